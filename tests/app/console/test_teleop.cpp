// Teleop against a real `cairn-robot`: SDL's virtual game controller drives the robot
// through the console window; odometry moves; releasing the stick, the dead-man button or
// unplugging the controller sends zero velocity; the keyboard of the teleop panel drives
// too. Skipped when the firmware's host build is not in the build tree.
#include "console/main_window.h"
#include "console/teleop_controller.h"
#include "runtime/team_runtime.h"
#include "runtime/tour_controller.h"
#include "runtime/waypoint_commands.h"
#include "protocol/layout_loader.h"
#include "widgets/robot_list_widget.h"
#include "widgets/teleop_widget.h"
#include "widgets/waypoint_list_widget.h"

#include "console_harness.h"
#include "support/team_harness.h"

#define SDL_MAIN_HANDLED
#include <SDL.h>

#include <QFileInfo>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTest>

#include <cmath>

using namespace cairn;

namespace {
const QString kRobotProgram = testing::robotProgram();
constexpr uint8_t kVelocityType = 0x53;

int16_t readI16(const Packet &p, int at) { return int16_t(p.payloadBytes[at] | (p.payloadBytes[at + 1] << 8)); }

bool isVelocity(const QList<QVariant> &signal, uint8_t robot, bool zero) {
  const auto p = signal.at(1).value<Packet>();
  if (signal.at(0).value<uint8_t>() != robot || p.type != kVelocityType || p.payloadSize != 4) return false;
  const bool isZero = readI16(p, 0) == 0 && readI16(p, 2) == 0;
  return zero == isZero;
}

int countVelocity(const QSignalSpy &spy, qsizetype from, uint8_t robot, bool zero) {
  int n = 0;
  for (qsizetype i = from; i < spy.count(); ++i) n += isVelocity(spy.at(i), robot, zero);
  return n;
}

// A virtual game controller, its joystick-level indices looked up through SDL's mapping.
class VirtualPad {
 public:
  bool attach() {
    const int index =
        SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_GAMECONTROLLER, SDL_CONTROLLER_AXIS_MAX, SDL_CONTROLLER_BUTTON_MAX, 0);
    if (index < 0) return false;
    joystick_ = SDL_JoystickOpen(index);
    controller_ = SDL_GameControllerOpen(index);
    if (!joystick_ || !controller_) return false;
    instance_ = SDL_JoystickInstanceID(joystick_);
    const auto axis = SDL_GameControllerGetBindForAxis(controller_, SDL_CONTROLLER_AXIS_LEFTY);
    const auto turn = SDL_GameControllerGetBindForAxis(controller_, SDL_CONTROLLER_AXIS_LEFTX);
    const auto button = SDL_GameControllerGetBindForButton(controller_, SDL_CONTROLLER_BUTTON_LEFTSHOULDER);
    if (axis.bindType != SDL_CONTROLLER_BINDTYPE_AXIS || turn.bindType != SDL_CONTROLLER_BINDTYPE_AXIS ||
        button.bindType != SDL_CONTROLLER_BINDTYPE_BUTTON)
      return false;
    lefty_ = axis.value.axis;
    leftx_ = turn.value.axis;
    deadman_ = button.value.button;
    return true;
  }
  void set(double forward, double left, bool deadman) {
    SDL_JoystickSetVirtualAxis(joystick_, lefty_, Sint16(std::lround(-forward * 32767)));
    SDL_JoystickSetVirtualAxis(joystick_, leftx_, Sint16(std::lround(-left * 32767)));
    SDL_JoystickSetVirtualButton(joystick_, deadman_, deadman ? 1 : 0);
  }
  void detach() {
    if (controller_) SDL_GameControllerClose(controller_);
    if (joystick_) SDL_JoystickClose(joystick_);
    controller_ = nullptr;
    joystick_ = nullptr;
    for (int i = 0; i < SDL_NumJoysticks(); ++i)
      if (SDL_JoystickGetDeviceInstanceID(i) == instance_) SDL_JoystickDetachVirtual(i);
  }
  ~VirtualPad() { detach(); }

 private:
  SDL_Joystick *joystick_ = nullptr;
  SDL_GameController *controller_ = nullptr;
  SDL_JoystickID instance_ = -1;
  int lefty_ = -1, leftx_ = -1, deadman_ = -1;
};

// The newest odometry of one robot.
struct Odometry {
  double x = 0, v = 0;
  int reports = 0;
};
}  // namespace

class TestTeleop : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void cleanupTestCase();
  void deadZoneAndLimits();
  void longToursSplitIntoAppendingPackets();
  void virtualJoystickDrivesARealRobot();
  void keyboardDrivesAndSpaceStops();
  void takingOverATourAsksFirst();
  void lostLinkStopsAndZeroFollowsItsReturn();

 private:
  bool sdl_ = false;
};

void TestTeleop::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);
  qputenv("CAIRN_ROBOT_BIN", kRobotProgram.toLocal8Bit());
  SDL_SetMainReady();
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  sdl_ = SDL_InitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) == 0;
}

void TestTeleop::cleanupTestCase() {
  if (sdl_) SDL_QuitSubSystem(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER);
}

void TestTeleop::deadZoneAndLimits() {
  using console::applyDeadZone;
  QCOMPARE(applyDeadZone(0.05, 0.1), 0.0);
  QCOMPARE(applyDeadZone(-0.1, 0.1), 0.0);
  QVERIFY(std::abs(applyDeadZone(0.55, 0.1) - 0.5) < 1e-12);  // starts from zero at the edge, not with a jump
  QCOMPARE(applyDeadZone(1.0, 0.1), 1.0);
  QCOMPARE(applyDeadZone(-2.0, 0.1), -1.0);
  const console::TeleopLimits limits{0.4, 1.2, 0.1};
  const auto c = console::velocityFor(0.5, -1.0, limits);
  QCOMPARE(c.v, 0.2);
  QCOMPARE(c.w, -1.2);
  QVERIFY(console::velocityFor(0.0001, 0, limits).isZero());
}

void TestTeleop::longToursSplitIntoAppendingPackets() {
  QList<widgets::Waypoint> tour;
  for (int i = 0; i < 60; ++i) tour.append({i * 0.1, -i * 0.05, 0.01 * i});
  const auto packets = runtime::waypointPackets(tour);
  QCOMPARE(packets.size(), std::size_t(3));
  const ProtocolLayoutPtr layout = builtinRobotLayout();
  const PacketLayout *waypoints = layout->findByName("Waypoints");
  QVERIFY(waypoints);
  const int expected[] = {25, 25, 10};
  for (std::size_t i = 0; i < packets.size(); ++i) {
    QCOMPARE(packets[i].at("append").front(), i == 0 ? 0.0 : 1.0);
    QCOMPARE(packets[i].at("waypoint.x").size(), std::size_t(expected[i]));
    const auto encoded = encodePayload(*waypoints, packets[i]);
    QVERIFY2(encoded.ok(), encoded.error.c_str());
    QVERIFY(encoded.bytes.size() <= frame::kMaxPayload);
  }
  QCOMPARE(packets[1].at("waypoint.x").front(), 2.5);
  // An empty tour is one packet that clears the robot's list.
  const auto clear = runtime::waypointPackets(QList<widgets::Waypoint>{});
  QCOMPARE(clear.size(), std::size_t(1));
  QVERIFY(encodePayload(*waypoints, clear.front()).ok());
}

void TestTeleop::virtualJoystickDrivesARealRobot() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  if (!sdl_) QSKIP("SDL's joystick subsystem does not start here");
  console::MainWindow window(testing::simulatedTeam(1));
  QCOMPARE(testing::showAndStart(window), QString());
  console::TeleopController *teleop = window.teleop();
  QTRY_COMPARE_WITH_TIMEOUT(teleop->controlledRobot(), 1, 10000);
  QTRY_VERIFY_WITH_TIMEOUT(window.teleopPanel()->robotText().contains(QStringLiteral("robot 1")), 2000);

  Odometry odo;
  connect(window.coordinator(), &Coordinator::reportReceived, this, [&odo](const DecodedReport &r) {
    if (r.robot != 1 || !r.packetLayout || r.packetLayout->name != "DeadReckoningData") return;
    odo.x = r.values.value("x");
    odo.v = r.values.value("v");
    ++odo.reports;
  });
  QTRY_VERIFY_WITH_TIMEOUT(odo.reports > 2, 5000);
  const double startX = odo.x;
  QSignalSpy sent(window.coordinator(), &Coordinator::commandSent);

  VirtualPad pad;
  QVERIFY2(pad.attach(), SDL_GetError());
  QTRY_VERIFY_WITH_TIMEOUT(teleop->status().joystickConnected, 2000);

  // The stick alone does nothing: the dead-man button is not held.
  pad.set(0.8, 0, false);
  QTest::qWait(300);
  QCOMPARE(countVelocity(sent, 0, 1, false), 0);
  QVERIFY(!teleop->isDriving());

  // Held: the robot drives forward and the odometry shows it.
  pad.set(0.8, 0, true);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);
  const qsizetype rateFrom = sent.count();
  QTest::qWait(1000);
  const int perSecond = countVelocity(sent, rateFrom, 1, false);
  QVERIFY2(perSecond >= 6 && perSecond <= 25,  // 10 Hz; a loaded machine may run the timer late
           qPrintable(QStringLiteral("%1 velocity commands in 1 s").arg(perSecond)));
  QTRY_VERIFY_WITH_TIMEOUT(odo.x - startX > 0.15, 8000);
  QVERIFY2(odo.v > 0.1, qPrintable(QString::number(odo.v)));
  QVERIFY(window.teleopPanel()->status().driving);

  // Stick released, dead-man still held: zero goes out at once, the robot stops.
  qsizetype mark = sent.count();
  pad.set(0, 0, true);
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, mark, 1, true) >= 1, 500);
  QVERIFY(!teleop->isDriving());
  QTRY_VERIFY_WITH_TIMEOUT(std::abs(odo.v) < 0.02, 3000);
  QVERIFY2(teleop->status().message.contains(QStringLiteral("stick released")), qPrintable(teleop->status().message));
  QTest::qWait(300);
  QCOMPARE(countVelocity(sent, mark, 1, false), 0);  // nothing but zeros while the stick rests

  // The stick moves again: driving resumes; the dead-man let go: zero.
  pad.set(0.5, 0.3, true);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);
  mark = sent.count();
  pad.set(0.5, 0.3, false);
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, mark, 1, true) >= 1, 500);
  QVERIFY(teleop->status().message.contains(QStringLiteral("dead-man")));

  // Driving, then the controller is unplugged: zero, and no drive after it.
  pad.set(0.5, 0, true);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);
  mark = sent.count();
  pad.detach();
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, mark, 1, true) >= 1, 1000);
  QVERIFY(!teleop->isDriving());
  QVERIFY2(teleop->status().message.contains(QStringLiteral("unplugged")), qPrintable(teleop->status().message));
  QTRY_VERIFY_WITH_TIMEOUT(std::abs(odo.v) < 0.02, 3000);
  QVERIFY(!teleop->status().joystickConnected);
  window.close();
}

void TestTeleop::keyboardDrivesAndSpaceStops() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  console::MainWindow window(testing::simulatedTeam(2));
  QCOMPARE(testing::showAndStart(window), QString());
  console::TeleopController *teleop = window.teleop();
  QTRY_VERIFY_WITH_TIMEOUT(teleop->controlledRobot() > 0, 10000);
  QTRY_COMPARE_WITH_TIMEOUT(window.coordinator()->robots().size(), qsizetype(2), 10000);
  teleop->setControlledRobot(2);
  QTRY_VERIFY_WITH_TIMEOUT(window.linkProblem(2).isEmpty(), 5000);

  widgets::TeleopWidget *panel = window.teleopPanel();
  panel->setFocus();
  QSignalSpy sent(window.coordinator(), &Coordinator::commandSent);
  QTest::keyPress(panel, Qt::Key_Up);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);
  QTest::qWait(350);
  QVERIFY(countVelocity(sent, 0, 2, false) >= 3);
  QCOMPARE(teleop->status().v, teleop->limits().maxLinear);
  QTest::keyPress(panel, Qt::Key_A);  // forward and left together
  QTRY_VERIFY_WITH_TIMEOUT(teleop->status().w > 0, 500);
  qsizetype mark = sent.count();
  QTest::keyRelease(panel, Qt::Key_A);
  QTest::keyRelease(panel, Qt::Key_Up);
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, mark, 2, true) >= 1, 500);
  QVERIFY(!teleop->isDriving());

  // Space stops and latches: a key still held does not drive until released and pressed again.
  QTest::keyPress(panel, Qt::Key_S);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 500);
  mark = sent.count();
  QTest::keyClick(panel, Qt::Key_Space);
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, mark, 2, true) >= 1, 500);
  QTest::qWait(300);
  QVERIFY(!teleop->isDriving());
  QTest::keyRelease(panel, Qt::Key_S);
  QTest::keyPress(panel, Qt::Key_S);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 500);

  // Switching robots stops the one driven now; the next one does not inherit the key.
  mark = sent.count();
  QTest::mouseClick(panel->findChild<QWidget *>(QStringLiteral("teleopNextRobot")), Qt::LeftButton);
  QCOMPARE(teleop->controlledRobot(), 1);
  QVERIFY(countVelocity(sent, mark, 2, true) >= 1);
  QTest::qWait(300);
  QCOMPARE(countVelocity(sent, mark, 1, false), 0);
  QVERIFY(panel->robotText().contains(QStringLiteral("robot 1")));
  QTest::keyRelease(panel, Qt::Key_S);
  window.close();
}

void TestTeleop::takingOverATourAsksFirst() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  console::MainWindow window(testing::simulatedTeam(2));
  QCOMPARE(testing::showAndStart(window), QString());
  console::TeleopController *teleop = window.teleop();
  QTRY_COMPARE_WITH_TIMEOUT(window.coordinator()->robots().size(), qsizetype(2), 10000);
  QTRY_VERIFY_WITH_TIMEOUT(window.linkProblem(2).isEmpty(), 5000);
  // Robot 2 drives a tour the console gave it.
  QCOMPARE(window.teamRuntime()->tours()->sendTour(2, {{30.0, 0.0, 0.0}, {31.0, 0.0, 0.0}}), QString());
  teleop->setControlledRobot(2);
  widgets::TeleopWidget *panel = window.teleopPanel();
  panel->setFocus();
  QSignalSpy sent(window.coordinator(), &Coordinator::commandSent);
  QTest::keyPress(panel, Qt::Key_Up);
  QTest::qWait(300);
  QVERIFY(!teleop->isDriving());  // the first press only warns
  QCOMPARE(countVelocity(sent, 0, 2, false), 0);
  QVERIFY2(teleop->status().message.contains(QStringLiteral("driving its tour")), qPrintable(teleop->status().message));
  QTest::keyRelease(panel, Qt::Key_Up);
  QTest::keyPress(panel, Qt::Key_Up);  // the second press takes it over
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, 0, 2, false) >= 1, 1000);
  QTest::keyRelease(panel, Qt::Key_Up);
  QTRY_VERIFY_WITH_TIMEOUT(!teleop->isDriving(), 1000);
  // Confirmed once for this robot: the next press drives at once.
  QTest::keyPress(panel, Qt::Key_Up);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);
  QTest::keyRelease(panel, Qt::Key_Up);
  window.close();
}

void TestTeleop::lostLinkStopsAndZeroFollowsItsReturn() {
  if (!QFileInfo(kRobotProgram).isExecutable()) QSKIP("cairn-robot is not built (ninja cairn-robot)");
  testing::RobotProcess robot(9);
  QCOMPARE(robot.start(), QString());
  console::MainWindow window(testing::consoleOn(robot));
  window.start();
  console::TeleopController *teleop = window.teleop();
  QTRY_COMPARE_WITH_TIMEOUT(teleop->controlledRobot(), 9, 10000);
  QTRY_VERIFY_WITH_TIMEOUT(window.linkProblem(9).isEmpty(), 5000);
  QSignalSpy sent(window.coordinator(), &Coordinator::commandSent);
  teleop->setKeyboardInput(1, 0, true);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);

  // The robot goes away while a key is held: driving stops, the operator is told why.
  QVERIFY(robot.stop(3000));
  QTRY_VERIFY_WITH_TIMEOUT(!teleop->isDriving(), 4000);
  QVERIFY2(
      teleop->status().message.contains(QStringLiteral("link")) || teleop->status().message.contains(QStringLiteral("silent")),
      qPrintable(teleop->status().message));
  // It comes back with the key still held: a zero goes out, and no drive until the key is pressed again.
  const qsizetype mark = sent.count();
  QCOMPARE(robot.start(), QString());
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, mark, 9, true) >= 1, 10000);
  QTest::qWait(300);
  QCOMPARE(countVelocity(sent, mark, 9, false), 0);
  QVERIFY(!teleop->isDriving());
  teleop->setKeyboardInput(0, 0, false);
  teleop->setKeyboardInput(1, 0, true);
  QTRY_VERIFY_WITH_TIMEOUT(teleop->isDriving(), 1000);
  teleop->setKeyboardInput(0, 0, false);
  QTRY_VERIFY_WITH_TIMEOUT(countVelocity(sent, mark, 9, true) >= 2, 1000);
  window.close();
  robot.stop(3000);
}

QTEST_MAIN(TestTeleop)
#include "test_teleop.moc"
