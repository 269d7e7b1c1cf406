#pragma once
// Coordinator settings (SPEC §3, Fig. 5.9): joystick limits and mapping, how often the
// views redraw, the speed of sound for ultrasonic ranges, the robots' system tick.
// One struct with defaults, loaded from and saved to QSettings in one place.

#include <QString>

class QSettings;

namespace cairn::widgets {

struct CoordinatorSettings {
  double maxLinearVelocity = 0.5;                ///< m/s at full stick
  double maxAngularVelocity = 1.5;               ///< rad/s at full stick
  double deadZone = 0.12;                        ///< share of the stick travel ignored around the centre
  QString linearAxis = QStringLiteral("lefty");  ///< SDL game-controller axis name
  QString angularAxis = QStringLiteral("leftx");
  QString deadmanButton = QStringLiteral("leftshoulder");  ///< hold to drive
  QString switchRobotButton = QStringLiteral("y");         ///< press to control the next robot
  int viewUpdateHz = 25;                                   ///< redraws of the views per second
  double speedOfSound = 343.0;                             ///< m/s, turns ultrasonic echo times into ranges
  int systemTickMs = 20;                                   ///< the robots' tick, turns intervals in ticks into seconds
  int plotSeconds = 30;                                    ///< time span the sensor plots show

  static CoordinatorSettings load(QSettings &settings);
  void save(QSettings &settings) const;
  /// The same values clamped to what the console accepts.
  CoordinatorSettings sanitized() const;
  bool operator==(const CoordinatorSettings &) const = default;
};

/// Axis and button names of SDL's game-controller API, for the mapping choosers.
const QStringList &gamepadAxisNames();
const QStringList &gamepadButtonNames();

}  // namespace cairn::widgets
