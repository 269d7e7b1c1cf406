#include "eval/landmark_error.h"

#include <algorithm>
#include <cmath>

namespace cairn::eval {

namespace {

constexpr double kVisibilityPeriod = 0.5;  // [s] of truth between the sightings counted
// The firmware range_bearing module's default reach (mod_range_bearing.c), and how often a
// landmark must be in it along a true path to count as seen (the filter's validation count).
constexpr double kLandmarkRange = 8.0;
constexpr int kLandmarkSightings = 4;

int landmarksSeen(const std::vector<TrueLandmark> &landmarks, const std::map<int, std::vector<TruthSample>> &readerTruth,
                  const RayCast &castRay) {
  int seen = 0;
  for (const TrueLandmark &l : landmarks) {
    int sightings = 0;
    for (const auto &[id, samples] : readerTruth) {
      double next = -1e9;
      for (const TruthSample &s : samples) {
        if (s.time < next) continue;
        next = s.time + kVisibilityPeriod;
        const double dx = l.x - s.pose.x(), dy = l.y - s.pose.y(), d = std::hypot(dx, dy);
        if (d > kLandmarkRange) continue;
        const double wall = castRay(s.pose.x(), s.pose.y(), std::atan2(dy, dx), d);
        if (wall < 0.0 || wall >= d - 0.05) ++sightings;
      }
    }
    if (sightings >= kLandmarkSightings) ++seen;
  }
  return seen;
}

/// The true landmark a map point lies on: by signature, else the nearest one close enough.
const TrueLandmark *landmarkOf(const slam::SlamSnapshot::Point &p, const std::vector<TrueLandmark> &landmarks,
                               double matchDistance) {
  const TrueLandmark *match = nullptr;
  for (const TrueLandmark &l : landmarks)
    if (p.signature >= 0 && l.id == p.signature) match = &l;
  if (match) return match;
  double best = matchDistance;
  for (const TrueLandmark &l : landmarks)
    if (const double d = (p.position - Eigen::Vector2d(l.x, l.y)).norm(); d <= best) {
      best = d;
      match = &l;
    }
  return match;
}

}  // namespace

LandmarkFigures evaluateLandmarks(const slam::SlamSnapshot &snapshot, const std::vector<TrueLandmark> &landmarks,
                                  const std::map<int, std::vector<TruthSample>> &readerTruth, const RayCast &castRay,
                                  double matchDistance) {
  LandmarkFigures f;
  f.landmarks = int(landmarks.size());
  f.points = int(snapshot.points.size());
  f.matchDistance = matchDistance;
  f.seen = landmarksSeen(landmarks, readerTruth, castRay);
  std::map<int, std::vector<const slam::SlamSnapshot::Point *>> onLandmark;
  for (const auto &p : snapshot.points) {
    if (const TrueLandmark *match = landmarkOf(p, landmarks, matchDistance))
      onLandmark[match->id].push_back(&p);
    else
      ++f.spurious;
  }
  double sum2 = 0.0;
  for (const TrueLandmark &l : landmarks) {
    const auto it = onLandmark.find(l.id);
    if (it == onLandmark.end()) continue;
    const Eigen::Vector2d truthXy(l.x, l.y);
    const auto *nearest = *std::min_element(it->second.begin(), it->second.end(), [&](const auto *a, const auto *b) {
      return (a->position - truthXy).squaredNorm() < (b->position - truthXy).squaredNorm();
    });
    const double e = (nearest->position - truthXy).norm();
    ++f.mapped;
    f.duplicates += int(it->second.size()) - 1;
    sum2 += e * e;
    f.maxError = std::max(f.maxError, e);
    f.pairs.push_back({l.id, truthXy, nearest->position, nearest->observations});
  }
  f.missed = std::max(0, f.seen - f.mapped);
  f.rmse = f.mapped ? std::sqrt(sum2 / f.mapped) : 0.0;
  return f;
}

}  // namespace cairn::eval
