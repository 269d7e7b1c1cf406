// Arbitrary bytes through the MAPINFO and map_server readers. A grid that reads must be
// well formed (cells = cols × rows, positive cell sizes, extent within the cells), and
// must write and read back equal: MAPINFO as text, map_server through a scratch folder.
#include "fuzz/map_formats_fuzz.h"

#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"

#include <QTemporaryDir>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

using namespace cairn::maps;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// Written files go here; one folder per process, reused by every input.
const std::string &scratch() {
  static QTemporaryDir dir;
  static const std::string path = dir.path().toStdString();
  check(dir.isValid());
  return path;
}

void writeFile(const std::string &path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  check(static_cast<bool>(out));
}

void checkWellFormed(const OccupancyGrid &g) {
  check(g.cols() >= 0 && g.rows() >= 0);
  check(g.cellCount() == static_cast<std::size_t>(g.cols()) * static_cast<std::size_t>(g.rows()));
  check(std::isfinite(g.cellWidth()) && g.cellWidth() > 0 && std::isfinite(g.cellHeight()) && g.cellHeight() > 0);
  check(std::isfinite(g.origin().x) && std::isfinite(g.origin().y));
  check(g.extentWidth() <= g.cols() * g.cellWidth() && g.extentHeight() <= g.rows() * g.cellHeight());
  for (CellState s : g.cells()) check(s == CellState::Free || s == CellState::Occupied || s == CellState::Unknown);
}

}  // namespace

int cairnFuzzMapInfo(const uint8_t *data, size_t size) {
  const std::string xml(reinterpret_cast<const char *>(data), size);
  const auto r = parseMapInfoXml(xml, "fuzz");
  if (!r) {
    check(r.error().rfind("fuzz: line ", 0) == 0);  // errors name the source and the line
    return 0;
  }
  const OccupancyGrid &grid = r.value();
  checkWellFormed(grid);
  check(!grid.empty());  // a MAPINFO with a positive MAPSIZE has at least one cell
  const auto again = parseMapInfoXml(mapInfoXml(grid), "again");
  check(again.ok());
  // The file keeps centimetres as shortest round-trip decimals, so geometry may move by an ulp.
  check(again.value().sameAs(
      grid, 1e-9 * (1 + std::abs(grid.origin().x) + std::abs(grid.origin().y) + grid.extentWidth() + grid.extentHeight())));
  return 0;
}

int cairnFuzzMapServer(const uint8_t *data, size_t size) {
  const std::string_view input(reinterpret_cast<const char *>(data), size);
  constexpr std::string_view kSplit = "\n---- image\n";
  const std::size_t split = input.find(kSplit);
  const std::string yaml(input.substr(0, split));
  const std::string_view image = split == std::string_view::npos ? std::string_view() : input.substr(split + kSplit.size());
  const std::string dir = scratch();
  // The last input's written map must not be there for this one's YAML to name.
  std::remove((dir + "/back.yaml").c_str());
  std::remove((dir + "/back.pgm").c_str());
  writeFile(dir + "/map.pgm", image);
  const auto r = parseMapServerYaml(yaml, dir, "fuzz");
  if (!r) {
    check(r.error().rfind("fuzz: ", 0) == 0);
    return 0;
  }
  const MapServerMap &map = r.value();
  checkWellFormed(map.grid);
  check(map.options.freeThresh <= map.options.occupiedThresh);
  if (map.grid.empty()) return 0;
  // Written with the options read (or map_saver's defaults when those could not hold the
  // three values), read back: the same grid.
  MapServerOptions options = map.options;
  options.image = "back.pgm";
  MapStatus written = writeMapServerYaml(map.grid, dir + "/back.yaml", options);
  if (!written) {
    check(written.error.find("would not read") != std::string::npos);
    options = MapServerOptions{};
    options.image = "back.pgm";
    options.originYaw = map.options.originYaw;
    written = writeMapServerYaml(map.grid, dir + "/back.yaml", options);
  }
  check(written.ok());
  const auto back = readMapServerYaml(dir + "/back.yaml");
  check(back.ok());
  check(back.value().grid.sameAs(map.grid, 1e-9 * (1 + std::abs(map.grid.origin().x) + std::abs(map.grid.origin().y))));
  check(back.value().grid.cells() == map.grid.cells());
  return 0;
}
