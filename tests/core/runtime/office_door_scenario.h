#pragma once
// The scenario test_localization_run and test_pose_corrected_tour drive: one real
// cairn-robot with a large systematic wheel error starting in the office corridor facing
// west, its tour down the corridor and north through the door at x = 2.45 into the room
// behind it. Header-only, for the tests of this folder.

#include "runtime/scenario.h"
#include "support/team_harness.h"

#include <QString>

#include <optional>

namespace cairn::testing {

inline const QString kOfficeMaps = QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps");

/// The scenario's JSON, named `name`, its robot's noise seeded with `seed`.
inline QByteArray officeDoorScenarioJson(const QString &name, int seed, int duration) {
  return QStringLiteral(R"({
  "name": "%1",
  "world": "office_lines.xml",
  "duration": %3,
  "robots": [ { "id": 1, "start": [7.0, 6.0, 3.14159265], "seed": %2, "wheel_error": 0.008,
                "tour": [[2.45, 6.0], [2.45, 9.5]] } ]
})")
      .arg(name)
      .arg(seed)
      .arg(duration)
      .toUtf8();
}

inline std::optional<runtime::Scenario> officeDoorScenario(const QString &name, int seed, int duration, QString *error) {
  return runtime::parseScenario(officeDoorScenarioJson(name, seed, duration), kOfficeMaps, name, error);
}

}  // namespace cairn::testing
