#include "sim/world.h"

#include "maps/automatic_grid.h"
#include "maps/line_map.h"
#include "maps/line_map_format.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "maps/plan_image.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cairn::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string lowerExtension(const std::string &path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Ray (x, y) + t (dx, dy) against segment s; t or −1.
double raySegment(double x, double y, double dx, double dy, const WallSegment &s) {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  const double denom = dx * ey - dy * ex;
  if (std::fabs(denom) < 1e-12) return -1.0;  // parallel
  const double t = ((s.ax - x) * ey - (s.ay - y) * ex) / denom;
  const double u = ((s.ax - x) * dy - (s.ay - y) * dx) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return -1.0;
  return t;
}

// floor(v) as an index clamped to [lo, hi]; NaN gives lo. Clamped in double first, so a
// coordinate far off the map never overflows int.
int clampedIndex(double v, int lo, int hi) {
  if (!(v > lo)) return lo;
  if (v >= hi) return hi;
  return int(std::floor(v));
}
int bucketIndex(double v, int count) { return clampedIndex(v, 0, count - 1); }

// Distance from p to segment s, and the closest point.
double pointSegment(double x, double y, const WallSegment &s, double *px, double *py) {
  const double ex = s.bx - s.ax, ey = s.by - s.ay;
  const double len2 = ex * ex + ey * ey;
  double u = len2 > 0.0 ? ((x - s.ax) * ex + (y - s.ay) * ey) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  *px = s.ax + u * ex;
  *py = s.ay + u * ey;
  return std::hypot(*px - x, *py - y);
}

}  // namespace

SimResult<std::vector<Landmark>> World::loadLandmarks(const std::string &path) {
  using Result = SimResult<std::vector<Landmark>>;
  std::ifstream in(path);
  if (!in) return Result::failure(path + ": cannot read the landmark file");
  std::vector<Landmark> landmarks;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first)) continue;  // blank or comment
    const std::string at = path + ": line " + std::to_string(number) + ": ";
    std::istringstream idText(first);
    long id = 0;
    double x = 0, y = 0;
    std::string extra;
    if (!(idText >> id) || !idText.eof() || !(fields >> x >> y) || (fields >> extra))
      return Result::failure(at + "expected \"ID X Y\" (a whole number and two coordinates in metres)");
    if (id < 1 || id > 65535) return Result::failure(at + "landmark ID " + std::to_string(id) + " is outside 1-65535");
    if (!std::isfinite(x) || !std::isfinite(y)) return Result::failure(at + "coordinates must be finite");
    for (const Landmark &l : landmarks)
      if (l.id == id) return Result::failure(at + "landmark " + std::to_string(id) + " is listed twice");
    landmarks.push_back({int(id), x, y});
  }
  if (landmarks.empty()) return Result::failure(path + ": the landmark file lists no landmarks");
  return landmarks;
}

SimResult<World> World::load(const std::string &path, const WorldLoadOptions &options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return SimResult<World>::failure(path + ": no such world file");
  const std::string ext = lowerExtension(path);
  World world;
  if (ext == ".xml") {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const std::string xml = text.str();
    if (xml.find("<LINEMAP") != std::string::npos) {
      auto map = maps::parseLineMapXml(xml, path);
      if (!map) return SimResult<World>::failure(map.error());
      if (map->segments().empty()) return SimResult<World>::failure(path + ": the line map has no walls");
      world = fromLineMap(map.value());
    } else if (xml.find("<MAPINFO") != std::string::npos) {
      auto grid = maps::parseMapInfoXml(xml, path);
      if (!grid) return SimResult<World>::failure(grid.error());
      world = fromGrid(grid.value());
    } else {
      return SimResult<World>::failure(path + ": neither a MAPINFO grid nor a LINEMAP (no <MAPINFO> or <LINEMAP> element)");
    }
  } else if (ext == ".yaml" || ext == ".yml") {
    auto map = maps::readMapServerYaml(path);
    if (!map) return SimResult<World>::failure(map.error());
    world = fromGrid(map->grid);
  } else if (ext == ".png" || ext == ".pgm" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
             ext == ".tiff") {
    auto plan = maps::loadPlanImage(path);
    if (!plan) return SimResult<World>::failure(plan.error());
    maps::AutomaticGridOptions grid;
    grid.cellWidthCm = grid.cellHeightCm = options.planCellCm;
    grid.cmPerPixel = options.planCmPerPixel;
    grid.freePercent = 90.0;
    grid.unknownPercent = 40.0;
    auto g = maps::automaticGridFromPlan(plan.value(), grid);
    if (!g) return SimResult<World>::failure(path + ": " + g.error());
    world = fromGrid(g.value());
  } else {
    return SimResult<World>::failure(path + ": unknown world format '" + ext +
                                     "' (expected a MAPINFO or LINEMAP .xml, a map_server .yaml or a floor-plan image)");
  }
  if (world.wallCount() == 0) return SimResult<World>::failure(path + ": the world has no walls");
  world.wallHeight_ = options.wallHeight;
  return world;
}

World World::fromGrid(const maps::OccupancyGrid &grid) {
  World w;
  w.isGrid_ = true;
  w.cols_ = grid.cols();
  w.rows_ = grid.rows();
  w.cellW_ = grid.cellWidth();
  w.cellH_ = grid.cellHeight();
  w.originX_ = grid.origin().x;
  w.originY_ = grid.origin().y;
  w.minX_ = w.originX_;
  w.minY_ = w.originY_;
  w.maxX_ = w.originX_ + w.cols_ * w.cellW_;
  w.maxY_ = w.originY_ + w.rows_ * w.cellH_;
  w.solid_.resize(grid.cellCount());
  for (std::size_t i = 0; i < grid.cellCount(); ++i) {
    w.solid_[i] = grid.cells()[i] != maps::CellState::Free ? 1 : 0;
    w.solidCells_ += w.solid_[i];
  }
  return w;
}

World World::fromLineMap(const maps::LineMap &map) {
  const auto [dx, dy] = map.cornerFrameOffset();
  std::vector<WallSegment> walls;
  walls.reserve(map.segments().size());
  for (const auto &s : map.segments()) walls.push_back({s.start.x + dx, s.start.y + dy, s.end.x + dx, s.end.y + dy});
  return fromSegments(std::move(walls));
}

World World::fromSegments(std::vector<WallSegment> walls) {
  World w;
  w.walls_ = std::move(walls);
  w.buildBuckets();
  return w;
}

void World::buildBuckets() {
  if (walls_.empty()) return;
  minX_ = minY_ = kInf;
  maxX_ = maxY_ = -kInf;
  for (const auto &s : walls_) {
    minX_ = std::min({minX_, s.ax, s.bx});
    maxX_ = std::max({maxX_, s.ax, s.bx});
    minY_ = std::min({minY_, s.ay, s.by});
    maxY_ = std::max({maxY_, s.ay, s.by});
  }
  // Buckets of about 1 m, a margin so points just outside the walls still find them.
  minX_ -= 1.0;
  minY_ -= 1.0;
  maxX_ += 1.0;
  maxY_ += 1.0;
  bucketSize_ = std::max(0.5, std::max(maxX_ - minX_, maxY_ - minY_) / 256.0);
  bucketCols_ = int(std::ceil((maxX_ - minX_) / bucketSize_));
  bucketRows_ = int(std::ceil((maxY_ - minY_) / bucketSize_));
  buckets_.assign(std::size_t(bucketCols_) * std::size_t(bucketRows_), {});
  for (uint32_t i = 0; i < walls_.size(); ++i) {
    const auto &s = walls_[i];
    const int c0 = std::clamp(int((std::min(s.ax, s.bx) - minX_) / bucketSize_), 0, bucketCols_ - 1);
    const int c1 = std::clamp(int((std::max(s.ax, s.bx) - minX_) / bucketSize_), 0, bucketCols_ - 1);
    const int r0 = std::clamp(int((std::min(s.ay, s.by) - minY_) / bucketSize_), 0, bucketRows_ - 1);
    const int r1 = std::clamp(int((std::max(s.ay, s.by) - minY_) / bucketSize_), 0, bucketRows_ - 1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) buckets_[std::size_t(r) * std::size_t(bucketCols_) + std::size_t(c)].push_back(i);
  }
}

bool World::solid(int col, int row) const {
  if (col < 0 || row < 0 || col >= cols_ || row >= rows_) return false;
  return solid_[std::size_t(row) * std::size_t(cols_) + std::size_t(col)] != 0;
}

double World::castRay(double x, double y, double angle, double maxRange) const {
  return isGrid_ ? castGrid(x, y, angle, maxRange) : castSegments(x, y, angle, maxRange);
}

// Amanatides–Woo voxel walk: visits every cell the ray crosses, in order. The ray is
// clipped to the grid's box first, so a start far outside (a client may send any number)
// neither overflows a cell index nor walks empty space cell by cell; inside, a straight
// ray crosses at most cols + rows cells, which bounds the loop for any input.
double World::castGrid(double x, double y, double angle, double maxRange) const {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(angle) || !(maxRange >= 0.0)) return -1.0;
  if (cols_ <= 0 || rows_ <= 0) return -1.0;
  const double dx = std::cos(angle), dy = std::sin(angle);
  double tEnter = 0.0, tExit = maxRange;
  auto clip = [&](double p, double d, double lo, double hi) {
    if (std::fabs(d) <= 1e-15) return p >= lo && p <= hi;  // parallel to this slab: inside it or never
    double t0 = (lo - p) / d, t1 = (hi - p) / d;
    if (t0 > t1) std::swap(t0, t1);
    tEnter = std::max(tEnter, t0);
    tExit = std::min(tExit, t1);
    return true;
  };
  if (!clip(x, dx, minX_, maxX_) || !clip(y, dy, minY_, maxY_) || tEnter > tExit) return -1.0;
  const double px = x + tEnter * dx, py = y + tEnter * dy;
  // The entry point lies on the box (up to rounding): clamp to its cells before converting.
  int col = int(std::clamp(std::floor((px - originX_) / cellW_), 0.0, double(cols_ - 1)));
  int row = int(std::clamp(std::floor((py - originY_) / cellH_), 0.0, double(rows_ - 1)));
  if (solid(col, row)) return tEnter;
  const int stepC = dx > 0 ? 1 : -1, stepR = dy > 0 ? 1 : -1;
  double tMaxX = kInf, tMaxY = kInf, tDeltaX = kInf, tDeltaY = kInf;
  if (std::fabs(dx) > 1e-15) {
    const double edge = originX_ + (dx > 0 ? col + 1 : col) * cellW_;
    tMaxX = tEnter + std::max(0.0, (edge - px) / dx);
    tDeltaX = cellW_ / std::fabs(dx);
  }
  if (std::fabs(dy) > 1e-15) {
    const double edge = originY_ + (dy > 0 ? row + 1 : row) * cellH_;
    tMaxY = tEnter + std::max(0.0, (edge - py) / dy);
    tDeltaY = cellH_ / std::fabs(dy);
  }
  const int64_t maxSteps = int64_t(cols_) + int64_t(rows_) + 2;
  for (int64_t i = 0; i < maxSteps; ++i) {
    double t;
    if (tMaxX < tMaxY) {
      t = tMaxX;
      col += stepC;
      tMaxX += tDeltaX;
    } else {
      t = tMaxY;
      row += stepR;
      tMaxY += tDeltaY;
    }
    if (t > maxRange) return -1.0;
    if (col < 0 || col >= cols_ || row < 0 || row >= rows_) return -1.0;  // left the grid: nothing out there
    if (solid(col, row)) return t;
  }
  return -1.0;
}

double World::castSegments(double x, double y, double angle, double maxRange) const {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(angle) || !(maxRange >= 0.0)) return -1.0;
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = kInf;
  if (x < minX_ || y < minY_ || x >= maxX_ || y >= maxY_) {  // outside the buckets: test every wall
    for (const auto &s : walls_) {
      const double t = raySegment(x, y, dx, dy, s);
      if (t >= 0.0 && t < best) best = t;
    }
    return best < kInf && best <= maxRange ? best : -1.0;  // an infinite range finds no hit as infinity
  }
  int col = bucketIndex((x - minX_) / bucketSize_, bucketCols_), row = bucketIndex((y - minY_) / bucketSize_, bucketRows_);
  const int stepC = dx > 0 ? 1 : -1, stepR = dy > 0 ? 1 : -1;
  double tMaxX = kInf, tMaxY = kInf, tDeltaX = kInf, tDeltaY = kInf;
  if (std::fabs(dx) > 1e-15) {
    tMaxX = (minX_ + (dx > 0 ? col + 1 : col) * bucketSize_ - x) / dx;
    tDeltaX = bucketSize_ / std::fabs(dx);
  }
  if (std::fabs(dy) > 1e-15) {
    tMaxY = (minY_ + (dy > 0 ? row + 1 : row) * bucketSize_ - y) / dy;
    tDeltaY = bucketSize_ / std::fabs(dy);
  }
  // The walk crosses at most cols + rows buckets; the bound holds whatever the input.
  const int64_t maxSteps = int64_t(bucketCols_) + int64_t(bucketRows_) + 2;
  for (int64_t step = 0; step < maxSteps; ++step) {
    for (uint32_t i : buckets_[std::size_t(row) * std::size_t(bucketCols_) + std::size_t(col)]) {
      const double t = raySegment(x, y, dx, dy, walls_[i]);
      if (t >= 0.0 && t < best) best = t;
    }
    const double exit = std::min(tMaxX, tMaxY);
    if (best <= exit) break;  // nothing in a later bucket can be nearer
    if (exit > maxRange) break;
    if (tMaxX < tMaxY) {
      col += stepC;
      tMaxX += tDeltaX;
    } else {
      row += stepR;
      tMaxY += tDeltaY;
    }
    if (col < 0 || row < 0 || col >= bucketCols_ || row >= bucketRows_) break;
  }
  return best < kInf && best <= maxRange ? best : -1.0;  // an infinite range finds no hit as infinity
}

WallContact World::nearestWall(double x, double y, double searchRadius) const {
  WallContact best;
  // A point nowhere is as good as inside a wall: nothing may stand or spawn there.
  if (!std::isfinite(x) || !std::isfinite(y)) return {0.0, 0.0};
  if (!(searchRadius >= 0.0)) searchRadius = 0.0;
  if (isGrid_) {
    // Off the grid counts as wall, so a point off it touches one (its own cell).
    if (x < minX_ || x >= maxX_ || y < minY_ || y >= maxY_) return {0.0, 0.0};
    // From a point on the grid the nearest off-grid space lies in the ring of cells just
    // outside it, so clamping to that ring is exact and bounds the loop.
    const int c0 = clampedIndex((x - searchRadius - originX_) / cellW_, -1, cols_);
    const int c1 = clampedIndex((x + searchRadius - originX_) / cellW_, -1, cols_);
    const int r0 = clampedIndex((y - searchRadius - originY_) / cellH_, -1, rows_);
    const int r1 = clampedIndex((y + searchRadius - originY_) / cellH_, -1, rows_);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        const bool offGrid = c < 0 || r < 0 || c >= cols_ || r >= rows_;
        if (!offGrid && !solid(c, r)) continue;  // off the map counts as wall: robots stay on it
        const double x0 = originX_ + c * cellW_, x1 = x0 + cellW_;
        const double y0 = originY_ + r * cellH_, y1 = y0 + cellH_;
        const double px = std::clamp(x, x0, x1), py = std::clamp(y, y0, y1);
        const double d = std::hypot(px - x, py - y);
        if (d < best.distance) {
          best.distance = d;
          best.direction = d > 0.0 ? std::atan2(py - y, px - x) : 0.0;
        }
      }
    }
    return best;
  }
  if (walls_.empty()) return best;
  const int c0 = bucketIndex((x - searchRadius - minX_) / bucketSize_, bucketCols_);
  const int c1 = bucketIndex((x + searchRadius - minX_) / bucketSize_, bucketCols_);
  const int r0 = bucketIndex((y - searchRadius - minY_) / bucketSize_, bucketRows_);
  const int r1 = bucketIndex((y + searchRadius - minY_) / bucketSize_, bucketRows_);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      for (uint32_t i : buckets_[std::size_t(r) * std::size_t(bucketCols_) + std::size_t(c)]) {
        double px, py;
        const double d = pointSegment(x, y, walls_[i], &px, &py);
        if (d < best.distance) {
          best.distance = d;
          best.direction = d > 0.0 ? std::atan2(py - y, px - x) : 0.0;
        }
      }
    }
  }
  return best;
}

std::optional<Pose2D> World::freePoseNearCentre(double radius) const {
  const double cx = 0.5 * (minX_ + maxX_), cy = 0.5 * (minY_ + maxY_);
  const double reach = 0.5 * std::hypot(maxX_ - minX_, maxY_ - minY_);
  const double margin = radius + 0.1;
  for (double r = 0.0; r <= reach; r += 0.1) {
    const int n = r == 0.0 ? 1 : std::max(8, int(2.0 * M_PI * r / 0.1));
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      const double x = cx + r * std::cos(a), y = cy + r * std::sin(a);
      if (x < minX_ || y < minY_ || x > maxX_ || y > maxY_) continue;
      if (isFree(x, y, margin)) return Pose2D{x, y, 0.0};
    }
  }
  return std::nullopt;
}

void World::magneticDisturbance(double x, double y, double *deflectionDeg, double *fieldScale) const {
  double deflection = 0.0, scale = 1.0;
  for (const auto &z : zones_) {
    const double d = std::hypot(x - z.x, y - z.y);
    if (d >= z.radius || z.radius <= 0.0) continue;
    const double w = 1.0 - d / z.radius;
    deflection += w * z.deflectionDeg;
    scale *= 1.0 + w * (z.fieldScale - 1.0);
  }
  *deflectionDeg = deflection;
  *fieldScale = scale;
}

}  // namespace cairn::sim
