#include "links/usarsim_link_worker.h"

#include "common/angle.h"

#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"

#include <QTcpSocket>

#include <cmath>
#include <map>

namespace cairn {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kSpeedOfSound = 343.0;          // m/s, the coordinator's default (SPEC §3)
constexpr std::size_t kRangesPerFragment = 120;  // (253 − 13 header bytes) / 2
// Module IDs of resources/protocol/cairn-robot.json.
constexpr uint8_t kDeadReckoning = 2, kUltrasonic = 5, kCompass = 6, kInfrared = 7, kBumpers = 8, kImu = 9, kBattery = 10,
                  kGps = 13, kLaser = 14, kRangeBearing = 16;
constexpr double kGravity = 9.80665;  // m/s², what a level accelerometer reads on z
constexpr uint8_t kVelocityCommand = 0x53;

// "45,48.9000,N" → signed degrees.
std::optional<double> degreesFromMinutes(const std::string &text) {
  const auto comma = text.rfind(',');
  if (comma == std::string::npos || comma + 2 != text.size()) return std::nullopt;
  const auto numbers = gamebots::parseNumbers(std::string_view(text).substr(0, comma), 2);
  if (!numbers) return std::nullopt;
  const char c = text.back();
  const double deg = (*numbers)[0] + (*numbers)[1] / 60.0;
  if (c == 'N' || c == 'E') return deg;
  if (c == 'S' || c == 'W') return -deg;
  return std::nullopt;
}
}  // namespace

struct UsarsimLinkWorker::Robot {
  UsarsimRobot spec;
  QTcpSocket *socket = nullptr;
  gamebots::LineSplitter lines;
  bool spawned = false;
  QTimer velocityTimeout;
  // Odometry differencing for v and ω.
  bool haveOdometry = false;
  double lastTime = 0, lastX = 0, lastY = 0, lastTheta = 0;
  int64_t leftTicks = 0, rightTicks = 0;
  uint16_t scanId = 0;
  // INS differencing for the IMU's rates and accelerations.
  bool haveIns = false, haveInsSpeed = false;
  double insTime = 0, insX = 0, insY = 0, insRoll = 0, insPitch = 0, insYaw = 0, insSpeed = 0;
  double odometryW = 0;  ///< the last odometry reading's turn rate
  bool warnedRfid = false;
};

UsarsimLinkWorker::UsarsimLinkWorker(LinkSettings settings)
    : LinkWorker(std::move(settings)),
      layout_(builtinRobotLayout()),
      commandFramer_(FramerOptions{false, true, false, frame::kConsoleId}) {}

UsarsimLinkWorker::~UsarsimLinkWorker() { closeTransport(); }

void UsarsimLinkWorker::openTransport() {
  closeTransport();
  for (const UsarsimRobot &spec : settings_.usarsim.robots) {
    auto robot = std::make_unique<Robot>();
    robot->spec = spec;
    Robot *r = robot.get();
    r->socket = new QTcpSocket(this);
    r->socket->setSocketOption(QAbstractSocket::LowDelayOption, 1);
    r->velocityTimeout.setSingleShot(true);
    r->velocityTimeout.setInterval(settings_.usarsim.velocityTimeoutMs);
    connect(&r->velocityTimeout, &QTimer::timeout, this, [this, r] { drive(r, 0, 0); });
    connect(r->socket, &QTcpSocket::connected, this, [this, r] { connected(r); });
    connect(r->socket, &QTcpSocket::readyRead, this, [this, r] { received(r); });
    connect(r->socket, &QTcpSocket::errorOccurred, this, [this, r](QAbstractSocket::SocketError) {
      lost(QStringLiteral("robot %1: %2").arg(r->spec.id).arg(r->socket->errorString()));
    });
    robots_.push_back(std::move(robot));
  }
  for (auto &r : robots_) r->socket->connectToHost(settings_.host, settings_.port);
}

void UsarsimLinkWorker::closeTransport() {
  for (auto &r : robots_) {
    r->velocityTimeout.stop();
    if (!r->socket) continue;
    r->socket->disconnect(this);
    r->socket->abort();
    r->socket->deleteLater();
    r->socket = nullptr;
  }
  robots_.clear();
  connectedCount_ = 0;
  commandFramer_.reset();
}

void UsarsimLinkWorker::lost(const QString &why) {
  // Queued: the socket that reports the error must not be deleted inside its own signal.
  QMetaObject::invokeMethod(
      this, [this, why] { failed(QStringLiteral("usarsim %1:%2: %3").arg(settings_.host).arg(settings_.port).arg(why)); },
      Qt::QueuedConnection);
}

void UsarsimLinkWorker::connected(Robot *r) {
  gamebots::Message init;
  init.type = "INIT";
  init.add("ClassName", settings_.usarsim.robotClass.toStdString());
  init.add("Name", "Cairn" + std::to_string(r->spec.id));
  init.add("Location", gamebots::formatNumbers({r->spec.x, r->spec.y, 0.0}, 4));
  init.add("Rotation", gamebots::formatNumbers({0.0, 0.0, r->spec.yaw}, 4));
  const std::string text = gamebots::formatMessage(init);
  r->socket->write(text.data(), static_cast<qint64>(text.size()));
  r->spawned = true;
  // What the firmware says when it starts: the coordinator learns the robot from it.
  uint32_t mask = 0;
  for (uint8_t m : {kDeadReckoning, kUltrasonic, kCompass, kInfrared, kBumpers, kImu, kBattery, kGps, kLaser, kRangeBearing})
    mask |= 1u << m;
  report(r, packet_type::kBootUp,
         {{"firmware_version", {double(kTimedFirmwareVersion)}},  // speaks the current layout
          {"robot_class", {0}},
          {"module_mask", {double(mask)}},
          {"tick_ms", {10}},
          {"boot_count", {double(++bootCount_)}}});
  if (++connectedCount_ == static_cast<int>(robots_.size())) setUp();
}

void UsarsimLinkWorker::received(Robot *r) {
  const QByteArray bytes = r->socket->readAll();
  for (const std::string &line : r->lines.feed(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())))) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const gamebots::ParseResult parsed = gamebots::parseMessage(line);
    if (!parsed.ok()) {
      qWarning("usarsim robot %d: malformed message ignored (%s): %.120s", r->spec.id, parsed.error.c_str(), line.c_str());
      continue;
    }
    handle(r, parsed.message);
  }
}

void UsarsimLinkWorker::handle(Robot *r, const gamebots::Message &m) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  if (m.type == "ERR") {
    const std::string text = m.value("Message").value_or("error");
    if (m.value("Command").value_or("") == "INIT") {
      lost(QStringLiteral("robot %1 not spawned: %2").arg(r->spec.id).arg(QString::fromStdString(text)));
      return;
    }
    qWarning("usarsim robot %d: the server says: %s", r->spec.id, text.c_str());
    return;
  }
  const double time = parseNumber(m.value("Time").value_or("")).value_or(0.0);
  if (m.type == "STA") {
    // Remaining seconds → a charge figure against one hour of running; voltage unknown.
    const auto battery = parseNumber(m.value("Battery").value_or(""));
    if (battery)
      report(r, packet_type::kModuleDataBase + kBattery,
             {{"voltage", {0}}, {"current", {0}}, {"charge", {std::clamp(*battery / 36.0, 0.0, 100.0)}}});
    return;
  }
  if (m.type != "SEN") return;
  const std::string type = m.value("Type").value_or("");
  using Handler = void (UsarsimLinkWorker::*)(Robot *, const gamebots::Message &, double);
  static const std::map<std::string, Handler> handlers{
      {"Encoder", &UsarsimLinkWorker::onEncoder},
      {"Odometry", &UsarsimLinkWorker::onOdometry},
      {"RangeScanner", &UsarsimLinkWorker::onRangeScanner},
      {"Sonar", &UsarsimLinkWorker::onSonar},
      {"IR", &UsarsimLinkWorker::onInfrared},
      {"INS", &UsarsimLinkWorker::onIns},
      {"RFIDTag", &UsarsimLinkWorker::onRfidTag},
      {"Touch", &UsarsimLinkWorker::onTouch},
      {"GPS", &UsarsimLinkWorker::onGps},
  };
  if (const auto h = handlers.find(type); h != handlers.end()) (this->*(h->second))(r, m, time);
}

void UsarsimLinkWorker::onEncoder(Robot *r, const gamebots::Message &m, double) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  for (const gamebots::Segment *s : m.all("Name")) {
    const auto tick = parseNumber(s->field("Tick").value_or(""));
    if (!tick) continue;
    const std::string name = s->field("Name").value_or("");
    if (name.find("Left") != std::string::npos)
      r->leftTicks = static_cast<int64_t>(*tick);
    else if (name.find("Right") != std::string::npos)
      r->rightTicks = static_cast<int64_t>(*tick);
  }
}

void UsarsimLinkWorker::onOdometry(Robot *r, const gamebots::Message &m, double time) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  const auto pose = parseNumbers(m.value("Pose").value_or(""), 3);
  if (!pose) return;
  const double x = (*pose)[0], y = (*pose)[1], theta = normaliseAngle((*pose)[2]);
  double v = 0, w = 0;
  if (r->haveOdometry && time > r->lastTime) {
    const double dt = time - r->lastTime;
    const double dx = x - r->lastX, dy = y - r->lastY;
    // Signed by the direction of travel against the heading.
    v = std::hypot(dx, dy) / dt * ((dx * std::cos(theta) + dy * std::sin(theta)) < 0 ? -1 : 1);
    w = normaliseAngle(theta - r->lastTheta) / dt;
  }
  r->haveOdometry = true;
  r->odometryW = w;
  r->lastTime = time, r->lastX = x, r->lastY = y, r->lastTheta = theta;
  report(r, packet_type::kModuleDataBase + kDeadReckoning,
         {{"time", {time}},
          {"x", {x}},
          {"y", {y}},
          {"theta", {theta}},
          {"v", {std::clamp(v, -30.0, 30.0)}},
          {"w", {std::clamp(w, -30.0, 30.0)}},
          {"left_ticks", {double(r->leftTicks)}},
          {"right_ticks", {double(r->rightTicks)}}});
}

void UsarsimLinkWorker::onRangeScanner(Robot *r, const gamebots::Message &m, double time) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  const auto ranges = parseNumbers(m.value("Range").value_or(""));
  const auto resolution = parseNumber(m.value("Resolution").value_or(""));
  const auto fov = parseNumber(m.value("FOV").value_or(""));
  if (!ranges || !resolution || !fov || *resolution <= 0) {
    qWarning("usarsim robot %d: RangeScanner without usable Range, Resolution or FOV", r->spec.id);
    return;
  }
  const double stepDeg = *resolution * 180.0 / kPi, minDeg = -*fov / 2 * 180.0 / kPi;
  if (stepDeg > 2.55 || ranges->size() > 255 * kRangesPerFragment) {
    qWarning("usarsim robot %d: scan of %zu beams at %.2f deg does not fit the laser packet", r->spec.id, ranges->size(),
             stepDeg);
    return;
  }
  const uint16_t id = r->scanId++;
  // As the firmware does: as few fragments as fit, the ranges shared evenly.
  const std::size_t fragments = (ranges->size() + kRangesPerFragment - 1) / kRangesPerFragment;
  const std::size_t perFragment = fragments ? (ranges->size() + fragments - 1) / fragments : 0;
  for (std::size_t f = 0; f < fragments; ++f) {
    std::vector<double> part;
    for (std::size_t i = f * perFragment; i < std::min(ranges->size(), (f + 1) * perFragment); ++i) {
      const double range = (*ranges)[i];
      part.push_back(range >= settings_.usarsim.laserMaxRange - 1e-3 || range <= 0 || range > 65.0 ? 0.0
                                                                                                   : range);  // 0 = no return
    }
    report(r, packet_type::kModuleDataBase + kLaser,
           {{"time", {time}},
            {"scan_id", {double(id)}},
            {"fragment", {double(f)}},
            {"fragment_count", {double(fragments)}},
            {"first_index", {double(f * perFragment)}},
            {"angle_min", {minDeg}},
            {"angle_step", {stepDeg}},
            {"range", part}});
  }
}

void UsarsimLinkWorker::onSonar(Robot *r, const gamebots::Message &m, double) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  std::vector<double> echoes;
  for (const gamebots::Segment *s : m.all("Name")) {
    const auto range = parseNumber(s->field("Range").value_or(""));
    echoes.push_back(range && *range > 0 ? std::min(2.0 * *range / kSpeedOfSound * 1e6, 65535.0) : 0.0);
  }
  if (!echoes.empty()) report(r, packet_type::kModuleDataBase + kUltrasonic, {{"echo", echoes}});
}

void UsarsimLinkWorker::onInfrared(Robot *r, const gamebots::Message &m, double) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  // Like the firmware's infrared module: metres, 0 where nothing is within range.
  std::vector<double> ranges;
  for (const gamebots::Segment *s : m.all("Name")) {
    const auto range = parseNumber(s->field("Range").value_or(""));
    ranges.push_back(range && *range > 0 && *range < settings_.usarsim.infraredMaxRange - 1e-3 ? std::min(*range, 65.0) : 0.0);
  }
  if (!ranges.empty() && ranges.size() <= 16)
    report(r, packet_type::kModuleDataBase + kInfrared, {{"count", {double(ranges.size())}}, {"range", ranges}});
}

void UsarsimLinkWorker::onIns(Robot *r, const gamebots::Message &m, double time) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  // INS gives the pose estimate (Location x,y,z; Orientation roll, pitch, yaw, yaw CCW from
  // +x in [0, 2π)). Its heading is the compass report (clockwise from north, as a compass
  // reads; no field strength, so the field figures stay 0 and the heading is accepted).
  // The IMU report: roll and pitch rates by differencing, the yaw rate from the odometry
  // reading it comes with (INS yaw follows the compass, whose noise differencing would
  // turn into a large false rate), and the accelerations of the path it traces (a ground
  // vehicle: gravity on z, tangential and centripetal acceleration in x, y).
  const auto location = parseNumbers(m.value("Location").value_or(""), 3);
  const auto orientation = parseNumbers(m.value("Orientation").value_or(""), 3);
  if (!location || !orientation) {
    qWarning("usarsim robot %d: INS without usable Location or Orientation", r->spec.id);
    return;
  }
  const double roll = (*orientation)[0], pitch = (*orientation)[1], yaw = (*orientation)[2];
  double heading = bearingDegreesOfHeading(yaw);
  if (heading >= 359.995) heading = 0.0;  // 36000 cdeg would wrap the u16 field
  report(r, packet_type::kModuleDataBase + kCompass,
         {{"heading", {heading}}, {"mx", {0}}, {"my", {0}}, {"mz", {0}}, {"field", {0}}, {"accepted", {1}}});
  const double x = (*location)[0], y = (*location)[1];
  if (r->haveIns && time > r->insTime) {
    const double dt = time - r->insTime;
    const double gx = normaliseAngle(roll - r->insRoll) / dt, gy = normaliseAngle(pitch - r->insPitch) / dt, gz = r->odometryW;
    const double dx = x - r->insX, dy = y - r->insY;
    const double speed = std::hypot(dx, dy) / dt * ((dx * std::cos(yaw) + dy * std::sin(yaw)) < 0 ? -1 : 1);
    const double ax = r->haveInsSpeed ? (speed - r->insSpeed) / dt : 0.0, ay = speed * gz;
    auto clampRate = [](double v) { return std::clamp(v, -32.0, 32.0); };  // the i16 fields' range
    report(r, packet_type::kModuleDataBase + kImu,
           {{"time", {time}},
            {"ax", {clampRate(ax)}},
            {"ay", {clampRate(ay)}},
            {"az", {kGravity}},
            {"gx", {clampRate(gx)}},
            {"gy", {clampRate(gy)}},
            {"gz", {clampRate(gz)}}});
    r->insSpeed = speed;
    r->haveInsSpeed = true;
  }
  r->haveIns = true;
  r->insTime = time, r->insX = x, r->insY = y, r->insRoll = roll, r->insPitch = pitch, r->insYaw = yaw;
}

void UsarsimLinkWorker::onRfidTag(Robot *r, const gamebots::Message &m, double time) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  // {ID n} {Location x,y,z} per tag, in the robot frame (the server sends one tag a
  // message; several pairs in one are taken in order) → a range_bearing report whose
  // barcode and subject are the tag's ID, as the firmware's RFID reader sends them.
  const auto ids = m.all("ID");
  const auto locations = m.all("Location");
  std::vector<double> barcodes, ranges, bearings;
  for (std::size_t i = 0; i < ids.size() && i < locations.size(); ++i) {
    const auto id = parseNumber(ids[i]->value());
    const auto at = parseNumbers(locations[i]->value(), 3);
    if (!id || !at || *id != std::floor(*id) || *id < 1 || *id > 65535) {
      if (!r->warnedRfid)
        qWarning(
            "usarsim robot %d: RFIDTag with ID \"%s\" and Location \"%s\" ignored: needs a whole-number ID 1-65535 and x,y,z",
            r->spec.id, ids[i]->value().c_str(), locations[i]->value().c_str());
      r->warnedRfid = true;
      continue;
    }
    barcodes.push_back(*id);
    ranges.push_back(std::min(std::hypot((*at)[0], (*at)[1]), 65.0));  // the u16 mm field's reach
    bearings.push_back(std::atan2((*at)[1], (*at)[0]));
  }
  if (!barcodes.empty())
    report(r, packet_type::kModuleDataBase + kRangeBearing,
           {{"time", {time}},
            {"count", {double(barcodes.size())}},
            {"barcode", barcodes},
            {"subject", barcodes},
            {"range", ranges},
            {"bearing", bearings}});
}

void UsarsimLinkWorker::onTouch(Robot *r, const gamebots::Message &m, double) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  int bits = 0, count = 0;
  for (const gamebots::Segment *s : m.all("Name")) {
    if (gamebots::parseBool(s->field("Touch").value_or("")).value_or(false)) bits |= 1 << count;
    ++count;
  }
  if (count) report(r, packet_type::kModuleDataBase + kBumpers, {{"count", {double(count)}}, {"pressed", {double(bits)}}});
}

void UsarsimLinkWorker::onGps(Robot *r, const gamebots::Message &m, double) {
  using gamebots::parseNumber;
  using gamebots::parseNumbers;
  const auto lat = degreesFromMinutes(m.value("Latitude").value_or("")),
             lon = degreesFromMinutes(m.value("Longitude").value_or(""));
  if (!lat || !lon) return;
  const double fix = parseNumber(m.value("Fix").value_or("0")).value_or(0) > 0 ? 1 : 0;
  report(r, packet_type::kModuleDataBase + kGps,
         {{"lat", {*lat}},
          {"lon", {*lon}},
          {"alt", {0}},
          {"fix", {fix}},
          {"satellites", {std::clamp(parseNumber(m.value("Satellites").value_or("0")).value_or(0), 0.0, 255.0)}}});
}

void UsarsimLinkWorker::report(Robot *r, uint8_t type, const FieldInputs &values) {
  const PacketLayout *packet = layout_ ? layout_->find(PacketKind::Report, type) : nullptr;
  if (!packet) return;
  const EncodedPayload payload = encodePayload(*packet, values);
  if (!payload.ok()) {
    qWarning("usarsim robot %d: %s not encoded: %s", r->spec.id, packet->name.c_str(), payload.error.c_str());
    return;
  }
  const std::vector<uint8_t> bytes = buildFrame(PacketKind::Report, settings_.framing.ownId, r->spec.id, type, payload.bytes);
  deliver(reinterpret_cast<const char *>(bytes.data()), static_cast<qint64>(bytes.size()));
}

void UsarsimLinkWorker::drive(Robot *r, double v, double w) {
  if (!r->socket || !r->spawned) return;
  const auto &u = settings_.usarsim;
  const double left = (v - w * u.wheelBase / 2) / u.wheelRadius, right = (v + w * u.wheelBase / 2) / u.wheelRadius;
  gamebots::Message m;
  m.type = "DRIVE";
  m.add("Left", gamebots::formatNumber(left, 4)).add("Right", gamebots::formatNumber(right, 4)).add("Normalized", "False");
  const std::string text = gamebots::formatMessage(m);
  r->socket->write(text.data(), static_cast<qint64>(text.size()));
}

qint64 UsarsimLinkWorker::writeTransport(const QByteArray &bytes) {
  if (robots_.empty()) return -1;
  const PacketLayout *velocity = layout_ ? layout_->find(PacketKind::Command, kVelocityCommand) : nullptr;
  CallbackSink sink([&](const Packet &p, uint64_t) {
    if (p.type != kVelocityCommand || !velocity) return;  // other commands have no USARSim counterpart
    const DecodedPayload d = decodePayload(*velocity, p.payload());
    if (!d.ok()) return;
    for (auto &r : robots_) {
      if (p.dst != frame::kBroadcastId && p.dst != r->spec.id) continue;
      drive(r.get(), d.value("v"), d.value("w"));
      r->velocityTimeout.start();  // not refreshed in time: the robot stops, as the firmware does
    }
  });
  commandFramer_.feed(std::span(reinterpret_cast<const uint8_t *>(bytes.constData()), static_cast<std::size_t>(bytes.size())),
                      sink);
  return bytes.size();
}

}  // namespace cairn
