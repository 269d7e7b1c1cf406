#include "center/grid_transfer.h"

#include "slam/pose_composition.h"

#include <algorithm>
#include <cmath>

namespace cairn::center {

namespace {

constexpr int kTileArea = kGridTileCells * kGridTileCells;
constexpr std::size_t kPackedBytes = kTileArea / 4;
constexpr int kMaxRun = 64;  // 6 bits of length − 1

uint8_t toWire(maps::CellState s) {
  switch (s) {
    case maps::CellState::Free: return static_cast<uint8_t>(GridCellWire::Free);
    case maps::CellState::Occupied: return static_cast<uint8_t>(GridCellWire::Occupied);
    case maps::CellState::Unknown: break;
  }
  return static_cast<uint8_t>(GridCellWire::Unknown);
}

std::optional<maps::CellState> fromWire(unsigned v) {
  switch (static_cast<GridCellWire>(v)) {
    case GridCellWire::Unknown: return maps::CellState::Unknown;
    case GridCellWire::Free: return maps::CellState::Free;
    case GridCellWire::Occupied: return maps::CellState::Occupied;
  }
  return std::nullopt;
}

bool allUnknown(const TileCells &cells) {
  return std::all_of(cells.begin(), cells.end(), [](maps::CellState s) { return s == maps::CellState::Unknown; });
}

/// GridTile's payload bytes: the fixed fields of cairn-center.json plus the cells.
std::size_t payloadBytes(const GridTile &t) {
  constexpr std::size_t kFixed = 4 + 4 + 4 + 2 + 2 + 2 + 2 + 1;
  return kFixed + t.cells.size();
}

bool sameFrame(const Eigen::Vector3d &a, double resA, const Eigen::Vector3d &b, double resB) {
  // Values come off the wire at 1 mm and 1e-4 rad; half a step apart is the same value.
  return std::abs(a.x() - b.x()) < 5e-4 && std::abs(a.y() - b.y()) < 5e-4 && std::abs(a.z() - b.z()) < 5e-5 &&
         std::abs(resA - resB) < 5e-4;
}

}  // namespace

std::pair<GridTileEncoding, std::vector<uint8_t>> encodeTileCells(const TileCells &cells) {
  std::vector<uint8_t> runs;
  for (int i = 0; i < kTileArea && runs.size() < kPackedBytes;) {
    int n = 1;
    while (i + n < kTileArea && n < kMaxRun && cells[i + n] == cells[i]) ++n;
    runs.push_back(static_cast<uint8_t>(toWire(cells[i]) << 6 | (n - 1)));
    i += n;
  }
  // Runs only when strictly shorter (the loop stops once they are not).
  int covered = 0;
  for (uint8_t r : runs) covered += (r & 0x3F) + 1;
  if (covered == kTileArea && runs.size() < kPackedBytes) return {GridTileEncoding::Runs, runs};
  std::vector<uint8_t> packed(kPackedBytes, 0);
  for (int i = 0; i < kTileArea; ++i) packed[i / 4] |= static_cast<uint8_t>(toWire(cells[i]) << (2 * (i % 4)));
  return {GridTileEncoding::Packed, packed};
}

std::string decodeTileCells(GridTileEncoding encoding, const std::vector<uint8_t> &bytes, TileCells &out) {
  if (encoding == GridTileEncoding::Packed) {
    if (bytes.size() != kPackedBytes)
      return "a packed tile has " + std::to_string(kPackedBytes) + " bytes, not " + std::to_string(bytes.size());
    for (int i = 0; i < kTileArea; ++i) {
      const auto s = fromWire((bytes[i / 4] >> (2 * (i % 4))) & 3u);
      if (!s) return "cell " + std::to_string(i) + " has state 3";
      out[i] = *s;
    }
    return {};
  }
  int i = 0;
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    const auto s = fromWire(bytes[k] >> 6);
    if (!s) return "run " + std::to_string(k) + " has state 3";
    const int n = (bytes[k] & 0x3F) + 1;
    if (i + n > kTileArea) return "the runs cover more than " + std::to_string(kTileArea) + " cells";
    std::fill_n(out.begin() + i, n, *s);
    i += n;
  }
  if (i != kTileArea) return "the runs cover " + std::to_string(i) + " of " + std::to_string(kTileArea) + " cells";
  return {};
}

maps::OccupancyGrid coarsenGrid(const maps::OccupancyGrid &grid, int factor) {
  if (factor <= 1 || grid.empty()) return grid;
  const int cols = (grid.cols() + factor - 1) / factor, rows = (grid.rows() + factor - 1) / factor;
  maps::OccupancyGrid out(cols, rows, grid.cellWidth() * factor, grid.cellHeight() * factor, grid.origin());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      int free = 0, unknown = 0;
      bool occupied = false;
      for (int dr = 0; dr < factor && !occupied; ++dr)
        for (int dc = 0; dc < factor; ++dc) {
          const maps::CellIndex fine{c * factor + dc, r * factor + dr};
          if (!grid.contains(fine)) continue;
          const maps::CellState s = grid.at(fine);
          if (s == maps::CellState::Occupied) {
            occupied = true;
            break;
          }
          (s == maps::CellState::Free ? free : unknown) += 1;
        }
      out.set(c, r,
              occupied                      ? maps::CellState::Occupied
              : free > 0 && free >= unknown ? maps::CellState::Free
                                            : maps::CellState::Unknown);
    }
  return out;
}

// ---- sender ----

GridTileSender::GridTileSender(GridTransferOptions options) : options_(options) {}

void GridTileSender::setGrid(const maps::OccupancyGrid &grid, const Eigen::Vector3d &gridFrame, double now) {
  if (grid.empty() || !(grid.cellWidth() > 0.0)) return;
  ++counters_.grids;
  const int factor = std::max(1, static_cast<int>(std::lround(options_.resolution / grid.cellWidth())));
  const maps::OccupancyGrid coarse = coarsenGrid(grid, factor);
  const Eigen::Vector3d frame = slam::composePoses(gridFrame, {coarse.origin().x, coarse.origin().y, 0.0});
  if (!tiles_.empty() && !sameFrame(frame, coarse.cellWidth(), frame_, resolution_)) tiles_.clear();
  frame_ = frame;
  resolution_ = coarse.cellWidth();
  const int tileCols = (coarse.cols() + kGridTileCells - 1) / kGridTileCells;
  const int tileRows = (coarse.rows() + kGridTileCells - 1) / kGridTileCells;
  for (int tr = 0; tr < std::min(tileRows, int(kMaxGridTileIndex) + 1); ++tr)
    for (int tc = 0; tc < std::min(tileCols, int(kMaxGridTileIndex) + 1); ++tc) {
      TileCells cells;
      cells.fill(maps::CellState::Unknown);
      for (int r = 0; r < kGridTileCells; ++r)
        for (int c = 0; c < kGridTileCells; ++c) {
          const maps::CellIndex cell{tc * kGridTileCells + c, tr * kGridTileCells + r};
          if (coarse.contains(cell)) cells[r * kGridTileCells + c] = coarse.at(cell);
        }
      const auto key = std::make_pair(static_cast<uint16_t>(tc), static_cast<uint16_t>(tr));
      auto it = tiles_.find(key);
      if (it == tiles_.end()) {
        if (allUnknown(cells)) continue;
        it = tiles_.emplace(key, Tile{}).first;
      } else if (it->second.revision > 0 && (it->second.due ? *it->second.due : it->second.cells) == cells) {
        continue;
      } else if (it->second.revision > 0 && it->second.cells == cells) {
        it->second.due.reset();  // changed back before its interval was up
        continue;
      }
      it->second.due = cells;
    }
  commitDue(now);
}

void GridTileSender::commitDue(double now) {
  for (auto &[key, t] : tiles_)
    if (t.due && now - t.changedAt >= options_.minChangeInterval) {
      t.cells = *t.due;
      t.due.reset();
      t.revision = nextRevision_++;
      t.changedAt = now;
      t.sends = 0;
      ++counters_.tilesChanged;
    }
}

GridTile GridTileSender::packetOf(uint16_t col, uint16_t row, const Tile &t) const {
  GridTile p;
  p.revision = t.revision;
  p.origin = frame_;
  p.resolution = resolution_;
  p.tileCol = col;
  p.tileRow = row;
  std::tie(p.encoding, p.cells) = encodeTileCells(t.cells);
  return p;
}

std::vector<GridTile> GridTileSender::packetsToSend(double now) {
  const double cap = options_.bytesPerSecond * options_.burstSeconds;
  tokens_ = tokensAt_ < 0.0 ? cap : std::min(cap, tokens_ + std::max(0.0, now - tokensAt_) * options_.bytesPerSecond);
  tokensAt_ = now;
  commitDue(now);
  std::vector<std::pair<uint16_t, uint16_t>> ready;
  for (const auto &[key, t] : tiles_) {
    if (t.revision == 0 || t.acked >= t.revision) continue;
    const double wait =
        t.sends == 0 ? 0.0 : std::min(options_.maxResendTimeout, options_.resendTimeout * std::pow(2.0, t.sends - 1));
    if (now - t.lastSent >= wait) ready.push_back(key);
  }
  // The longest waiting first: a tile never sent, then the oldest send.
  std::stable_sort(ready.begin(), ready.end(),
                   [this](const auto &a, const auto &b) { return tiles_.at(a).lastSent < tiles_.at(b).lastSent; });
  std::vector<GridTile> out;
  for (std::size_t i = 0; i < ready.size(); ++i) {
    Tile &t = tiles_.at(ready[i]);
    GridTile p = packetOf(ready[i].first, ready[i].second, t);
    const auto bytes = static_cast<double>(payloadBytes(p));
    if (tokens_ < bytes) {
      counters_.deferred += ready.size() - i;
      break;
    }
    tokens_ -= bytes;
    counters_.payloadBytes += payloadBytes(p);
    ++(t.sends == 0 ? counters_.tilesSent : counters_.tilesResent);
    ++t.sends;
    t.lastSent = now;
    out.push_back(std::move(p));
  }
  return out;
}

void GridTileSender::onAck(const GridAck &ack) {
  for (const GridAck::Tile &a : ack.tiles) {
    const auto it = tiles_.find({a.tileCol, a.tileRow});
    if (it == tiles_.end()) continue;
    Tile &t = it->second;
    ++counters_.acks;
    if (a.revision < t.revision) ++counters_.staleAcks;
    t.acked = std::max(t.acked, std::min(a.revision, t.revision));
  }
}

void GridTileSender::resendAll() {
  ++counters_.resets;
  for (auto &[key, t] : tiles_) {
    t.acked = 0;
    t.sends = 0;
    t.lastSent = -1e9;
  }
}

std::size_t GridTileSender::pendingTiles() const {
  return static_cast<std::size_t>(
      std::count_if(tiles_.begin(), tiles_.end(), [](const auto &kv) { return kv.second.acked < kv.second.revision; }));
}

// ---- receiver ----

std::optional<GridAck::Tile> GridTileReceiver::accept(const GridTile &tile, std::string *error) {
  ++counters_.tiles;
  auto refuse = [&](std::string why, uint64_t &counter) -> std::optional<GridAck::Tile> {
    ++counter;
    if (error) *error = std::move(why);
    return std::nullopt;
  };
  if (!(tile.resolution > 0.0) || !tile.origin.allFinite())
    return refuse("grid tile with a cell of " + std::to_string(tile.resolution) + " m", counters_.undecodable);
  if (tile.tileCol > kMaxGridTileIndex || tile.tileRow > kMaxGridTileIndex)
    return refuse("grid tile " + std::to_string(tile.tileCol) + "," + std::to_string(tile.tileRow) + " is beyond tile " +
                      std::to_string(kMaxGridTileIndex),
                  counters_.undecodable);
  TileCells cells;
  if (std::string why = decodeTileCells(tile.encoding, tile.cells, cells); !why.empty())
    return refuse("grid tile: " + why, counters_.undecodable);
  if (!tiles_.empty() && !sameFrame(tile.origin, tile.resolution, frame_, resolution_)) {
    // The coordinator's grid changed its geometry: its newer tiles replace the old grid,
    // a late tile of the old geometry changes nothing.
    if (tile.revision <= newest_) return refuse("grid tile of a grid replaced since", counters_.staleGeometry);
    tiles_.clear();
    ++counters_.geometryResets;
  }
  const auto key = std::make_pair(tile.tileCol, tile.tileRow);
  if (!tiles_.count(key) && !tiles_.empty()) {
    const auto [c0, c1, r0, r1] = tileBox(key);
    const std::size_t cellsInBox = std::size_t(c1 - c0 + 1) * std::size_t(r1 - r0 + 1) * kTileArea;
    if (cellsInBox > kMaxGridCells)
      return refuse("grid tile " + std::to_string(tile.tileCol) + "," + std::to_string(tile.tileRow) + " would make the grid " +
                        std::to_string(cellsInBox) + " cells",
                    counters_.undecodable);
  }
  if (tiles_.empty()) {
    frame_ = tile.origin;
    resolution_ = tile.resolution;
  }
  Held &held = tiles_[key];
  if (tile.revision <= held.revision) {
    ++counters_.stale;
    return GridAck::Tile{tile.tileCol, tile.tileRow, held.revision};
  }
  held.revision = tile.revision;
  held.cells = cells;
  newest_ = std::max(newest_, tile.revision);
  ++changes_;
  ++counters_.applied;
  return GridAck::Tile{tile.tileCol, tile.tileRow, held.revision};
}

void GridTileReceiver::reset() {
  tiles_.clear();
  newest_ = 0;
  ++changes_;
}

std::array<uint16_t, 4> GridTileReceiver::tileBox(std::pair<uint16_t, uint16_t> with) const {
  uint16_t c0 = with.first, c1 = with.first, r0 = with.second, r1 = with.second;
  for (const auto &[k, held] : tiles_) {
    c0 = std::min(c0, k.first), c1 = std::max(c1, k.first);
    r0 = std::min(r0, k.second), r1 = std::max(r1, k.second);
  }
  return {c0, c1, r0, r1};
}

maps::OccupancyGrid GridTileReceiver::grid() const {
  if (tiles_.empty()) return {};
  const auto [c0, c1, r0, r1] = tileBox(tiles_.begin()->first);
  const int cols = (c1 - c0 + 1) * kGridTileCells, rows = (r1 - r0 + 1) * kGridTileCells;
  maps::OccupancyGrid out(cols, rows, resolution_, resolution_,
                          {c0 * kGridTileCells * resolution_, r0 * kGridTileCells * resolution_});
  for (const auto &[k, held] : tiles_)
    for (int r = 0; r < kGridTileCells; ++r)
      for (int c = 0; c < kGridTileCells; ++c)
        out.set((k.first - c0) * kGridTileCells + c, (k.second - r0) * kGridTileCells + r, held.cells[r * kGridTileCells + c]);
  return out;
}

}  // namespace cairn::center
