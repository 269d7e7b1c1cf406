#include "maps/line_map_format.h"

#include "maps/text_numbers.h"

#include <QByteArray>
#include <QFile>
#include <QXmlStreamReader>

#include <cmath>
#include <fstream>
#include <numbers>

namespace cairn::maps {

namespace {

constexpr double kEndPointTolerance = 0.01;  // metres: hand edits may round a little

std::string located(const std::string &source, long long line, const std::string &element, const std::string &what) {
  std::string s = source + ": line " + std::to_string(line) + ": ";
  if (!element.empty()) s += element + ": ";
  return s + what;
}

}  // namespace

MapResult<LineMap> parseLineMapXml(const std::string &xml, const std::string &source) {
  using Result = MapResult<LineMap>;
  QXmlStreamReader reader(QByteArray::fromRawData(xml.data(), static_cast<qsizetype>(xml.size())));
  if (!reader.readNextStartElement())
    return Result::failure(
        located(source, reader.lineNumber(), "", reader.hasError() ? reader.errorString().toStdString() : "no root element"));
  if (reader.name() != QLatin1String("LINEMAP"))
    return Result::failure(located(source, reader.lineNumber(), "",
                                   "root element is <" + reader.name().toString().toStdString() + ">, expected <LINEMAP>"));
  if (const auto version = reader.attributes().value("version"); !version.isEmpty() && version != QLatin1String("1"))
    return Result::failure(located(source, reader.lineNumber(), "LINEMAP",
                                   "version " + version.toString().toStdString() + " is not supported (this reader knows 1)"));

  // Reads attribute `name` of the current element as a number, or explains why not.
  auto number = [&](const char *element, const char *name, double &out) -> std::optional<std::string> {
    const QStringView text = reader.attributes().value(QLatin1String(name));
    if (text.isNull()) return located(source, reader.lineNumber(), element, std::string("attribute ") + name + " missing");
    const auto v = text::parseNumber(text.toString().toStdString());
    if (!v)
      return located(source, reader.lineNumber(), element,
                     std::string("attribute ") + name + " is \"" + text.toString().toStdString() + "\", not a number");
    out = *v;
    return std::nullopt;
  };

  LineMap map;
  bool haveFrame = false;
  std::vector<LineMapSegment> segments;
  while (reader.readNextStartElement()) {
    const std::string name = reader.name().toString().toStdString();
    const long long line = reader.lineNumber();
    if (name == "FRAME") {
      if (haveFrame) return Result::failure(located(source, line, name, "appears twice"));
      if (const auto origin = reader.attributes().value("origin"); !origin.isEmpty() && origin != QLatin1String("image-centre"))
        return Result::failure(located(
            source, line, name, "origin \"" + origin.toString().toStdString() + "\" is not supported (expected image-centre)"));
      if (const auto units = reader.attributes().value("units"); !units.isEmpty() && units != QLatin1String("m"))
        return Result::failure(
            located(source, line, name, "units \"" + units.toString().toStdString() + "\" are not supported (expected m)"));
      double w = 0, h = 0, scale = 0;
      for (auto [attr, out] : {std::pair{"imageWidth", &w}, std::pair{"imageHeight", &h}, std::pair{"cmPerPixel", &scale}})
        if (auto err = number("FRAME", attr, *out)) return Result::failure(*err);
      if (w < 0 || h < 0 || w != std::floor(w) || h != std::floor(h) || w > 1e7 || h > 1e7)
        return Result::failure(located(source, line, name, "imageWidth and imageHeight must be whole numbers of pixels"));
      if (!(scale > 0)) return Result::failure(located(source, line, name, "cmPerPixel must be positive"));
      map = LineMap(static_cast<int>(w), static_cast<int>(h), scale);
      haveFrame = true;
      reader.skipCurrentElement();
    } else if (name == "LINE") {
      LineMapSegment s;
      for (auto [attr, out] : {std::pair{"rho", &s.rho}, std::pair{"theta", &s.theta}, std::pair{"x1", &s.start.x},
                               std::pair{"y1", &s.start.y}, std::pair{"x2", &s.end.x}, std::pair{"y2", &s.end.y}})
        if (auto err = number("LINE", attr, *out)) return Result::failure(*err);
      if (s.rho < 0) return Result::failure(located(source, line, name, "rho must be ≥ 0 (Hessian normal form)"));
      if (s.theta <= -std::numbers::pi - 1e-12 || s.theta > std::numbers::pi + 1e-12)
        return Result::failure(located(source, line, name, "theta must lie in (−π, π]"));
      const double off = std::max(std::abs(s.signedDistance(s.start)), std::abs(s.signedDistance(s.end)));
      if (off > kEndPointTolerance)
        return Result::failure(
            located(source, line, name, "an end point lies " + text::formatNumber(off) + " m off the line (rho, theta)"));
      segments.push_back(s);
      reader.skipCurrentElement();
    } else {
      reader.skipCurrentElement();
    }
  }
  if (reader.hasError()) return Result::failure(located(source, reader.lineNumber(), "", reader.errorString().toStdString()));
  if (!haveFrame) return Result::failure(located(source, reader.lineNumber(), "FRAME", "missing"));
  map.segments() = std::move(segments);
  return map;
}

MapResult<LineMap> readLineMapFile(const std::string &path) {
  QFile file(QString::fromStdString(path));
  if (!file.open(QIODevice::ReadOnly))
    return MapResult<LineMap>::failure(path + ": cannot open: " + file.errorString().toStdString());
  return parseLineMapXml(file.readAll().toStdString(), path);
}

std::string lineMapXml(const LineMap &map) {
  using text::formatNumber;
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<LINEMAP version=\"1\">\n";
  out += "  <FRAME origin=\"image-centre\" units=\"m\" imageWidth=\"" + std::to_string(map.imageWidth()) + "\" imageHeight=\"" +
         std::to_string(map.imageHeight()) + "\" cmPerPixel=\"" + formatNumber(map.cmPerPixel()) + "\"/>\n";
  for (const LineMapSegment &s : map.segments()) {
    out += "  <LINE rho=\"" + formatNumber(s.rho) + "\" theta=\"" + formatNumber(s.theta) + "\" x1=\"" + formatNumber(s.start.x) +
           "\" y1=\"" + formatNumber(s.start.y) + "\" x2=\"" + formatNumber(s.end.x) + "\" y2=\"" + formatNumber(s.end.y) +
           "\"/>\n";
  }
  out += "</LINEMAP>\n";
  return out;
}

MapStatus writeLineMapFile(const LineMap &map, const std::string &path) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return MapStatus::failure(path + ": cannot open for writing");
  file << lineMapXml(map);
  file.close();
  if (!file) return MapStatus::failure(path + ": write failed");
  return MapStatus::success();
}

}  // namespace cairn::maps
