// A recorded session in the 3D tab (issue 8), under Xvfb: a session in a real SQLite file
// (a robot driving along a wall, estimated and reference poses, laser scans) is listed by
// the tab's chooser; the slider shows it up to its time — forward appends to the same view,
// backward rebuilds once into a new one — with the scans, the robot's pose and the time
// label as the database holds them up to that time; "Live team" brings the live view back.
// Its recorded map (issue 15: map_snapshots of features and of the online grid) follows the
// slider: the newest snapshot at or before the time shown, a broken one reported once while
// the last good map stays.
// CAIRN_TEST_SCREENSHOTS=DIR with the CARMEN data saves screenshot-3d-session.png.

#include "console/map_tabs.h"
#include "console/session_3d_panel.h"
#include "console/session_3d_source.h"
#include "runtime/map_snapshot_format.h"

#include "store/batch_inserter.h"
#include "store/carmen_importer.h"
#include "store/catalog.h"
#include "store/report_queries.h"
#include "store/schema.h"
#include "widgets/view3d/vtk_view_host.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QSlider>
#include <QTemporaryDir>
#include <QVBoxLayout>
#include <QtTest>

#include <cmath>

using namespace cairn;
using namespace cairn::console;

namespace {

constexpr double kT0 = 1700000000.0;
constexpr int kRobot = 7;

// 40 s along y = 0 at 0.1 m/s, a wall at y = 2: poses at 10 Hz, a 181-beam scan each second.
QString writeSession(const StoreSettings &settings, qint64 *sessionId) {
  StoreConnection c(settings);
  if (QString error = Schema::openAndMigrate(c); !error.isEmpty()) return error;
  Catalog catalog(c);
  RobotRecord record;
  record.name = QStringLiteral("walker");
  record.networkId = kRobot;
  const IdResult robot = catalog.ensureRobot(record);
  const IdResult laser = catalog.ensureSensor(robot.id, QStringLiteral("laser"), QStringLiteral("laser"));
  const IdResult session = catalog.createSession(QStringLiteral("along the wall"), QStringLiteral("test"), kT0);
  if (!robot.ok() || !laser.ok() || !session.ok()) return robot.error + laser.error + session.error;
  ReportBatch batch;
  for (int i = 0; i <= 400; ++i) {
    PoseRow p;
    p.stamp = {session.id, robot.id, 0, kT0 + i * 0.1};
    p.x = i * 0.01;
    p.source = QStringLiteral("ekf");
    p.covariance = {0.01f, 0, 0, 0, 0.01f, 0, 0, 0, 0.001f};
    batch.estimatedPoses.push_back(p);
    PoseRow r = p;
    r.covariance.clear();
    r.y = 0.05;
    r.source = QStringLiteral("truth");
    batch.referencePoses.push_back(r);
  }
  for (int s = 0; s <= 40; ++s) {
    LaserScanRow scan;
    scan.stamp = {session.id, robot.id, laser.id, kT0 + s};
    scan.angleMin = -M_PI / 2;
    scan.angleStep = M_PI / 180;
    for (int b = 0; b <= 180; ++b) {
      const double a = scan.angleMin + b * scan.angleStep;
      scan.ranges.push_back(std::sin(a) > 0.1 ? static_cast<float>(2.0 / std::sin(a)) : std::nanf(""));
    }
    batch.laserScans.push_back(std::move(scan));
  }
  *sessionId = session.id;
  return BatchInserter(c).write(batch);
}

// A team map of `walls` lines along y = 2 (one per metre of x), recorded at kT0 + atS.
MapSnapshotRow featuresAt(qint64 session, double atS, int walls) {
  slam::SlamSnapshot map;
  for (int i = 0; i < walls; ++i) {
    slam::SlamSnapshot::Line line;
    line.id = i + 1;
    line.params = {2.0, M_PI / 2};
    line.covariance = Eigen::Matrix2d::Identity() * 1e-4;
    line.segment.a = {double(i), 2.0};
    line.segment.b = {i + 0.9, 2.0};
    map.lines.push_back(line);
  }
  MapSnapshotRow row = runtime::map_snapshot::featuresRow(map);
  row.sessionId = session;
  row.timeS = kT0 + atS;
  return row;
}

// The online grid at kT0 + atS: 6 × 3 m at 0.1 m, the wall row occupied up to x = seenM.
MapSnapshotRow gridAt(qint64 session, double atS, double seenM) {
  maps::OccupancyGrid grid(60, 30, 0.1, 0.1, {-1.0, -0.5});
  for (int c = 0; c < 60 && (c + 0.5) * 0.1 - 1.0 < seenM; ++c) {
    grid.set(c, 25, maps::CellState::Occupied);
    for (int r = 0; r < 25; ++r) grid.set(c, r, maps::CellState::Free);
  }
  MapSnapshotRow row = runtime::map_snapshot::gridRow(grid);
  row.sessionId = session;
  row.timeS = kT0 + atS;
  return row;
}

// A window holding a MapTabs' 3D page, shown.
struct View3dWindow {
  QWidget window, otherPages;
  MapTabs tabs{&otherPages};
  View3dWindow() {
    window.resize(900, 600);
    auto *box = new QVBoxLayout(&window);
    box->addWidget(tabs.view3dPage());
    window.show();
  }
};

}  // namespace

class TestSession3d : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

 private slots:
  void initTestCase() {
    QString why;
    if (!view3d::VtkViewWidget::openGlUsable(&why)) QSKIP(qPrintable(why));
  }

  void sliderShowsTheSessionUpToItsTime() {
    const StoreSettings settings = StoreSettings::sqliteFile(tmp_.filePath(QStringLiteral("walk.db")));
    qint64 id = 0;
    QCOMPARE(writeSession(settings, &id), QString());

    std::vector<ViewableSession> sessions;
    QCOMPARE(Session3dSource::listSessions(settings, &sessions), QString());
    QCOMPARE(sessions.size(), std::size_t{1});
    QCOMPARE(sessions[0].scans, qint64{41});
    QCOMPARE(sessions[0].estimatedPoses, qint64{401});
    QCOMPARE(sessions[0].referencePoses, qint64{401});
    QCOMPARE(sessions[0].firstS, kT0);
    QCOMPARE(sessions[0].lastS, kT0 + 40);

    View3dWindow shown;
    QVERIFY(QTest::qWaitForWindowExposed(&shown.window));
    Session3dPanel *panel = shown.tabs.session3d();
    QVERIFY(panel);
    QCOMPARE(panel->setDatabase(settings), QString());
    QCOMPARE(panel->chooser()->count(), 2);
    QVERIFY(panel->chooser()->itemText(1).contains(QLatin1String("along the wall")));
    QVERIFY(!panel->slider()->isEnabled());
    QVERIFY(panel->showSession(9999).contains(QLatin1String("no poses or laser scans")));

    QCOMPARE(panel->showSession(id), QString());
    QVERIFY(panel->sessionView());
    QVERIFY(panel->slider()->isEnabled());
    QTRY_VERIFY(!panel->liveWidget()->isVisible());
    QTRY_VERIFY(panel->sessionWidget()->isVisible());
    view3d::VtkViewWidget *first = panel->sessionView();
    QCOMPARE(first->scene().statistics().scans, 1L);  // at the start: the first scan only

    panel->setPosition(0.5);
    QCOMPARE(panel->shownTimeS(), kT0 + 20);
    QCOMPARE(panel->sessionView(), first);  // forward: appended to the same scene
    QCOMPARE(first->scene().statistics().scans, 21L);
    QCOMPARE(panel->source()->scansShown(), qint64{21});
    QVERIFY(panel->timeLabel()->text().startsWith(QLatin1String("20.0 s / 40.0 s")));
    std::optional<Eigen::Vector3d> pose = first->scene().robotPose(kRobot);
    QVERIFY(pose);
    QVERIFY2(std::abs(pose->x() - 2.0) < 1e-9 && std::abs(pose->y()) < 1e-9, qPrintable(QString::number(pose->x())));

    panel->setPosition(1.0);
    QCOMPARE(panel->sessionView(), first);
    QCOMPARE(first->scene().statistics().scans, 41L);
    QCOMPARE(panel->rebuilds(), 0);
    QVERIFY(std::abs(first->scene().robotPose(kRobot)->x() - 4.0) < 1e-9);

    // Backwards: one rebuild into an empty view, then the scans up to 10 s.
    panel->setPosition(0.25);
    QCOMPARE(panel->rebuilds(), 1);
    QVERIFY(panel->sessionView() != first);
    view3d::VtkViewWidget *rebuilt = panel->sessionView();
    QCOMPARE(rebuilt->scene().statistics().scans, 11L);
    QVERIFY(std::abs(rebuilt->scene().robotPose(kRobot)->x() - 1.0) < 1e-9);
    // The scans are there as the database holds them up to that time.
    StoreConnection c(settings);
    QCOMPARE(c.open(), QString());
    ReportFilter upTo;
    upTo.sessionId = id;
    upTo.toS = panel->shownTimeS();
    qint64 stored = 0;
    QCOMPARE(ReportQueries(c).count(QStringLiteral("laser_scans"), upTo, &stored), QString());
    QCOMPARE(rebuilt->scene().statistics().scans, long(stored));

    // The wall is drawn: the view holds pixels in the robot's colour family, not background only.
    rebuilt->topView();
    QTRY_VERIFY(panel->sessionWidget()->isVisible());
    QTRY_VERIFY_WITH_TIMEOUT(rebuilt->renderNow(), 10000);
    const QImage image = rebuilt->screenshot();
    QVERIFY(!image.isNull());
    const view3d::Rgb bg = view3d::SceneOptions{}.background;
    const QColor background = QColor::fromRgbF(float(bg.r), float(bg.g), float(bg.b));
    int drawn = 0;
    for (int y = 0; y < image.height(); y += 2)
      for (int x = 0; x < image.width(); x += 2) {
        const QColor p = image.pixelColor(x, y);
        if (std::abs(p.red() - background.red()) + std::abs(p.green() - background.green()) +
                std::abs(p.blue() - background.blue()) >
            60)
          ++drawn;
      }
    QVERIFY2(drawn > 200, qPrintable(QString::number(drawn)));

    // Back to the live team.
    QCOMPARE(panel->showSession(0), QString());
    QVERIFY(!panel->sessionView());
    QTRY_VERIFY(panel->liveWidget()->isVisible());
    QVERIFY(!panel->slider()->isEnabled());
  }

  void recordedMapFollowsTheSlider() {
    const StoreSettings settings = StoreSettings::sqliteFile(tmp_.filePath(QStringLiteral("mapped.db")));
    qint64 id = 0;
    QCOMPARE(writeSession(settings, &id), QString());
    {
      StoreConnection c(settings);
      QCOMPARE(c.open(), QString());
      ReportBatch maps;
      maps.mapSnapshots = {featuresAt(id, 10, 1), gridAt(id, 10, 1.0), featuresAt(id, 20, 2), gridAt(id, 20, 2.0),
                           featuresAt(id, 40, 4)};
      MapSnapshotRow broken = featuresAt(id, 30, 3);
      broken.featuresJson = QStringLiteral("[{\"type\": \"line\", \"params\": [1]}]");
      maps.mapSnapshots.push_back(broken);
      QCOMPARE(BatchInserter(c).write(maps), QString());
    }
    View3dWindow shown;
    QVERIFY(QTest::qWaitForWindowExposed(&shown.window));
    Session3dPanel *panel = shown.tabs.session3d();
    QCOMPARE(panel->setDatabase(settings), QString());
    QStringList problems;
    connect(panel, &Session3dPanel::problem, this, [&](const QString &p) { problems << p; });
    QCOMPARE(panel->showSession(id), QString());
    view3d::VtkViewWidget *view = panel->sessionView();
    QCOMPARE(view->scene().statistics().lineFeatures, 0);  // before the first snapshot
    QCOMPARE(view->scene().statistics().floorCells, 0L);

    panel->setPosition(0.25);  // 10 s: the first map and grid
    QCOMPARE(view->scene().statistics().lineFeatures, 1);
    QCOMPARE(view->scene().statistics().floorCells, 1800L);
    QCOMPARE(view->scene().statistics().floorOccupied, 20L);
    QVERIFY2(panel->timeLabel()->text().contains(QLatin1String("map of 10.0 s (1 lines)")),
             qPrintable(panel->timeLabel()->text()));
    panel->setPosition(0.6);  // 24 s: the 20 s map
    QCOMPARE(view->scene().statistics().lineFeatures, 2);
    QCOMPARE(view->scene().statistics().floorOccupied, 30L);
    QVERIFY(problems.isEmpty());

    // 30 s holds a broken row: said once, the 20 s map stays.
    panel->setPosition(0.8);
    QCOMPARE(problems.size(), 1);
    QVERIFY2(problems[0].contains(QLatin1String("map snapshot")) && problems[0].contains(QLatin1String("feature 0")),
             qPrintable(problems[0]));
    QCOMPARE(view->scene().statistics().lineFeatures, 2);
    QCOMPARE(panel->source()->featuresShownAtS(), kT0 + 20);  // the label says which map it is
    panel->setPosition(0.85);
    QCOMPARE(problems.size(), 1);

    panel->setPosition(1.0);  // the final map
    QCOMPARE(view->scene().statistics().lineFeatures, 4);
    QCOMPARE(panel->source()->featuresShownAtS(), kT0 + 40);
    QCOMPARE(panel->source()->gridShownAtS(), kT0 + 20);

    // Backwards: the rebuilt view gets the map of its time, not the newest.
    panel->setPosition(0.3);
    QVERIFY(panel->sessionView() != view);
    QCOMPARE(panel->sessionView()->scene().statistics().lineFeatures, 1);
    QCOMPARE(panel->sessionView()->scene().statistics().floorOccupied, 20L);
  }

  void screenshotOfACarmenSession() {
    const QString dir = qEnvironmentVariable("CAIRN_TEST_SCREENSHOTS");
    if (dir.isEmpty()) QSKIP("set CAIRN_TEST_SCREENSHOTS=DIR for the docs picture");
    const QString data =
        qEnvironmentVariable("CAIRN_DATA").isEmpty() ? QStringLiteral("/work/shared/data") : qEnvironmentVariable("CAIRN_DATA");
    const QString log = data + QStringLiteral("/carmen/intel-corrected.log.gz");
    if (!QFile::exists(log)) QSKIP(qPrintable(QStringLiteral("dataset not found at %1, skipped").arg(log)));
    const StoreSettings settings = StoreSettings::sqliteFile(tmp_.filePath(QStringLiteral("intel.db")));
    qint64 id = 0;
    {
      StoreConnection c(settings);
      QCOMPARE(Schema::openAndMigrate(c), QString());
      const ImportSummary s = CarmenImporter(c).run(log);
      QVERIFY2(s.ok(), qPrintable(s.error));
      id = s.sessionId;
    }
    QWidget window, otherPages;  // the Map and editor pages stay out of the picture
    window.resize(1100, 720);
    MapTabs tabs(&otherPages);
    auto *box = new QVBoxLayout(&window);
    box->setContentsMargins(0, 0, 0, 0);
    box->addWidget(tabs.view3dPage());
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    Session3dPanel *panel = tabs.session3d();
    QCOMPARE(panel->setDatabase(settings), QString());
    QCOMPARE(panel->showSession(id), QString());
    panel->setPosition(0.6);
    QVERIFY(panel->source()->scansShown() > 400);
    panel->sessionView()->overview();
    panel->sessionView()->orbit(0, -25);
    QTest::qWait(400);
    QTRY_VERIFY_WITH_TIMEOUT(panel->sessionView()->renderNow(), 10000);
    QDir().mkpath(dir);
    const QString path = dir + QStringLiteral("/screenshot-3d-session.png");
    QVERIFY2(view3d::VtkViewHost::grabWithViews(&window).save(path), qPrintable(path));
  }
};

int main(int argc, char **argv) {
  QSurfaceFormat::setDefaultFormat(view3d::VtkViewWidget::defaultFormat());  // before the application
  QApplication app(argc, argv);
  TestSession3d test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_session_3d.moc"
