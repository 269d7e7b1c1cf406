#pragma once
// Joysticks and gamepads through SDL2's game-controller API: opens the first controller
// SDL recognises, reads the mapped axes and buttons, notices when it is unplugged.
// Polled by the owner's timer; no SDL events are waited for. SDL needs no window here.
// Thread affinity: the thread that created it (SDL joystick calls stay on one thread).

#include <QString>

struct _SDL_GameController;

namespace cairn::console {

/// Which controls drive: SDL game-controller names ("lefty", "leftshoulder", …).
struct GamepadMapping {
  QString linearAxis = QStringLiteral("lefty");
  QString angularAxis = QStringLiteral("leftx");
  QString deadmanButton = QStringLiteral("leftshoulder");
  QString switchRobotButton = QStringLiteral("y");
};

struct GamepadState {
  bool connected = false;
  QString name;
  double linearAxis = 0;   ///< −1…1 as SDL reports it (stick up is negative)
  double angularAxis = 0;  ///< −1…1 (stick left is negative)
  bool deadman = false;
  bool switchRobotPressed = false;  ///< the next-robot button went down since the last poll
};

class GamepadSource {
 public:
  GamepadSource();
  ~GamepadSource();
  GamepadSource(const GamepadSource &) = delete;
  GamepadSource &operator=(const GamepadSource &) = delete;

  /// False when SDL's joystick subsystem could not start; error() says why.
  bool available() const { return available_; }
  QString error() const { return error_; }

  void setMapping(const GamepadMapping &mapping);
  /// Adds controller mappings from an SDL gamecontrollerdb.txt; returns how many, −1 on error.
  static int addMappingsFromFile(const QString &path);

  /// Reads the controller now (opens one when none is open).
  GamepadState poll();

 private:
  void close();
  void openFirst();

  bool available_ = false;
  QString error_;
  GamepadMapping mapping_;
  _SDL_GameController *controller_ = nullptr;
  int instanceId_ = -1;
  int linearAxis_ = -1, angularAxis_ = -1, deadmanButton_ = -1, switchButton_ = -1;
  bool switchWasDown_ = false;
};

}  // namespace cairn::console
