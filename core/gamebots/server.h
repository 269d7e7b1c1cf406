#pragma once
// GamebotsServer: the built-in simulator served over TCP in USARSim's Gamebots protocol
// (SPEC §10, thesis App. D), so a USARSim client — Cairn's own usarsim link or any other
// — can drive simulated robots. One robot per connection, as in USARSim: INIT spawns it
// (ClassName from the robot classes, Location x,y,z in metres, Rotation r,p,y with yaw
// in radians counter-clockwise in the world frame), DRIVE {Left}{Right}[{Normalized}]
// sets its wheel spin (rad/s, or −100..100 of top speed), and the server sends STA and
// SEN messages (RangeScanner, Odometry, Sonar, IR, INS, GPS, Encoder, Touch, RFIDTag)
// as the robot's sensors fire. The world stepped in real time (or faster).
// An aerial class (issue 18: USARBot.AirRobot, a quad-rotor of sim/aerial_robot.h) takes
// USARSim's aerial DRIVE {AltitudeVelocity}{LinearVelocity}{LateralVelocity}
// {RotationalVelocity}[{Normalized}] (m/s and rad/s, or −100..100 of its limits) and sends
// SEN {Type IMU} (specific force and angular rate, body frame), {Type Altimeter} and
// {Type Tracker} (each camera frame: the altitude and, per ground robot found, a segment
// {Robot NAME Position x,y Covariance xx,xy,yy [Heading h,σ]} in the body frame), and
// STA {Type AerialVehicle}. Its camera sees every ground robot of the server.
//
// Bad input never stops the server: a malformed or unknown command gets an
// `ERR {Command …} {Message …}` line back and a log line; the connection stays. Numbers
// must be finite (parseNumber) and an INIT Location inside the world and clear of walls.
// A client that does not read cannot grow the server's memory: its output is capped
// (ClientStats) and the oldest sensor messages give way. A dropped connection takes its
// robot out of the world.
// Thread affinity: the thread that created it (its sockets and timer live there).

#include "sim/simulator.h"

#include <QElapsedTimer>
#include <QHostAddress>
#include <QList>
#include <QObject>
#include <QString>
#include <QTimer>

#include <memory>
#include <optional>
#include <string>
#include <vector>

class QTcpServer;
class QTcpSocket;

namespace cairn::gamebots {

class LineSplitter;
struct Message;

/// What INIT {ClassName …} may spawn: a body and sensor set (start pose and name ignored).
struct RobotClass {
  std::string className = "USARBot.P2AT";
  sim::RobotOptions robot;
  bool ins = true;      ///< SEN {Type INS} with each odometry reading
  bool encoder = true;  ///< SEN {Type Encoder} with each odometry reading
  bool aerial = false;  ///< a quad-rotor: `aerialRobot` instead of `robot`
  sim::AerialRobotOptions aerialRobot;
};

struct ServerOptions {
  QHostAddress address = QHostAddress::Any;
  quint16 port = 3000;     ///< 0: any free port (see port())
  int tickMs = 20;         ///< how often the world is advanced and messages go out
  double speed = 1.0;      ///< simulated seconds per wall second
  double staRateHz = 1.0;  ///< STA messages per robot
  uint64_t seed = 1;
  double gpsSatellites = 8;
  /// Bound on a client's unsent output; 0: derived from its robot class, a few seconds
  /// of its sensor messages (Server::outputCapFor).
  std::size_t outputCapBytes = 0;
};

/// One client's output queue, for monitoring and tests.
struct ClientStats {
  std::string robotName;         ///< empty before INIT
  std::size_t queuedBytes = 0;   ///< not yet taken by the kernel: the server's queue and the socket's buffer
  std::size_t capBytes = 0;      ///< queuedBytes stays at or below this
  uint64_t droppedMessages = 0;  ///< sensor messages dropped unsent because the client did not read
};

/// The classes a server offers when no --robots file is given: USARBot.P2AT with a
/// laser, odometry and encoders, sonar ring, bumpers, RFID (landmark) reader and GPS, and
/// the quad-rotor USARBot.AirRobot with its IMU, altimeter and downward camera.
std::vector<RobotClass> defaultRobotClasses();

/// Reads a --robots file (JSON, see docs in gamebots_server.cpp and
/// resources/sim/gamebots-robots.json). Errors name the file and the field.
std::optional<std::vector<RobotClass>> loadRobotClasses(const QString &path, QString *error);

class Server : public QObject {
  Q_OBJECT
 public:
  Server(sim::World world, std::vector<RobotClass> classes, ServerOptions options = {}, QObject *parent = nullptr);
  ~Server() override;

  bool listen(QString *error);
  quint16 port() const;
  int clientCount() const { return static_cast<int>(sessions_.size()); }
  sim::Simulator &simulator() { return sim_; }
  /// The robot a connected client spawned as `name`, or null.
  const sim::Robot *robotNamed(const std::string &name) const;
  /// The quad-rotor a connected client spawned as `name`, or null.
  const sim::AerialRobot *aerialRobotNamed(const std::string &name) const;
  /// One entry per connected client, in the order they connected.
  std::vector<ClientStats> clientStats() const;
  /// The output cap for a client driving a robot of class `c` (see ServerOptions).
  std::size_t outputCapFor(const RobotClass &c) const;
  static constexpr std::size_t kMinOutputCap = 64 * 1024;

 signals:
  void robotSpawned(const QString &name);
  void clientDropped(const QString &robotName);
  void logLine(const QString &line);  ///< also written with qInfo/qWarning

 private:
  struct Session;
  void accept();
  void received(Session *session);
  void handle(Session *session, const Message &message);
  void handleInit(Session *session, const Message &message);
  void handleDrive(Session *session, const Message &message);
  void handleAerialDrive(Session *session, const Message &message);
  void spawnAerial(Session *session, const RobotClass &c, const std::string &name, double x, double y, double yaw);
  void publishAerial(Session *session);
  /// A robot was spawned for the session: its bookkeeping, the log line, robotSpawned.
  void spawned(Session *session, const RobotClass &c, const std::string &name, const sim::Pose2D &start);
  /// Every ground robot's camera ID and body, for the quad-rotors' cameras.
  std::vector<sim::WatchedRobot> groundRobots() const;
  void reply(Session *session, const std::string &command, const std::string &text);
  void drop(Session *session);
  void tick();
  void publish(Session *session);
  void send(Session *session, const Message &message);
  void trim(Session *session);
  void flush(Session *session);
  void log(const QString &line, bool warning = false);

  sim::Simulator sim_;
  std::vector<RobotClass> classes_;
  ServerOptions options_;
  QTcpServer *server_ = nullptr;
  std::vector<std::unique_ptr<Session>> sessions_;
  std::size_t spawned_ = 0;  ///< robots ever spawned, for default names and the cameras' IDs
  QTimer timer_;
  QElapsedTimer wall_;
  double wallOffset_ = 0.0;
};

}  // namespace cairn::gamebots
