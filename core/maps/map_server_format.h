#pragma once
// ROS map_server maps: a YAML file plus an image (PGM, PNG …), with map_server's
// documented semantics (wiki.ros.org/map_server):
//   p = (255 − v) / 255, or v / 255 with negate (v = mean of the colour channels);
//   occupied if p > occupied_thresh, free if p < free_thresh, otherwise unknown.
// The image's top row is the map's highest y. Cairn's grid is trinary, so in "scale" mode
// the in-between values (map_server's 1–99) load as unknown; "raw" reads v as 0–100 with
// p = v / 100 and values above 100 unknown. The origin's yaw is kept but not applied,
// as map_server's consumers mostly do. Writing gives map_saver's trinary 0/254/205.

#include "maps/map_result.h"
#include "maps/occupancy_grid.h"

#include <opencv2/core.hpp>

#include <string>

namespace cairn::maps {

enum class MapServerMode { Trinary, Scale, Raw };

/// The YAML's fields other than resolution and origin x, y (those live in the grid).
struct MapServerOptions {
  std::string image;  ///< as written in the YAML; the writer defaults it to <yaml stem>.pgm
  MapServerMode mode = MapServerMode::Trinary;
  bool negate = false;
  double occupiedThresh = 0.65;  ///< the ROS tutorials' values; used when the YAML omits them
  double freeThresh = 0.196;
  double originYaw = 0.0;  ///< radians, kept for the round trip
};

struct MapServerMap {
  OccupancyGrid grid;
  MapServerOptions options;
};

/// Reads the YAML and the image it names (relative to the YAML's folder).
/// Errors read "map.yaml: line 3: resolution: …" or "map.yaml: image "x.pgm": …".
MapResult<MapServerMap> readMapServerYaml(const std::string &yamlPath);
/// The YAML text alone; `yamlDir` resolves a relative image path.
MapResult<MapServerMap> parseMapServerYaml(const std::string &yaml, const std::string &yamlDir,
                                           const std::string &sourceName = "map.yaml");
/// map_server's pixel rule applied to an 8-bit image (1, 3 or 4 channels; alpha ignored).
OccupancyGrid classifyMapServerImage(const cv::Mat &image, double resolution, WorldPoint origin, const MapServerOptions &options);
CellState classifyMapServerPixel(double channelMean, const MapServerOptions &options);

/// Writes the YAML and the image beside it. Needs square cells; fails if the thresholds
/// would not read the written values 0/254/205 back as occupied/free/unknown.
MapStatus writeMapServerYaml(const OccupancyGrid &grid, const std::string &yamlPath, MapServerOptions options = {});

const char *toString(MapServerMode mode);

}  // namespace cairn::maps
