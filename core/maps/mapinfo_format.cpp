#include "maps/mapinfo_format.h"

#include "maps/text_numbers.h"

#include <QByteArray>
#include <QFile>
#include <QXmlStreamReader>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace cairn::maps {

namespace {

constexpr double kCmPerMetre = 100.0;
// Refuse sizes whose cell count would not fit in memory rather than trying to allocate.
constexpr double kMaxCells = 4.0e8;

std::string located(const std::string &source, long long line, const std::string &element, const std::string &what) {
  std::string s = source + ": line " + std::to_string(line) + ": ";
  if (!element.empty()) s += element + ": ";
  return s + what;
}

}  // namespace

// GRIDDATA's values in file order: comma-separated -1/0/1, blanks and line breaks
// allowed, one trailing comma tolerated. The error ("" when every value was read); more
// than cols x rows values is one. `values` grows with the data read, never with what
// MAPSIZE asks for, so a short file cannot make the reader allocate a large grid.
std::string readGridData(const std::string &gridData, long long gridDataLine, const std::string &source, int cols, int rows,
                         std::vector<CellState> *values) {
  const std::size_t limit = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  values->clear();
  long long line = gridDataLine;
  std::size_t pos = 0;
  const std::size_t n = gridData.size();
  while (pos < n) {
    std::size_t end = pos;
    while (end < n && gridData[end] != ',') ++end;
    const std::string_view token = text::trimmed(std::string_view(gridData).substr(pos, end - pos));
    const std::size_t tokenStart = token.empty() ? end : static_cast<std::size_t>(token.data() - gridData.data());
    for (std::size_t i = pos; i < tokenStart; ++i)
      if (gridData[i] == '\n') ++line;
    const long long tokenLine = line;
    for (std::size_t i = tokenStart; i < end; ++i)
      if (gridData[i] == '\n') ++line;
    const bool lastToken = end >= n;
    if (token.empty() && lastToken && !values->empty()) break;  // trailing comma or blanks
    CellState state;
    if (token == "0")
      state = CellState::Free;
    else if (token == "1")
      state = CellState::Occupied;
    else if (token == "-1")
      state = CellState::Unknown;
    else
      return located(source, tokenLine, "GRIDDATA",
                     "value " + std::to_string(values->size() + 1) + " is \"" + std::string(token) +
                         "\" (allowed: 0 free, 1 occupied, -1 unknown)");
    if (values->size() >= limit)
      return located(source, tokenLine, "GRIDDATA",
                     "more than the " + std::to_string(limit) + " values MAPSIZE / GRIDSIZE give (" + std::to_string(cols) +
                         " x " + std::to_string(rows) + " cells)");
    values->push_back(state);
    pos = end + 1;
  }
  return {};
}

MapResult<OccupancyGrid> parseMapInfoXml(const std::string &xml, const std::string &source) {
  using Result = MapResult<OccupancyGrid>;
  QXmlStreamReader reader(QByteArray::fromRawData(xml.data(), static_cast<qsizetype>(xml.size())));
  if (!reader.readNextStartElement()) {
    return Result::failure(
        located(source, reader.lineNumber(), "", reader.hasError() ? reader.errorString().toStdString() : "no root element"));
  }
  if (reader.name() != QLatin1String("MAPINFO")) {
    return Result::failure(located(source, reader.lineNumber(), "",
                                   "root element is <" + reader.name().toString().toStdString() + ">, expected <MAPINFO>"));
  }

  struct Pair {
    std::vector<double> v;
    long long line = 0;
  };
  std::optional<Pair> origin, mapSize, gridSize;
  std::string gridData;
  long long gridDataLine = 0;
  bool haveGridData = false;

  while (reader.readNextStartElement()) {
    const std::string name = reader.name().toString().toStdString();
    const long long line = reader.lineNumber();
    if (name == "MAPORIGIN" || name == "MAPSIZE" || name == "GRIDSIZE") {
      const std::string text = reader.readElementText().toStdString();
      if (reader.hasError()) break;
      auto &slot = name == "MAPORIGIN" ? origin : name == "MAPSIZE" ? mapSize : gridSize;
      if (slot) return Result::failure(located(source, line, name, "appears twice"));
      const auto numbers = text::parseNumberList(text, ',', 2);
      if (!numbers)
        return Result::failure(located(source, line, name, "expected two numbers \"a,b\" in cm, got \"" + text + "\""));
      slot = Pair{*numbers, line};
    } else if (name == "GRIDDATA") {
      if (haveGridData) return Result::failure(located(source, line, name, "appears twice"));
      gridDataLine = line;
      gridData = reader.readElementText().toStdString();
      if (reader.hasError()) break;
      haveGridData = true;
    } else {
      reader.skipCurrentElement();
    }
  }
  if (reader.hasError()) return Result::failure(located(source, reader.lineNumber(), "", reader.errorString().toStdString()));

  const long long endLine = reader.lineNumber();
  if (!mapSize) return Result::failure(located(source, endLine, "MAPSIZE", "missing"));
  if (!gridSize) return Result::failure(located(source, endLine, "GRIDSIZE", "missing"));
  if (!haveGridData) return Result::failure(located(source, endLine, "GRIDDATA", "missing"));
  const WorldPoint originM = origin ? WorldPoint{origin->v[0] / kCmPerMetre, origin->v[1] / kCmPerMetre} : WorldPoint{};

  const double cellW = gridSize->v[0], cellH = gridSize->v[1];
  const double mapW = mapSize->v[0], mapH = mapSize->v[1];
  if (cellW <= 0 || cellH <= 0)
    return Result::failure(located(source, gridSize->line, "GRIDSIZE", "cell sizes must be positive"));
  if (mapW <= 0 || mapH <= 0) return Result::failure(located(source, mapSize->line, "MAPSIZE", "map sizes must be positive"));
  // 1e-9 keeps a MAPSIZE that is an exact multiple from growing a spurious partial cell;
  // a positive size below 1e-9 cells is still one (partial) cell, not zero rows, whose
  // product with an infinite column count was NaN and slipped past the size check.
  const double colsD = std::max(1.0, std::ceil(mapW / cellW - 1e-9)), rowsD = std::max(1.0, std::ceil(mapH / cellH - 1e-9));
  if (colsD * rowsD > kMaxCells)
    return Result::failure(
        located(source, mapSize->line, "MAPSIZE",
                "grid of " + text::formatNumber(colsD) + " x " + text::formatNumber(rowsD) + " cells is too large"));
  const int cols = static_cast<int>(colsD), rows = static_cast<int>(rowsD);
  std::vector<CellState> values;
  if (std::string error = readGridData(gridData, gridDataLine, source, cols, rows, &values); !error.empty())
    return Result::failure(error);
  const std::size_t cells = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  if (values.size() != cells)
    return Result::failure(located(source, gridDataLine, "GRIDDATA",
                                   "has " + std::to_string(values.size()) + " values, MAPSIZE / GRIDSIZE give " +
                                       std::to_string(cols) + " x " + std::to_string(rows) + " = " + std::to_string(cells)));

  OccupancyGrid grid(cols, rows, cellW / kCmPerMetre, cellH / kCmPerMetre, originM, CellState::Unknown);
  grid.setExtent(mapW / kCmPerMetre, mapH / kCmPerMetre);
  grid.cells() = std::move(values);
  return grid;
}

MapResult<OccupancyGrid> readMapInfoFile(const std::string &path) {
  QFile file(QString::fromStdString(path));
  if (!file.open(QIODevice::ReadOnly))
    return MapResult<OccupancyGrid>::failure(path + ": cannot open: " + file.errorString().toStdString());
  const QByteArray bytes = file.readAll();
  return parseMapInfoXml(bytes.toStdString(), path);
}

std::string mapInfoXml(const OccupancyGrid &grid) {
  auto pair = [](double a, double b) { return text::formatNumber(a * kCmPerMetre) + "," + text::formatNumber(b * kCmPerMetre); };
  std::string out;
  out.reserve(grid.cellCount() * 2 + 256);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<MAPINFO>\n";
  out += "  <MAPORIGIN>" + pair(grid.origin().x, grid.origin().y) + "</MAPORIGIN>\n";
  out += "  <MAPSIZE>" + pair(grid.extentWidth(), grid.extentHeight()) + "</MAPSIZE>\n";
  out += "  <GRIDSIZE>" + pair(grid.cellWidth(), grid.cellHeight()) + "</GRIDSIZE>\n";
  out += "  <GRIDDATA>";
  bool first = true;
  for (CellState s : grid.cells()) {
    if (!first) out += ',';
    first = false;
    out += s == CellState::Free ? "0" : s == CellState::Occupied ? "1" : "-1";
  }
  out += "</GRIDDATA>\n</MAPINFO>\n";
  return out;
}

MapStatus writeMapInfoFile(const OccupancyGrid &grid, const std::string &path) {
  if (grid.empty()) return MapStatus::failure(path + ": the grid is empty");
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return MapStatus::failure(path + ": cannot open for writing");
  file << mapInfoXml(grid);
  file.close();
  if (!file) return MapStatus::failure(path + ": write failed");
  return MapStatus::success();
}

}  // namespace cairn::maps
