#include "maps/online_grid.h"

#include "common/segment_clip.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

// Inverse sensor models. A reading r with range noise σ says: the echo s came from
// N(r, σ²) along the beam (cut at ±2σ), and nothing reflected in front of it. For the
// stretch [a, b] of the beam inside a cell: s beyond b means the beam passed (free), s
// inside means the cell reflected it (occupied), s before a leaves the cell hidden, so
//   p = q_in · occupiedProbability + q_behind · freeProbability + q_before · ½.
// Cells wholly in front of r − 2σ are plainly free. A ray gives its hit to the one cell
// most likely to hold the echo; a cone (ultrasonic) spreads it over the arc, each cell's
// q_in scaled by its share of the arc (cell / (2 · halfAngle · r)), because a cone does
// not tell where on its arc the echo came from — so per cell the evidence is weaker, and
// only cones from other places pin a wall down. No return: free up to maxRange, no hit.
// Default probabilities: a laser or infrared echo is as telling as a beam passing (0.7 /
// 0.3), so a wall on a cell boundary, whose echoes fall half in the cell in front, leaves
// that cell near the prior instead of drifting occupied. Ultrasonic 0.75 / 0.4: specular
// echoes and a cone the simulator samples with three rays make its "free" weaker.

namespace cairn::maps {

namespace {

constexpr double kScale = 1000.0;  // fixed point: evidence is log-odds × 1000
constexpr double kMaxSensorRange = 1000.0;
constexpr double kMaxMountOffset = 100.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double logit(double p) { return std::log(p / (1.0 - p)); }

int32_t toFixed(double logOdds) {
  const double v = std::clamp(logOdds * kScale, -1e6, 1e6);
  return static_cast<int32_t>(std::lround(v));
}

int32_t saturatingAdd(int32_t a, int64_t b) {
  const int64_t s = int64_t(a) + b;
  return static_cast<int32_t>(std::clamp<int64_t>(s, std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()));
}

double wrap(double a) { return std::remainder(a, kTwoPi); }

bool finite(double v) { return std::isfinite(v); }

bool validModel(const RangeSensorModel &m) {
  if (!finite(m.minRange) || !finite(m.maxRange) || !finite(m.sigma) || !finite(m.halfAngle) || !finite(m.originOffset))
    return false;
  if (m.minRange < 0.0 || m.minRange >= m.maxRange || m.maxRange > kMaxSensorRange) return false;
  if (m.sigma < 0.0 || m.sigma > 10.0 || std::abs(m.originOffset) > kMaxMountOffset) return false;
  if (m.shape == BeamShape::Cone && !(m.halfAngle > 0.0 && m.halfAngle < 0.5 * std::numbers::pi)) return false;
  if (!(m.occupiedProbability >= 0.5 && m.occupiedProbability < 1.0)) return false;
  if (!(m.freeProbability > 0.0 && m.freeProbability <= 0.5)) return false;
  return true;
}

bool validMount(const SensorMount &s) {
  return finite(s.x) && finite(s.y) && finite(s.yaw) && std::abs(s.x) <= kMaxMountOffset && std::abs(s.y) <= kMaxMountOffset;
}

bool validPose(const RobotPose &p) { return finite(p.x) && finite(p.y) && finite(p.theta); }

// Clips the segment (u0, v0) + t·(du, dv), t in [t0, t1], to the cols × rows grid; false
// when nothing of it lies inside.
inline bool clipToGrid(int cols, int rows, double u0, double v0, double du, double dv, double &t0, double &t1) {
  return clipSegmentToBox(u0, v0, du, dv, 0.0, 0.0, cols, rows, t0, t1);
}

// Visits the cells that the segment from (u0, v0) along the unit direction (du, dv) for
// `length` (all in cells) crosses inside a cols × rows grid, with the stretch [t0, t1]
// of the segment inside each. Clipped first (Liang–Barsky), then a DDA (Amanatides–Woo)
// whose steps are bounded by the clipped segment's cell count.
template <class Visit>
void traverse(int cols, int rows, double u0, double v0, double du, double dv, double length, Visit &&visit) {
  double t0 = 0.0, t1 = length;
  if (!clipToGrid(cols, rows, u0, v0, du, dv, t0, t1)) return;
  const double u = u0 + du * t0, v = v0 + dv * t0;
  int c = std::clamp(static_cast<int>(std::floor(u)), 0, cols - 1);
  int r = std::clamp(static_cast<int>(std::floor(v)), 0, rows - 1);
  const int stepC = du > 0 ? 1 : -1, stepR = dv > 0 ? 1 : -1;
  constexpr double inf = std::numeric_limits<double>::infinity();
  double tMaxC = du > 0 ? t0 + (c + 1 - u) / du : du < 0 ? t0 + (c - u) / du : inf;
  double tMaxR = dv > 0 ? t0 + (r + 1 - v) / dv : dv < 0 ? t0 + (r - v) / dv : inf;
  const double dC = du != 0 ? 1.0 / std::abs(du) : inf, dR = dv != 0 ? 1.0 / std::abs(dv) : inf;
  double t = t0;
  std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
  const std::ptrdiff_t cellStepR = stepR * static_cast<std::ptrdiff_t>(cols);
  const int maxSteps = cols + rows + 4;
  for (int steps = 0; steps < maxSteps; ++steps) {
    const double next = std::min(std::min(tMaxC, tMaxR), t1);
    if (next > t) visit(cell, t, next);
    t = next;
    if (t >= t1) break;
    // Branch-free choice of the axis: on a slanted beam it alternates unpredictably.
    const bool alongC = tMaxC <= tMaxR;
    c += alongC ? stepC : 0;
    r += alongC ? 0 : stepR;
    cell += alongC ? static_cast<std::ptrdiff_t>(stepC) : cellStepR;
    tMaxC += alongC ? dC : 0.0;
    tMaxR += alongC ? 0.0 : dR;
    if (static_cast<unsigned>(c) >= static_cast<unsigned>(cols) || static_cast<unsigned>(r) >= static_cast<unsigned>(rows)) break;
  }
}

// The cells alone (no stretches) of the same segment, for the free part of a beam: the
// count of cells is known from the clipped end points, so the loop carries no distances.
template <class Visit>
void traverseCells(int cols, int rows, double u0, double v0, double du, double dv, double length, Visit &&visit) {
  double t0 = 0.0, t1 = length;
  if (!clipToGrid(cols, rows, u0, v0, du, dv, t0, t1)) return;
  const double u = u0 + du * t0, v = v0 + dv * t0;
  int c = std::clamp(static_cast<int>(std::floor(u)), 0, cols - 1);
  int r = std::clamp(static_cast<int>(std::floor(v)), 0, rows - 1);
  const int cEnd = std::clamp(static_cast<int>(std::floor(u0 + du * t1)), 0, cols - 1);
  const int rEnd = std::clamp(static_cast<int>(std::floor(v0 + dv * t1)), 0, rows - 1);
  const int stepC = du > 0 ? 1 : -1, stepR = dv > 0 ? 1 : -1;
  constexpr double inf = std::numeric_limits<double>::infinity();
  double tMaxC = du > 0 ? t0 + (c + 1 - u) / du : du < 0 ? t0 + (c - u) / du : inf;
  double tMaxR = dv > 0 ? t0 + (r + 1 - v) / dv : dv < 0 ? t0 + (r - v) / dv : inf;
  const double dC = du != 0 ? 1.0 / std::abs(du) : inf, dR = dv != 0 ? 1.0 / std::abs(dv) : inf;
  std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
  const std::ptrdiff_t cellStepR = stepR * static_cast<std::ptrdiff_t>(cols);
  const int n = std::abs(cEnd - c) + std::abs(rEnd - r);  // ≤ cols + rows
  for (int i = 0;; ++i) {
    visit(cell);
    if (i == n) break;
    const bool alongC = tMaxC <= tMaxR;
    c += alongC ? stepC : 0;
    r += alongC ? 0 : stepR;
    cell += alongC ? static_cast<std::ptrdiff_t>(stepC) : cellStepR;
    tMaxC += alongC ? dC : 0.0;
    tMaxR += alongC ? 0.0 : dR;
    if (static_cast<unsigned>(c) >= static_cast<unsigned>(cols) || static_cast<unsigned>(r) >= static_cast<unsigned>(rows)) break;
  }
}

}  // namespace

RangeSensorModel laserModel(double maxRange, double sigma, double minRange) {
  RangeSensorModel m;
  m.shape = BeamShape::Ray;
  m.maxRange = maxRange;
  m.sigma = sigma;
  m.minRange = minRange;
  return m;
}

RangeSensorModel ultrasonicModel(double halfAngleDeg, double maxRange, double sigma, double ringRadius) {
  RangeSensorModel m;
  m.shape = BeamShape::Cone;
  m.halfAngle = halfAngleDeg * std::numbers::pi / 180.0;
  m.maxRange = maxRange;
  m.sigma = sigma;
  m.originOffset = ringRadius;
  m.occupiedProbability = 0.75;
  m.freeProbability = 0.4;
  return m;
}

RangeSensorModel infraredModel(double maxRange, double sigma, double minRange, double ringRadius) {
  RangeSensorModel m;
  m.shape = BeamShape::Ray;
  m.maxRange = maxRange;
  m.sigma = sigma;
  m.minRange = minRange;
  m.originOffset = ringRadius;
  m.occupiedProbability = 0.7;
  m.freeProbability = 0.3;
  return m;
}

OnlineGrid::OnlineGrid(int cols, int rows, double resolution, WorldPoint origin)
    : cols_(std::clamp(cols, 0, kMaxSide)), rows_(std::clamp(rows, 0, kMaxSide)), resolution_(resolution), origin_(origin) {
  assert(std::isfinite(resolution) && resolution > 0.0);
  if (cols_ == 0 || rows_ == 0) cols_ = rows_ = 0;
  const std::size_t n = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
  cells_.assign(n, Cell{});
}

OnlineGrid OnlineGrid::covering(WorldPoint min, WorldPoint max, double resolution) {
  auto side = [resolution](double lo, double hi) {
    const double n = std::ceil((hi - lo) / resolution - 1e-9);
    return std::isfinite(n) && n > 0 ? static_cast<int>(std::min<double>(n, kMaxSide)) : 0;
  };
  return OnlineGrid(side(min.x, max.x), side(min.y, max.y), resolution, min);
}

std::optional<CellIndex> OnlineGrid::cellAt(WorldPoint p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  const double c = std::floor((p.x - origin_.x) / resolution_), r = std::floor((p.y - origin_.y) / resolution_);
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return std::nullopt;
  return CellIndex{static_cast<int>(c), static_cast<int>(r)};
}

WorldPoint OnlineGrid::cellCentre(CellIndex c) const {
  return {origin_.x + (c.col + 0.5) * resolution_, origin_.y + (c.row + 0.5) * resolution_};
}

double OnlineGrid::logOdds(CellIndex c) const { return std::clamp(cells_[index(c)].evidence / kScale, -clamp_, clamp_); }

double OnlineGrid::probability(CellIndex c) const { return 1.0 - 1.0 / (1.0 + std::exp(logOdds(c))); }

std::optional<std::size_t> OnlineGrid::insertScan(int robot, double time, const RobotPose &pose, const RangeSensor &sensor,
                                                  const RangeScan &scan) {
  KeptScan k{robot, time, pose, sensor, scan};
  std::size_t ignored = 0;
  if (!std::isfinite(time) || !apply(k, +1, &ignored)) {
    ++stats_.scansRejected;
    return std::nullopt;
  }
  ++stats_.scansInserted;
  stats_.beamsIgnored += ignored;
  kept_.push_back(std::move(k));
  return kept_.size() - 1;
}

bool OnlineGrid::reinsertScan(std::size_t i, const RobotPose &corrected, const ReinsertOptions &options) {
  if (i >= kept_.size() || !kept_[i] || !validPose(corrected)) return false;
  KeptScan &k = *kept_[i];
  const double moved = std::hypot(corrected.x - k.pose.x, corrected.y - k.pose.y);
  const double turned = std::abs(wrap(corrected.theta - k.pose.theta));
  if (moved <= options.translationTolerance && turned <= options.rotationTolerance) return false;
  apply(k, -1, nullptr);
  k.pose = corrected;
  apply(k, +1, nullptr);
  return true;
}

ReinsertStats OnlineGrid::reinsert(int robot, std::vector<TimedPose> corrected, const ReinsertOptions &options) {
  std::erase_if(corrected, [](const TimedPose &p) { return !std::isfinite(p.time) || !validPose(p.pose); });
  std::stable_sort(corrected.begin(), corrected.end(), [](const TimedPose &a, const TimedPose &b) { return a.time < b.time; });
  ReinsertStats stats;
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    if (!kept_[i] || kept_[i]->robot != robot) continue;
    const double t = kept_[i]->time;
    if (corrected.empty() || t < corrected.front().time || t > corrected.back().time) {
      ++stats.outsideTrajectory;
      continue;
    }
    auto hi = std::lower_bound(corrected.begin(), corrected.end(), t, [](const TimedPose &p, double v) { return p.time < v; });
    RobotPose pose = hi->pose;
    if (hi->time > t && hi != corrected.begin()) {
      const TimedPose &a = *(hi - 1);
      const double s = (t - a.time) / (hi->time - a.time);
      pose.x = a.pose.x + s * (hi->pose.x - a.pose.x);
      pose.y = a.pose.y + s * (hi->pose.y - a.pose.y);
      pose.theta = a.pose.theta + s * wrap(hi->pose.theta - a.pose.theta);
    }
    ++stats.checked;
    if (reinsertScan(i, pose, options)) ++stats.moved;
  }
  return stats;
}

void OnlineGrid::forgetScansBefore(int robot, double time) {
  for (auto &k : kept_)
    if (k && k->robot == robot && k->time < time) k.reset();
}

bool OnlineGrid::apply(const KeptScan &k, int sign, std::size_t *ignored) {
  const RangeSensorModel &m = k.sensor.model;
  if (!validPose(k.pose) || !validMount(k.sensor.mount) || !validModel(m) || !finite(k.scan.angleMin) ||
      !finite(k.scan.angleStep))
    return false;
  if (cells_.empty()) return true;
  const double c = std::cos(k.pose.theta), s = std::sin(k.pose.theta);
  const double sx = k.pose.x + c * k.sensor.mount.x - s * k.sensor.mount.y;
  const double sy = k.pose.y + s * k.sensor.mount.x + c * k.sensor.mount.y;
  const double yaw = k.pose.theta + k.sensor.mount.yaw;
  // A sensor farther from the grid than it can see changes nothing; skipping it also keeps
  // the cell arithmetic below within a few grid sizes of the grid (a pose of 1e300 m).
  const double reach = m.maxRange + std::abs(m.originOffset) + m.sigma;
  const double gx = std::clamp(sx, origin_.x, origin_.x + cols_ * resolution_);
  const double gy = std::clamp(sy, origin_.y, origin_.y + rows_ * resolution_);
  if (!(std::hypot(sx - gx, sy - gy) <= reach)) return true;
  for (std::size_t i = 0; i < k.scan.ranges.size(); ++i) {
    const double r = k.scan.ranges[i];
    bool hit = true;
    if (std::isnan(r) || r == 0.0 || r >= m.maxRange) {
      hit = false;  // +∞ lands here too
    } else if (r < m.minRange) {
      if (ignored) ++*ignored;  // negative, −∞ or too close
      continue;
    }
    if (!hit && !m.noReturnClears) continue;
    const double a = yaw + k.scan.angleMin + static_cast<double>(i) * k.scan.angleStep;
    const double ca = std::cos(a), sa = std::sin(a);
    const double u = (sx + m.originOffset * ca - origin_.x) / resolution_;
    const double v = (sy + m.originOffset * sa - origin_.y) / resolution_;
    const double range = hit ? r : m.maxRange;
    if (m.shape == BeamShape::Cone)
      castCone(u, v, a, range, m, hit);
    else
      castRay(u, v, ca, sa, range, m, hit);
  }
  commit(sign);
  return true;
}

[[gnu::always_inline]] inline void OnlineGrid::touch(std::size_t cell, int32_t value) {
  if (value == 0) return;
  int32_t &t = cells_[cell].scan;
  if (t == 0) {
    touched_.push_back(static_cast<uint32_t>(cell));
    t = value;
    return;
  }
  // The strongest occupied evidence wins (one echo from a cell outweighs beams passing
  // it), else the strongest free evidence.
  if (value > 0 ? value > t : (t < 0 && value < t)) t = value;
}

// Evidence for a stretch [a, b] of a beam whose echo s ~ N(range, sigma²), cut at ±2σ:
// the echo lies in it (q_in, times the cell's share of a cone's arc), beyond it (the beam
// passed: free) or before it (the cell is hidden: no evidence). A q_in below 0.1 counts
// as hidden: the cells behind a wall are never cleared, so a faint tail would otherwise
// pile up there scan after scan.
int32_t OnlineGrid::hitEvidence(double a, double b, double range, double sigma, double arcShare, const RangeSensorModel &m) {
  constexpr double kCut = 2.0, kMass = 0.9544997361036416;  // erf(√2)
  const double k = 1.0 / (sigma * std::numbers::sqrt2);
  auto cdf = [&](double x) {
    const double z = (x - range) / sigma;
    if (z <= -kCut) return 0.0;
    if (z >= kCut) return 1.0;
    return 0.5 + 0.5 * std::erf((x - range) * k) / kMass;
  };
  const double before = cdf(a), upToB = cdf(b);
  double in = upToB - before;
  const double behind = 1.0 - upToB;
  if (in < 0.1) in = 0.0;
  const double p = arcShare * in * m.occupiedProbability + behind * m.freeProbability + (1.0 - behind - arcShare * in) * 0.5;
  return toFixed(logit(std::clamp(p, 1e-6, 1.0 - 1e-6)));
}

void OnlineGrid::castRay(double u, double v, double ca, double sa, double range, const RangeSensorModel &m, bool hit) {
  const int32_t freeValue = toFixed(logit(m.freeProbability));
  if (!hit) {
    traverseCells(cols_, rows_, u, v, ca, sa, range / resolution_, [&](std::size_t cell) { touch(cell, freeValue); });
    return;
  }
  const double sigma = std::max(m.sigma, 1e-4);
  const double res = resolution_;
  // Cells in the echo's ±2σ window are collected first: only the one most likely to hold
  // the echo gets the hit; those before it are partly passed, those behind it hidden. So a
  // noisy echo a little past a wall does not also mark the cell behind it, scan after scan.
  // The free part up to r − 2σ, then the window after it (the cell on the border gets
  // both: the window's partial evidence does not undo the full free update).
  const double freeEnd = range - 2.0 * sigma;
  traverseCells(cols_, rows_, u, v, ca, sa, freeEnd / res, [&](std::size_t cell) { touch(cell, freeValue); });
  window_.clear();
  const double start = std::max(freeEnd, 0.0);
  traverse(cols_, rows_, u + ca * start / res, v + sa * start / res, ca, sa, (range + 2.0 * sigma - start) / res,
           [&](std::size_t cell, double t0, double t1) {
             window_.push_back({cell, start + t0 * res, start + t1 * res});
           });
  if (window_.empty()) return;
  const double k = 1.0 / (sigma * std::numbers::sqrt2);
  std::size_t best = 0;
  double bestMass = -1.0;
  for (std::size_t i = 0; i < window_.size(); ++i) {
    const double mass = std::erf((window_[i].b - range) * k) - std::erf((window_[i].a - range) * k);
    if (mass > bestMass) {
      bestMass = mass;
      best = i;
    }
  }
  for (std::size_t i = 0; i <= best; ++i)
    touch(window_[i].cell, hitEvidence(window_[i].a, window_[i].b, range, sigma, i == best ? 1.0 : 0.0, m));
}

void OnlineGrid::castCone(double u, double v, double angle, double range, const RangeSensorModel &m, bool hit) {
  const int32_t freeValue = toFixed(logit(m.freeProbability));
  const double res = resolution_, h = m.halfAngle;
  const double sigma = std::max(m.sigma, 1e-4);
  const double reach = (hit ? range + 2.0 * sigma + res : range) / res;  // cells
  // The sector's bounding box: apex, both edges' ends, and the arc's extreme points.
  double uMin = u, uMax = u, vMin = v, vMax = v;
  auto extend = [&](double a) {
    uMin = std::min(uMin, u + reach * std::cos(a));
    uMax = std::max(uMax, u + reach * std::cos(a));
    vMin = std::min(vMin, v + reach * std::sin(a));
    vMax = std::max(vMax, v + reach * std::sin(a));
  };
  extend(angle - h);
  extend(angle + h);
  for (int k = 0; k < 4; ++k) {
    const double axis = k * 0.5 * std::numbers::pi;
    if (std::abs(wrap(axis - angle)) <= h) extend(axis);
  }
  // Clamped as doubles first: the box may lie far off the grid (a tiny resolution).
  auto clampedCell = [](double x, int n) { return static_cast<int>(std::clamp(std::floor(x), -1.0, double(n))); };
  const int c0 = std::max(0, clampedCell(uMin, cols_)), c1 = std::min(cols_ - 1, clampedCell(uMax, cols_));
  const int r0 = std::max(0, clampedCell(vMin, rows_)), r1 = std::min(rows_ - 1, clampedCell(vMax, rows_));
  // The echo came from somewhere on the arc: each cell holds res / arc length of it.
  const double arcShare = std::min(1.0, res / (2.0 * h * std::max(range, res)));
  const int apexC = clampedCell(u, cols_), apexR = clampedCell(v, rows_);
  const double ca = std::cos(angle), sa = std::sin(angle), cosH2 = std::cos(h) * std::cos(h);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const double dx = c + 0.5 - u, dy = r + 0.5 - v;
      const double along = dx * ca + dy * sa, d2 = dx * dx + dy * dy;
      const bool apexCell = c == apexC && r == apexR;                          // the cone is narrower than a cell there
      if (!apexCell && (along < 0.0 || along * along < d2 * cosH2)) continue;  // off-axis by more than h
      const double d = std::sqrt(d2) * res;                                    // metres from the apex to the cell centre
      const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c);
      if (!hit) {
        if (d <= range) touch(cell, freeValue);
      } else if (d + 0.5 * res <= range - 2.0 * sigma) {
        touch(cell, freeValue);
      } else if (d - 0.5 * res < range + 2.0 * sigma) {
        touch(cell, hitEvidence(d - 0.5 * res, d + 0.5 * res, range, sigma, arcShare, m));
      }
    }
  }
}

void OnlineGrid::commit(int sign) {
  for (const uint32_t i : touched_) {
    Cell &c = cells_[i];
    c.evidence = saturatingAdd(c.evidence, int64_t(sign) * c.scan);
    c.scan = 0;
  }
  touched_.clear();
}

OccupancyGrid OnlineGrid::toOccupancyGrid(double freeThreshold, double occupiedThreshold) const {
  OccupancyGrid g(cols_, rows_, resolution_, resolution_, origin_, CellState::Unknown);
  if (g.empty()) return g;
  auto limit = [this](double p) {
    p = std::clamp(std::isfinite(p) ? p : 0.5, 1e-9, 1.0 - 1e-9);
    return static_cast<int64_t>(toFixed(std::clamp(logit(p), -clamp_, clamp_)));
  };
  const int64_t freeLimit = limit(freeThreshold), occupiedLimit = limit(occupiedThreshold);
  const int64_t cap = static_cast<int64_t>(std::llround(clamp_ * kScale));
  auto &cells = g.cells();
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const int64_t e = std::clamp<int64_t>(cells_[i].evidence, -cap, cap);
    if (e < 0 && e <= freeLimit)
      cells[i] = CellState::Free;
    else if (e > 0 && e >= occupiedLimit)
      cells[i] = CellState::Occupied;
  }
  return g;
}

std::vector<FrontierRegion> OnlineGrid::frontiers(std::size_t minCells, double freeThreshold, double occupiedThreshold) const {
  return findFrontiers(toOccupancyGrid(freeThreshold, occupiedThreshold), minCells);
}

std::vector<FrontierRegion> findFrontiers(const OccupancyGrid &grid, std::size_t minCells) {
  const int cols = grid.cols(), rows = grid.rows();
  std::vector<uint8_t> frontier(grid.cellCount(), 0);
  auto unknownAt = [&](int c, int r) { return grid.contains({c, r}) && grid.at(c, r) == CellState::Unknown; };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (grid.at(c, r) == CellState::Free &&
          (unknownAt(c - 1, r) || unknownAt(c + 1, r) || unknownAt(c, r - 1) || unknownAt(c, r + 1)))
        frontier[grid.indexOf({c, r})] = 1;
  std::vector<FrontierRegion> regions;
  std::vector<CellIndex> stack;
  for (std::size_t start = 0; start < frontier.size(); ++start) {
    if (frontier[start] != 1) continue;
    FrontierRegion region;
    frontier[start] = 2;
    stack.push_back(grid.cellOfIndex(start));
    while (!stack.empty()) {
      const CellIndex cell = stack.back();
      stack.pop_back();
      region.cells.push_back(cell);
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const CellIndex n{cell.col + dc, cell.row + dr};
          if (!grid.contains(n)) continue;
          uint8_t &f = frontier[grid.indexOf(n)];
          if (f == 1) {
            f = 2;
            stack.push_back(n);
          }
        }
    }
    if (region.cells.size() < std::max<std::size_t>(minCells, 1)) continue;
    double sx = 0, sy = 0;
    for (const CellIndex &c : region.cells) {
      const WorldPoint p = grid.cellCentre(c);
      sx += p.x;
      sy += p.y;
    }
    const double n = static_cast<double>(region.cells.size());
    region.centre = {sx / n, sy / n};
    double best = std::numeric_limits<double>::infinity();
    for (const CellIndex &c : region.cells) {
      const WorldPoint p = grid.cellCentre(c);
      const double d = std::hypot(p.x - region.centre.x, p.y - region.centre.y);
      if (d < best) {
        best = d;
        region.nearestCell = c;
      }
    }
    std::sort(region.cells.begin(), region.cells.end(),
              [](const CellIndex &a, const CellIndex &b) { return a.row != b.row ? a.row < b.row : a.col < b.col; });
    regions.push_back(std::move(region));
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const FrontierRegion &a, const FrontierRegion &b) { return a.size() > b.size(); });
  return regions;
}

MapResult<GridAgreement> compareGrids(const OccupancyGrid &estimate, const OccupancyGrid &reference) {
  const double w = reference.cellWidth(), h = reference.cellHeight();
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); };
  if (!same(estimate.cellWidth(), w) || !same(estimate.cellHeight(), h))
    return MapResult<GridAgreement>::failure("compareGrids: the grids' cell sizes differ");
  const double offC = (reference.origin().x - estimate.origin().x) / w;
  const double offR = (reference.origin().y - estimate.origin().y) / h;
  if (!std::isfinite(offC) || !std::isfinite(offR) || std::abs(offC - std::round(offC)) > 1e-6 ||
      std::abs(offR - std::round(offR)) > 1e-6 || std::abs(offC) > 1e9 || std::abs(offR) > 1e9)
    return MapResult<GridAgreement>::failure("compareGrids: the grids' origins are not a whole number of cells apart");
  const int dc = static_cast<int>(std::lround(offC)), dr = static_cast<int>(std::lround(offR));
  GridAgreement a;
  for (int r = 0; r < reference.rows(); ++r) {
    for (int c = 0; c < reference.cols(); ++c) {
      const CellState want = reference.at(c, r);
      if (want == CellState::Unknown) continue;
      ++a.referenceCells;
      a.referenceOccupied += want == CellState::Occupied;
      const CellIndex e{c + dc, r + dr};
      if (!estimate.contains(e)) continue;
      const CellState got = estimate.at(e);
      if (got == CellState::Unknown) continue;
      ++a.seen;
      if (got == want) {
        ++a.agreeing;
        a.occupiedFound += want == CellState::Occupied;
      }
    }
  }
  return a;
}

}  // namespace cairn::maps
