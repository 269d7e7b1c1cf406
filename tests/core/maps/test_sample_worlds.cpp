// The shipped worlds in resources/maps/ load in every format, agree with each other,
// have no duplicate lines, and can be driven across.
#include "maps/automatic_grid.h"
#include "maps/line_map_format.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "maps/plan_image.h"
#include "maps/world_path_planner.h"

#include <QtTest>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>
#include <limits>

using namespace cairn::maps;

namespace {

std::string resource(const std::string &name) { return std::string(CAIRN_SOURCE_DIR) + "/resources/maps/" + name; }

struct World {
  const char *name;
  double cmPerPixel, cellCm;
  WorldPoint from, to;  // two rooms far apart, metres
  std::size_t minLines;
};

const World kWorlds[] = {
    {"office", 2.0, 10.0, {2.0, 10.0}, {14.0, 1.2}, 25},
    {"building", 6.0, 20.0, {10.5, 37.0}, {46.5, 2.8}, 50},
};

double pointToSegment(WorldPoint p, WorldPoint a, WorldPoint b) {
  const double ax = b.x - a.x, ay = b.y - a.y, l2 = ax * ax + ay * ay;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * ax + (p.y - a.y) * ay) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - a.x - t * ax, p.y - a.y - t * ay);
}

// Shortest distance between the segments pq and ab (0 when they cross).
double segmentToSegment(WorldPoint p, WorldPoint q, WorldPoint a, WorldPoint b) {
  auto side = [](WorldPoint o, WorldPoint u, WorldPoint v) { return (u.x - o.x) * (v.y - o.y) - (u.y - o.y) * (v.x - o.x); };
  if (side(a, b, p) * side(a, b, q) < 0 && side(p, q, a) * side(p, q, b) < 0) return 0.0;
  return std::min({pointToSegment(p, a, b), pointToSegment(q, a, b), pointToSegment(a, p, q), pointToSegment(b, p, q)});
}

}  // namespace

class TestSampleWorlds : public QObject {
  Q_OBJECT
 private slots:
  void worldsLoadAndAgree_data() {
    QTest::addColumn<int>("index");
    for (int i = 0; i < 2; ++i) QTest::newRow(kWorlds[i].name) << i;
  }
  void worldsLoadAndAgree() {
    QFETCH(int, index);
    const World &w = kWorlds[index];
    const std::string base = w.name;
    const auto plan = loadPlanImage(resource(base + ".png"));
    QVERIFY2(plan.ok(), plan.error().c_str());
    QVERIFY(plan->cols <= 1000 && plan->rows <= 1000);

    const auto xml = readMapInfoFile(resource(base + ".xml"));
    QVERIFY2(xml.ok(), xml.error().c_str());
    AutomaticGridOptions o;
    o.cellWidthCm = o.cellHeightCm = w.cellCm;
    o.cmPerPixel = w.cmPerPixel;
    o.freePercent = 90;
    o.unknownPercent = 40;
    QVERIFY(xml->sameAs(automaticGridFromPlan(plan.value(), o).value()));
    const auto yaml = readMapServerYaml(resource(base + ".yaml"));
    QVERIFY2(yaml.ok(), yaml.error().c_str());
    QVERIFY(yaml->grid.sameAs(xml.value(), 1e-9) ||
            (yaml->grid.cells() == xml->cells() && std::abs(yaml->grid.cellWidth() - xml->cellWidth()) < 1e-12));

    const auto lines = readLineMapFile(resource(base + "_lines.xml"));
    QVERIFY2(lines.ok(), lines.error().c_str());
    QCOMPARE(lines->imageWidth(), plan->cols);
    QCOMPARE(lines->cmPerPixel(), w.cmPerPixel);
    QVERIFY(lines->segments().size() >= w.minLines);
    // No duplicates: no two segments parallel within 1°, within 2 px, and overlapping.
    const auto &s = lines->segments();
    const double px = w.cmPerPixel / 100.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = i + 1; j < s.size(); ++j) {
        double dTheta = std::abs(std::remainder(s[i].theta - s[j].theta, M_PI));
        if (dTheta > 1.0 * M_PI / 180.0) continue;
        if (std::abs(s[i].signedDistance(s[j].start)) > 2 * px || std::abs(s[i].signedDistance(s[j].end)) > 2 * px) continue;
        const double dx = std::cos(s[i].theta + M_PI / 2), dy = std::sin(s[i].theta + M_PI / 2);
        auto along = [&](WorldPoint p) { return p.x * dx + p.y * dy; };
        const double a0 = std::min(along(s[i].start), along(s[i].end)), a1 = std::max(along(s[i].start), along(s[i].end));
        const double b0 = std::min(along(s[j].start), along(s[j].end)), b1 = std::max(along(s[j].start), along(s[j].end));
        QVERIFY2(std::min(a1, b1) - std::max(a0, b0) < 0,
                 qPrintable(QString("%1: segments %2 and %3 duplicate each other").arg(w.name).arg(i).arg(j)));
      }
    }

    PlanningGridOptions robot;
    robot.robotRadiusMetres = 0.25;
    WorldPathPlanner planner(xml.value(), robot);
    const auto path = planner.plan(w.from, {w.to});
    QVERIFY2(path.ok(), path.error().c_str());
    QVERIFY(path->lengthMetres > std::hypot(w.to.x - w.from.x, w.to.y - w.from.y));
  }

  // The waypoint controller drives straight from the start to each waypoint in turn, so
  // every leg of a shipped scenario's tours must keep the robot's body (radius 0.2 m,
  // firmware/host/sim_body.c) clear of the true walls; a leg through a wall stops the
  // robot at it for the rest of the run (building-4's robots 1 and 2 did, tours unfinished).
  void scenarioToursStayClearOfWalls() {
    const QDir dir(QStringLiteral(CAIRN_SOURCE_DIR "/resources/scenarios"));
    const QStringList files = dir.entryList({QStringLiteral("*.json")}, QDir::Files);
    QVERIFY(files.size() >= 2);
    for (const QString &file : files) {
      QFile f(dir.filePath(file));
      QVERIFY(f.open(QIODevice::ReadOnly));
      const QJsonObject scenario = QJsonDocument::fromJson(f.readAll()).object();
      const QString walls = scenario.value(QStringLiteral("walls")).toString(scenario.value(QStringLiteral("world")).toString());
      const auto lines = readLineMapFile(dir.filePath(walls).toStdString());
      QVERIFY2(lines.ok(), lines.error().c_str());
      const auto [ox, oy] = lines->cornerFrameOffset();
      for (const QJsonValue &robotValue : scenario.value(QStringLiteral("robots")).toArray()) {
        const QJsonObject robot = robotValue.toObject();
        const QJsonArray start = robot.value(QStringLiteral("start")).toArray();
        WorldPoint from{start[0].toDouble(), start[1].toDouble()};
        for (const QJsonValue &waypointValue : robot.value(QStringLiteral("tour")).toArray()) {
          const QJsonArray waypoint = waypointValue.toArray();
          const WorldPoint to{waypoint[0].toDouble(), waypoint[1].toDouble()};
          double clearance = std::numeric_limits<double>::infinity();
          for (const LineMapSegment &s : lines->segments())
            clearance =
                std::min(clearance, segmentToSegment(from, to, {s.start.x + ox, s.start.y + oy}, {s.end.x + ox, s.end.y + oy}));
          QVERIFY2(clearance > 0.3, qPrintable(QString("%1, robot %2: the leg (%3, %4) → (%5, %6) passes %7 m from a wall")
                                                   .arg(file)
                                                   .arg(robot.value(QStringLiteral("id")).toInt())
                                                   .arg(from.x)
                                                   .arg(from.y)
                                                   .arg(to.x)
                                                   .arg(to.y)
                                                   .arg(clearance, 0, 'f', 2)));
          from = to;
        }
      }
    }
  }
};

QTEST_GUILESS_MAIN(TestSampleWorlds)
#include "test_sample_worlds.moc"
