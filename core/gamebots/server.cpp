#include "gamebots/server.h"

#include "common/angle.h"

#include "gamebots/message.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTcpServer>
#include <QTcpSocket>

#include <algorithm>
#include <cmath>
#include <deque>

namespace cairn::gamebots {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Seconds of a client's sensor messages its output queue holds: enough to ride out a
// stalled reader (a GC pause, a busy event loop), short enough that what it reads next is
// still news for a robot moving at walking pace.
constexpr double kOutputSeconds = 5.0;
// What the server hands the socket at a time: the socket's buffer cannot drop old lines.
constexpr qint64 kSocketChunk = 16 * 1024;
// The kernel's send buffer per client (Linux doubles it). Left to autotuning it grows to
// megabytes for a client that does not read, lines older than the cap and beyond it;
// 64 KiB still carries several seconds of a robot's messages on a slow link.
constexpr int kKernelSendBuffer = 64 * 1024;
// parseNumber's rule, for the error replies.
const std::string kNumberRule = " (finite, at most 1e12 in size)";

// Degrees, decimal minutes and a cardinal letter, as App. D's {Latitude int,float,char}.
std::string degreesMinutes(double deg, char positive, char negative) {
  const double a = std::abs(deg);
  const int whole = static_cast<int>(a);
  return std::to_string(whole) + "," + formatNumber((a - whole) * 60.0, 4) + "," + (deg >= 0 ? positive : negative);
}

/// `SEN {Time t} {Type type}`, t in the world's seconds (as UT's are).
Message sensorMessage(double worldTime, const char *type) {
  Message m;
  m.type = "SEN";
  m.add("Time", formatNumber(worldTime, 3));
  m.add("Type", type);
  return m;
}

sim::RobotOptions baseRobot() {
  sim::RobotOptions o;
  auto &s = o.sensors;
  s.infrared.enabled = false;
  s.compass.enabled = true;  // INS orientation
  s.gyro.enabled = false;
  s.accelerometer.enabled = false;
  s.depthCamera.enabled = false;
  s.gps.enabled = true;
  return o;
}

}  // namespace

std::vector<RobotClass> defaultRobotClasses() {
  RobotClass p2at;
  p2at.className = "USARBot.P2AT";
  p2at.robot = baseRobot();
  RobotClass air;
  air.className = "USARBot.AirRobot";
  air.aerial = true;
  air.ins = air.encoder = false;
  return {p2at, air};
}

// The --robots file:
//   { "robots": [ { "class": "USARBot.P2AT", "wheel_diameter": 0.1, "wheel_base": 0.35,
//                   "top_speed": 1.0, "radius": 0.2, "wheel_error": 0.002,
//                   "sensors": { "laser": { "rate": 5, "fov": 180, "resolution": 0.5,
//                                           "range": 20, "sigma": 0.01 },
//                                "odometry": { "rate": 10 }, "sonar": { "rate": 10, "count": 8 },
//                                "ir": { "rate": 10, "count": 4 }, "touch": { "rate": 10 },
//                                "gps": { "rate": 1 }, "rfid": { "rate": 5, "range": 8 },
//                                "ins": true, "encoder": true } } ] }
// A sensor left out of "sensors" is off; without "sensors" the class has the default set.
// { "class": "USARBot.AirRobot", "aerial": true } is a quad-rotor with the simulator's
// IMU, altimeter and downward camera (sim/aerial_robot.h); its other keys are not read.
std::optional<std::vector<RobotClass>> loadRobotClasses(const QString &path, QString *error) {
  auto fail = [&](const QString &why) -> std::optional<std::vector<RobotClass>> {
    if (error) *error = QStringLiteral("%1: %2").arg(path, why);
    return std::nullopt;
  };
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return fail(file.errorString());
  QJsonParseError pe;
  const QJsonDocument doc = QJsonDocument::fromJson(file.readAll(), &pe);
  if (pe.error != QJsonParseError::NoError) return fail(QStringLiteral("offset %1: %2").arg(pe.offset).arg(pe.errorString()));
  const QJsonArray list = doc.object().value("robots").toArray();
  if (list.isEmpty()) return fail(QStringLiteral("expected {\"robots\": [ … ]} with at least one robot class"));
  std::vector<RobotClass> out;
  for (int i = 0; i < list.size(); ++i) {
    const QJsonObject o = list[i].toObject();
    const QString where = QStringLiteral("robots[%1]").arg(i);
    RobotClass c;
    c.robot = baseRobot();
    c.className = o.value("class").toString().toStdString();
    if (c.className.empty()) return fail(where + QStringLiteral(".class: missing (e.g. \"USARBot.P2AT\")"));
    if (o.value("aerial").toBool()) {  // a quad-rotor with the simulator's sensors (sim/aerial_robot.h)
      c.aerial = true;
      c.ins = c.encoder = false;
      for (const RobotClass &other : out)
        if (other.className == c.className)
          return fail(where + QStringLiteral(".class: \"%1\" given twice").arg(QString::fromStdString(c.className)));
      out.push_back(std::move(c));
      continue;
    }
    auto number = [&](const QJsonObject &obj, const char *key, double fallback, double min, double max, const QString &at,
                      bool *ok) {
      const QJsonValue v = obj.value(key);
      if (v.isUndefined()) return fallback;
      if (!v.isDouble() || v.toDouble() < min || v.toDouble() > max) {
        *ok = false;
        if (error) *error = QStringLiteral("%1: %2.%3: expected a number from %4 to %5").arg(path, at, key).arg(min).arg(max);
      }
      return v.toDouble();
    };
    bool ok = true;
    auto &body = c.robot.body;
    body.wheelDiameter = number(o, "wheel_diameter", body.wheelDiameter, 0.01, 2, where, &ok);
    body.wheelBase = number(o, "wheel_base", body.wheelBase, 0.05, 5, where, &ok);
    body.topSpeed = number(o, "top_speed", body.topSpeed, 0.01, 20, where, &ok);
    body.radius = number(o, "radius", body.radius, 0.02, 5, where, &ok);
    const double wheelError = number(o, "wheel_error", body.leftWheelError, -0.1, 0.1, where, &ok);
    body.leftWheelError = wheelError;
    body.rightWheelError = -wheelError;
    if (o.contains("sensors")) {
      const QJsonObject s = o.value("sensors").toObject();
      const QString at = where + ".sensors";
      auto &set = c.robot.sensors;
      auto section = [&](const char *key, bool *enabled) {
        const QJsonValue v = s.value(key);
        *enabled = v.isObject() || (v.isBool() && v.toBool());
        return v.toObject();
      };
      QJsonObject x = section("laser", &set.laser.enabled);
      set.laser.rateHz = number(x, "rate", set.laser.rateHz, 0.1, 100, at + ".laser", &ok);
      set.laser.fovDeg = number(x, "fov", set.laser.fovDeg, 1, 360, at + ".laser", &ok);
      set.laser.resolutionDeg = number(x, "resolution", set.laser.resolutionDeg, 0.1, 10, at + ".laser", &ok);
      set.laser.maxRange = number(x, "range", set.laser.maxRange, 0.5, 200, at + ".laser", &ok);
      set.laser.sigma = number(x, "sigma", set.laser.sigma, 0, 1, at + ".laser", &ok);
      x = section("odometry", &set.odometry.enabled);
      set.odometry.rateHz = number(x, "rate", set.odometry.rateHz, 0.1, 200, at + ".odometry", &ok);
      x = section("sonar", &set.ultrasonic.enabled);
      set.ultrasonic.rateHz = number(x, "rate", set.ultrasonic.rateHz, 0.1, 100, at + ".sonar", &ok);
      set.ultrasonic.count = static_cast<int>(number(x, "count", set.ultrasonic.count, 1, 32, at + ".sonar", &ok));
      x = section("ir", &set.infrared.enabled);
      set.infrared.rateHz = number(x, "rate", set.infrared.rateHz, 0.1, 100, at + ".ir", &ok);
      set.infrared.count = static_cast<int>(number(x, "count", set.infrared.count, 1, 32, at + ".ir", &ok));
      x = section("touch", &set.bumpers.enabled);
      set.bumpers.rateHz = number(x, "rate", set.bumpers.rateHz, 0.1, 100, at + ".touch", &ok);
      x = section("gps", &set.gps.enabled);
      set.gps.rateHz = number(x, "rate", set.gps.rateHz, 0.1, 100, at + ".gps", &ok);
      x = section("rfid", &set.landmarks.enabled);
      set.landmarks.rateHz = number(x, "rate", set.landmarks.rateHz, 0.1, 100, at + ".rfid", &ok);
      set.landmarks.maxRange = number(x, "range", set.landmarks.maxRange, 0.1, 100, at + ".rfid", &ok);
      bool ins = false, encoder = false;
      section("ins", &ins);
      section("encoder", &encoder);
      c.ins = ins;
      c.encoder = encoder;
      set.compass.enabled = ins;
    }
    if (!ok) return std::nullopt;
    for (const RobotClass &other : out)
      if (other.className == c.className)
        return fail(where + QStringLiteral(".class: \"%1\" given twice").arg(QString::fromStdString(c.className)));
    out.push_back(std::move(c));
  }
  return out;
}

struct Server::Session {
  struct Pending {
    std::string text;  ///< one formatted line
    bool sensor;       ///< STA / SEN: may be dropped for a newer one
  };
  QTcpSocket *socket = nullptr;
  LineSplitter lines;
  sim::Robot *robot = nullptr;         ///< null before INIT (and for a quad-rotor)
  sim::AerialRobot *aerial = nullptr;  ///< a quad-rotor's body, null otherwise
  int cameraId = 0;                    ///< how the quad-rotors' cameras know a ground robot
  const RobotClass *robotClass = nullptr;
  std::string name;
  sim::Pose2D start;
  double nextSta = 0;
  double spawnTime = 0;  ///< world time at INIT: a robot's own clock starts at 0 there
  double heading = 0;    ///< latest compass heading as a CCW world yaw, for INS
  bool haveHeading = false;
  std::deque<Pending> out;  ///< lines not yet handed to the socket
  std::size_t outBytes = 0;
  std::size_t capBytes = Server::kMinOutputCap;
  uint64_t dropped = 0;
  bool closing = false;  ///< being disconnected: nothing more is queued
};

Server::Server(sim::World world, std::vector<RobotClass> classes, ServerOptions options, QObject *parent)
    : QObject(parent),
      sim_(std::move(world), sim::SimulatorOptions{0.01, options.seed}),
      classes_(std::move(classes)),
      options_(options),
      timer_(this) {
  timer_.setInterval(std::max(1, options_.tickMs));
  connect(&timer_, &QTimer::timeout, this, &Server::tick);
}

Server::~Server() {
  for (auto &s : sessions_)
    if (s->socket) s->socket->disconnect(this);
}

bool Server::listen(QString *error) {
  server_ = new QTcpServer(this);
  if (!server_->listen(options_.address, options_.port)) {
    if (error) *error = QStringLiteral("gamebots: cannot listen on port %1: %2").arg(options_.port).arg(server_->errorString());
    return false;
  }
  connect(server_, &QTcpServer::newConnection, this, &Server::accept);
  wall_.start();
  wallOffset_ = sim_.time();
  timer_.start();
  log(QStringLiteral("gamebots: serving on port %1 (%2 robot classes)").arg(port()).arg(classes_.size()));
  return true;
}

quint16 Server::port() const { return server_ ? server_->serverPort() : 0; }

const sim::Robot *Server::robotNamed(const std::string &name) const {
  for (const auto &s : sessions_)
    if (s->robot && s->name == name) return s->robot;
  return nullptr;
}

const sim::AerialRobot *Server::aerialRobotNamed(const std::string &name) const {
  for (const auto &s : sessions_)
    if (s->aerial && s->name == name) return s->aerial;
  return nullptr;
}

std::vector<sim::WatchedRobot> Server::groundRobots() const {
  std::vector<sim::WatchedRobot> out;
  for (const auto &s : sessions_)
    if (s->robot) out.push_back({s->cameraId, s->robot, true});
  return out;
}

std::vector<ClientStats> Server::clientStats() const {
  std::vector<ClientStats> out;
  for (const auto &s : sessions_) {
    ClientStats c;
    c.robotName = s->name;
    c.queuedBytes = s->outBytes + static_cast<std::size_t>(std::max<qint64>(0, s->socket->bytesToWrite()));
    c.capBytes = s->capBytes;
    c.droppedMessages = s->dropped;
    out.push_back(std::move(c));
  }
  return out;
}

// Bytes per simulated second: each sensor's rate times the length of its SEN line
// (measured on the default P2AT's lines and rounded up), STA included.
std::size_t Server::outputCapFor(const RobotClass &c) const {
  if (options_.outputCapBytes) return options_.outputCapBytes;
  if (c.aerial) {  // IMU, altimeter, tracker (a few robots in view), STA
    const sim::AerialRobotOptions &a = c.aerialRobot;
    const double perSecond = a.imu.rateHz * 130 + a.altimeter.rateHz * 80 + a.camera.rateHz * 400 + options_.staRateHz * 120;
    return std::max(kMinOutputCap,
                    static_cast<std::size_t>(std::min(kOutputSeconds * perSecond * std::max(0.0, options_.speed), 1e9)));
  }
  const auto &set = c.robot.sensors;
  auto rate = [](bool on, double hz) { return on ? std::max(0.0, hz) : 0.0; };
  double perSecond = rate(true, options_.staRateHz) * 160;
  if (set.laser.enabled && set.laser.resolutionDeg > 0)
    perSecond += rate(true, set.laser.rateHz) * (120 + 7 * (set.laser.fovDeg / set.laser.resolutionDeg + 1));
  perSecond += rate(set.odometry.enabled, set.odometry.rateHz) * (90 + (c.encoder ? 90 : 0) + (c.ins ? 120 : 0));
  perSecond += rate(set.ultrasonic.enabled, set.ultrasonic.rateHz) * (40 + 30 * set.ultrasonic.count);
  perSecond += rate(set.infrared.enabled, set.infrared.rateHz) * (40 + 30 * set.infrared.count);
  perSecond += rate(set.bumpers.enabled, set.bumpers.rateHz) * 90;
  perSecond += rate(set.gps.enabled, set.gps.rateHz) * 130;
  perSecond += rate(set.landmarks.enabled, set.landmarks.rateHz) * 100 * static_cast<double>(sim_.world().landmarks().size());
  const double bytes = kOutputSeconds * perSecond * std::max(0.0, options_.speed);
  return std::max(kMinOutputCap, static_cast<std::size_t>(std::min(bytes, 1e9)));
}

void Server::accept() {
  while (QTcpSocket *socket = server_->nextPendingConnection()) {
    auto session = std::make_unique<Session>();
    session->socket = socket;
    socket->setSocketOption(QAbstractSocket::LowDelayOption, 1);
    socket->setSocketOption(QAbstractSocket::SendBufferSizeSocketOption, kKernelSendBuffer);
    Session *s = session.get();
    sessions_.push_back(std::move(session));
    connect(socket, &QTcpSocket::readyRead, this, [this, s] { received(s); });
    connect(socket, &QTcpSocket::bytesWritten, this, [this, s] { flush(s); });
    connect(socket, &QTcpSocket::disconnected, this, [this, s] { drop(s); });
    log(QStringLiteral("gamebots: client %1:%2 connected").arg(socket->peerAddress().toString()).arg(socket->peerPort()));
  }
}

void Server::received(Session *s) {
  const QByteArray bytes = s->socket->readAll();
  const std::size_t overlongBefore = s->lines.overlongLines();
  for (const std::string &line : s->lines.feed(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())))) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines are not commands
    const ParseResult parsed = parseMessage(line);
    if (!parsed.ok()) {
      reply(s, "", "malformed message: " + parsed.error + " in \"" + line.substr(0, 120) + "\"");
      continue;
    }
    handle(s, parsed.message);
  }
  if (s->lines.overlongLines() > overlongBefore) reply(s, "", "line too long: dropped (no newline within 256 KiB)");
}

void Server::handle(Session *s, const Message &m) {
  if (m.type == "INIT") return handleInit(s, m);
  if (m.type == "DRIVE") return handleDrive(s, m);
  reply(s, m.type, "unknown command '" + m.type + "' (this server takes INIT and DRIVE)");
}

void Server::handleInit(Session *s, const Message &m) {
  if (s->robot || s->aerial)
    return reply(s, "INIT", "this connection already drives robot '" + s->name + "' (one robot per connection)");
  const auto className = m.value("ClassName");
  if (!className || className->empty()) return reply(s, "INIT", "{ClassName …} missing");
  const RobotClass *c = nullptr;
  for (const RobotClass &rc : classes_)
    if (rc.className == *className) c = &rc;
  if (!c) {
    std::string known;
    for (const RobotClass &rc : classes_) known += (known.empty() ? "" : ", ") + rc.className;
    return reply(s, "INIT", "unknown ClassName '" + *className + "' (this server has " + known + ")");
  }
  const auto location = m.value("Location");
  if (!location) return reply(s, "INIT", "{Location x,y,z} missing");
  const auto xyz = parseNumbers(*location, 3);
  if (!xyz) return reply(s, "INIT", "{Location " + *location + "}: expected three numbers x,y,z in metres" + kNumberRule);
  double yaw = 0.0;
  if (const auto rotation = m.value("Rotation")) {
    const auto rpy = parseNumbers(*rotation, 3);
    if (!rpy) return reply(s, "INIT", "{Rotation " + *rotation + "}: expected three numbers r,p,y in radians" + kNumberRule);
    yaw = (*rpy)[2];
  }
  const double x = (*xyz)[0], y = (*xyz)[1];
  const sim::World &world = sim_.world();
  if (!world.contains(x, y))
    return reply(s, "INIT",
                 "Location " + formatNumber(x, 3) + "," + formatNumber(y, 3) + " lies outside the world (x " +
                     formatNumber(world.minX(), 2) + " to " + formatNumber(world.maxX(), 2) + ", y " +
                     formatNumber(world.minY(), 2) + " to " + formatNumber(world.maxY(), 2) + " m)");
  if (!c->aerial && !world.isFree(x, y, c->robot.body.radius))
    return reply(s, "INIT",
                 "Location " + formatNumber(x, 3) + "," + formatNumber(y, 3) +
                     " lies in or too near a wall for a robot of radius " + formatNumber(c->robot.body.radius, 2) + " m");
  std::string name = m.value("Name").value_or("");
  if (name.empty()) name = "Robot" + std::to_string(spawned_ + 1);
  for (const auto &s2 : sessions_)
    if (s2.get() != s && (s2->robot || s2->aerial) && s2->name == name)
      return reply(s, "INIT", "a robot named '" + name + "' is already driven");
  if (c->aerial) return spawnAerial(s, *c, name, x, y, yaw);
  sim::RobotOptions o = c->robot;
  o.name = name;
  o.start = {x, y, yaw};
  o.seed = 0;  // derived from the simulator's seed and the robot's index
  sim::Robot &robot = sim_.addRobot(o);
  s->robot = &robot;
  spawned(s, *c, name, robot.pose());
  s->cameraId = static_cast<int>(spawned_);
  for (auto &other : sessions_)  // the quad-rotors' cameras see the newcomer too
    if (other->aerial) other->aerial->setWatchedRobots(groundRobots());
}

void Server::spawned(Session *s, const RobotClass &c, const std::string &name, const sim::Pose2D &start) {
  ++spawned_;
  s->capBytes = outputCapFor(c);
  s->robotClass = &c;
  s->name = name;
  s->start = start;
  s->nextSta = sim_.time();
  s->spawnTime = sim_.time();
  // The cap in the log: what bounds the process's memory for a client that stops reading.
  log(QStringLiteral("gamebots: spawned %1 '%2' at (%3, %4, %5 rad), output cap %6 bytes")
          .arg(QString::fromStdString(c.className), QString::fromStdString(name))
          .arg(start.x, 0, 'f', 2)
          .arg(start.y, 0, 'f', 2)
          .arg(start.theta, 0, 'f', 3)
          .arg(s->capBytes));
  emit robotSpawned(QString::fromStdString(name));
}

void Server::spawnAerial(Session *s, const RobotClass &c, const std::string &name, double x, double y, double yaw) {
  sim::AerialRobotOptions o = c.aerialRobot;
  o.name = name;
  o.start = {x, y, yaw};  // on the floor: a quad-rotor takes off when told to climb
  o.seed = 0;
  sim::AerialRobot &quad = sim_.addAerialRobot(o);
  quad.setWatchedRobots(groundRobots());
  s->aerial = &quad;
  spawned(s, c, name, quad.pose());
}

void Server::handleAerialDrive(Session *s, const Message &m) {
  if (m.value("Left") || m.value("Right"))
    return reply(
        s, "DRIVE",
        "'" + s->name + "' is an aerial robot: DRIVE {AltitudeVelocity} {LinearVelocity} {LateralVelocity} {RotationalVelocity}");
  const char *keys[4] = {"AltitudeVelocity", "LinearVelocity", "LateralVelocity", "RotationalVelocity"};
  double values[4] = {0, 0, 0, 0};
  bool any = false;
  for (int k = 0; k < 4; ++k)
    if (const auto text = m.value(keys[k])) {
      const auto v = parseNumber(*text);
      if (!v) return reply(s, "DRIVE", std::string("{") + keys[k] + " " + *text + "}: not a number" + kNumberRule);
      values[k] = *v;
      any = true;
    }
  if (!any)
    return reply(
        s, "DRIVE",
        "an aerial DRIVE needs at least one of {AltitudeVelocity} {LinearVelocity} {LateralVelocity} {RotationalVelocity}");
  bool normalized = false;
  if (const auto n = m.value("Normalized")) {
    const auto b = parseBool(*n);
    if (!b) return reply(s, "DRIVE", "{Normalized " + *n + "}: expected True or False");
    normalized = *b;
  }
  const sim::QuadrotorOptions &body = s->aerial->options().body;
  // Normalized: −100..100 of each limit; absolute: m/s and rad/s. The body clamps to its limits.
  auto scaled = [normalized](double value, double limit) {
    return normalized ? std::clamp(value, -100.0, 100.0) / 100.0 * limit : value;
  };
  s->aerial->setCommand({scaled(values[1], body.maxSpeed), scaled(values[2], body.maxSpeed), scaled(values[0], body.maxClimbRate),
                         scaled(values[3], body.maxYawRate)});
}

void Server::handleDrive(Session *s, const Message &m) {
  if (s->aerial) return handleAerialDrive(s, m);
  if (!s->robot) return reply(s, "DRIVE", "no robot yet: send INIT first");
  const auto left = m.value("Left"), right = m.value("Right");
  if (!left || !right) return reply(s, "DRIVE", "{Left f} and {Right f} are both needed");
  const auto l = parseNumber(*left), r = parseNumber(*right);
  if (!l || !r) return reply(s, "DRIVE", "{Left " + *left + "} {Right " + *right + "}: not numbers" + kNumberRule);
  bool normalized = false;
  if (const auto n = m.value("Normalized")) {
    const auto b = parseBool(*n);
    if (!b) return reply(s, "DRIVE", "{Normalized " + *n + "}: expected True or False");
    normalized = *b;
  }
  const auto &body = s->robotClass->robot.body;
  const double wheelRadius = body.wheelDiameter / 2;
  // Normalized: −100..100 of top speed; absolute: wheel spin in rad/s. Clamped to what the motors do.
  auto surface = [&](double value) {
    const double v = normalized ? std::clamp(value, -100.0, 100.0) / 100.0 * body.topSpeed : value * wheelRadius;
    return std::clamp(v, -body.topSpeed, body.topSpeed);
  };
  s->robot->setWheelSpeeds(surface(*l), surface(*r));
}

void Server::reply(Session *s, const std::string &command, const std::string &text) {
  // Braces would end the segment early: the client's own text may hold them.
  std::string clean = text;
  for (char &c : clean) {
    if (c == '{')
      c = '(';
    else if (c == '}')
      c = ')';
    else if (c == '\r' || c == '\n' || static_cast<unsigned char>(c) < 0x20)
      c = ' ';
  }
  Message err;
  err.type = "ERR";
  if (!command.empty()) err.add("Command", command);
  err.add("Message", clean);
  send(s, err);
  log(QStringLiteral("gamebots: client %1: %2")
          .arg(s->name.empty() ? QStringLiteral("(no robot)") : QString::fromStdString(s->name), QString::fromStdString(text)),
      true);
}

void Server::drop(Session *s) {
  const QString name = QString::fromStdString(s->name);
  if (s->robot) {
    // Out of the world, not parked: a client that reconnects spawns afresh, and robots of
    // clients long gone would pile up (and cost a physics step each) for ever.
    sim_.removeRobot(s->robot);
    s->robot = nullptr;
    log(QStringLiteral("gamebots: connection of '%1' dropped: robot removed (%2 robots left)").arg(name).arg(sim_.robotCount()),
        true);
  } else if (s->aerial) {
    sim_.removeAerialRobot(s->aerial);
    s->aerial = nullptr;
    log(QStringLiteral("gamebots: connection of '%1' dropped: quad-rotor removed").arg(name), true);
  } else {
    log(QStringLiteral("gamebots: a client without a robot disconnected"));
  }
  s->socket->disconnect(this);  // no late readyRead / bytesWritten for a session erased below
  s->socket->deleteLater();
  for (auto it = sessions_.begin(); it != sessions_.end(); ++it)
    if (it->get() == s) {
      sessions_.erase(it);
      break;
    }
  emit clientDropped(name);
}

void Server::tick() {
  const double target = wallOffset_ + wall_.elapsed() * 1e-3 * options_.speed;
  // At most one simulated second per tick: a stalled event loop must not spiral.
  const double limit = sim_.time() + 1.0;
  while (sim_.time() + 0.5 * sim_.options().physicsStep < std::min(target, limit)) sim_.step();
  if (target > limit) wallOffset_ -= target - limit;
  for (auto &s : sessions_) {
    if (s->robot) publish(s.get());
    if (s->aerial) publishAerial(s.get());
  }
}

void Server::send(Session *s, const Message &m) {
  if (!s->socket || s->closing || s->socket->state() != QAbstractSocket::ConnectedState) return;
  std::string text = formatMessage(m);
  s->outBytes += text.size();
  s->out.push_back({std::move(text), m.type == "SEN" || m.type == "STA"});
  trim(s);
  flush(s);
}

// Over the cap the oldest sensor lines go: a client that falls behind wants the newest
// readings, and one that reads again later gets whole lines and a live robot. Only when
// the lines left are ERR replies (a client sending bad commands and reading nothing) is
// the client disconnected: those cannot be dropped without hiding an error from it.
void Server::trim(Session *s) {
  const auto held = [s] { return s->outBytes + static_cast<std::size_t>(std::max<qint64>(0, s->socket->bytesToWrite())); };
  const uint64_t before = s->dropped;
  for (auto it = s->out.begin(); held() > s->capBytes && it != s->out.end();) {
    if (!it->sensor) {
      ++it;
      continue;
    }
    s->outBytes -= it->text.size();
    it = s->out.erase(it);
    ++s->dropped;
  }
  if (before == 0 && s->dropped > 0)
    log(QStringLiteral("gamebots: client '%1' does not read: dropping its oldest sensor messages (output cap %2 bytes)")
            .arg(QString::fromStdString(s->name))
            .arg(s->capBytes),
        true);
  if (held() > s->capBytes) {
    s->closing = true;
    log(QStringLiteral("gamebots: client '%1' does not read its error replies (over %2 bytes): disconnecting it")
            .arg(QString::fromStdString(s->name))
            .arg(s->capBytes),
        true);
    // Later, from the event loop: the caller may be walking the sessions.
    QTimer::singleShot(0, s->socket, [socket = s->socket] { socket->abort(); });
  }
}

void Server::flush(Session *s) {
  while (!s->out.empty()) {
    const std::string &text = s->out.front().text;
    const qint64 buffered = s->socket->bytesToWrite();
    if (buffered > 0 && buffered + static_cast<qint64>(text.size()) > kSocketChunk) break;
    s->socket->write(text.data(), static_cast<qint64>(text.size()));
    s->outBytes -= text.size();
    s->out.pop_front();
  }
}

void Server::publish(Session *s) {
  sim::Robot &robot = *s->robot;
  const RobotClass &c = *s->robotClass;
  // Times are the world's (seconds since the server started), as UT's are.
  auto sen = [s](double robotTime, const char *type) { return sensorMessage(s->spawnTime + robotTime, type); };
  for (const sim::SensorReading &reading : robot.takeReadings()) {
    if (const auto *o = std::get_if<sim::OdometryReading>(&reading)) {
      // The simulator's dead reckoning runs in the world frame from the start pose; App. D's
      // Pose is relative to the start point and orientation.
      const double cs = std::cos(s->start.theta), sn = std::sin(s->start.theta);
      const double dx = o->x - s->start.x, dy = o->y - s->start.y;
      const double relTheta = normaliseAngle(o->theta - s->start.theta);
      Message m = sen(o->time, "Odometry");
      m.add("Name", "Odometry").add("Pose", formatNumbers({cs * dx + sn * dy, -sn * dx + cs * dy, relTheta}, 4));
      send(s, m);
      if (c.encoder) {
        Message e = sen(o->time, "Encoder");
        e.addWords({"Name", "ECLeft", "Tick", std::to_string(o->leftTicks)});
        e.addWords({"Name", "ECRight", "Tick", std::to_string(o->rightTicks)});
        send(s, e);
      }
      if (c.ins) {
        // The estimate in the world frame: dead reckoning for the place, the compass for the heading.
        const double yaw = s->haveHeading ? s->heading : o->theta;
        Message n = sen(o->time, "INS");
        n.add("Name", "INS")
            .add("Location", formatNumbers({o->x, o->y, 0.0}, 4))
            .add("Orientation", formatNumbers({0.0, 0.0, angleInFullTurn(yaw)}, 4));
        send(s, n);
      }
    } else if (const auto *l = std::get_if<sim::LaserScan>(&reading)) {
      Message m = sen(l->time, "RangeScanner");
      std::string ranges;
      ranges.reserve(l->ranges.size() * 7);
      for (std::size_t i = 0; i < l->ranges.size(); ++i) {
        if (i) ranges.push_back(',');
        // USARSim reports the maximum range where a beam hit nothing.
        ranges.append(formatNumber(l->ranges[i] > 0 ? l->ranges[i] : l->maxRange, 3));
      }
      const double fov = l->ranges.empty() ? 0.0 : l->angleStep * static_cast<double>(l->ranges.size() - 1);
      m.add("Name", "Scanner1")
          .add("Resolution", formatNumber(l->angleStep, 5))
          .add("FOV", formatNumber(fov, 5))
          .add("Range", ranges);
      send(s, m);
    } else if (const auto *r = std::get_if<sim::RingReading>(&reading)) {
      const bool sonar = r->kind == sim::RingKind::Ultrasonic;
      const auto &ring = sonar ? c.robot.sensors.ultrasonic : c.robot.sensors.infrared;
      Message m = sen(r->time, sonar ? "Sonar" : "IR");
      for (std::size_t i = 0; i < r->ranges.size(); ++i)
        m.addWords({"Name", std::string(sonar ? "F" : "IR") + std::to_string(i + 1), "Range",
                    formatNumber(r->ranges[i] > 0 ? r->ranges[i] : ring.maxRange, 3)});
      send(s, m);
    } else if (const auto *b = std::get_if<sim::BumperReading>(&reading)) {
      Message m = sen(b->time, "Touch");
      m.addWords({"Name", "Front", "Touch", formatBool(b->front)}).addWords({"Name", "Rear", "Touch", formatBool(b->rear)});
      send(s, m);
    } else if (const auto *g = std::get_if<sim::GpsReading>(&reading)) {
      Message m = sen(g->time, "GPS");
      m.add("Name", "GPS")
          .add("Latitude", degreesMinutes(g->latDeg, 'N', 'S'))
          .add("Longitude", degreesMinutes(g->lonDeg, 'E', 'W'));
      m.add("Fix", "1").add("Satellites", std::to_string(static_cast<int>(options_.gpsSatellites)));
      send(s, m);
    } else if (const auto *k = std::get_if<sim::LandmarkReading>(&reading)) {
      for (const auto &tag : k->seen) {
        Message m = sen(k->time, "RFIDTag");
        m.add("Name", "RFID").add("ID", std::to_string(tag.id));
        m.add("Location", formatNumbers({tag.range * std::cos(tag.bearing), tag.range * std::sin(tag.bearing), 0.0}, 3));
        send(s, m);
      }
    } else if (const auto *h = std::get_if<sim::CompassReading>(&reading)) {
      s->heading = (90.0 - h->headingDeg) * kPi / 180.0;  // clockwise from north → CCW from +x
      s->haveHeading = true;
    }
  }
  if (sim_.time() + 1e-9 >= s->nextSta) {
    s->nextSta = sim_.time() + 1.0 / std::max(0.01, options_.staRateHz);
    const auto &st = robot.state();
    const double amps = std::max(0.5, std::abs(st.current));
    const double seconds = st.stateOfCharge * c.robot.body.batteryCapacityAh * 3600.0 / amps;
    Message m;
    m.type = "STA";
    m.add("Type", "GroundVehicle")
        .add("Time", formatNumber(sim_.time(), 3))
        .add("FrontSteer", "0.0000")
        .add("RearSteer", "0.0000");
    m.add("LightToggle", "False").add("LightIntensity", "100").add("Battery", std::to_string(static_cast<long>(seconds)));
    send(s, m);
  }
}

void Server::publishAerial(Session *s) {
  sim::AerialRobot &quad = *s->aerial;
  auto sen = [s](double robotTime, const char *type) { return sensorMessage(s->spawnTime + robotTime, type); };
  auto nameOf = [this](int cameraId) -> std::string {
    for (const auto &other : sessions_)
      if (other->robot && other->cameraId == cameraId) return other->name;
    return {};
  };
  for (const sim::AerialReading &reading : quad.takeReadings()) {
    if (const auto *imu = std::get_if<sim::AerialImuReading>(&reading)) {
      Message m = sen(imu->time, "IMU");
      m.add("Name", "IMU")
          .add("Acceleration", formatNumbers({imu->ax, imu->ay, imu->az}, 4))
          .add("AngularVelocity", formatNumbers({imu->wx, imu->wy, imu->wz}, 5));
      send(s, m);
    } else if (const auto *alt = std::get_if<sim::AltitudeReading>(&reading)) {
      Message m = sen(alt->time, "Altimeter");
      m.add("Name", "Altimeter").add("Altitude", formatNumber(alt->altitude, 3));
      send(s, m);
    } else if (const auto *frame = std::get_if<sim::TrackerReading>(&reading)) {
      Message m = sen(frame->time, "Tracker");
      m.add("Name", "Camera").add("Altitude", formatNumber(frame->altitude, 3));
      for (const sim::TrackedRobot &t : frame->seen) {
        const std::string robot = nameOf(t.id);
        if (robot.empty()) continue;  // gone since the frame
        std::vector<std::string> words = {
            "Robot", robot, "Position", formatNumbers({t.x, t.y}, 3), "Covariance", formatNumbers({t.varX, t.covXY, t.varY}, 6)};
        if (t.hasHeading) words.insert(words.end(), {"Heading", formatNumbers({t.heading, t.headingSigma}, 4)});
        m.addWords(words);
      }
      send(s, m);
    }
  }
  if (sim_.time() + 1e-9 >= s->nextSta) {
    s->nextSta = sim_.time() + 1.0 / std::max(0.01, options_.staRateHz);
    const auto &st = quad.state();
    const double amps = std::max(0.5, std::abs(st.current));
    const double seconds = st.stateOfCharge * quad.options().body.batteryCapacityAh * 3600.0 / amps;
    Message m;
    m.type = "STA";
    m.add("Type", "AerialVehicle")
        .add("Time", formatNumber(sim_.time(), 3))
        .add("Altitude", formatNumber(st.altitude, 3))
        .add("Battery", std::to_string(static_cast<long>(seconds)));
    send(s, m);
  }
}

void Server::log(const QString &line, bool warning) {
  if (warning)
    qWarning("%s", qPrintable(line));
  else
    qInfo("%s", qPrintable(line));
  emit logLine(line);
}

}  // namespace cairn::gamebots
