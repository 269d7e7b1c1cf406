// The map subcommands, called in-process: outputs readable by the library, bad
// arguments exit 2 with a message, failed work exits 1.
#include "cli/map_commands.h"
#include "maps/automatic_grid.h"
#include "maps/line_map_format.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "core/maps/test_helpers.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace cairn;
using namespace cairn::maps;
using namespace cairn::maps::testing;

namespace {

// 4 × 3 m room at 1 cm/px with 10 cm walls and an inner wall with a door.
cv::Mat roomPlan() {
  cv::Mat plan(300, 400, CV_8UC1, cv::Scalar(255));
  cv::rectangle(plan, {0, 0}, {399, 299}, cv::Scalar(0), 20);
  cv::rectangle(plan, {195, 0}, {204, 200}, cv::Scalar(0), cv::FILLED);
  return plan;
}

QStringList words(const QString &s) { return s.split(' ', Qt::SkipEmptyParts); }

}  // namespace

class TestMapCommands : public QObject {
  Q_OBJECT
 private:
  QTemporaryDir dir_;
  QString plan_;
  QString path(const char *name) const { return dir_.filePath(name); }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    plan_ = path("room.png");
    QVERIFY(cv::imwrite(plan_.toStdString(), roomPlan()));
  }

  void gridFromPlanWritesEveryFormat() {
    QCOMPARE(cli::runGridFromPlanCommand(words(plan_ + " --cell 20x20 --free 90 --unknown 40 --out " + path("room.xml"))), 0);
    QCOMPARE(
        cli::runGridFromPlanCommand(words(plan_ + " --cell 20 --free 90 --unknown 40 --cm-per-px 1 --out " + path("room.yaml"))),
        0);
    QCOMPARE(cli::runGridFromPlanCommand(words(plan_ + " --cell 20x10 --free 90 --unknown 40 --out " + path("room-grid.png"))),
             0);
    AutomaticGridOptions o;
    o.cellWidthCm = o.cellHeightCm = 20;
    o.freePercent = 90;
    o.unknownPercent = 40;
    const auto expected = automaticGridFromPlan(roomPlan(), o);
    const auto xml = readMapInfoFile(path("room.xml").toStdString());
    QVERIFY2(xml.ok(), xml.error().c_str());
    QVERIFY(xml->sameAs(expected.value()));
    const auto yaml = readMapServerYaml(path("room.yaml").toStdString());
    QVERIFY2(yaml.ok(), yaml.error().c_str());
    QVERIFY(yaml->grid.sameAs(expected.value()));
    QVERIFY(QFile::exists(path("room-grid.png")));
  }

  void gridFromPlanBadArguments_data() {
    QTest::addColumn<QString>("args");
    QTest::addColumn<int>("exitCode");
    QTest::newRow("no cell") << "PLAN --free 90 --unknown 40 --out x.xml" << 2;
    QTest::newRow("bad cell") << "PLAN --cell 20xx --free 90 --unknown 40 --out x.xml" << 2;
    QTest::newRow("negative cell") << "PLAN --cell -5x5 --free 90 --unknown 40 --out x.xml" << 2;
    QTest::newRow("free > 100") << "PLAN --cell 20 --free 190 --unknown 40 --out x.xml" << 2;
    QTest::newRow("unknown > free") << "PLAN --cell 20 --free 50 --unknown 60 --out x.xml" << 2;
    QTest::newRow("bad scale") << "PLAN --cell 20 --free 90 --unknown 40 --cm-per-px zero --out x.xml" << 2;
    QTest::newRow("bad extension") << "PLAN --cell 20 --free 90 --unknown 40 --out x.txt" << 2;
    QTest::newRow("unknown option") << "PLAN --cell 20 --free 90 --unknown 40 --out x.xml --colour" << 2;
    QTest::newRow("two plans") << "PLAN PLAN --cell 20 --free 90 --unknown 40 --out x.xml" << 2;
    // Issue 20: these crashed (0 columns, out-of-bounds write); now refused, no file written.
    QTest::newRow("cell far larger than the plan") << "PLAN --cell 1e12 --free 90 --unknown 40 --out x.xml" << 1;
    QTest::newRow("scale far too small") << "PLAN --cell 20 --free 90 --unknown 40 --cm-per-px 1e-11 --out x.xml" << 1;
    QTest::newRow("too many cells") << "PLAN --cell 1e-6 --free 90 --unknown 40 --out x.xml" << 1;
    QTest::newRow("missing plan file") << "nothing.png --cell 20 --free 90 --unknown 40 --out x.xml" << 1;
    QTest::newRow("help") << "--help" << 0;
  }
  void gridFromPlanBadArguments() {
    QFETCH(QString, args);
    QFETCH(int, exitCode);
    args.replace("PLAN", plan_).replace("x.xml", path("x.xml")).replace("nothing.png", path("nothing.png"));
    QFile::remove(path("x.xml"));
    QCOMPARE(cli::runGridFromPlanCommand(words(args)), exitCode);
    if (exitCode != 0) QVERIFY(!QFile::exists(path("x.xml")));
  }

  void linesFromPlan() {
    QCOMPARE(cli::runLinesFromPlanCommand(words(plan_ + " --cm-per-px 1 --out " + path("lines.xml"))), 0);
    const auto map = readLineMapFile(path("lines.xml").toStdString());
    QVERIFY2(map.ok(), map.error().c_str());
    QVERIFY(map->segments().size() >= 4);
    QCOMPARE(map->imageWidth(), 400);
    QCOMPARE(cli::runLinesFromPlanCommand(
                 words(plan_ + " --keep-faces --canny 40,120 --votes 20 --min-length 30 --max-gap 4 --out " + path("faces.xml"))),
             0);
    QCOMPARE(cli::runLinesFromPlanCommand(words(plan_ + " --out " + path("lines.json"))), 2);
    QCOMPARE(cli::runLinesFromPlanCommand(words(plan_ + " --canny 150,50 --out " + path("l.xml"))), 2);
    QCOMPARE(cli::runLinesFromPlanCommand(words(plan_)), 2);
    QCOMPARE(cli::runLinesFromPlanCommand(words(path("room.xml") + " --out " + path("l.xml"))), 1);  // not an image
  }

  void planPath() {
    QCOMPARE(cli::runGridFromPlanCommand(words(plan_ + " --cell 10x10 --free 90 --unknown 40 --out " + path("fine.xml"))), 0);
    // From the left room to the right one, through the door below the inner wall.
    QCOMPARE(
        cli::runPlanPathCommand(words(
            path("fine.xml") + " --from 0.5,2.5 --to 3.5,2.5 --algorithm astar --heuristic euclidean --robot-radius 0.1 --out " +
            path("p.json"))),
        0);
    QFile f(path("p.json"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject doc = QJsonDocument::fromJson(f.readAll()).object();
    const QJsonArray points = doc["path"].toArray();
    QVERIFY(points.size() > 10);
    QCOMPARE(points.first().toArray()[0].toDouble(), 0.55);
    QVERIFY(doc["length_m"].toDouble() > 4.0);  // the straight line is 3 m; the door is 1.5 m lower
    QVERIFY(doc["expanded_cells"].toDouble() > 0);
    QCOMPARE(doc["algorithm"].toString(), QString("astar"));
    // Several goals: the nearer one (in the same room) wins.
    QCOMPARE(cli::runPlanPathCommand(
                 words(path("fine.xml") + " --from 0.5,2.5 --to 3.5,2.5;1.5,0.5 --algorithm dijkstra --out " + path("q.json"))),
             0);
    QFile g(path("q.json"));
    QVERIFY(g.open(QIODevice::ReadOnly));
    QCOMPARE(QJsonDocument::fromJson(g.readAll()).object()["goal_index"].toInt(), 1);
    QCOMPARE(
        cli::runPlanPathCommand(words(
            path("room.yaml") + " --from 0.5,2.5 --to 3.5,2.5 --algorithm greedy --heuristic manhattan --out " + path("r.json"))),
        0);
  }

  void planPathErrors_data() {
    QTest::addColumn<QString>("args");
    QTest::addColumn<int>("exitCode");
    QTest::newRow("no from") << "MAP --to 1,1 --out OUT" << 2;
    QTest::newRow("bad from") << "MAP --from 1 --to 1,1 --out OUT" << 2;
    QTest::newRow("bad goal") << "MAP --from 0.5,0.5 --to 1,1;x,2 --out OUT" << 2;
    QTest::newRow("bad algorithm") << "MAP --from 0.5,0.5 --to 1,1 --algorithm bfs --out OUT" << 2;
    QTest::newRow("bad heuristic") << "MAP --from 0.5,0.5 --to 1,1 --heuristic octile --out OUT" << 2;
    QTest::newRow("bad radius") << "MAP --from 0.5,0.5 --to 1,1 --robot-radius -1 --out OUT" << 2;
    QTest::newRow("bad map type") << "PLAN --from 0.5,0.5 --to 1,1 --out OUT" << 2;
    QTest::newRow("goal in a wall") << "MAP --from 0.5,2.5 --to 2.0,2.5 --out OUT" << 1;
    QTest::newRow("off the map") << "MAP --from 0.5,2.5 --to 9,9 --out OUT" << 1;
    QTest::newRow("missing map") << "NOMAP --from 0.5,2.5 --to 1,1 --out OUT" << 1;
  }
  void planPathErrors() {
    QFETCH(QString, args);
    QFETCH(int, exitCode);
    args.replace("NOMAP", path("none.xml"))
        .replace("MAP", path("fine.xml"))
        .replace("PLAN", plan_)
        .replace("OUT", path("e.json"));
    QCOMPARE(cli::runPlanPathCommand(words(args)), exitCode);
  }
};

QTEST_GUILESS_MAIN(TestMapCommands)
#include "test_map_commands.moc"
