#pragma once
// What an operator must be told about the team without watching it (issue 21): a robot on
// a tour that makes no progress, a robot on a tour stuck beside another that does not move
// (two stuck nose to nose in a corridor, or one parked in its way), a SLAM correction that
// stays large, a link that hears nothing. Fed by the console's redraw timer with each
// robot's latest pose, tour state and map→odometry correction and each link's frame count;
// evaluate() says which alerts hold now, in plain words. Plain C++ with Eigen; no Qt, so
// `cairn run` can use it.

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace cairn::runtime {

struct TeamAlertOptions {
  double stuckSeconds = 15.0;   ///< [s] a robot on a tour that moved less than stuckDistance in this long is stuck
  double stuckDistance = 0.10;  ///< [m] well above the pose noise of a standing robot, well below 15 s of driving
  /// [m] a stuck robot this close to another that does not move (for stuckSeconds too, on a
  /// tour or not) is blocked by it: two robot bodies (0.2 m radius each) and a margin.
  double blockingDistance = 1.0;
  double silentLinkSeconds = 5.0;  ///< [s] a link that is up and has delivered no frame in this long hears nothing
  /// A correction that stays large: SLAM moving a robot this far from where its dead reckoning
  /// alone puts it means more than the drift wheels have. The simulator's wheel errors (0.2 %
  /// of the diameter, 0.5 % of the base; 0.2–0.4 % in building-4) drift 0.5–0.9 m (ATE) and
  /// about 20° over a two-minute, 28 m tour (README's building-4 row, docs/fusion.md): 2 m or
  /// 45° is over twice that, so it says a wheel slips or SLAM placed the robot wrongly. Drift
  /// grows with distance, so a mission far longer than that reaches it too: the operator is
  /// then told that the wheels alone no longer place the robot.
  double correctionDistance = 2.0;                                 ///< [m]
  double correctionAngle = 45.0 * 3.14159265358979323846 / 180.0;  ///< [rad]
  /// [s] a jump SLAM takes back (a wall re-associated after a blind stretch) lasts a few
  /// snapshots; one that holds for 20 s (20 of the tour controller's re-send intervals) is
  /// where SLAM keeps the robot.
  double correctionSeconds = 20.0;
};

struct TeamAlert {
  enum class Kind { NoProgress, Blocking, LargeCorrection, SilentLink };
  Kind kind = Kind::NoProgress;
  std::vector<int> robots;  ///< the robots concerned (empty for a link)
  std::string link;         ///< the link concerned (SilentLink)
  std::string text;         ///< for the operator
};

class TeamAlerts {
 public:
  explicit TeamAlerts(TeamAlertOptions options = {}) : options_(options) {}

  /// The robot's pose (x, y, θ; world frame) at `timeS`, and whether it has a tour to drive.
  void robotPose(int robot, double timeS, const Eigen::Vector3d &pose, bool onTour);
  /// SLAM's correction of the robot at `timeS`: the corrected pose minus the dead-reckoned
  /// one (dx, dy [m], dθ [rad]; TeamRuntime::mapCorrection).
  void robotCorrection(int robot, double timeS, const Eigen::Vector3d &correction);
  /// The link's frames delivered so far (a counter) at `timeS`, and whether it is up.
  void linkFrames(const std::string &link, double timeS, unsigned long long frames, bool up);
  void forgetRobot(int robot) { robots_.erase(robot); }

  /// The alerts that hold at `timeS`, robots in ID order, then links.
  std::vector<TeamAlert> evaluate(double timeS) const;

 private:
  struct RobotTrack {
    std::vector<std::pair<double, Eigen::Vector2d>> history;  ///< (time, position), the last stuckSeconds and a little
    bool onTour = false;
    double tourSinceS = 0.0;  ///< the first pose on the current tour: progress counts from it
    Eigen::Vector3d correction = Eigen::Vector3d::Zero();
    bool correctionLarge = false;
    double correctionLargeSinceS = 0.0;
  };
  struct LinkTrack {
    unsigned long long frames = 0;
    double lastChangeS = 0.0;
    bool up = false;
    bool seen = false;
  };
  /// Whether the robot moved less than stuckDistance over the last stuckSeconds, all of them
  /// watched since `sinceS`.
  bool still(const RobotTrack &track, double timeS, double sinceS) const;
  /// Whether the robot, on a tour, moved less than stuckDistance over the last stuckSeconds.
  bool stuck(const RobotTrack &track, double timeS) const { return track.onTour && still(track, timeS, track.tourSinceS); }

  TeamAlertOptions options_;
  std::map<int, RobotTrack> robots_;
  std::map<std::string, LinkTrack> links_;
};

}  // namespace cairn::runtime
