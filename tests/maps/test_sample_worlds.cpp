// The shipped worlds in resources/maps/ load in every format, agree with each other,
// have no duplicate lines, and can be driven across.
#include "maps/automatic_grid.h"
#include "maps/line_map_format.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "maps/plan_image.h"
#include "maps/world_path_planner.h"

#include <QtTest>

#include <cmath>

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
    QVERIFY(yaml->grid.sameAs(xml.value(), 1e-9) || (yaml->grid.cells() == xml->cells() && std::abs(yaml->grid.cellWidth() - xml->cellWidth()) < 1e-12));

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
        QVERIFY2(std::min(a1, b1) - std::max(a0, b0) < 0, qPrintable(QString("%1: segments %2 and %3 duplicate each other").arg(w.name).arg(i).arg(j)));
      }
    }

    PlanningGridOptions robot;
    robot.robotRadiusMetres = 0.25;
    WorldPathPlanner planner(xml.value(), robot);
    const auto path = planner.plan(w.from, {w.to});
    QVERIFY2(path.ok(), path.error().c_str());
    QVERIFY(path->lengthMetres > std::hypot(w.to.x - w.from.x, w.to.y - w.from.y));
  }
};

QTEST_GUILESS_MAIN(TestSampleWorlds)
#include "test_sample_worlds.moc"
