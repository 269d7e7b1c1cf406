#pragma once
// The coordinator ↔ center messages as plain structs, and their packets. The byte layout
// lives once, in resources/protocol/cairn-center.json (compiled in); encoding and decoding
// go through the generic payload codec, so the packet debugger reads the same bytes.

#include "protocol/packet.h"
#include "protocol/protocol_layout.h"
#include "slam/feature_kind.h"
#include "slam/slam_snapshot.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cairn::center {

constexpr uint8_t kCenterId = 250;            ///< the center's frame ID
constexpr uint8_t kMaxCoordinatorId = 249;    ///< coordinators are 1 … 249
constexpr uint8_t kProtocolVersion = 1;       ///< Hello.protocolVersion of this build
constexpr std::size_t kMaxPlaneCorners = 12;  ///< a plane's boundary on the wire is at most this many corners
constexpr std::size_t kMaxPosesPerPacket = 7;
constexpr std::size_t kMaxWaypointsPerPacket = 24;
constexpr int kGridTileCells = 16;  ///< a grid tile is 16 × 16 cells
constexpr std::size_t kMaxGridAcksPerPacket = 30;

enum class RobotClass : uint8_t { Ground = 0, Aerial = 1 };
enum class FullMapReason : uint8_t { Operator = 0, Gap = 1, CenterRestart = 2 };
enum class CommandStatus : uint8_t { Accepted = 0, Done = 1, UnknownRobot = 2, Rejected = 3, Failed = 4 };

struct Hello {
  struct Robot {
    uint8_t id = 0;
    RobotClass robotClass = RobotClass::Ground;
    bool operator==(const Robot &) const = default;
  };
  uint8_t coordinatorId = 0;
  uint8_t protocolVersion = kProtocolVersion;
  uint32_t bootEpoch = 0;
  std::vector<Robot> robots;
  bool operator==(const Hello &) const = default;
};

struct HelloAck {
  uint32_t coordinatorEpoch = 0;  ///< the Hello's boot epoch this answers
  uint64_t sessionNonce = 0;      ///< random per center start
  bool operator==(const HelloAck &) const = default;
};

struct RobotPose {
  uint8_t id = 0;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  ///< x, y [m], θ [rad] in the coordinator's frame
  std::array<float, 6> covariance{};               ///< upper triangle: xx xy xθ yy yθ θθ
};

struct RobotPoses {
  double mapTime = 0.0;           ///< [s]
  std::vector<RobotPose> robots;  ///< at most kMaxPosesPerPacket
};

struct RemovedFeature {
  slam::FeatureKind kind = slam::FeatureKind::Line;
  int id = 0;
  bool operator==(const RemovedFeature &) const = default;
};

/// One fragment of a local-map version. Feature ids are ≥ 0; plane boundaries are at
/// most kMaxPlaneCorners corners; `observations` of the snapshot types is not sent.
struct LocalMapFragment {
  uint32_t version = 0;
  uint32_t baseVersion = 0;  ///< 0: a full map
  uint16_t fragment = 0;
  uint16_t fragmentCount = 1;
  std::vector<slam::SlamSnapshot::Line> lines;
  std::vector<slam::SlamSnapshot::Point> points;
  std::vector<slam::SlamSnapshot::Plane> planes;
  std::vector<RemovedFeature> removed;
};

struct MapAck {
  uint32_t heldVersion = 0;  ///< applied at the center; the next delta's base
  uint32_t version = 0;      ///< in reassembly (0: none)
  uint16_t firstFragment = 0;
  std::vector<bool> held;  ///< held[i]: fragment firstFragment + i is there (bitmap on the wire, padded to bytes)
  bool operator==(const MapAck &) const = default;
};

struct RequestPoses {
  bool operator==(const RequestPoses &) const = default;
};
struct RequestFullMap {
  FullMapReason reason = FullMapReason::Operator;
  bool operator==(const RequestFullMap &) const = default;
};

struct Waypoints {
  uint32_t commandId = 0;
  uint8_t robot = 0;
  std::vector<Eigen::Vector3d> waypoints;  ///< x, y, θ in the coordinator's frame; at most kMaxWaypointsPerPacket
};

struct Explore {
  uint32_t commandId = 0;
  std::vector<uint8_t> robots;
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();  ///< area box corners [m]
};

struct Stop {
  uint32_t commandId = 0;
  uint8_t robot = 0;  ///< 0: all
  bool operator==(const Stop &) const = default;
};

struct CommandAck {
  uint32_t commandId = 0;
  CommandStatus status = CommandStatus::Accepted;
  bool operator==(const CommandAck &) const = default;
};

/// Cell states on the wire (cairn-center.json GridTile.cells).
enum class GridCellWire : uint8_t { Unknown = 0, Free = 1, Occupied = 2 };
enum class GridTileEncoding : uint8_t { Packed = 0, Runs = 1 };

/// 16 × 16 cells of a coordinator's occupancy grid (grid_transfer.h). The grid's frame —
/// the outer corner of its cell (0, 0) and its x axis — is given in the coordinator's frame.
struct GridTile {
  uint32_t revision = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< x, y [m], θ [rad]
  double resolution = 0.1;                           ///< [m] a cell's side
  uint16_t tileCol = 0, tileRow = 0;
  GridTileEncoding encoding = GridTileEncoding::Packed;
  std::vector<uint8_t> cells;  ///< encoded (grid_transfer.h encodeTileCells)
  bool operator==(const GridTile &) const = default;
};

struct GridAck {
  struct Tile {
    uint16_t tileCol = 0, tileRow = 0;
    uint32_t revision = 0;  ///< held at the center
    bool operator==(const Tile &) const = default;
  };
  std::vector<Tile> tiles;  ///< at most kMaxGridAcksPerPacket
  bool operator==(const GridAck &) const = default;
};

using CenterMessage = std::variant<Hello, HelloAck, RobotPoses, LocalMapFragment, MapAck, RequestPoses, RequestFullMap, Waypoints,
                                   Explore, Stop, CommandAck, GridTile, GridAck>;

/// resources/protocol/cairn-center.json as compiled into the library.
ProtocolLayoutPtr builtinCenterLayout();

/// Name of the message's packet in the layout ("Hello", "MapAck", …).
std::string_view messageName(const CenterMessage &message);
/// Reports go coordinator → center, commands center → coordinator.
PacketKind messageKind(const CenterMessage &message);

struct EncodeResult {
  Packet packet;
  std::string error;  ///< empty on success: names the field that did not fit
  bool ok() const { return error.empty(); }
};
/// A packet from `src` to `dst` holding the message, by the center layout.
EncodeResult encodeMessage(const CenterMessage &message, uint8_t src, uint8_t dst);

struct DecodeResult {
  std::optional<CenterMessage> message;
  std::string error;  ///< set when message is empty: truncated, inconsistent or unknown packet
  bool ok() const { return message.has_value(); }
};
/// The message a packet holds. Never reads past the payload.
DecodeResult decodeMessage(const Packet &packet);

/// Bytes a fragment's payload takes, to pack fragments under the 253-byte limit.
std::size_t fragmentPayloadBytes(const LocalMapFragment &fragment);
std::size_t lineRecordBytes();
std::size_t pointRecordBytes();
std::size_t planeRecordBytes(std::size_t corners);
std::size_t removedRecordBytes();
std::size_t fragmentHeaderBytes();

}  // namespace cairn::center
