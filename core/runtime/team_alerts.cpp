#include "runtime/team_alerts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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
}  // namespace

void TeamAlerts::robotPose(int robot, double timeS, const Eigen::Vector3d &pose, bool onTour) {
  if (!pose.allFinite()) return;
  RobotTrack &t = robots_[robot];
  if (!onTour || !t.onTour) t.history.clear();  // a tour starts (or ends): progress counts from now
  t.onTour = onTour;
  t.history.emplace_back(timeS, pose.head<2>());
  // Keep one sample older than the window, so the window is always covered.
  while (t.history.size() > 2 && t.history[1].first <= timeS - options_.stuckSeconds) t.history.erase(t.history.begin());
}

void TeamAlerts::linkFrames(const std::string &link, double timeS, unsigned long long frames, bool up) {
  LinkTrack &l = links_[link];
  if (!l.seen || frames != l.frames || up != l.up) l.lastChangeS = timeS;
  if (up && !l.up) l.lastChangeS = timeS;  // a link that came up is given its time from then
  l.frames = frames;
  l.up = up;
  l.seen = true;
}

bool TeamAlerts::stuck(const RobotTrack &t, double timeS) const {
  if (!t.onTour || t.history.empty()) return false;
  if (timeS - t.history.front().first < options_.stuckSeconds) return false;  // not watched long enough
  const Eigen::Vector2d now = t.history.back().second;
  for (const auto &[time, position] : t.history)
    if (time >= timeS - options_.stuckSeconds && (position - now).norm() > options_.stuckDistance) return false;
  return (t.history.front().second - now).norm() <= options_.stuckDistance;
}

std::vector<TeamAlert> TeamAlerts::evaluate(double timeS) const {
  std::vector<TeamAlert> alerts;
  std::vector<int> stuckRobots;
  for (const auto &[id, track] : robots_)
    if (stuck(track, timeS)) stuckRobots.push_back(id);
  // Stuck robots near each other block each other; the rest are stuck on their own.
  std::vector<int> blocked;
  for (std::size_t i = 0; i < stuckRobots.size(); ++i)
    for (std::size_t j = i + 1; j < stuckRobots.size(); ++j) {
      const int a = stuckRobots[i], b = stuckRobots[j];
      const double gap = (robots_.at(a).history.back().second - robots_.at(b).history.back().second).norm();
      if (gap > options_.blockingDistance) continue;
      TeamAlert alert;
      alert.kind = TeamAlert::Kind::Blocking;
      alert.robots = {a, b};
      alert.text = "robots " + std::to_string(a) + " and " + std::to_string(b) + " block each other: " + metres(gap) +
                   " apart, neither has moved for " + seconds(options_.stuckSeconds);
      alerts.push_back(alert);
      blocked.push_back(a);
      blocked.push_back(b);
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
