#include "globalmap/global_map.h"

#include "globalmap/map_transform.h"
#include "slam/angle.h"
#include "slam/chi_square.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

namespace cairn::globalmap {

namespace {

double threadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::string format(const char *fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

/// Information-weighted mean of two estimates of one quantity, `b` already in a's
/// representation.
template <int N>
void fuseEstimates(Eigen::Matrix<double, N, 1> &a, Eigen::Matrix<double, N, N> &Ca, const Eigen::Matrix<double, N, 1> &b,
                   const Eigen::Matrix<double, N, N> &Cb) {
  const Eigen::Matrix<double, N, N> Ia = Ca.inverse(), Ib = Cb.inverse();
  Eigen::Matrix<double, N, N> C = (Ia + Ib).inverse();
  a = C * (Ia * a + Ib * b);
  Ca = 0.5 * (C + C.transpose());
}

constexpr double kFar = std::numeric_limits<double>::infinity();

/// The fused feature from another source than `source` with the smallest squared distance
/// below `gate`, or −1.
template <typename F, typename Distance2>
int closest(const std::vector<F> &fused, const std::vector<std::set<int>> &sources, int source, double gate,
            const Distance2 &d2) {
  int best = -1;
  double bestD2 = gate;
  for (int k = 0; k < int(fused.size()); ++k) {
    if (sources[k].count(source)) continue;
    const double d = d2(fused[k]);
    if (d < bestD2) {
      best = k;
      bestD2 = d;
    }
  }
  return best;
}

using Line = slam::SlamSnapshot::Line;

/// χ² of the difference of `l` and `f` (independent estimates; l in f's representation), or
/// kFar when their extents, on f's line, overlap by less than `minOverlap` (negative: a gap).
double lineDistance2(const Line &l, const Line &f, double minOverlap) {
  if (overlapAlong(f.segment, l.segment) < minOverlap) return kFar;
  const auto res = lineResidual(l.params, f.params);
  return res.r.dot((res.sign * l.covariance * res.sign + f.covariance).inverse() * res.r);
}

/// `l` fused into `f`: (ρ, α) the information-weighted mean, the extent the union of both on
/// the fused line.
void mergeLineInto(Line &f, const Line &l) {
  const auto res = lineResidual(l.params, f.params);
  fuseEstimates<2>(f.params, f.covariance, Eigen::Vector2d(f.params + res.r), res.sign * l.covariance * res.sign);
  f.params(1) = slam::normaliseAngle(f.params(1));
  f.segment = slam::LineSegment::merged(f.segment, l.segment, f.params(0), f.params(1));
  f.observations += l.observations;
}

/// Merges two of `lines` (each with the sources it holds) whose difference passes `gate` and
/// whose extents overlap, closest pair first, until no pair passes; returns the merges.
/// Lines of different sources may leave a gap of `overlapTolerance` between their extents (one
/// map saw the wall to its end, the other stopped short); lines sharing a source must overlap:
/// collinear pieces of one map that merely come near each other are what one SLAM maps on the
/// two sides of a doorway. Closest first and every pair tried (not one pass in arrival order),
/// because a merged line grows and can then overlap a line it did not reach before, and of a
/// wall mapped twice beside a parallel wall the two copies are nearer each other than either
/// is to the other wall. `withinSources` false: lines sharing a source never merge.
long mergeClosestLines(std::vector<Line> &lines, std::vector<std::set<int>> &sources, double gate, double overlapTolerance,
                       bool withinSources) {
  struct Candidate {
    double d2;
    int keep, gone;
  };
  const int n = int(lines.size());
  std::vector<Candidate> candidates;
  std::vector<bool> alive(size_t(n), true);
  const auto consider = [&](int i, int j) {
    const auto &si = sources[size_t(i)], &sj = sources[size_t(j)];
    const bool shared = std::any_of(si.begin(), si.end(), [&](int s) { return sj.count(s) > 0; });
    if (shared && !withinSources) return;
    const double d2 = lineDistance2(lines[size_t(j)], lines[size_t(i)], shared ? 0.0 : -overlapTolerance);
    if (!(d2 < gate)) return;
    // The better-observed line keeps its id (the SLAM's own rule for its duplicates).
    const bool iStays = lines[size_t(i)].observations >= lines[size_t(j)].observations;
    candidates.push_back({d2, iStays ? i : j, iStays ? j : i});
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) consider(i, j);
  long merged = 0;
  while (!candidates.empty()) {
    const Candidate best = *std::min_element(candidates.begin(), candidates.end(),
                                             [](const Candidate &a, const Candidate &b) { return a.d2 < b.d2; });
    mergeLineInto(lines[size_t(best.keep)], lines[size_t(best.gone)]);
    sources[size_t(best.keep)].insert(sources[size_t(best.gone)].begin(), sources[size_t(best.gone)].end());
    alive[size_t(best.gone)] = false;
    ++merged;
    // The kept line moved and grew: its pairs are tested again; the other one's are void.
    std::erase_if(candidates, [&](const Candidate &c) {
      return c.keep == best.keep || c.gone == best.keep || c.keep == best.gone || c.gone == best.gone;
    });
    for (int k = 0; k < n; ++k)
      if (k != best.keep && alive[size_t(k)]) consider(best.keep, k);
  }
  int kept = 0;
  for (int k = 0; k < n; ++k)
    if (alive[size_t(k)]) {
      lines[size_t(kept)] = lines[size_t(k)];
      sources[size_t(kept)] = sources[size_t(k)];
      ++kept;
    }
  lines.resize(size_t(kept));
  sources.resize(size_t(kept));
  return merged;
}

template <typename F>
void append(std::vector<F> &fused, std::vector<std::set<int>> &sources, const F &feature, int source) {
  fused.push_back(feature);
  fused.back().id = int(fused.size()) - 1;
  sources.push_back({source});
}

}  // namespace

const char *placementName(PlacementKind kind) {
  switch (kind) {
    case PlacementKind::Unplaced: return "unplaced";
    case PlacementKind::Reference: return "reference";
    case PlacementKind::Known: return "known";
    case PlacementKind::Aligned: return "aligned";
    case PlacementKind::Manual: return "manual";
  }
  return "?";
}

slam::SlamSnapshot mergeOwnLines(const slam::SlamSnapshot &map, double mergeProbability, long *mergedLines) {
  slam::SlamSnapshot out = map;
  // One source for all: its lines merge only where they overlap (the tolerance is unused).
  std::vector<std::set<int>> sources(out.lines.size(), std::set<int>{0});
  const long n = mergeClosestLines(out.lines, sources, slam::chiSquareQuantile(2, mergeProbability), 0.0, true);
  if (mergedLines) *mergedLines = n;
  return out;
}

slam::SlamSnapshot fuseMaps(const std::vector<std::pair<int, slam::SlamSnapshot>> &maps, double mergeProbability,
                            double overlapTolerance, long *mergedLines, long *mergedPoints, bool mergeWithinSources) {
  const double gate = slam::chiSquareQuantile(2, mergeProbability);
  slam::SlamSnapshot out;
  std::vector<std::set<int>> lineSources, pointSources;
  long nl = 0, np = 0;
  for (const auto &[source, map] : maps) {
    out.time = std::max(out.time, map.time);
    out.robots.insert(out.robots.end(), map.robots.begin(), map.robots.end());
    out.planes.insert(out.planes.end(), map.planes.begin(), map.planes.end());
    out.tentativeFeatures += map.tentativeFeatures;
    for (const auto &l : map.lines) {
      out.lines.push_back(l);
      lineSources.push_back({source});
    }
    for (const auto &p : map.points) {
      // Equal known signatures are the same landmark whatever the distance; different ones never.
      const int best = closest(out.points, pointSources, source, gate, [&](const slam::SlamSnapshot::Point &f) {
        if (p.signature >= 0 && f.signature >= 0) return p.signature == f.signature ? -1.0 : kFar;
        const Eigen::Vector2d r = p.position - f.position;
        return r.dot((p.covariance + f.covariance).inverse() * r);
      });
      if (best < 0) {
        append(out.points, pointSources, p, source);
        continue;
      }
      auto &f = out.points[best];
      fuseEstimates<2>(f.position, f.covariance, p.position, p.covariance);
      f.observations += p.observations;
      if (f.signature < 0) f.signature = p.signature;
      pointSources[best].insert(source);
      ++np;
    }
  }
  // All pairs, closest first, lines holding a common source too (where they overlap): two
  // pieces of one map that another map's lines have joined into one wall are one wall.
  nl = mergeClosestLines(out.lines, lineSources, gate, overlapTolerance, mergeWithinSources);
  for (int k = 0; k < int(out.lines.size()); ++k) out.lines[k].id = k;
  for (int k = 0; k < int(out.planes.size()); ++k) out.planes[k].id = k;
  if (mergedLines) *mergedLines = nl;
  if (mergedPoints) *mergedPoints = np;
  return out;
}

GlobalMap::GlobalMap(GlobalMapOptions options) : options_(std::move(options)) {}

bool GlobalMap::setLocalMap(int coordinator, const slam::SlamSnapshot &map, int version) {
  auto it = locals_.find(coordinator);
  if (it != locals_.end() && version <= it->second.version) {
    ++ignoredVersions_;
    return false;
  }
  SanitiseCounts removed;
  Local &l = locals_[coordinator];
  l.map = sanitise(map, &removed);
  l.version = version;
  rejectedFeatures_ += removed.total();
  return true;
}

void GlobalMap::setKnownFrame(int coordinator, const Eigen::Vector3d &pose, const Eigen::Matrix3d &covariance) {
  known_[coordinator] = {pose, covariance};
  fusedDirty_ = true;
}

Alignment GlobalMap::anchorByHand(int a, int b, const FeaturePair &first, const FeaturePair &second) {
  Alignment r;
  const auto ia = locals_.find(a), ib = locals_.find(b);
  if (ia == locals_.end() || ib == locals_.end() || a == b) {
    r.status = AlignmentStatus::InvalidInput;
    r.reason = "anchor needs the local maps of two different coordinators";
    return r;
  }
  r = alignByPairs(ia->second.map, ib->second.map, first, second);
  if (r.aligned()) {
    anchors_[b] = {a, r.transform, r.covariance};
    // The hand anchor replaces whatever placed b before.
    placements_.erase(b);
    lastTry_.erase(b);
    fusedDirty_ = true;
  }
  pairs_[{a, b}] = {a, b, ia->second.version, ib->second.version, r};
  return r;
}

int GlobalMap::referenceCoordinator() const {
  for (const auto &[c, k] : known_)
    if (locals_.count(c)) return c;
  return locals_.empty() ? -1 : locals_.begin()->first;
}

std::vector<int> GlobalMap::coordinators() const {
  std::vector<int> out;
  for (const auto &[c, l] : locals_) out.push_back(c);
  return out;
}

std::vector<int> GlobalMap::unplaced() const {
  std::vector<int> out;
  for (const auto &[c, l] : locals_)
    if (!placement(c).placed()) out.push_back(c);
  return out;
}

Placement GlobalMap::placement(int coordinator) const {
  const auto it = placements_.find(coordinator);
  if (it != placements_.end()) return it->second;
  Placement p;
  p.reason = locals_.count(coordinator) ? "not aligned yet" : "no local map";
  return p;
}

const slam::SlamSnapshot *GlobalMap::localMap(int coordinator) const {
  const auto it = locals_.find(coordinator);
  return it == locals_.end() ? nullptr : &it->second.map;
}

GlobalMap::Versions GlobalMap::placedVersions(int self) const {
  Versions v;
  for (const auto &[c, p] : placements_)
    if (p.placed() && c != self) v[c] = locals_.at(c).version;
  v[self] = locals_.at(self).version;
  return v;
}

slam::SlamSnapshot GlobalMap::placedUnion(int exclude) const {
  std::vector<std::pair<int, slam::SlamSnapshot>> maps;
  for (const auto &[c, p] : placements_)
    if (p.placed() && c != exclude) maps.emplace_back(c, transformSnapshot(locals_.at(c).map, p.pose, p.covariance));
  // Alignment sees the maps as their SLAMs made them, a coordinator's own lines unmerged: in
  // six replays of building-3 runs' maps, aligning on cleaned maps put coordinator 2 0.03–0.05 m
  // off its true frame in three, where the maps as made gave 0.005–0.023 m.
  return fuseMaps(maps, options_.mergeProbability, options_.alignment.overlapTolerance, nullptr, nullptr, false);
}

bool GlobalMap::tryPlace(int c) {
  const Versions v = placedVersions(c);
  if (lastTry_.count(c) && lastTry_[c] == v) return false;
  lastTry_[c] = v;
  const Local &mine = locals_.at(c);
  Placement placed;
  int bestScore = -1;
  int placedCount = 0;
  // Pairwise first (each pair's state is what the operator reads), then the union of the
  // placed maps: three maps overlapping a little may each overlap the union enough.
  for (const auto &[p, pl] : placements_) {
    if (!pl.placed() || p == c) continue;
    ++placedCount;
    const Local &theirs = locals_.at(p);
    const Alignment a = alignMaps(theirs.map, mine.map, options_.alignment);
    ++alignmentsTried_;
    pairs_[{p, c}] = {p, c, theirs.version, mine.version, a};
    if (!a.aligned() || a.best.score() <= bestScore) continue;
    bestScore = a.best.score();
    placed.kind = PlacementKind::Aligned;
    composeUncertain(pl.pose, pl.covariance, a.transform, a.covariance, placed.pose, placed.covariance);
    placed.via = p;
    placed.reason = format("aligned against coordinator %d: %s", p, a.reason.c_str());
  }
  if (bestScore < 0 && placedCount > 1) {
    const Alignment a = alignMaps(placedUnion(c), mine.map, options_.alignment);
    ++alignmentsTried_;
    pairs_[{-1, c}] = {-1, c, -1, mine.version, a};
    if (a.aligned()) {
      placed.kind = PlacementKind::Aligned;
      placed.pose = a.transform;
      placed.covariance = a.covariance;
      placed.via = -1;
      placed.reason = "aligned against the global map: " + a.reason;
    }
  }
  if (!placed.placed()) {
    // The operator reads why: every pair tried, in words.
    std::string why;
    for (const auto &[key, st] : pairs_)
      if (key.second == c && st.otherVersion == mine.version)
        why += (why.empty() ? "" : "; ") + (key.first < 0 ? std::string("global map") : format("coordinator %d", key.first)) +
               ": " + st.alignment.reason;
    Placement &p = placements_[c];
    p.kind = PlacementKind::Unplaced;
    p.reason = why.empty() ? "no placed map to align against" : why;
    return false;
  }
  placements_[c] = placed;
  lastRefit_[c] = placedVersions(c);
  return true;
}

void GlobalMap::refit(int c) {
  const Versions v = placedVersions(c);
  if (lastRefit_.count(c) && lastRefit_[c] == v) return;
  lastRefit_[c] = v;
  Placement &pl = placements_[c];
  const Alignment a = refineAlignment(placedUnion(c), locals_.at(c).map, pl.pose, pl.covariance, options_.alignment);
  ++alignmentsTried_;
  pairs_[{-1, c}] = {-1, c, -1, locals_.at(c).version, a};
  // A placement the grown maps no longer bear out was wrong (a repeated part of the building
  // matched while the maps were small): it is dropped and searched for again, rather than
  // kept fused in the wrong place. The operator's hand anchors stay.
  auto unplace = [&](const std::string &why) {
    if (pl.kind != PlacementKind::Aligned) {
      pl.reason = why + "; kept the placement made by hand";
      return;
    }
    ++pl.contradictions;
    Placement dropped;
    dropped.contradictions = pl.contradictions;
    dropped.reason = why + "; the placement was dropped and is searched for again";
    pl = dropped;
    lastTry_.erase(c);
    fusedDirty_ = true;
  };
  if (!a.aligned()) {
    unplace("refit refused (" + a.reason + ")");
    return;
  }
  Eigen::Vector3d d = a.transform - pl.pose;
  d.z() = slam::normaliseAngle(d.z());
  const Eigen::Matrix3d S = a.covariance + pl.covariance;
  const double d2 = d.dot(S.ldlt().solve(d));
  if (!(d2 <= slam::chiSquareQuantile(3, options_.contradictionProbability))) {
    unplace(format("contradiction: the refit moves it %.2f m and %.1f° (χ² %.0f)", d.head<2>().norm(),
                   std::abs(d.z()) * 180.0 / M_PI, d2));
    return;
  }
  pl.pose = a.transform;
  pl.covariance = a.covariance;
  pl.reason = a.reason;
  fusedDirty_ = true;
}

void GlobalMap::update() {
  const double start = threadSeconds();
  ++updateCount_;
  const int ref = referenceCoordinator();
  if (ref != lastReference_) {
    // The global frame moved to another coordinator (a lower id's map arrived): every frame
    // found against the old one is in the wrong frame now, so all are found again.
    for (auto it = placements_.begin(); it != placements_.end();)
      it = it->second.kind == PlacementKind::Reference || it->second.kind == PlacementKind::Aligned ||
                   it->second.kind == PlacementKind::Manual
               ? placements_.erase(it)
               : std::next(it);
    lastTry_.clear();
    lastRefit_.clear();
    fusedDirty_ = true;
    lastReference_ = ref;
  }
  if (ref >= 0) {
    // Frames that do not need the maps: the reference and every known frame.
    for (const auto &[c, l] : locals_) {
      auto k = known_.find(c);
      if (k != known_.end()) {
        Placement &p = placements_[c];
        p.kind = PlacementKind::Known;
        p.pose = k->second.first;
        p.covariance = k->second.second;
        p.reason = "known frame from the deployment";
      } else if (c == ref) {
        Placement &p = placements_[c];
        p.kind = PlacementKind::Reference;
        p.pose.setZero();
        p.covariance.setZero();
        p.reason = "the global frame";
      }
    }
    // Until nothing moves: a coordinator placed now may let another one be placed.
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto &[b, anchor] : anchors_) {
        const Placement pa = placement(anchor.a);
        if (!pa.placed() || !locals_.count(b) || placement(b).kind == PlacementKind::Manual) continue;
        Placement p;
        p.kind = PlacementKind::Manual;
        composeUncertain(pa.pose, pa.covariance, anchor.pose, anchor.covariance, p.pose, p.covariance);
        p.via = anchor.a;
        p.reason = format("anchored by hand to coordinator %d", anchor.a);
        placements_[b] = p;
        changed = true;
      }
      for (const auto &[c, l] : locals_)
        if (!placement(c).placed() && tryPlace(c)) changed = true;
    }
    for (const auto &[c, p] : placements_)
      if (p.kind == PlacementKind::Aligned) refit(c);
  }
  const Versions now = [&] {
    Versions v;
    for (const auto &[c, l] : locals_) v[c] = l.version;
    return v;
  }();
  if (fusedDirty_ || now != fusedVersions_) rebuildFused();
  fusedVersions_ = now;
  lastUpdateSeconds_ = threadSeconds() - start;
  totalUpdateSeconds_ += lastUpdateSeconds_;
}

void GlobalMap::rebuildFused() {
  std::vector<std::pair<int, slam::SlamSnapshot>> maps;
  ownMergedLines_ = 0;
  for (const auto &[c, p] : placements_) {
    if (!p.placed() || !locals_.count(c)) continue;
    // A coordinator's own duplicate walls (its SLAM mapped a wall twice) are merged in its own
    // frame first, where the two copies share no transform error that would widen the gate.
    long own = 0;
    const slam::SlamSnapshot clean = mergeOwnLines(locals_.at(c).map, options_.mergeProbability, &own);
    ownMergedLines_ += own;
    maps.emplace_back(c, transformSnapshot(clean, p.pose, p.covariance));
  }
  long nl = 0, np = 0;
  fused_ = fuseMaps(maps, options_.mergeProbability, options_.alignment.overlapTolerance, &nl, &np);
  mergedLines_ = nl + ownMergedLines_;
  mergedPoints_ = np;
  fusedDirty_ = false;
}

}  // namespace cairn::globalmap
