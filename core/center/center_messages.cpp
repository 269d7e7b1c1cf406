#include "center/center_messages.h"

#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"

#include <QtGlobal>

#include <cmath>
#include <limits>

namespace cairn::center {

ProtocolLayoutPtr builtinCenterLayout() {
  static const ProtocolLayoutPtr layout = [] {
    auto result = loadLayoutFile(QStringLiteral(":/cairn/center/cairn-center.json"));
    // The shipped file is checked by the tests; failing here is a build defect.
    Q_ASSERT_X(result.ok(), "builtinCenterLayout", qPrintable(result.error));
    return result.layout;
  }();
  return layout;
}

namespace {

// Packet names in the order of CenterMessage's alternatives.
constexpr std::array<std::string_view, std::variant_size_v<CenterMessage>> kPacketNames{
    "Hello",     "HelloAck", "RobotPoses", "LocalMapFragment", "MapAck",   "RequestPoses", "RequestFullMap",
    "Waypoints", "Explore",  "Stop",       "CommandAck",       "GridTile", "GridAck"};

const PacketLayout &packetLayout(std::string_view name) {
  const PacketLayout *p = builtinCenterLayout()->findByName(name);
  Q_ASSERT_X(p, "center packetLayout", "packet missing from cairn-center.json");
  return *p;
}

std::size_t groupElementBytes(std::string_view packet, std::string_view group) {
  const FieldSpec *f = packetLayout(packet).field(group);
  Q_ASSERT(f);
  return f->elementSize();
}

constexpr int kFeatureKinds = 3;
// Wire enum of cairn-center.json's removed.kind (fixed there, independent of FeatureKind's numbering).
double kindToWire(slam::FeatureKind k) {
  switch (k) {
    case slam::FeatureKind::Point: return 0;
    case slam::FeatureKind::Line: return 1;
    case slam::FeatureKind::Plane: return 2;
  }
  return 0;
}
slam::FeatureKind kindFromWire(int raw) {
  return raw == 0 ? slam::FeatureKind::Point : raw == 1 ? slam::FeatureKind::Line : slam::FeatureKind::Plane;
}

/// Upper triangle, row by row, of a symmetric n×n matrix.
template <class M>
void pushUpper(std::vector<double> &out, const M &m) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = r; c < m.cols(); ++c) out.push_back(static_cast<float>(m(r, c)));
}
template <class M>
void readUpper(const std::vector<double> &in, std::size_t first, M &m) {
  std::size_t k = first;
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = r; c < m.cols(); ++c) m(r, c) = m(c, r) = in[k++];
}

struct Encoder {
  FieldInputs in;
  std::string error;
  std::vector<double> &operator[](const std::string &name) { return in[name]; }
  void set(const std::string &name, double v) { in[name] = {v}; }
};

std::string checkId(int id, const char *what) {
  return id < 0 ? std::string(what) + " id " + std::to_string(id) + " is negative; feature ids on the wire are 0 … 2^32-1" : "";
}

Encoder encodeFields(const Hello &m) {
  Encoder e;
  e.set("coordinator_id", m.coordinatorId);
  e.set("protocol_version", m.protocolVersion);
  e.set("boot_epoch", m.bootEpoch);
  for (const auto &r : m.robots) {
    e["robot.id"].push_back(r.id);
    e["robot.class"].push_back(static_cast<double>(r.robotClass));
  }
  return e;
}

Encoder encodeFields(const HelloAck &m) {
  Encoder e;
  e.set("coordinator_epoch", m.coordinatorEpoch);
  e.set("session_nonce_lo", static_cast<double>(m.sessionNonce & 0xFFFFFFFFu));
  e.set("session_nonce_hi", static_cast<double>(m.sessionNonce >> 32));
  return e;
}

Encoder encodeFields(const RobotPoses &m) {
  Encoder e;
  e.set("map_time", m.mapTime);
  for (const auto &r : m.robots) {
    e["robot.id"].push_back(r.id);
    e["robot.x"].push_back(r.pose.x());
    e["robot.y"].push_back(r.pose.y());
    e["robot.theta"].push_back(r.pose.z());
    for (float c : r.covariance) e["robot.covariance"].push_back(c);
  }
  return e;
}

Encoder encodeFields(const LocalMapFragment &m) {
  Encoder e;
  e.set("map_version", m.version);
  e.set("base_version", m.baseVersion);
  e.set("fragment", m.fragment);
  e.set("fragment_count", m.fragmentCount);
  e.set("line_count", static_cast<double>(m.lines.size()));
  e.set("point_count", static_cast<double>(m.points.size()));
  e.set("plane_count", static_cast<double>(m.planes.size()));
  e.set("removed_count", static_cast<double>(m.removed.size()));
  if (m.fragment >= m.fragmentCount) e.error = "fragment " + std::to_string(m.fragment) + " is not below fragment_count";
  for (const auto &l : m.lines) {
    if (e.error.empty()) e.error = checkId(l.id, "line");
    e["line.id"].push_back(l.id);
    e["line.rho"].push_back(l.params.x());
    e["line.alpha"].push_back(l.params.y());
    pushUpper(e["line.covariance"], l.covariance);
    e["line.ax"].push_back(l.segment.a.x());
    e["line.ay"].push_back(l.segment.a.y());
    e["line.bx"].push_back(l.segment.b.x());
    e["line.by"].push_back(l.segment.b.y());
  }
  for (const auto &p : m.points) {
    if (e.error.empty()) e.error = checkId(p.id, "point");
    e["point.id"].push_back(p.id);
    e["point.signature"].push_back(p.signature);
    e["point.x"].push_back(p.position.x());
    e["point.y"].push_back(p.position.y());
    pushUpper(e["point.covariance"], p.covariance);
  }
  std::size_t corners = 0;
  for (const auto &p : m.planes) {
    if (e.error.empty()) e.error = checkId(p.id, "plane");
    if (p.boundary.size() > kMaxPlaneCorners && e.error.empty())
      e.error = "plane " + std::to_string(p.id) + " has " + std::to_string(p.boundary.size()) + " boundary corners, at most " +
                std::to_string(kMaxPlaneCorners) + " fit";
    e["plane.id"].push_back(p.id);
    e["plane.rho"].push_back(p.params.x());
    e["plane.theta"].push_back(p.params.y());
    e["plane.phi"].push_back(p.params.z());
    pushUpper(e["plane.covariance"], p.covariance);
    e["plane.corners"].push_back(static_cast<double>(p.boundary.size()));
    for (const auto &c : p.boundary) {
      e["corner.x"].push_back(c.x());
      e["corner.y"].push_back(c.y());
      e["corner.z"].push_back(c.z());
    }
    corners += p.boundary.size();
  }
  e.set("corner_count", static_cast<double>(corners));
  for (const auto &r : m.removed) {
    if (e.error.empty()) e.error = checkId(r.id, "removed feature");
    e["removed.kind"].push_back(kindToWire(r.kind));
    e["removed.id"].push_back(r.id);
  }
  return e;
}

Encoder encodeFields(const MapAck &m) {
  Encoder e;
  e.set("held_version", m.heldVersion);
  e.set("version", m.version);
  e.set("first_fragment", m.firstFragment);
  auto &bits = e["held"];
  bits.assign((m.held.size() + 7) / 8, 0.0);
  for (std::size_t i = 0; i < m.held.size(); ++i)
    if (m.held[i]) bits[i / 8] += static_cast<double>(1u << (i % 8));
  return e;
}

Encoder encodeFields(const RequestPoses &) { return {}; }

Encoder encodeFields(const RequestFullMap &m) {
  Encoder e;
  e.set("reason", static_cast<double>(m.reason));
  return e;
}

Encoder encodeFields(const Waypoints &m) {
  Encoder e;
  e.set("command_id", m.commandId);
  e.set("robot", m.robot);
  for (const auto &w : m.waypoints) {
    e["waypoint.x"].push_back(w.x());
    e["waypoint.y"].push_back(w.y());
    e["waypoint.theta"].push_back(w.z());
  }
  return e;
}

Encoder encodeFields(const Explore &m) {
  Encoder e;
  e.set("command_id", m.commandId);
  auto &robots = e["robot"];
  for (uint8_t r : m.robots) robots.push_back(r);
  e.set("min_x", m.min.x());
  e.set("min_y", m.min.y());
  e.set("max_x", m.max.x());
  e.set("max_y", m.max.y());
  return e;
}

Encoder encodeFields(const Stop &m) {
  Encoder e;
  e.set("command_id", m.commandId);
  e.set("robot", m.robot);
  return e;
}

Encoder encodeFields(const CommandAck &m) {
  Encoder e;
  e.set("command_id", m.commandId);
  e.set("status", static_cast<double>(m.status));
  return e;
}

Encoder encodeFields(const GridTile &m) {
  Encoder e;
  e.set("revision", m.revision);
  e.set("origin_x", m.origin.x());
  e.set("origin_y", m.origin.y());
  e.set("origin_theta", m.origin.z());
  e.set("resolution", m.resolution);
  e.set("tile_col", m.tileCol);
  e.set("tile_row", m.tileRow);
  e.set("encoding", static_cast<double>(m.encoding));
  auto &cells = e["cells"];
  for (uint8_t b : m.cells) cells.push_back(b);
  return e;
}

Encoder encodeFields(const GridAck &m) {
  Encoder e;
  for (const auto &t : m.tiles) {
    e["tile.tile_col"].push_back(t.tileCol);
    e["tile.tile_row"].push_back(t.tileRow);
    e["tile.revision"].push_back(t.revision);
  }
  return e;
}

/// Reads decoded columns by name; a missing column means the compiled-in layout and this
/// file disagree, which is reported, not assumed.
struct Fields {
  const DecodedPayload &d;
  std::string &error;
  const std::vector<double> &col(std::string_view name) const {
    static const std::vector<double> none;
    const FieldValue *f = d.find(name);
    if (!f) {
      if (error.empty()) error = "layout has no field '" + std::string(name) + "'";
      return none;
    }
    return f->values;
  }
  double one(std::string_view name) const {
    const auto &c = col(name);
    return c.empty() ? 0.0 : c.front();
  }
  /// Element i of a column, or 0 with an error when the column is short.
  double at(std::string_view name, std::size_t i) const {
    const auto &c = col(name);
    if (i < c.size()) return c[i];
    if (error.empty()) error = "field '" + std::string(name) + "' has " + std::to_string(c.size()) + " values, needs more";
    return 0.0;
  }
  int id(std::string_view name, std::size_t i) const {
    const double v = at(name, i);
    if (v > std::numeric_limits<int>::max()) {
      if (error.empty()) error = std::string(name) + " " + std::to_string(static_cast<uint64_t>(v)) + " is above the largest id";
      return 0;
    }
    return static_cast<int>(v);
  }
  int enumValue(std::string_view name, std::size_t i, int count) const {
    const int v = static_cast<int>(at(name, i));
    if (v < 0 || v >= count) {
      if (error.empty())
        error = std::string(name) + " " + std::to_string(v) + " is not one of the " + std::to_string(count) + " values";
      return 0;
    }
    return v;
  }
};

CenterMessage decodeHello(const Fields &f) {
  Hello m;
  const double id = f.one("coordinator_id");
  if ((id < 1 || id > kMaxCoordinatorId) && f.error.empty())
    f.error = "coordinator_id " + std::to_string(static_cast<int>(id)) + " is not in 1 … 249";
  m.coordinatorId = static_cast<uint8_t>(id);
  m.protocolVersion = static_cast<uint8_t>(f.one("protocol_version"));
  m.bootEpoch = static_cast<uint32_t>(f.one("boot_epoch"));
  const std::size_t n = f.col("robot.id").size();
  for (std::size_t i = 0; i < n; ++i)
    m.robots.push_back({static_cast<uint8_t>(f.at("robot.id", i)), static_cast<RobotClass>(f.enumValue("robot.class", i, 2))});
  return m;
}

CenterMessage decodeHelloAck(const Fields &f) {
  HelloAck m;
  m.coordinatorEpoch = static_cast<uint32_t>(f.one("coordinator_epoch"));
  m.sessionNonce = static_cast<uint64_t>(f.one("session_nonce_hi")) << 32 | static_cast<uint64_t>(f.one("session_nonce_lo"));
  return m;
}

CenterMessage decodeRobotPoses(const Fields &f) {
  RobotPoses m;
  m.mapTime = f.one("map_time");
  const std::size_t n = f.col("robot.id").size();
  for (std::size_t i = 0; i < n; ++i) {
    RobotPose r;
    r.id = static_cast<uint8_t>(f.at("robot.id", i));
    r.pose = {f.at("robot.x", i), f.at("robot.y", i), f.at("robot.theta", i)};
    for (std::size_t k = 0; k < 6; ++k) r.covariance[k] = static_cast<float>(f.at("robot.covariance", i * 6 + k));
    m.robots.push_back(r);
  }
  return m;
}

CenterMessage decodeFragment(const Fields &f) {
  LocalMapFragment m;
  m.version = static_cast<uint32_t>(f.one("map_version"));
  m.baseVersion = static_cast<uint32_t>(f.one("base_version"));
  m.fragment = static_cast<uint16_t>(f.one("fragment"));
  m.fragmentCount = static_cast<uint16_t>(f.one("fragment_count"));
  if (f.error.empty() && m.fragment >= m.fragmentCount)
    f.error = "fragment " + std::to_string(m.fragment) + " of " + std::to_string(m.fragmentCount) + " is out of range";
  if (f.error.empty() && (m.version == 0 || m.baseVersion >= m.version))
    f.error =
        "map_version " + std::to_string(m.version) + " must be above 0 and above base_version " + std::to_string(m.baseVersion);
  for (std::size_t i = 0, n = f.col("line.id").size(); i < n; ++i) {
    slam::SlamSnapshot::Line l;
    l.id = f.id("line.id", i);
    l.params = {f.at("line.rho", i), f.at("line.alpha", i)};
    if (f.col("line.covariance").size() >= (i + 1) * 3) readUpper(f.col("line.covariance"), i * 3, l.covariance);
    l.segment.a = {f.at("line.ax", i), f.at("line.ay", i)};
    l.segment.b = {f.at("line.bx", i), f.at("line.by", i)};
    m.lines.push_back(l);
  }
  for (std::size_t i = 0, n = f.col("point.id").size(); i < n; ++i) {
    slam::SlamSnapshot::Point p;
    p.id = f.id("point.id", i);
    p.signature = static_cast<int>(f.at("point.signature", i));
    p.position = {f.at("point.x", i), f.at("point.y", i)};
    if (f.col("point.covariance").size() >= (i + 1) * 3) readUpper(f.col("point.covariance"), i * 3, p.covariance);
    m.points.push_back(p);
  }
  const std::size_t corners = f.col("corner.x").size();
  std::size_t next = 0;
  for (std::size_t i = 0, n = f.col("plane.id").size(); i < n; ++i) {
    slam::SlamSnapshot::Plane p;
    p.id = f.id("plane.id", i);
    p.params = {f.at("plane.rho", i), f.at("plane.theta", i), f.at("plane.phi", i)};
    if (f.col("plane.covariance").size() >= (i + 1) * 6) readUpper(f.col("plane.covariance"), i * 6, p.covariance);
    const auto own = static_cast<std::size_t>(f.at("plane.corners", i));
    if (own > kMaxPlaneCorners || next + own > corners) {
      if (f.error.empty())
        f.error = "plane " + std::to_string(p.id) + " claims " + std::to_string(own) + " corners; " +
                  std::to_string(corners - std::min(next, corners)) + " are left of corner_count " + std::to_string(corners);
      break;
    }
    for (std::size_t k = 0; k < own; ++k, ++next)
      p.boundary.emplace_back(f.at("corner.x", next), f.at("corner.y", next), f.at("corner.z", next));
    m.planes.push_back(std::move(p));
  }
  if (f.error.empty() && next != corners)
    f.error = "corner_count " + std::to_string(corners) + " but the planes own " + std::to_string(next) + " corners";
  for (std::size_t i = 0, n = f.col("removed.id").size(); i < n; ++i)
    m.removed.push_back({kindFromWire(f.enumValue("removed.kind", i, kFeatureKinds)), f.id("removed.id", i)});
  return m;
}

CenterMessage decodeMapAck(const Fields &f) {
  MapAck m;
  m.heldVersion = static_cast<uint32_t>(f.one("held_version"));
  m.version = static_cast<uint32_t>(f.one("version"));
  m.firstFragment = static_cast<uint16_t>(f.one("first_fragment"));
  for (double byte : f.col("held"))
    for (int bit = 0; bit < 8; ++bit) m.held.push_back((static_cast<unsigned>(byte) >> bit) & 1u);
  return m;
}

CenterMessage decodeWaypoints(const Fields &f) {
  Waypoints m;
  m.commandId = static_cast<uint32_t>(f.one("command_id"));
  m.robot = static_cast<uint8_t>(f.one("robot"));
  for (std::size_t i = 0, n = f.col("waypoint.x").size(); i < n; ++i)
    m.waypoints.emplace_back(f.at("waypoint.x", i), f.at("waypoint.y", i), f.at("waypoint.theta", i));
  return m;
}

CenterMessage decodeExplore(const Fields &f) {
  Explore m;
  m.commandId = static_cast<uint32_t>(f.one("command_id"));
  for (double r : f.col("robot")) m.robots.push_back(static_cast<uint8_t>(r));
  m.min = {f.one("min_x"), f.one("min_y")};
  m.max = {f.one("max_x"), f.one("max_y")};
  if (f.error.empty() && (m.min.x() > m.max.x() || m.min.y() > m.max.y())) f.error = "explore area has min above max";
  return m;
}

CenterMessage decodeStop(const Fields &f) {
  return Stop{static_cast<uint32_t>(f.one("command_id")), static_cast<uint8_t>(f.one("robot"))};
}

CenterMessage decodeCommandAck(const Fields &f) {
  return CommandAck{static_cast<uint32_t>(f.one("command_id")), static_cast<CommandStatus>(f.enumValue("status", 0, 5))};
}

CenterMessage decodeRequestFullMap(const Fields &f) {
  return RequestFullMap{static_cast<FullMapReason>(f.enumValue("reason", 0, 3))};
}

CenterMessage decodeRequestPoses(const Fields &) { return RequestPoses{}; }

CenterMessage decodeGridTile(const Fields &f) {
  GridTile m;
  m.revision = static_cast<uint32_t>(f.one("revision"));
  m.origin = {f.one("origin_x"), f.one("origin_y"), f.one("origin_theta")};
  m.resolution = f.one("resolution");
  m.tileCol = static_cast<uint16_t>(f.one("tile_col"));
  m.tileRow = static_cast<uint16_t>(f.one("tile_row"));
  m.encoding = static_cast<GridTileEncoding>(f.enumValue("encoding", 0, 2));
  for (double b : f.col("cells")) m.cells.push_back(static_cast<uint8_t>(b));
  return m;
}

CenterMessage decodeGridAck(const Fields &f) {
  GridAck m;
  for (std::size_t i = 0, n = f.col("tile.tile_col").size(); i < n; ++i)
    m.tiles.push_back({static_cast<uint16_t>(f.at("tile.tile_col", i)), static_cast<uint16_t>(f.at("tile.tile_row", i)),
                       static_cast<uint32_t>(f.at("tile.revision", i))});
  return m;
}

struct Decoder {
  PacketKind kind;
  std::string_view name;
  CenterMessage (*decode)(const Fields &);
};

constexpr std::array kDecoders{
    Decoder{PacketKind::Report, "Hello", &decodeHello},
    Decoder{PacketKind::Report, "RobotPoses", &decodeRobotPoses},
    Decoder{PacketKind::Report, "LocalMapFragment", &decodeFragment},
    Decoder{PacketKind::Report, "CommandAck", &decodeCommandAck},
    Decoder{PacketKind::Report, "GridTile", &decodeGridTile},
    Decoder{PacketKind::Command, "HelloAck", &decodeHelloAck},
    Decoder{PacketKind::Command, "MapAck", &decodeMapAck},
    Decoder{PacketKind::Command, "RequestPoses", &decodeRequestPoses},
    Decoder{PacketKind::Command, "RequestFullMap", &decodeRequestFullMap},
    Decoder{PacketKind::Command, "Waypoints", &decodeWaypoints},
    Decoder{PacketKind::Command, "Explore", &decodeExplore},
    Decoder{PacketKind::Command, "Stop", &decodeStop},
    Decoder{PacketKind::Command, "GridAck", &decodeGridAck},
};

}  // namespace

std::string_view messageName(const CenterMessage &message) { return kPacketNames[message.index()]; }

PacketKind messageKind(const CenterMessage &message) { return packetLayout(messageName(message)).kind; }

EncodeResult encodeMessage(const CenterMessage &message, uint8_t src, uint8_t dst) {
  EncodeResult out;
  Encoder e = std::visit([](const auto &m) { return encodeFields(m); }, message);
  const PacketLayout &layout = packetLayout(messageName(message));
  // An empty repeated field has no values pushed; give it its empty column so its count is 0.
  for (const FieldSpec &f : layout.fields) {
    if (!f.isRepeated()) continue;
    if (!f.isGroup()) e.in.try_emplace(f.name);
    for (const FieldSpec &c : f.children) e.in.try_emplace(f.name + "." + c.name);
  }
  if (!e.error.empty()) {
    out.error = layout.name + ": " + e.error;
    return out;
  }
  const EncodedPayload payload = encodePayload(layout, e.in);
  if (!payload.ok()) {
    out.error = layout.name + ": " + payload.error;
    return out;
  }
  out.packet.kind = layout.kind;
  out.packet.type = layout.type;
  out.packet.src = src;
  out.packet.dst = dst;
  out.packet.setPayload(payload.bytes);  // encodePayload refused anything over 253 bytes
  return out;
}

DecodeResult decodeMessage(const Packet &packet) {
  DecodeResult out;
  const PacketLayout *layout = builtinCenterLayout()->find(packet.kind, packet.type);
  if (!layout) {
    out.error = std::string("no center ") + std::string(toString(packet.kind)) + " of type " + std::to_string(packet.type);
    return out;
  }
  const DecodedPayload decoded = decodePayload(*layout, packet.payload());
  if (!decoded.ok()) {
    out.error = layout->name + ": " + decoded.error;
    return out;
  }
  for (const Decoder &d : kDecoders) {
    if (d.kind != layout->kind || d.name != layout->name) continue;
    std::string error;
    CenterMessage m = d.decode(Fields{decoded, error});
    if (!error.empty()) {
      out.error = layout->name + ": " + error;
      return out;
    }
    out.message = std::move(m);
    return out;
  }
  out.error = layout->name + ": no decoder for this packet";
  return out;
}

std::size_t fragmentHeaderBytes() {
  std::size_t n = 0;
  for (const auto &f : packetLayout("LocalMapFragment").fields)
    if (!f.isRepeated()) n += f.elementSize();
  return n;
}
std::size_t lineRecordBytes() { return groupElementBytes("LocalMapFragment", "line"); }
std::size_t pointRecordBytes() { return groupElementBytes("LocalMapFragment", "point"); }
std::size_t planeRecordBytes(std::size_t corners) {
  return groupElementBytes("LocalMapFragment", "plane") + corners * groupElementBytes("LocalMapFragment", "corner");
}
std::size_t removedRecordBytes() { return groupElementBytes("LocalMapFragment", "removed"); }

std::size_t fragmentPayloadBytes(const LocalMapFragment &m) {
  std::size_t n = fragmentHeaderBytes() + m.lines.size() * lineRecordBytes() + m.points.size() * pointRecordBytes() +
                  m.removed.size() * removedRecordBytes();
  for (const auto &p : m.planes) n += planeRecordBytes(p.boundary.size());
  return n;
}

}  // namespace cairn::center
