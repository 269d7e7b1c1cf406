#pragma once
// A coordinator's occupancy grid sent to the center in tiles over a link that loses,
// duplicates and reorders (issue 17: the center explores on the fused grid). The grid is
// cut into 16 × 16-cell tiles at the center's resolution (the team grid's finer cells
// merged); a tile whose cells changed gets a new revision and is sent, resent until the
// center acknowledges that revision (or a newer one), at most once per minChangeInterval
// while the robots keep changing it, and within a byte budget so the grid never starves
// the poses and the line map. The center keeps per tile the highest revision it got, so
// a late or repeated tile changes nothing. Tiles nobody has seen (all unknown) are never
// sent. Plain C++, not thread-safe (one owner thread each).

#include "center/center_messages.h"
#include "maps/occupancy_grid.h"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cairn::center {

using TileCells = std::array<maps::CellState, kGridTileCells * kGridTileCells>;

/// The tile's cells as GridTile carries them: runs when shorter, else 2 bits a cell.
std::pair<GridTileEncoding, std::vector<uint8_t>> encodeTileCells(const TileCells &cells);
/// Empty on success, else why the bytes are not a tile (runs not summing to 256 cells,
/// a packed tile not 64 bytes, a cell state 3).
std::string decodeTileCells(GridTileEncoding encoding, const std::vector<uint8_t> &bytes, TileCells &out);

/// `grid` with cells `factor` × `factor` times larger: a coarse cell is occupied when any of
/// its cells is (a wall must not vanish), else free when at least as many of its cells are
/// free as unknown, else unknown.
maps::OccupancyGrid coarsenGrid(const maps::OccupancyGrid &grid, int factor);

struct GridTransferOptions {
  double resolution = 0.1;         ///< [m] the center's cell: the team grid's cells are merged to it
  double minChangeInterval = 2.0;  ///< [s] a tile that keeps changing is sent at most this often
  double resendTimeout = 1.0;      ///< [s] first resend of an unacknowledged tile …
  double maxResendTimeout = 8.0;   ///< [s] … doubling up to this
  double bytesPerSecond = 2000.0;  ///< budget of the tiles' payload bytes on the link
  double burstSeconds = 2.0;       ///< the budget saved up at most (a token bucket)
};

struct GridSenderCounters {
  uint64_t grids = 0;         ///< grids handed in
  uint64_t tilesChanged = 0;  ///< new revisions made
  uint64_t tilesSent = 0;     ///< first sends of a revision
  uint64_t tilesResent = 0;
  uint64_t acks = 0;          ///< tile acknowledgements received
  uint64_t staleAcks = 0;     ///< of an older revision than the newest (it changed since)
  uint64_t deferred = 0;      ///< tiles due but left for later by the byte budget
  uint64_t payloadBytes = 0;  ///< GridTile payload bytes sent
  uint64_t resets = 0;        ///< everything sent again (a new center session)
};

/// Coordinator side.
class GridTileSender {
 public:
  explicit GridTileSender(GridTransferOptions options = {});

  /// The newest grid; `frame` is where its cell (0, 0) outer corner and x axis lie in the
  /// coordinator's frame. A grid finer than options.resolution is coarsened by the nearest
  /// whole factor. A new geometry (frame, cell size or factor) makes every tile new.
  void setGrid(const maps::OccupancyGrid &grid, const Eigen::Vector3d &frame, double now);
  /// Tiles to send now: changed ones and unacknowledged ones whose resend time has come,
  /// the longest waiting first, as far as the byte budget allows.
  std::vector<GridTile> packetsToSend(double now);
  void onAck(const GridAck &ack);
  /// The center holds nothing of ours (its new session): every seen tile goes again.
  void resendAll();

  /// Tiles not acknowledged in their newest revision.
  std::size_t pendingTiles() const;
  std::size_t tiles() const { return tiles_.size(); }
  double resolution() const { return resolution_; }
  const GridSenderCounters &counters() const { return counters_; }

 private:
  struct Tile {
    TileCells cells{};
    uint32_t revision = 0;
    uint32_t acked = 0;            ///< the revision the center holds (0: none)
    double changedAt = -1e9;       ///< when its newest revision was made
    double lastSent = -1e9;        ///< when it was last sent
    int sends = 0;                 ///< of the newest revision
    std::optional<TileCells> due;  ///< changed cells held back by minChangeInterval
  };
  GridTile packetOf(uint16_t col, uint16_t row, const Tile &t) const;
  /// Changes held back whose interval is up become new revisions.
  void commitDue(double now);

  GridTransferOptions options_;
  std::map<std::pair<uint16_t, uint16_t>, Tile> tiles_;
  Eigen::Vector3d frame_ = Eigen::Vector3d::Zero();
  double resolution_ = 0.0;
  uint32_t nextRevision_ = 1;
  double tokens_ = 0.0, tokensAt_ = -1.0;
  GridSenderCounters counters_;
};

struct GridReceiverCounters {
  uint64_t tiles = 0;  ///< received, whatever became of them
  uint64_t applied = 0;
  uint64_t stale = 0;           ///< a revision not above the one held (repeated or reordered)
  uint64_t undecodable = 0;     ///< cells that are not a tile, or a tile beyond the grid's bound
  uint64_t geometryResets = 0;  ///< a newer tile of another geometry replaced the grid
  uint64_t staleGeometry = 0;   ///< an older tile of another geometry: ignored
};

/// Center side, one per coordinator; reset() when the coordinator starts again.
class GridTileReceiver {
 public:
  /// The tile's entry for the acknowledgement (the revision now held), or nothing when the
  /// tile is refused outright (`error` says why).
  std::optional<GridAck::Tile> accept(const GridTile &tile, std::string *error = nullptr);
  void reset();

  bool empty() const { return tiles_.empty(); }
  std::size_t tileCount() const { return tiles_.size(); }
  /// Grows with every tile applied (a cheap "did it change" for the fusion).
  uint64_t changes() const { return changes_; }
  /// The grid as held, in its own frame (cell (0, 0)'s outer corner at the origin), and
  /// that frame in the coordinator's. Empty before any tile.
  maps::OccupancyGrid grid() const;
  const Eigen::Vector3d &frame() const { return frame_; }
  double resolution() const { return resolution_; }
  const GridReceiverCounters &counters() const { return counters_; }

 private:
  struct Held {
    uint32_t revision = 0;
    TileCells cells{};
  };
  /// Tile columns and rows {first, last, first, last} round the held tiles and `with`.
  std::array<uint16_t, 4> tileBox(std::pair<uint16_t, uint16_t> with) const;
  std::map<std::pair<uint16_t, uint16_t>, Held> tiles_;
  Eigen::Vector3d frame_ = Eigen::Vector3d::Zero();
  double resolution_ = 0.0;
  uint32_t newest_ = 0;
  uint64_t changes_ = 0;
  GridReceiverCounters counters_;
};

/// Largest tile index a receiver takes (1024 tiles a side: 1.6 km at 0.1 m cells) …
constexpr uint16_t kMaxGridTileIndex = 1023;
/// … and the most cells the box around its tiles may hold (4,000 × 4,000: 400 m square at
/// 0.1 m), so a faulty sender cannot make the center allocate gigabytes.
constexpr std::size_t kMaxGridCells = 16'000'000;

}  // namespace cairn::center
