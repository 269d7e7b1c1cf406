#include "maps/map_server_format.h"

#include "maps/grid_image.h"
#include "maps/image_header.h"
#include "maps/text_numbers.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace cairn::maps {

namespace fs = std::filesystem;

namespace {

struct YamlEntry {
  std::string value;
  long long line = 0;
};

std::string located(const std::string &source, long long line, const std::string &key, const std::string &what) {
  return source + ": line " + std::to_string(line) + ": " + key + ": " + what;
}

std::string unquoted(std::string_view v) {
  v = text::trimmed(v);
  if (v.size() >= 2 && ((v.front() == '"' && v.back() == '"') || (v.front() == '\'' && v.back() == '\'')))
    v = v.substr(1, v.size() - 2);
  return std::string(v);
}

// The flat "key: value" subset of YAML that map_server files use; '#' starts a comment
// outside quotes. Nested blocks are not part of the format and are reported.
MapResult<std::map<std::string, YamlEntry>> parseFlatYaml(const std::string &yaml, const std::string &source) {
  std::map<std::string, YamlEntry> entries;
  std::istringstream in(yaml);
  std::string raw;
  long long lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    std::string line;
    char quote = 0;
    for (char c : raw) {
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#') {
        break;
      }
      line += c;
    }
    const std::string_view body = text::trimmed(line);
    if (body.empty() || body == "---" || body == "...") continue;
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos)
      return MapResult<std::map<std::string, YamlEntry>>::failure(source + ": line " + std::to_string(lineNo) +
                                                                  ": expected \"key: value\", got \"" + std::string(body) + "\"");
    const std::string key(text::trimmed(body.substr(0, colon)));
    if (entries.count(key))
      return MapResult<std::map<std::string, YamlEntry>>::failure(located(source, lineNo, key, "appears twice"));
    entries[key] = {std::string(text::trimmed(body.substr(colon + 1))), lineNo};
  }
  return entries;
}

bool classifiesAs(uint8_t pixel, CellState expected, const MapServerOptions &o) {
  return classifyMapServerPixel(pixel, o) == expected;
}

}  // namespace

const char *toString(MapServerMode mode) {
  switch (mode) {
    case MapServerMode::Trinary: return "trinary";
    case MapServerMode::Scale: return "scale";
    case MapServerMode::Raw: return "raw";
  }
  return "trinary";
}

CellState classifyMapServerPixel(double v, const MapServerOptions &o) {
  double p;
  if (o.mode == MapServerMode::Raw) {
    const double raw = o.negate ? 255.0 - v : v;
    if (raw > 100.0) return CellState::Unknown;
    p = raw / 100.0;
  } else {
    p = o.negate ? v / 255.0 : (255.0 - v) / 255.0;
  }
  if (p > o.occupiedThresh) return CellState::Occupied;
  if (p < o.freeThresh) return CellState::Free;
  return CellState::Unknown;
}

OccupancyGrid classifyMapServerImage(const cv::Mat &image, double resolution, WorldPoint origin,
                                     const MapServerOptions &options) {
  OccupancyGrid grid(image.cols, image.rows, resolution, resolution, origin, CellState::Unknown);
  const int channels = image.channels();
  const int colourChannels = (channels == 4 || channels == 2) ? channels - 1 : channels;
  // 256 possible means per channel count: classify each once, then look up.
  std::vector<CellState> lookup(static_cast<std::size_t>(255 * colourChannels + 1));
  for (std::size_t sum = 0; sum < lookup.size(); ++sum)
    lookup[sum] = classifyMapServerPixel(static_cast<double>(sum) / colourChannels, options);
  for (int y = 0; y < image.rows; ++y) {
    const uint8_t *px = image.ptr<uint8_t>(y);
    const int row = image.rows - 1 - y;
    for (int x = 0; x < image.cols; ++x, px += channels) {
      int sum = 0;
      for (int k = 0; k < colourChannels; ++k) sum += px[k];
      grid.set(x, row, lookup[static_cast<std::size_t>(sum)]);
    }
  }
  return grid;
}

MapResult<MapServerMap> parseMapServerYaml(const std::string &yaml, const std::string &yamlDir, const std::string &source) {
  using Result = MapResult<MapServerMap>;
  auto parsed = parseFlatYaml(yaml, source);
  if (!parsed) return Result::failure(parsed.error());
  const auto &entries = parsed.value();
  auto missing = [&](const std::string &key) { return Result::failure(source + ": " + key + ": missing (map_server needs it)"); };

  MapServerOptions options;
  auto it = entries.find("image");
  if (it == entries.end()) return missing("image");
  options.image = unquoted(it->second.value);
  if (options.image.empty()) return Result::failure(located(source, it->second.line, "image", "empty"));

  it = entries.find("resolution");
  if (it == entries.end()) return missing("resolution");
  const auto resolution = text::parseNumber(unquoted(it->second.value));
  if (!resolution || *resolution <= 0)
    return Result::failure(located(source, it->second.line, "resolution",
                                   "expected a positive number of metres per pixel, got \"" + it->second.value + "\""));

  it = entries.find("origin");
  if (it == entries.end()) return missing("origin");
  std::optional<std::vector<double>> xyz;
  if (const std::string_view v = text::trimmed(it->second.value); v.size() >= 2 && v.front() == '[' && v.back() == ']')
    xyz = text::parseNumberList(v.substr(1, v.size() - 2), ',', 3);
  if (!xyz)
    return Result::failure(located(source, it->second.line, "origin", "expected [x, y, yaw], got \"" + it->second.value + "\""));
  const WorldPoint originXY{(*xyz)[0], (*xyz)[1]};
  options.originYaw = (*xyz)[2];

  auto threshold = [&](const char *key, double &out) -> std::optional<std::string> {
    const auto e = entries.find(key);
    if (e == entries.end()) return std::nullopt;
    const auto t = text::parseNumber(unquoted(e->second.value));
    if (!t || *t < 0.0 || *t > 1.0)
      return located(source, e->second.line, key, "expected a number from 0 to 1, got \"" + e->second.value + "\"");
    out = *t;
    return std::nullopt;
  };
  if (auto err = threshold("occupied_thresh", options.occupiedThresh)) return Result::failure(*err);
  if (auto err = threshold("free_thresh", options.freeThresh)) return Result::failure(*err);
  // Inverted thresholds would make a pixel both free (p < free) and occupied (p > occupied).
  if (options.freeThresh > options.occupiedThresh) {
    const auto e = entries.find("free_thresh");
    return Result::failure(
        located(source, e != entries.end() ? e->second.line : entries.find("occupied_thresh")->second.line, "free_thresh",
                "free_thresh " + text::formatNumber(options.freeThresh) + " is above occupied_thresh " +
                    text::formatNumber(options.occupiedThresh) +
                    ": a pixel would be both free and occupied (free_thresh must not exceed occupied_thresh)"));
  }

  if (const auto e = entries.find("negate"); e != entries.end()) {
    const std::string n = unquoted(e->second.value);
    if (n == "0" || n == "false" || n == "False")
      options.negate = false;
    else if (n == "1" || n == "true" || n == "True")
      options.negate = true;
    else
      return Result::failure(located(source, e->second.line, "negate", "expected 0 or 1, got \"" + n + "\""));
  }
  if (const auto e = entries.find("mode"); e != entries.end()) {
    const std::string m = unquoted(e->second.value);
    if (m == "trinary")
      options.mode = MapServerMode::Trinary;
    else if (m == "scale")
      options.mode = MapServerMode::Scale;
    else if (m == "raw")
      options.mode = MapServerMode::Raw;
    else
      return Result::failure(located(source, e->second.line, "mode", "expected trinary, scale or raw, got \"" + m + "\""));
  }

  fs::path imagePath(options.image);
  if (imagePath.is_relative()) imagePath = fs::path(yamlDir) / imagePath;
  const std::string imageName = source + ": image \"" + options.image + "\"";
  std::error_code ec;
  if (!fs::is_regular_file(imagePath, ec)) return Result::failure(imageName + ": no such file (" + imagePath.string() + ")");
  std::string why;
  if (readImageHeader(imagePath.string(), &why).format.empty()) return Result::failure(imageName + ": " + why);
  cv::Mat image;
  try {
    image = cv::imread(imagePath.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception &e) { return Result::failure(imageName + ": " + e.what()); }
  if (image.empty()) return Result::failure(imageName + ": not an image OpenCV can read");
  if (image.depth() != CV_8U) return Result::failure(imageName + ": only 8-bit images are supported (map_server's own limit)");
  return MapServerMap{classifyMapServerImage(image, *resolution, originXY, options), options};
}

MapResult<MapServerMap> readMapServerYaml(const std::string &yamlPath) {
  std::ifstream in(yamlPath, std::ios::binary);
  if (!in) return MapResult<MapServerMap>::failure(yamlPath + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseMapServerYaml(buffer.str(), fs::path(yamlPath).parent_path().string(), yamlPath);
}

MapStatus writeMapServerYaml(const OccupancyGrid &grid, const std::string &yamlPath, MapServerOptions options) {
  if (grid.empty()) return MapStatus::failure(yamlPath + ": the grid is empty");
  if (std::abs(grid.cellWidth() - grid.cellHeight()) > 1e-12)
    return MapStatus::failure(yamlPath + ": map_server needs square cells, the grid's are " +
                              text::formatNumber(grid.cellWidth()) + " x " + text::formatNumber(grid.cellHeight()) + " m");
  GridImageValues values;
  if (options.negate)
    values = {static_cast<uint8_t>(255 - values.free), static_cast<uint8_t>(255 - values.occupied),
              static_cast<uint8_t>(255 - values.unknown)};
  if (options.mode == MapServerMode::Raw) values = {0, 100, 255};
  if (options.negate && options.mode == MapServerMode::Raw) values = {255, 155, 0};
  if (!classifiesAs(values.free, CellState::Free, options) || !classifiesAs(values.occupied, CellState::Occupied, options) ||
      !classifiesAs(values.unknown, CellState::Unknown, options))
    return MapStatus::failure(yamlPath + ": occupied_thresh " + text::formatNumber(options.occupiedThresh) + " and free_thresh " +
                              text::formatNumber(options.freeThresh) +
                              " would not read the written pixels back as occupied, free and unknown");

  const fs::path yaml(yamlPath);
  if (options.image.empty()) options.image = yaml.stem().string() + ".pgm";
  fs::path imagePath(options.image);
  if (imagePath.is_relative()) imagePath = yaml.parent_path() / imagePath;
  if (auto status = writeGridImage(grid, imagePath.string(), values); !status) return status;

  std::ofstream out(yamlPath, std::ios::binary | std::ios::trunc);
  if (!out) return MapStatus::failure(yamlPath + ": cannot open for writing");
  out << "image: " << options.image << "\n"
      << "mode: " << toString(options.mode) << "\n"
      << "resolution: " << text::formatNumber(grid.cellWidth()) << "\n"
      << "origin: [" << text::formatNumber(grid.origin().x) << ", " << text::formatNumber(grid.origin().y) << ", "
      << text::formatNumber(options.originYaw) << "]\n"
      << "negate: " << (options.negate ? 1 : 0) << "\n"
      << "occupied_thresh: " << text::formatNumber(options.occupiedThresh) << "\n"
      << "free_thresh: " << text::formatNumber(options.freeThresh) << "\n";
  out.close();
  if (!out) return MapStatus::failure(yamlPath + ": write failed");
  return MapStatus::success();
}

}  // namespace cairn::maps
