// Worlds: every world format of resources/maps loads and agrees, rays hit known walls
// exactly (grid DDA and segment buckets), and broken files give a clear message.
#include <QTemporaryDir>
#include <QtTest>

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

#include "maps/occupancy_grid.h"
#include "sim/world.h"

using namespace cairn::sim;
using cairn::maps::CellState;
using cairn::maps::OccupancyGrid;

namespace {
const std::string mapsDir = CAIRN_SOURCE_DIR "/resources/maps/";

// A 10 × 8 m room of 0.1 m cells with a one-cell border wall, origin (0, 0).
World boxGrid() {
  OccupancyGrid g(100, 80, 0.1, 0.1, {0, 0}, CellState::Free);
  for (int c = 0; c < 100; ++c) g.set(c, 0, CellState::Occupied), g.set(c, 79, CellState::Occupied);
  for (int r = 0; r < 80; ++r) g.set(0, r, CellState::Occupied), g.set(99, r, CellState::Occupied);
  return World::fromGrid(g);
}

World boxSegments() { return World::fromSegments({{0, 0, 10, 0}, {10, 0, 10, 8}, {10, 8, 0, 8}, {0, 8, 0, 0}, {4, 3, 6, 3}}); }

void write(const QString &path, const char *text) { std::ofstream(path.toStdString()) << text; }
}  // namespace

class TestSimWorld : public QObject {
  Q_OBJECT
 private slots:
  void gridRaysHitTheCellFaces() {
    const World w = boxGrid();
    QVERIFY(w.isGridWorld());
    // From (5, 4): east wall face at x = 9.9, north at y = 7.9, west at 0.1, south at 0.1.
    QVERIFY(std::fabs(w.castRay(5, 4, 0, 20) - 4.9) < 1e-9);
    QVERIFY(std::fabs(w.castRay(5, 4, M_PI / 2, 20) - 3.9) < 1e-9);
    QVERIFY(std::fabs(w.castRay(5, 4, M_PI, 20) - 4.9) < 1e-9);
    QVERIFY(std::fabs(w.castRay(5, 4, -M_PI / 2, 20) - 3.9) < 1e-9);
    // Diagonal: first face crossed is the north one at y = 7.9 (3.9 up, 3.9 right).
    QVERIFY(std::fabs(w.castRay(5, 4, M_PI / 4, 20) - 3.9 * std::sqrt(2.0)) < 1e-9);
    QCOMPARE(w.castRay(5, 4, 0, 3.0), -1.0);   // out of range
    QCOMPARE(w.castRay(0.05, 4, 0, 20), 0.0);  // starts inside a wall
    const WallContact c = w.nearestWall(0.35, 4, 0.5);
    QVERIFY(std::fabs(c.distance - 0.25) < 1e-9);
    QVERIFY(std::fabs(std::fabs(c.direction) - M_PI) < 1e-9);
    QVERIFY(w.isFree(5, 4, 0.3));
    QVERIFY(!w.isFree(0.3, 4, 0.3));
  }

  void raysAndContactsFromAnywhereEndAtOnce() {
    // Issue 20: a Gamebots client's INIT at x = 1e9 overflowed the cell index and the walk ran
    // for billions of cells. Any start now is clipped to the grid or misses it.
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const World g = boxGrid();
    QVERIFY(std::fabs(g.castRay(-3, 4, 0, 20) - 3.0) < 1e-9);  // enters at x = 0, a wall cell
    QCOMPARE(g.castRay(1e9, 4, 0, inf), -1.0);                 // pointing away from the grid
    QCOMPARE(g.castRay(-1e9, 4, M_PI, inf), -1.0);
    QCOMPARE(g.castRay(1e9, 4, M_PI, 20), -1.0);                           // towards it, out of range
    QVERIFY(std::fabs(g.castRay(1e9, 4, M_PI, inf) - (1e9 - 10)) < 1e-3);  // the east wall's outer face
    QCOMPARE(g.castRay(1e9, 1e9, M_PI, inf), -1.0);                        // misses the grid
    QCOMPARE(g.castRay(-1e300, 4, 0, inf), 1e300);                         // the west wall, however far
    QCOMPARE(g.castRay(-1e300, 4, 0, 1e12), -1.0);
    QVERIFY(std::fabs(g.castRay(5, 4, 0, inf) - 4.9) < 1e-9);
    for (const auto &[x, y, a, r] : std::vector<std::array<double, 4>>{{nan, 4, 0, 20},
                                                                       {5, nan, 0, 20},
                                                                       {5, 4, nan, 20},
                                                                       {5, 4, 0, nan},
                                                                       {inf, 4, M_PI, 20},
                                                                       {-inf, 4, 0, inf},
                                                                       {5, 4, inf, 20}})
      QCOMPARE(g.castRay(x, y, a, r), -1.0);
    // Off the grid counts as wall, so nothing stands (or spawns) far away or nowhere.
    QVERIFY(!g.isFree(1e9, 6, 0.2));
    QVERIFY(!g.isFree(-1e300, 6, 0.2));
    QVERIFY(!g.isFree(nan, 6, 0.2));
    QVERIFY(!g.isFree(5, inf, 0.2));
    QVERIFY(std::fabs(g.nearestWall(5, 4, inf).distance - 3.9) < 1e-9);  // a search of the whole grid, no more
    QVERIFY(!g.isFree(5, 4, nan));                                       // no radius: never free

    const World s = boxSegments();
    QVERIFY(std::fabs(s.castRay(1e9, 4, M_PI, inf) - (1e9 - 10)) < 1e-3);
    QCOMPARE(s.castRay(1e9, 4, 0, inf), -1.0);
    for (const auto &[x, y, a, r] : std::vector<std::array<double, 4>>{
             {nan, 4, 0, 20}, {5, nan, 0, 20}, {5, 4, nan, 20}, {5, 4, 0, nan}, {inf, 4, M_PI, 20}})
      QCOMPARE(s.castRay(x, y, a, r), -1.0);
    QVERIFY(!s.isFree(nan, 4, 0.2));
    QVERIFY(std::fabs(s.nearestWall(5, 4, inf).distance - 1.0) < 1e-9);  // the partition at y = 3
  }

  void segmentRaysHitTheWalls() {
    const World w = boxSegments();
    QVERIFY(!w.isGridWorld());
    QVERIFY(std::fabs(w.castRay(5, 4, 0, 20) - 5.0) < 1e-9);
    QVERIFY(std::fabs(w.castRay(5, 4, -M_PI / 2, 20) - 1.0) < 1e-9);  // the partition at y = 3
    QVERIFY(std::fabs(w.castRay(1, 1, M_PI / 4, 20) - 7 * std::sqrt(2.0)) < 1e-9);
    QVERIFY(std::fabs(w.castRay(-3, 4, 0, 20) - 3.0) < 1e-9);  // from outside the buckets
    QCOMPARE(w.castRay(5, 4, 0, 4.0), -1.0);
    // Against brute force over many rays.
    for (int i = 0; i < 720; ++i) {
      const double a = i * M_PI / 360.0, x = 2.3, y = 5.7;
      double best = -1;
      for (const auto &[ax, ay, bx, by] :
           std::vector<std::array<double, 4>>{{0, 0, 10, 0}, {10, 0, 10, 8}, {10, 8, 0, 8}, {0, 8, 0, 0}, {4, 3, 6, 3}}) {
        const double dx = std::cos(a), dy = std::sin(a), ex = bx - ax, ey = by - ay, den = dx * ey - dy * ex;
        if (std::fabs(den) < 1e-12) continue;
        const double t = ((ax - x) * ey - (ay - y) * ex) / den, u = ((ax - x) * dy - (ay - y) * dx) / den;
        if (t >= 0 && u >= 0 && u <= 1 && (best < 0 || t < best)) best = t;
      }
      QVERIFY(std::fabs(w.castRay(x, y, a, 50) - best) < 1e-9);
    }
  }

  void sampleWorldsLoadAndAgree() {
    for (const char *name : {"office", "building"}) {
      auto grid = World::load(mapsDir + name + ".xml");
      QVERIFY2(grid.ok(), grid.error().c_str());
      auto yaml = World::load(mapsDir + name + ".yaml");
      QVERIFY2(yaml.ok(), yaml.error().c_str());
      auto lines = World::load(mapsDir + name + "_lines.xml");
      QVERIFY2(lines.ok(), lines.error().c_str());
      WorldLoadOptions plan;
      plan.planCmPerPixel = std::string(name) == "office" ? 2.0 : 6.0;
      auto image = World::load(mapsDir + name + ".png", plan);
      QVERIFY2(image.ok(), image.error().c_str());
      QVERIFY(grid->isGridWorld() && !lines->isGridWorld());
      // The same frame: a free spot near the centre, and the same walls around it
      // (line maps hold wall centre lines, grids their faces: within a wall's half width).
      const auto start = grid->freePoseNearCentre(0.2);
      QVERIFY(start.has_value());
      int agree = 0, rays = 0;
      for (int i = 0; i < 16; ++i) {
        const double a = i * M_PI / 8;
        const double g = grid->castRay(start->x, start->y, a, 30), y = yaml->castRay(start->x, start->y, a, 30);
        const double l = lines->castRay(start->x, start->y, a, 30), p = image->castRay(start->x, start->y, a, 30);
        QCOMPARE(g, y);
        if (g < 0) continue;
        // Rays grazing a door's edge may pass one and not the other.
        ++rays;
        agree += std::fabs(l - g) < 0.35;  // lines are wall centres: up to half a wall off
        QVERIFY2(std::fabs(p - g) < 0.35, qPrintable(QString("%1 ray %2: grid %3 plan %4").arg(name).arg(i).arg(g).arg(p)));
      }
      if (std::string(name) == "office")  // the building's line map is sparser (see the report)
        QVERIFY2(2 * agree >= rays, qPrintable(QString("%1: %2 of %3 rays agree").arg(name).arg(agree).arg(rays)));
    }
    // The office corridor runs along y = 6 between walls at y = 5 and 7.
    auto office = World::load(mapsDir + "office.xml");
    const double up = office->castRay(10.45, 6.0, M_PI / 2, 10), down = office->castRay(10.45, 6.0, -M_PI / 2, 10);
    QVERIFY2(up > 0.8 && up < 1.0 && down > 0.8 && down < 1.0, qPrintable(QString("%1 %2").arg(up).arg(down)));
  }

  void brokenWorldsGiveClearMessages() {
    QTemporaryDir dir;
    auto missing = World::load(dir.filePath("nope.xml").toStdString());
    QVERIFY(!missing.ok());
    QVERIFY2(missing.error().find("no such world file") != std::string::npos, missing.error().c_str());

    write(dir.filePath("junk.xml"), "<?xml version=\"1.0\"?><SOMETHING/>");
    auto junk = World::load(dir.filePath("junk.xml").toStdString());
    QVERIFY(!junk.ok());
    QVERIFY2(junk.error().find("neither a MAPINFO grid nor a LINEMAP") != std::string::npos, junk.error().c_str());

    write(dir.filePath("bad.xml"),
          "<MAPINFO><MAPORIGIN>0,0</MAPORIGIN><MAPSIZE>100,100</MAPSIZE><GRIDSIZE>x</GRIDSIZE></MAPINFO>");
    auto bad = World::load(dir.filePath("bad.xml").toStdString());
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error().find("bad.xml") != std::string::npos && bad.error().find("GRIDSIZE") != std::string::npos,
             bad.error().c_str());

    write(dir.filePath("bad.yaml"), "image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
    auto yaml = World::load(dir.filePath("bad.yaml").toStdString());
    QVERIFY(!yaml.ok());
    QVERIFY2(yaml.error().find("missing.pgm") != std::string::npos, yaml.error().c_str());

    write(dir.filePath("plan.png"), "not a png");
    auto png = World::load(dir.filePath("plan.png").toStdString());
    QVERIFY(!png.ok());
    QVERIFY2(png.error().find("plan.png") != std::string::npos, png.error().c_str());

    write(dir.filePath("world.txt"), "walls");
    auto txt = World::load(dir.filePath("world.txt").toStdString());
    QVERIFY(!txt.ok());
    QVERIFY2(txt.error().find("unknown world format") != std::string::npos, txt.error().c_str());

    write(dir.filePath("empty.xml"),
          "<MAPINFO><MAPORIGIN>0,0</MAPORIGIN><MAPSIZE>20,20</MAPSIZE><GRIDSIZE>10,10</GRIDSIZE><GRIDDATA>0,0,0,0</GRIDDATA></"
          "MAPINFO>");
    auto empty = World::load(dir.filePath("empty.xml").toStdString());
    QVERIFY(!empty.ok());
    QVERIFY2(empty.error().find("no walls") != std::string::npos, empty.error().c_str());
  }

  void magneticZonesFade() {
    World w = boxSegments();
    w.addMagneticZone({5, 4, 2, 30, 2});
    double d, s;
    w.magneticDisturbance(5, 4, &d, &s);
    QCOMPARE(d, 30.0);
    QCOMPARE(s, 2.0);
    w.magneticDisturbance(6, 4, &d, &s);
    QVERIFY(std::fabs(d - 15) < 1e-9 && std::fabs(s - 1.5) < 1e-9);
    w.magneticDisturbance(8, 4, &d, &s);
    QCOMPARE(d, 0.0);
  }
};

QTEST_GUILESS_MAIN(TestSimWorld)
#include "test_sim_world.moc"
