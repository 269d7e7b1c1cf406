// The occupancy grid from a coordinator to the center in tiles (grid_transfer.h): the tile
// encodings, the coarsening to the center's cells, and the transfer through a channel that
// loses, duplicates and reorders — the center ends with the coordinator's grid, tile for
// tile, never takes an old revision over a new one, and the byte budget holds.
#include "center/grid_transfer.h"

#include <QTest>

#include <algorithm>
#include <deque>
#include <random>

using namespace cairn;
using namespace cairn::center;
using maps::CellState;

namespace {

/// A room of 6.4 × 4.8 m at 5 cm cells: walls round it, free inside where `seen` says.
maps::OccupancyGrid room(double seenUpToX) {
  maps::OccupancyGrid g(128, 96, 0.05, 0.05, {-1.0, -2.0});
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const maps::WorldPoint p = g.cellCentre({c, r});
      if (p.x > seenUpToX) continue;
      const bool wall = c < 2 || r < 2 || c >= g.cols() - 2 || r >= g.rows() - 2;
      g.set(c, r, wall ? CellState::Occupied : CellState::Free);
    }
  return g;
}

/// What the center should hold: the sender's coarse grid, cut into whole tiles.
CellState expectedAt(const maps::OccupancyGrid &coarse, int col, int row) {
  return coarse.contains({col, row}) ? coarse.at(col, row) : CellState::Unknown;
}

void compareHeld(const GridTileReceiver &rx, const maps::OccupancyGrid &coarse) {
  const maps::OccupancyGrid held = rx.grid();
  QVERIFY(!held.empty());
  QCOMPARE(held.cellWidth(), coarse.cellWidth());
  const int c0 = int(std::lround(held.origin().x / held.cellWidth())), r0 = int(std::lround(held.origin().y / held.cellWidth()));
  int known = 0;
  for (int r = 0; r < held.rows(); ++r)
    for (int c = 0; c < held.cols(); ++c) {
      QCOMPARE(int(held.at(c, r)), int(expectedAt(coarse, c0 + c, r0 + r)));
      known += held.at(c, r) != CellState::Unknown;
    }
  QCOMPARE(std::size_t(known), coarse.cellCount() - coarse.count(CellState::Unknown));
}

}  // namespace

class TestGridTransfer : public QObject {
  Q_OBJECT
 private slots:
  void tilesEncodeAndDecodeBack() {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
      TileCells cells;
      // From uniform (no runs) to one state (one run in four bytes).
      const int runLength = 1 + trial % 80;
      CellState s = CellState::Unknown;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (i % runLength == 0) s = static_cast<CellState>(int(rng() % 3) - 1);
        cells[i] = s;
      }
      const auto [encoding, bytes] = encodeTileCells(cells);
      QVERIFY(bytes.size() <= 64);
      if (runLength >= 8) QCOMPARE(encoding, GridTileEncoding::Runs);
      TileCells back;
      QCOMPARE(QString::fromStdString(decodeTileCells(encoding, bytes, back)), QString());
      QVERIFY(back == cells);
    }
  }

  void brokenTileBytesAreRefused() {
    TileCells out;
    QVERIFY(!decodeTileCells(GridTileEncoding::Packed, std::vector<uint8_t>(63, 0), out).empty());
    QVERIFY(!decodeTileCells(GridTileEncoding::Packed, std::vector<uint8_t>(64, 0xFF), out).empty());  // state 3
    QVERIFY(!decodeTileCells(GridTileEncoding::Runs, {0x3F, 0x3F, 0x3F}, out).empty());                // 192 cells
    QVERIFY(!decodeTileCells(GridTileEncoding::Runs, {0x3F, 0x3F, 0x3F, 0x3F, 0x00}, out).empty());    // 257 cells
    QVERIFY(!decodeTileCells(GridTileEncoding::Runs, {0xFF, 0x3F, 0x3F, 0x3F}, out).empty());          // state 3
    QVERIFY(decodeTileCells(GridTileEncoding::Runs, {0x3F, 0x7F, 0xBF, 0x3F}, out).empty());
    QCOMPARE(int(out[64]), int(CellState::Free));
    QCOMPARE(int(out[128]), int(CellState::Occupied));
  }

  void coarseningKeepsWallsAndNeedsHalfTheCellsSeen() {
    maps::OccupancyGrid g(4, 2, 0.05, 0.05);
    g.set(0, 0, CellState::Occupied);  // one wall cell among three free ones: occupied
    g.set(1, 0, CellState::Free);
    g.set(0, 1, CellState::Free);
    g.set(1, 1, CellState::Free);
    g.set(2, 0, CellState::Free);  // two free, two unknown: free
    g.set(3, 0, CellState::Free);
    g.set(2, 1, CellState::Unknown);
    const maps::OccupancyGrid one = coarsenGrid(g, 2);
    QCOMPARE(one.cols(), 2);
    QCOMPARE(one.rows(), 1);
    QCOMPARE(one.cellWidth(), 0.1);
    QCOMPARE(int(one.at(0, 0)), int(CellState::Occupied));
    QCOMPARE(int(one.at(1, 0)), int(CellState::Free));
    g.set(3, 0, CellState::Unknown);  // one free of four: unknown
    QCOMPARE(int(coarsenGrid(g, 2).at(1, 0)), int(CellState::Unknown));
  }

  void theCenterEndsWithTheGridThroughALossyChannel() {
    for (const uint32_t seed : {1u, 2u, 3u}) {
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      GridTransferOptions o;
      o.bytesPerSecond = 4000;
      GridTileSender tx(o);
      GridTileReceiver rx;
      std::deque<GridTile> toCenter;
      std::deque<GridAck> toCoordinator;
      double seenUpTo = 0.0;
      for (int step = 0; step < 600; ++step) {
        const double t = step * 0.1;
        seenUpTo = std::min(5.5, 0.5 + t * 0.2);  // the robots see more of the room as they go
        if (step % 10 == 0) tx.setGrid(room(seenUpTo), Eigen::Vector3d(0.3, -0.2, 0.1), t);
        for (GridTile &p : tx.packetsToSend(t)) {
          if (u(rng) < 0.2) continue;                                                                       // lost
          if (u(rng) < 0.2) toCenter.push_back(p);                                                          // duplicated
          toCenter.insert(toCenter.begin() + std::ptrdiff_t(rng() % (toCenter.size() + 1)), std::move(p));  // reordered
        }
        GridAck ack;
        while (!toCenter.empty()) {
          if (auto a = rx.accept(toCenter.front())) ack.tiles.push_back(*a);
          toCenter.pop_front();
        }
        if (!ack.tiles.empty() && u(rng) >= 0.2) toCoordinator.push_back(ack);
        while (!toCoordinator.empty()) {
          tx.onAck(toCoordinator.front());
          toCoordinator.pop_front();
        }
      }
      QCOMPARE(tx.pendingTiles(), std::size_t{0});
      QVERIFY(rx.counters().stale > 0);  // the duplicates were taken once
      compareHeld(rx, coarsenGrid(room(seenUpTo), 2));
      // The grid's frame: the cell (0,0) corner of the room, in the coordinator's frame.
      const Eigen::Vector3d expected = Eigen::Vector3d(0.3 + std::cos(0.1) * -1.0 - std::sin(0.1) * -2.0,
                                                       -0.2 + std::sin(0.1) * -1.0 + std::cos(0.1) * -2.0, 0.1);
      QVERIFY((rx.frame() - expected).norm() < 1e-9);
    }
  }

  void anOlderRevisionNeverReplacesANewerOne() {
    GridTileSender tx({.minChangeInterval = 0.0});
    tx.setGrid(room(1.0), Eigen::Vector3d::Zero(), 0.0);
    const std::vector<GridTile> first = tx.packetsToSend(0.0);
    tx.setGrid(room(6.0), Eigen::Vector3d::Zero(), 1.0);
    const std::vector<GridTile> second = tx.packetsToSend(10.0);
    GridTileReceiver rx;
    for (const GridTile &p : second) QVERIFY(rx.accept(p));
    const maps::OccupancyGrid now = rx.grid();
    int stale = 0;
    for (const GridTile &p : first) {
      const auto a = rx.accept(p);  // arrives late
      QVERIFY(a);
      stale += a->revision > p.revision;
    }
    QVERIFY(stale > 0);
    QVERIFY(rx.grid() == now);
  }

  void tilesThatKeepChangingWaitTheirInterval() {
    GridTileSender tx({.minChangeInterval = 2.0});
    tx.setGrid(room(1.0), Eigen::Vector3d::Zero(), 0.0);
    const uint64_t first = tx.counters().tilesChanged;
    QVERIFY(first > 0);
    tx.setGrid(room(1.2), Eigen::Vector3d::Zero(), 0.5);
    QCOMPARE(tx.counters().tilesChanged, first);  // held back
    tx.packetsToSend(2.5);
    QVERIFY(tx.counters().tilesChanged > first);  // now made
  }

  void theByteBudgetHolds() {
    GridTransferOptions o;
    o.bytesPerSecond = 500;
    o.burstSeconds = 1.0;
    GridTileSender tx(o);
    // 400 tiles of speckle (packed, 85 bytes each): 34 kB, far beyond 10 s at 500 B/s.
    maps::OccupancyGrid speckle(320, 320, 0.1, 0.1);
    std::mt19937 rng(3);
    for (auto &c : speckle.cells()) c = static_cast<CellState>(int(rng() % 3) - 1);
    tx.setGrid(speckle, Eigen::Vector3d::Zero(), 0.0);
    QCOMPARE(tx.tiles(), std::size_t{400});
    std::size_t bytes = 0;
    for (int step = 0; step <= 100; ++step)
      for (const GridTile &p : tx.packetsToSend(step * 0.1)) bytes += 21 + p.cells.size();
    QVERIFY2(bytes <= 500 * 10 + 500, qPrintable(QString::number(bytes)));  // 10 s at 500 B/s plus the burst
    QVERIFY(tx.counters().deferred > 0);
    QCOMPARE(tx.counters().payloadBytes, uint64_t(bytes));
  }

  void aNewCenterGetsEveryTileAgain() {
    GridTileSender tx;
    tx.setGrid(room(6.0), Eigen::Vector3d::Zero(), 0.0);
    GridTileReceiver rx;
    GridAck ack;
    for (const GridTile &p : tx.packetsToSend(0.0)) ack.tiles.push_back(*rx.accept(p));
    tx.onAck(ack);
    QCOMPARE(tx.pendingTiles(), std::size_t{0});
    tx.resendAll();
    QCOMPARE(tx.pendingTiles(), tx.tiles());
    GridTileReceiver restarted;
    for (const GridTile &p : tx.packetsToSend(0.1)) QVERIFY(restarted.accept(p));
    QVERIFY(restarted.grid() == rx.grid());
  }

  void aNewGeometryReplacesTheOldGrid() {
    GridTileSender tx;
    GridTileReceiver rx;
    tx.setGrid(room(6.0), Eigen::Vector3d::Zero(), 0.0);
    const std::vector<GridTile> old = tx.packetsToSend(0.0);
    tx.setGrid(room(6.0), Eigen::Vector3d(5.0, 0.0, 0.0), 1.0);  // the grid moved
    for (const GridTile &p : tx.packetsToSend(1.0)) QVERIFY(rx.accept(p));
    std::string why;
    QVERIFY(!rx.accept(old.front(), &why));
    QVERIFY(!why.empty());
    QCOMPARE(rx.frame().x(), 4.0);  // 5 m + the room's −1 m corner
  }

  void hostileTilesAreRefusedWithAReason() {
    GridTileReceiver rx;
    GridTile t;
    t.revision = 1;
    t.encoding = GridTileEncoding::Runs;
    t.cells = {0x3F, 0x3F, 0x3F, 0x3F};
    std::string why;
    t.resolution = 0.0;
    QVERIFY(!rx.accept(t, &why) && !why.empty());
    t.resolution = 0.1;
    t.tileCol = kMaxGridTileIndex + 1;
    QVERIFY(!rx.accept(t, &why) && why.find("beyond") != std::string::npos);
    t.tileCol = 0;
    QVERIFY(rx.accept(t));
    // Two far corners would make a box of 1024² tiles: refused, nothing allocated.
    t.tileCol = t.tileRow = kMaxGridTileIndex;
    t.revision = 2;
    QVERIFY(!rx.accept(t, &why) && why.find("cells") != std::string::npos);
    QCOMPARE(rx.tileCount(), std::size_t{1});
  }
};

QTEST_GUILESS_MAIN(TestGridTransfer)
#include "test_grid_transfer.moc"
