#include "maps/segment_merger.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cairn::maps {

// A group of segments taken as one line: direction φ ∈ [0, π), the offsets of its member
// faces along the normal, and its extent along the direction.
struct SegmentMerger::Cluster {
  std::vector<PixelSegment> members;
  double phi = 0.0;
  cv::Point2d dir{1, 0}, normal{0, 1};
  double faceMin = 0.0, faceMax = 0.0;  // offsets (normal · p) of the outermost member faces
  double tMin = 0.0, tMax = 0.0;        // extent (dir · p)
  double totalLength = 0.0;

  double centreOffset() const { return 0.5 * (faceMin + faceMax); }
  PixelSegment segment() const { return {centreOffset() * normal + tMin * dir, centreOffset() * normal + tMax * dir}; }

  void recompute() {
    // Length-weighted mean of the doubled angles: directions θ and θ + π are the same line.
    double c = 0.0, s = 0.0;
    totalLength = 0.0;
    for (const PixelSegment &m : members) {
      const double len = m.length();
      const double a = 2.0 * std::atan2(m.b.y - m.a.y, m.b.x - m.a.x);
      c += len * std::cos(a);
      s += len * std::sin(a);
      totalLength += len;
    }
    phi = 0.5 * std::atan2(s, c);
    if (phi < 0) phi += std::numbers::pi;
    dir = {std::cos(phi), std::sin(phi)};
    normal = {-dir.y, dir.x};
    faceMin = tMin = std::numeric_limits<double>::infinity();
    faceMax = tMax = -std::numeric_limits<double>::infinity();
    for (const PixelSegment &m : members) {
      const double mid = normal.dot(0.5 * (m.a + m.b));
      faceMin = std::min(faceMin, mid);
      faceMax = std::max(faceMax, mid);
      for (const cv::Point2d &p : {m.a, m.b}) {
        tMin = std::min(tMin, dir.dot(p));
        tMax = std::max(tMax, dir.dot(p));
      }
    }
  }
};

SegmentMerger::SegmentMerger(SegmentMergeOptions options, cv::Mat plan) : options_(options), plan_(std::move(plan)) {}

bool SegmentMerger::darkBetween(const Cluster &a, double offsetB, double t0, double t1) const {
  if (plan_.empty() || plan_.type() != CV_8UC1) return false;
  const double offset = 0.5 * (a.centreOffset() + offsetB);
  constexpr int kSamples = 9;
  int dark = 0, inside = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double t = t0 + (t1 - t0) * (i + 0.5) / kSamples;
    const cv::Point2d p = offset * a.normal + t * a.dir;
    const int u = static_cast<int>(std::floor(p.x)), v = static_cast<int>(std::floor(p.y));
    if (u < 0 || v < 0 || u >= plan_.cols || v >= plan_.rows) continue;
    ++inside;
    dark += plan_.at<uint8_t>(v, u) < options_.whiteThreshold;
  }
  // Most samples dark: a door or a crack in the wall drawing may break a few.
  return inside > 0 && dark * 10 >= inside * 7;
}

bool SegmentMerger::mergeable(const Cluster &a, const Cluster &b) const {
  double dphi = std::abs(a.phi - b.phi);
  dphi = std::min(dphi, std::numbers::pi - dphi);
  if (dphi > options_.angleToleranceDeg * std::numbers::pi / 180.0) return false;

  // b's extent and faces measured in a's frame.
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, o0 = t0, o1 = -t0;
  for (const PixelSegment &m : b.members) {
    for (const cv::Point2d &p : {m.a, m.b}) {
      t0 = std::min(t0, a.dir.dot(p));
      t1 = std::max(t1, a.dir.dot(p));
      o0 = std::min(o0, a.normal.dot(p));
      o1 = std::max(o1, a.normal.dot(p));
    }
  }
  const double gap = std::max(t0 - a.tMax, a.tMin - t1);
  if (gap > options_.maxGapPx) return false;
  const double span = std::max(a.faceMax, o1) - std::min(a.faceMin, o0);
  if (span <= options_.duplicateDistancePx) return true;
  // Two pieces of one wall already merged from their faces: same centre line, end to end.
  const PixelSegment centreB = b.segment();
  const double ca = a.centreOffset();
  if (std::abs(a.normal.dot(centreB.a) - ca) <= options_.duplicateDistancePx &&
      std::abs(a.normal.dot(centreB.b) - ca) <= options_.duplicateDistancePx &&
      std::abs((a.faceMax - a.faceMin) - (b.faceMax - b.faceMin)) <= options_.duplicateDistancePx)
    return true;
  if (options_.wallFaces == WallFaces::KeepBoth || span > options_.maxWallThicknessPx) return false;
  const double overlap0 = std::max(a.tMin, t0), overlap1 = std::min(a.tMax, t1);
  if (overlap1 - overlap0 < options_.duplicateDistancePx) return false;  // faces of one wall run side by side
  return darkBetween(a, 0.5 * (o0 + o1), overlap0, overlap1);
}

std::vector<PixelSegment> SegmentMerger::merge(const std::vector<PixelSegment> &input) const {
  std::vector<PixelSegment> sorted;
  for (const PixelSegment &s : input)
    if (s.length() > 0) sorted.push_back(s);
  std::sort(sorted.begin(), sorted.end(), [](const PixelSegment &x, const PixelSegment &y) { return x.length() > y.length(); });

  std::vector<Cluster> clusters;
  auto singleton = [](const PixelSegment &s) {
    Cluster c;
    c.members.push_back(s);
    c.recompute();
    return c;
  };
  // Longest first, so short fragments join the long wall they belong to.
  for (const PixelSegment &s : sorted) {
    Cluster candidate = singleton(s);
    bool placed = false;
    for (Cluster &c : clusters) {
      if (mergeable(c, candidate)) {
        c.members.push_back(s);
        c.recompute();
        placed = true;
        break;
      }
    }
    if (!placed) clusters.push_back(std::move(candidate));
  }
  // Clusters that grew towards each other may now join; repeat until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      for (std::size_t j = i + 1; j < clusters.size();) {
        if (mergeable(clusters[i], clusters[j]) || mergeable(clusters[j], clusters[i])) {
          clusters[i].members.insert(clusters[i].members.end(), clusters[j].members.begin(), clusters[j].members.end());
          clusters[i].recompute();
          clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(j));
          changed = true;
          j = i + 1;  // cluster i moved: look at the others again
        } else {
          ++j;
        }
      }
    }
  }
  std::vector<PixelSegment> out;
  for (const Cluster &c : clusters) {
    const PixelSegment s = c.segment();
    if (s.length() >= options_.minLengthPx) out.push_back(s);
  }
  return out;
}

}  // namespace cairn::maps
