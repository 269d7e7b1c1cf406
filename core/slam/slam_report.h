#pragma once
// The result of an offline run, and its JSON form (the shape of issue #4), written by hand
// so the core needs no JSON library.

#include <array>
#include <map>
#include <string>
#include <vector>

namespace cairn::slam {

struct RobotReport {
    double ateRmse = 0.0;             ///< [m] SE(2)-aligned
    double ateRmseUnaligned = 0.0;    ///< [m]
    double rpe = 0.0;                 ///< [m] translational, over MrclamOptions::rpeWindow
    double deadReckoningAteRmse = 0.0;///< [m] SE(2)-aligned ATE of odometry alone
    double neesMean = 0.0;            ///< 3-dof pose NEES, 3 when consistent
    std::vector<std::array<double, 4>> trajectory; ///< (t, x, y, θ)
};

struct SlamReport {
    bool ok = false;
    std::string error;
    std::map<int, RobotReport> robots;
    double landmarkRmse = 0.0;  ///< [m] mapped points against the nearest true landmark
    int landmarkCount = 0;      ///< mapped points
    int lines = 0;
    int planes = 0;
    int points = 0;
    int duplicates = 0;         ///< mapped features beyond one per real landmark (see README)
    double wallSeconds = 0.0;
    double updateMicrosMean = 0.0; ///< mean time of one observation call (association + update)
    // Extras that help reading the figures; written under "diagnostics".
    std::map<std::string, long> rejected;
    long recoveries = 0;
    long consistencyFailures = 0;
    std::map<std::string, long> counters; ///< runner-specific counts (line extraction, log lines skipped)
    std::string mode;
};

/// JSON text of the report; trajectories are included when `withTrajectories`.
std::string toJson(const SlamReport &report, bool withTrajectories = true);

} // namespace cairn::slam
