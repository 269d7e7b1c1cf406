#include "core/globalmap/explore_sim.h"

#include "eval/grid_truth.h"
#include "maps/line_map.h"
#include "maps/line_map_format.h"
#include "maps/online_grid.h"
#include "maps/planning_grid.h"
#include "sim/simulator.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <optional>

namespace cairn::explore_sim {

namespace {

using maps::WorldPoint;

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

/// One robot's drive along its tour: turn on the spot towards the next waypoint, then drive
/// at it steering the heading error out (the firmware's straight legs).
struct Driver {
  std::vector<WorldPoint> tour;
  std::size_t next = 0;
  std::optional<WorldPoint> goal;
  std::optional<WorldPoint> lookAt;  ///< the frontier: faced on arrival (the laser sees ahead only)
  bool facing = false;               ///< arrived and turned to lookAt
  // Progress watch: a robot with legs to drive that has neither moved nor turned for
  // kStuckAfter is stuck (against a wall the grid does not show yet); it backs off.
  double watchSince = 0.0;
  sim::Pose2D watchPose;
  bool stuck = false;
  double reverseUntil = -1.0;
  bool idle() const { return next >= tour.size() && (facing || !lookAt); }
};

constexpr double kWaypointReached = 0.15;  ///< m: close enough to turn to the next leg
constexpr double kTurnFirst = 0.35;        ///< rad: a larger heading error turns on the spot
constexpr double kStuckAfter = 3.0;        ///< s without progress before backing off and asking for a new plan
constexpr double kReverse = 1.0;           ///< s of backing off at a fifth of the speed

/// The true free cells a robot of `radius` can stand on, reached from the starts (8-connected
/// over the true grid inflated by the radius), and the free cells its body covers there.
/// The true grid's own flood is a point's: it leaks through joints of the line map narrower
/// than any robot (into corner rooms and round the outside of the building).
std::vector<std::size_t> bodyReachable(const maps::OccupancyGrid &truth, const std::vector<Eigen::Vector2d> &starts,
                                       double radius) {
  const maps::PlanningGrid pg = maps::planningGridFromOccupancy(truth, {radius, false});
  std::vector<uint8_t> reached(truth.cellCount(), 0);
  std::vector<maps::CellIndex> stack;
  for (const Eigen::Vector2d &s : starts)
    if (const auto c = truth.cellAt({s.x(), s.y()}); c && !pg.isBlocked({c->col, c->row, 0}) && !reached[truth.indexOf(*c)]) {
      reached[truth.indexOf(*c)] = 1;
      stack.push_back(*c);
    }
  while (!stack.empty()) {
    const maps::CellIndex c = stack.back();
    stack.pop_back();
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const maps::CellIndex n{c.col + dc, c.row + dr};
        if (!truth.contains(n) || pg.isBlocked({n.col, n.row, 0}) || reached[truth.indexOf(n)]) continue;
        reached[truth.indexOf(n)] = 1;
        stack.push_back(n);
      }
  }
  const int h = static_cast<int>(std::ceil(radius / truth.cellWidth()));
  std::vector<uint8_t> covered(truth.cellCount(), 0);
  for (std::size_t i = 0; i < reached.size(); ++i) {
    if (!reached[i]) continue;
    const maps::CellIndex c = truth.cellOfIndex(i);
    for (int dr = -h; dr <= h; ++dr)
      for (int dc = -h; dc <= h; ++dc) {
        const maps::CellIndex n{c.col + dc, c.row + dr};
        if (truth.contains(n) && std::hypot(dc * truth.cellWidth(), dr * truth.cellHeight()) <= radius &&
            truth.at(n) == maps::CellState::Free)
          covered[truth.indexOf(n)] = 1;
      }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < covered.size(); ++i)
    if (covered[i]) out.push_back(i);
  return out;
}

}  // namespace

double Result::timeTo(double level) const {
  for (const auto &[t, s] : share)
    if (s >= level) return t;
  return -1.0;
}

maps::MapResult<std::vector<RobotStart>> scenarioStarts(const std::vector<std::string> &paths) {
  using R = maps::MapResult<std::vector<RobotStart>>;
  std::vector<RobotStart> out;
  for (const std::string &path : paths) {
    QFile file(QString::fromStdString(path));
    if (!file.open(QIODevice::ReadOnly)) return R::failure(path + ": cannot be read");
    const QJsonDocument doc = QJsonDocument::fromJson(file.readAll());
    for (const QJsonValue &v : doc.object().value(QStringLiteral("robots")).toArray()) {
      const QJsonObject r = v.toObject();
      const QJsonArray s = r.value(QStringLiteral("start")).toArray();
      if (s.size() != 3) return R::failure(path + ": a robot's start needs [x, y, theta]");
      out.push_back({r.value(QStringLiteral("id")).toInt(), s[0].toDouble(), s[1].toDouble(), s[2].toDouble()});
    }
  }
  return out;
}

maps::MapResult<Result> run(const Options &o) {
  using R = maps::MapResult<Result>;
  const auto wallClock = std::chrono::steady_clock::now();
  const auto lineMap = maps::readLineMapFile(o.linesPath);
  if (!lineMap) return R::failure(lineMap.error());
  if (o.robots.empty()) return R::failure("explore_sim: no robot");
  const WorldPoint shift = lineMap->cornerFrameOffset();
  eval::WallList walls;
  for (const auto &s : lineMap->segments())
    walls.emplace_back(Eigen::Vector2d(s.start.x + shift.x, s.start.y + shift.y),
                       Eigen::Vector2d(s.end.x + shift.x, s.end.y + shift.y));
  const auto [min, max] = eval::boundsOfWalls(walls, 1.0);
  std::vector<Eigen::Vector2d> starts;
  for (const RobotStart &r : o.reachableFrom.empty() ? o.robots : o.reachableFrom) starts.emplace_back(r.x, r.y);
  const maps::OccupancyGrid truth = eval::trueGridOfWalls(walls, starts, o.resolution, min, max);
  maps::OnlineGrid team = maps::OnlineGrid::covering(min, max, o.resolution);
  if (team.cols() != truth.cols() || team.rows() != truth.rows())
    return R::failure("explore_sim: team and true grids differ in size");
  const double bodyRadius = sim::RobotOptions{}.body.radius;
  const std::vector<std::size_t> reachable = bodyReachable(truth, starts, bodyRadius);
  if (reachable.empty()) return R::failure("explore_sim: no reachable free cell (a start inside a wall?)");
  std::vector<std::size_t> pointReachable;
  for (std::size_t i = 0; i < truth.cellCount(); ++i)
    if (truth.cells()[i] == maps::CellState::Free) pointReachable.push_back(i);

  sim::SimulatorOptions so;
  so.seed = o.seed;
  sim::Simulator simulator(sim::World::fromLineMap(lineMap.value()), so);
  std::vector<sim::Robot *> robots;
  for (std::size_t i = 0; i < o.robots.size(); ++i) {
    sim::RobotOptions ro;
    ro.name = "robot " + std::to_string(o.robots[i].id);
    ro.start = {o.robots[i].x, o.robots[i].y, o.robots[i].theta};
    ro.seed = 0;  // derived from (seed, index)
    // Only the laser builds the grid; the rings would only cost time here.
    ro.sensors.ultrasonic.enabled = false;
    ro.sensors.infrared.enabled = false;
    robots.push_back(&simulator.addRobot(ro));
  }
  const sim::LaserOptions &laser = robots.front()->options().sensors.laser;
  const maps::RangeSensor sensor{{laser.mount.x, laser.mount.y, 0.0},
                                 maps::laserModel(laser.maxRange, laser.sigma, laser.minRange)};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    sim::Robot *robot = robots[i];
    const int id = o.robots[i].id;
    robot->setReadingSink([&team, &sensor, robot, id](const sim::SensorReading &reading) {
      const auto *scan = std::get_if<sim::LaserScan>(&reading);
      if (!scan) return;
      const sim::Pose2D &p = robot->pose();  // true pose: the planning core is judged, not SLAM
      team.insertScan(id, scan->time, {p.x, p.y, p.theta}, sensor, {scan->angleMin, scan->angleStep, scan->ranges});
    });
  }

  globalmap::ExplorerOptions eo = o.explorer;
  // The body's radius plus a margin: a robot's centre lies anywhere in its cell (up to half
  // a diagonal from the centre the planner checked) and the controller steers, it does not
  // follow the line exactly.
  if (o.inflateBody) eo.robotRadius = robots.front()->options().body.radius + std::hypot(o.resolution, o.resolution);
  globalmap::FrontierExplorer explorer(eo);
  const globalmap::AreaBox area{min, max};
  std::vector<Driver> drivers(robots.size());
  Result result;
  result.reachableCells = reachable.size();
  double nextPlan = 0.0, nextSample = 0.0, planMsSum = 0.0;
  auto sample = [&] {
    const maps::OccupancyGrid seen = team.toOccupancyGrid();
    std::size_t known = 0;
    for (std::size_t i : reachable) known += seen.cells()[i] != maps::CellState::Unknown ? 1 : 0;
    result.share.emplace_back(simulator.time(), double(known) / double(reachable.size()));
  };
  while (simulator.time() < o.maxTime) {
    const double now = simulator.time();
    if (now >= nextSample - 1e-9) {
      sample();
      nextSample += o.sampleStep;
    }
    // Re-plan on the period, and sooner (not more than once a second) when a robot waits.
    const bool waiting =
        std::any_of(drivers.begin(), drivers.end(), [&](const Driver &d) { return (d.goal && d.idle()) || d.stuck; });
    if (now >= nextPlan - 1e-9 || (waiting && now >= nextPlan - o.replanPeriod + 1.0)) {
      std::vector<globalmap::ExplorerRobot> in;
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const sim::Pose2D &p = robots[i]->pose();
        // A stuck robot gives up its goal: the same plan would drive it into the same wall.
        in.push_back({o.robots[i].id, {p.x, p.y}, drivers[i].stuck ? std::nullopt : drivers[i].goal});
      }
      const auto t0 = std::chrono::steady_clock::now();
      auto plan = explorer.plan(team.toOccupancyGrid(), area, in);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++result.plans;
      planMsSum += ms;
      result.planMsMax = std::max(result.planMsMax, ms);
      if (!plan) return R::failure("explore_sim: at " + std::to_string(now) + " s: " + plan.error());
      if (o.trace) {
        std::fprintf(stderr, "t %.0f s: %zu frontiers\n", now, plan->frontiers.size());
        for (std::size_t i = 0; i < robots.size(); ++i)
          std::fprintf(stderr, "  robot %d at (%.2f, %.2f)%s: %s\n", o.robots[i].id, robots[i]->pose().x, robots[i]->pose().y,
                       drivers[i].stuck ? " stuck" : "", plan->robots[i].reason.c_str());
      }
      if (plan->done) {
        result.done = true;
        result.doneReason = plan->doneReason;
        break;
      }
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const globalmap::RobotAssignment &a = plan->robots[i];
        Driver &d = drivers[i];
        if (a.goal && a.kept && d.goal && !d.idle() && !d.stuck) continue;  // same goal: keep driving the legs begun
        d.goal = a.goal;
        d.tour = a.tour;
        d.lookAt = a.lookAt;
        d.next = 0;
        d.facing = false;
        d.stuck = false;
        d.watchSince = now;
        d.watchPose = robots[i]->pose();
      }
      nextPlan = now + o.replanPeriod;
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Driver &d = drivers[i];
      sim::Robot &r = *robots[i];
      while (!d.idle() && std::hypot(d.tour[d.next].x - r.pose().x, d.tour[d.next].y - r.pose().y) < kWaypointReached) ++d.next;
      if (now < d.reverseUntil) {
        r.setVelocity(-0.2 * o.speed, 0.0);
        continue;
      }
      if (d.idle() || d.stuck) {
        r.setVelocity(0.0, 0.0);
        continue;
      }
      const bool arrived = d.next >= d.tour.size();
      const WorldPoint w = arrived ? *d.lookAt : d.tour[d.next];
      const double err = wrap(std::atan2(w.y - r.pose().y, w.x - r.pose().x) - r.pose().theta);
      const double turn = std::clamp(2.0 * err, -o.turnRate, o.turnRate);
      if (arrived && std::abs(err) < 0.1) d.facing = true;
      r.setVelocity(arrived || std::abs(err) > kTurnFirst ? 0.0 : o.speed * std::cos(err), turn);
      const sim::Pose2D &p = r.pose();
      if (std::hypot(p.x - d.watchPose.x, p.y - d.watchPose.y) > 0.1 || std::abs(wrap(p.theta - d.watchPose.theta)) > 0.2) {
        d.watchSince = now;
        d.watchPose = p;
      } else if (now - d.watchSince > kStuckAfter) {
        d.stuck = true;
        d.reverseUntil = now + kReverse;
      }
    }
    simulator.step();
  }
  sample();
  result.endTime = simulator.time();
  {
    const maps::OccupancyGrid seen = team.toOccupancyGrid();
    std::size_t known = 0;
    for (std::size_t i : pointReachable) known += seen.cells()[i] != maps::CellState::Unknown ? 1 : 0;
    result.pointReachableCells = pointReachable.size();
    result.finalPointShare = pointReachable.empty() ? 0.0 : double(known) / double(pointReachable.size());
  }
  for (std::size_t i = 0; i < robots.size(); ++i) result.distance.emplace_back(o.robots[i].id, robots[i]->state().distance);
  result.planMsMean = result.plans ? planMsSum / double(result.plans) : 0.0;
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallClock).count();
  return result;
}

}  // namespace cairn::explore_sim
