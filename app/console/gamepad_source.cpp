#include "console/gamepad_source.h"

#define SDL_MAIN_HANDLED
#include <SDL.h>

#include <QLoggingCategory>

#include <algorithm>

namespace cairn::console {

Q_LOGGING_CATEGORY(lcGamepad, "cairn.console.gamepad")

namespace {
double axisValue(SDL_GameController *c, int axis) {
  if (axis < 0) return 0;
  const Sint16 raw = SDL_GameControllerGetAxis(c, static_cast<SDL_GameControllerAxis>(axis));
  return std::clamp(raw / 32767.0, -1.0, 1.0);
}
bool buttonDown(SDL_GameController *c, int button) {
  return button >= 0 && SDL_GameControllerGetButton(c, static_cast<SDL_GameControllerButton>(button)) != 0;
}
}  // namespace

GamepadSource::GamepadSource() {
  // No SDL window exists: without this hint SDL would drop input while "unfocused".
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  SDL_SetMainReady();
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) != 0) {
    error_ = QStringLiteral("joysticks unavailable: %1").arg(QString::fromUtf8(SDL_GetError()));
    qCWarning(lcGamepad).noquote() << error_;
    return;
  }
  available_ = true;
  const QString db = qEnvironmentVariable("CAIRN_GAMECONTROLLERDB");
  if (!db.isEmpty()) addMappingsFromFile(db);
  setMapping(mapping_);
}

GamepadSource::~GamepadSource() {
  close();
  if (available_) SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER);
}

int GamepadSource::addMappingsFromFile(const QString &path) {
  const int n = SDL_GameControllerAddMappingsFromFile(path.toLocal8Bit().constData());
  if (n < 0) qCWarning(lcGamepad).noquote() << "cannot read controller mappings" << path << SDL_GetError();
  return n;
}

void GamepadSource::setMapping(const GamepadMapping &mapping) {
  mapping_ = mapping;
  linearAxis_ = SDL_GameControllerGetAxisFromString(mapping.linearAxis.toLatin1().constData());
  angularAxis_ = SDL_GameControllerGetAxisFromString(mapping.angularAxis.toLatin1().constData());
  deadmanButton_ = SDL_GameControllerGetButtonFromString(mapping.deadmanButton.toLatin1().constData());
  switchButton_ = SDL_GameControllerGetButtonFromString(mapping.switchRobotButton.toLatin1().constData());
}

void GamepadSource::close() {
  if (controller_) SDL_GameControllerClose(controller_);
  controller_ = nullptr;
  instanceId_ = -1;
  switchWasDown_ = false;
}

void GamepadSource::openFirst() {
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    if (!SDL_IsGameController(i)) continue;
    controller_ = SDL_GameControllerOpen(i);
    if (!controller_) continue;
    instanceId_ = SDL_JoystickInstanceID(SDL_GameControllerGetJoystick(controller_));
    const char *name = SDL_GameControllerName(controller_);
    qCInfo(lcGamepad) << "using controller" << (name ? name : "(unnamed)");
    // A button already held when the controller appears is not a press.
    switchWasDown_ = buttonDown(controller_, switchButton_);
    return;
  }
}

GamepadState GamepadSource::poll() {
  GamepadState state;
  if (!available_) return state;
  SDL_Event event;
  while (SDL_PollEvent(&event)) {  // also updates the joysticks; only unplugging matters here
    if (event.type == SDL_CONTROLLERDEVICEREMOVED && event.cdevice.which == instanceId_) close();
  }
  SDL_GameControllerUpdate();
  if (controller_ && !SDL_GameControllerGetAttached(controller_)) close();
  if (!controller_) openFirst();
  if (!controller_) return state;
  state.connected = true;
  const char *name = SDL_GameControllerName(controller_);
  state.name = name ? QString::fromUtf8(name) : QStringLiteral("controller");
  state.linearAxis = axisValue(controller_, linearAxis_);
  state.angularAxis = axisValue(controller_, angularAxis_);
  state.deadman = buttonDown(controller_, deadmanButton_);
  const bool switchDown = buttonDown(controller_, switchButton_);
  state.switchRobotPressed = switchDown && !switchWasDown_;
  switchWasDown_ = switchDown;
  return state;
}

}  // namespace cairn::console
