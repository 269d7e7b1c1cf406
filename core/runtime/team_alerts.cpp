#include "runtime/team_alerts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cairn::runtime {

namespace {
std::string metres(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f m", m);
  return text;
}
std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f s", s);
  return text;
}
std::string degrees(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f°", rad * 180.0 / 3.14159265358979323846);
  return text;
}
}  // namespace

void TeamAlerts::robotPose(int robot, double timeS, const Eigen::Vector3d &pose, bool onTour) {
  if (!pose.allFinite()) return;
  RobotTrack &t = robots_[robot];
  if (onTour && !t.onTour) t.tourSinceS = timeS;  // a tour starts: progress counts from now
  t.onTour = onTour;
  t.history.emplace_back(timeS, pose.head<2>());
  // Keep one sample older than the window, so the window is always covered.
  while (t.history.size() > 2 && t.history[1].first <= timeS - options_.stuckSeconds) t.history.erase(t.history.begin());
}

void TeamAlerts::robotCorrection(int robot, double timeS, const Eigen::Vector3d &correction) {
  if (!correction.allFinite()) return;
  RobotTrack &t = robots_[robot];
  const bool large =
      correction.head<2>().norm() > options_.correctionDistance || std::abs(correction.z()) > options_.correctionAngle;
  if (large && !t.correctionLarge) t.correctionLargeSinceS = timeS;
  t.correctionLarge = large;
  t.correction = correction;
}

void TeamAlerts::linkFrames(const std::string &link, double timeS, unsigned long long frames, bool up) {
  LinkTrack &l = links_[link];
  if (!l.seen || frames != l.frames || up != l.up) l.lastChangeS = timeS;
  if (up && !l.up) l.lastChangeS = timeS;  // a link that came up is given its time from then
  l.frames = frames;
  l.up = up;
  l.seen = true;
}

bool TeamAlerts::still(const RobotTrack &t, double timeS, double sinceS) const {
  const double from = timeS - options_.stuckSeconds;
  // The window starts at the last sample at or before `from` (one is kept older than it).
  auto start = t.history.end();
  for (auto it = t.history.begin(); it != t.history.end() && it->first <= from; ++it) start = it;
  if (start == t.history.end() || start->first < sinceS) return false;  // not watched long enough
  const Eigen::Vector2d now = t.history.back().second;
  for (auto it = start; it != t.history.end(); ++it)
    if ((it->second - now).norm() > options_.stuckDistance) return false;
  return true;
}

std::vector<TeamAlert> TeamAlerts::evaluate(double timeS) const {
  std::vector<TeamAlert> alerts;
  std::vector<int> stuckRobots, standing;  // standing: not moving, on a tour or not
  for (const auto &[id, track] : robots_) {
    if (stuck(track, timeS)) stuckRobots.push_back(id);
    if (still(track, timeS, -std::numeric_limits<double>::infinity())) standing.push_back(id);
  }
  auto isStuck = [&](int id) { return std::find(stuckRobots.begin(), stuckRobots.end(), id) != stuckRobots.end(); };
  // A stuck robot near another that does not move is blocked by it (two stuck ones block
  // each other); the rest are stuck on their own.
  std::vector<int> blocked;
  for (const int a : stuckRobots)
    for (const int b : standing) {
      if (b == a || (b < a && isStuck(b))) continue;  // a pair of stuck robots is told once
      const double gap = (robots_.at(a).history.back().second - robots_.at(b).history.back().second).norm();
      if (gap > options_.blockingDistance) continue;
      TeamAlert alert;
      alert.kind = TeamAlert::Kind::Blocking;
      alert.robots = {a, b};
      if (isStuck(b)) {
        alert.text = "robots " + std::to_string(a) + " and " + std::to_string(b) + " block each other: " + metres(gap) +
                     " apart, neither has moved for " + seconds(options_.stuckSeconds);
        blocked.push_back(b);
      } else {
        alert.text = "robot " + std::to_string(a) + " is stuck " + metres(gap) + " from robot " + std::to_string(b) +
                     ", which is not moving: neither has moved for " + seconds(options_.stuckSeconds);
      }
      alerts.push_back(alert);
      blocked.push_back(a);
    }
  for (int id : stuckRobots) {
    if (std::find(blocked.begin(), blocked.end(), id) != blocked.end()) continue;
    TeamAlert alert;
    alert.kind = TeamAlert::Kind::NoProgress;
    alert.robots = {id};
    alert.text = "robot " + std::to_string(id) + " makes no progress on its tour: under " + metres(options_.stuckDistance) +
                 " in " + seconds(options_.stuckSeconds);
    alerts.push_back(alert);
  }
  for (const auto &[id, t] : robots_) {
    if (!t.correctionLarge || timeS - t.correctionLargeSinceS < options_.correctionSeconds) continue;
    TeamAlert alert;
    alert.kind = TeamAlert::Kind::LargeCorrection;
    alert.robots = {id};
    alert.text = "the map has moved robot " + std::to_string(id) + " by " + metres(t.correction.head<2>().norm()) + ", " +
                 degrees(t.correction.z()) + " from its odometry for " + seconds(timeS - t.correctionLargeSinceS) +
                 ": a wheel may slip, or SLAM may have placed it wrongly; check it against the map";
    alerts.push_back(alert);
  }
  for (const auto &[name, l] : links_) {
    if (!l.up || timeS - l.lastChangeS < options_.silentLinkSeconds) continue;
    TeamAlert alert;
    alert.kind = TeamAlert::Kind::SilentLink;
    alert.link = name;
    alert.text = "link " + name + " is open but has heard nothing for " + seconds(timeS - l.lastChangeS);
    alerts.push_back(alert);
  }
  return alerts;
}

}  // namespace cairn::runtime
