#pragma once
// What an operator must be told about the team without watching it (issue 21): a robot on
// a tour that makes no progress, two robots that block each other (stuck nose to nose in a
// corridor), a link that hears nothing. Fed by the console's redraw timer with each
// robot's latest pose and tour state and each link's frame count; evaluate() says which
// alerts hold now, in plain words. Plain C++ with Eigen; no Qt, so `cairn run` can use it.

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace cairn::runtime {

struct TeamAlertOptions {
  double stuckSeconds = 15.0;   ///< [s] a robot on a tour that moved less than stuckDistance in this long is stuck
  double stuckDistance = 0.10;  ///< [m] well above the pose noise of a standing robot, well below 15 s of driving
  double blockingDistance = 1.0;  ///< [m] two stuck robots closer than this block each other (two robot bodies and a margin)
  double silentLinkSeconds = 5.0;  ///< [s] a link that is up and has delivered no frame in this long hears nothing
};

struct TeamAlert {
  enum class Kind { NoProgress, Blocking, SilentLink };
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
  /// The link's frames delivered so far (a counter) at `timeS`, and whether it is up.
  void linkFrames(const std::string &link, double timeS, unsigned long long frames, bool up);
  void forgetRobot(int robot) { robots_.erase(robot); }

  /// The alerts that hold at `timeS`, robots in ID order, then links.
  std::vector<TeamAlert> evaluate(double timeS) const;

 private:
  struct RobotTrack {
    std::vector<std::pair<double, Eigen::Vector2d>> history;  ///< (time, position), the last stuckSeconds and a little
    bool onTour = false;
  };
  struct LinkTrack {
    unsigned long long frames = 0;
    double lastChangeS = 0.0;
    bool up = false;
    bool seen = false;
  };
  /// Whether the robot, on a tour, moved less than stuckDistance over the last stuckSeconds.
  bool stuck(const RobotTrack &track, double timeS) const;

  TeamAlertOptions options_;
  std::map<int, RobotTrack> robots_;
  std::map<std::string, LinkTrack> links_;
};

}  // namespace cairn::runtime
