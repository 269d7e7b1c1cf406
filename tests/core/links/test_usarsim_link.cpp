// The USARSim client link against the built-in Gamebots server, both in this process:
// the link spawns a robot with INIT, its SEN/STA messages reach the coordinator as the
// firmware's own report packets (BootUp, laser scans, dead reckoning, sonar, bumpers,
// GPS, infrared from IR, compass and IMU from INS, landmark sightings from RFIDTag checked
// against the world's tags), a Velocity command becomes DRIVE and
// moves (and turns) the robot, stopping the link stops the robot, and a server that goes
// away is reported as a lost link.
#include <QtTest>

#include <cmath>
#include <map>
#include <set>

#include "links/link.h"
#include "protocol/layout_loader.h"
#include "gamebots/server.h"
#include "team/coordinator.h"

using namespace cairn;

namespace {
const char *const kOfficeLandmarks = CAIRN_SOURCE_DIR "/resources/maps/office_landmarks.txt";

// The office grid with its RFID tags (the server sends SEN RFIDTag for those in reach).
sim::World officeWorld() {
  auto loaded = sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
  if (!loaded) qFatal("%s", loaded.error().c_str());
  const auto tags = sim::World::loadLandmarks(kOfficeLandmarks);
  if (!tags) qFatal("%s", tags.error().c_str());
  for (const auto &l : tags.value()) loaded.value().addLandmark(l);
  return std::move(loaded).value();
}
}  // namespace

class TestUsarsimLink : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    qRegisterMetaType<DecodedReport>();
    qRegisterMetaType<cairn::LaserScan>();
  }

  void uriNamesTheProblem() {
    QString error;
    const auto s =
        LinkSettings::fromUri("usarsim:localhost:3000?robots=1@1,6,0;2@19,6,3.14&class=USARBot.P2DX&wheelbase=0.33", &error);
    QVERIFY2(s, qPrintable(error));
    QVERIFY(s->kind == LinkKind::Usarsim);
    QCOMPARE(s->port, quint16(3000));
    QCOMPARE(s->usarsim.robots.size(), 2);
    QCOMPARE(int(s->usarsim.robots[1].id), 2);
    QCOMPARE(s->usarsim.robots[1].yaw, 3.14);
    QCOMPARE(s->usarsim.robotClass, QString("USARBot.P2DX"));
    QCOMPARE(s->usarsim.wheelBase, 0.33);
    const auto again = LinkSettings::fromUri(s->uri(), &error);  // uri() round-trips
    QVERIFY2(again, qPrintable(error));
    QCOMPARE(again->usarsim.robots.size(), 2);
    struct Case {
      const char *uri, *expect;
    } cases[] = {
        {"usarsim:localhost:3000", "no robots"},
        {"usarsim:localhost:3000?robots=0@1,2", "1 to 253"},
        {"usarsim:localhost:3000?robots=1@1", "x,y[,yaw]"},
        {"usarsim:localhost:3000?robots=1@1,a", "not a number"},
        {"usarsim:localhost:3000?robots=1;1", "given twice"},
        {"usarsim:localhost:3000?robots=1&wheelradius=-1", "wheelradius"},
        {"usarsim:localhost:3000?robots=1&speed=3", "unknown option 'speed'"},
        {"usarsim:localhost?robots=1", "HOST:PORT"},
        {"usarsim:localhost:99999?robots=1", "not a port"},
    };
    for (const Case &c : cases) {
      QVERIFY2(!LinkSettings::fromUri(c.uri, &error), c.uri);
      QVERIFY2(error.contains(c.expect), qPrintable(QString("%1 → %2").arg(c.uri, error)));
    }
  }

  void spawnsReportsDrivesAndStops() {
    std::vector<gamebots::RobotClass> classes = gamebots::defaultRobotClasses();
    classes[0].robot.sensors.infrared.enabled = true;  // SEN {Type IR} too
    const int irCount = classes[0].robot.sensors.infrared.count;
    auto server = std::make_unique<gamebots::Server>(officeWorld(), classes,
                                                     gamebots::ServerOptions{QHostAddress::LocalHost, 0, 10, 2.0, 1.0, 9});
    QString error;
    QVERIFY2(server->listen(&error), qPrintable(error));
    auto settings = LinkSettings::fromUri(QStringLiteral("usarsim:127.0.0.1:%1?robots=3@3,6,0").arg(server->port()), &error);
    QVERIFY2(settings, qPrintable(error));
    settings->reconnectMinMs = 200;
    Link link(*settings);
    Coordinator coordinator(builtinRobotLayout());
    coordinator.addLink(&link);
    QSignalSpy discovered(&coordinator, &Coordinator::robotDiscovered);
    QSignalSpy states(&link, &Link::stateChanged);
    QSignalSpy decodeFailures(&coordinator, &Coordinator::decodeFailed);
    QList<cairn::LaserScan> scans;
    QList<DecodedReport> odometry, sonar, bumpers, gps, infrared, compass, imu;
    connect(&coordinator, &Coordinator::laserScanReceived, this, [&](const cairn::LaserScan &s) { scans.append(s); });
    QList<RangeBearingSightings> tags;
    connect(&coordinator, &Coordinator::rangeBearingReceived, this, [&](const RangeBearingSightings &s) { tags.append(s); });
    connect(&coordinator, &Coordinator::reportReceived, this, [&](const DecodedReport &r) {
      if (!r.packetLayout) return;
      const std::string &name = r.packetLayout->name;
      if (name == "DeadReckoningData")
        odometry.append(r);
      else if (name == "UltrasonicData")
        sonar.append(r);
      else if (name == "BumpersData")
        bumpers.append(r);
      else if (name == "GpsData")
        gps.append(r);
      else if (name == "InfraredData")
        infrared.append(r);
      else if (name == "CompassData")
        compass.append(r);
      else if (name == "ImuData")
        imu.append(r);
    });
    link.start();
    QTRY_VERIFY_WITH_TIMEOUT(link.state() == LinkState::Up, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(discovered.count(), 1, 5000);
    QCOMPARE(discovered.at(0).at(0).value<uint8_t>(), uint8_t(3));
    QTRY_VERIFY_WITH_TIMEOUT(coordinator.robot(3) && coordinator.robot(3)->firmwareVersion == kTimedFirmwareVersion,
                             3000);  // from the BootUp report
    // The BootUp report goes out with INIT, before the server has spawned the robot.
    QTRY_VERIFY_WITH_TIMEOUT(server->robotNamed("Cairn3"), 3000);
    const sim::Robot *robot = server->robotNamed("Cairn3");

    // A laser scan, reassembled from its fragments by the coordinator.
    QTRY_VERIFY_WITH_TIMEOUT(!scans.isEmpty(), 5000);
    const cairn::LaserScan scan = scans.last();
    QCOMPARE(int(scan.robot), 3);
    QVERIFY(scan.complete);
    QCOMPARE(scan.ranges.size(), std::size_t(361));
    QVERIFY(std::abs(scan.angleMin + M_PI / 2) < 1e-3);
    QVERIFY(std::abs(scan.angleStep - 0.5 * M_PI / 180) < 1e-4);
    const double trueLeft = server->simulator().world().castRay(3.0, 6.0, M_PI / 2, 20);
    QVERIFY2(std::abs(scan.ranges.back() - trueLeft) < 0.06,
             qPrintable(QString("%1 vs %2").arg(scan.ranges.back()).arg(trueLeft)));
    // Dead reckoning, sonar, bumpers and GPS, decoded by the robot layout.
    QTRY_VERIFY_WITH_TIMEOUT(!odometry.isEmpty() && !sonar.isEmpty() && !bumpers.isEmpty() && !gps.isEmpty(), 5000);
    QVERIFY(std::abs(odometry.last().values.value("x")) < 0.02);
    QCOMPARE(sonar.last().values.find("echo")->values.size(), std::size_t(8));
    QCOMPARE(bumpers.last().values.value("count"), 2.0);
    QVERIFY(std::abs(gps.last().values.value("lat") - 45.815) < 0.01);
    // Infrared: one range per sensor of the ring, within its reach or 0 (no return).
    QTRY_VERIFY_WITH_TIMEOUT(!infrared.isEmpty() && !compass.isEmpty() && !imu.isEmpty(), 5000);
    QCOMPARE(int(infrared.last().values.value("count")), irCount);
    const auto &irRanges = infrared.last().values.find("range")->values;
    QCOMPARE(int(irRanges.size()), irCount);
    for (double range : irRanges) QVERIFY2(range == 0.0 || (range > 0.05 && range < 1.5), qPrintable(QString::number(range)));
    // INS: facing +x (east) is a compass heading of 90°; standing still, no turn rate, gravity on z.
    QVERIFY2(std::abs(compass.last().values.value("heading") - 90.0) < 5.0,
             qPrintable(QString::number(compass.last().values.value("heading"))));
    QCOMPARE(compass.last().values.value("accepted"), 1.0);
    QVERIFY2(std::abs(imu.last().values.value("gz")) < 0.05, qPrintable(QString::number(imu.last().values.value("gz"))));
    QVERIFY(std::abs(imu.last().values.value("az") - 9.807) < 0.01);
    // RFIDTag: range_bearing reports whose tag, range and bearing match the world's tags
    // as seen from the start pose (3, 6, 0), within the reader's noise (3 cm, 1°).
    QTRY_VERIFY_WITH_TIMEOUT(tags.size() >= 10, 5000);
    std::map<int, sim::Landmark> truthTags;
    for (const auto &l : server->simulator().world().landmarks()) truthTags[l.id] = l;
    std::set<int> seenIds;
    for (const RangeBearingSightings &s : tags) {
      QCOMPARE(int(s.robot), 3);
      for (const RangeBearingReading &r : s.readings) {
        QVERIFY2(truthTags.count(r.barcode), qPrintable(QString("unknown tag %1").arg(r.barcode)));
        QCOMPARE(r.subject, r.barcode);
        const sim::Landmark &l = truthTags[r.barcode];
        const double range = std::hypot(l.x - 3.0, l.y - 6.0), bearing = std::atan2(l.y - 6.0, l.x - 3.0);
        QVERIFY2(range <= 8.0, qPrintable(QString("tag %1 out of reach reported").arg(r.barcode)));
        QVERIFY2(std::abs(r.range - range) < 0.15,
                 qPrintable(QString("tag %1: %2 vs %3 m").arg(r.barcode).arg(r.range).arg(range)));
        QVERIFY2(std::abs(std::remainder(r.bearing - bearing, 2 * M_PI)) < 5.0 * M_PI / 180.0,
                 qPrintable(QString("tag %1: %2 vs %3 rad").arg(r.barcode).arg(r.bearing).arg(bearing)));
        seenIds.insert(r.barcode);
      }
    }
    QVERIFY2(seenIds.size() >= 3, qPrintable(QString::number(seenIds.size())));
    QVERIFY2(coordinator.robot(3)->moduleMask & (1u << 16), "the BootUp report does not list range_bearing");
    QCOMPARE(decodeFailures.count(), 0);

    // A velocity command drives it (refreshed like the console's teleop does).
    const double x0 = robot->pose().x;
    for (int i = 0; i < 6; ++i) {
      QCOMPARE(coordinator.sendVelocity(3, 0.4, 0.0), QString());
      QTest::qWait(250);
    }
    QVERIFY2(robot->pose().x > x0 + 0.5, qPrintable(QString("%1 → %2").arg(x0).arg(robot->pose().x)));
    QTRY_VERIFY_WITH_TIMEOUT(odometry.last().values.value("x") > 0.4, 3000);
    QVERIFY(odometry.last().values.value("v") > 0.2);
    // Not refreshed: after the firmware's 1 s timeout the link sends DRIVE 0 and it stops.
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(robot->state().v) < 0.01, 4000);

    // Turning on the spot counter-clockwise: the IMU's z rate follows, the compass heading falls.
    imu.clear();
    for (int i = 0; i < 6; ++i) {
      QCOMPARE(coordinator.sendVelocity(3, 0.0, 0.4), QString());
      QTest::qWait(250);
    }
    double fastest = 0;
    for (const DecodedReport &r : imu) fastest = std::max(fastest, r.values.value("gz"));
    QVERIFY2(fastest > 0.25 && fastest < 0.6, qPrintable(QString::number(fastest)));
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(robot->state().w) < 0.01, 4000);
    QTest::qWait(300);
    const double trueHeading = std::fmod(90.0 - robot->pose().theta * 180.0 / M_PI + 720.0, 360.0);
    QVERIFY2(std::abs(std::remainder(trueHeading - 90.0, 360.0)) > 20.0, qPrintable(QString::number(trueHeading)));  // it turned
    QVERIFY2(std::abs(std::remainder(compass.last().values.value("heading") - trueHeading, 360.0)) < 6.0,
             qPrintable(QString("%1 vs %2").arg(compass.last().values.value("heading")).arg(trueHeading)));
    QCOMPARE(decodeFailures.count(), 0);

    // The link stops while the robot drives: the server takes the robot out of the world.
    QCOMPARE(coordinator.sendVelocity(3, 0.4, 0.0), QString());
    QTRY_VERIFY_WITH_TIMEOUT(robot->state().v > 0.2, 2000);
    link.stop();
    QTRY_VERIFY_WITH_TIMEOUT(link.state() == LinkState::Closed, 2000);
    QTRY_COMPARE_WITH_TIMEOUT(server->simulator().robotCount(), std::size_t(0), 3000);
    QVERIFY(!server->robotNamed("Cairn3"));

    // Started again: a new robot is spawned. Then the server goes away: a lost link, with why.
    link.start();
    QTRY_VERIFY_WITH_TIMEOUT(link.state() == LinkState::Up, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(server->clientCount(), 1, 3000);
    states.clear();
    server.reset();
    QTRY_VERIFY_WITH_TIMEOUT(link.state() == LinkState::Lost, 5000);
    QVERIFY2(link.stateReason().contains("usarsim 127.0.0.1"), qPrintable(link.stateReason()));
    qInfo("lost: %s", qPrintable(link.stateReason()));
    link.stop();
  }

  void aRefusedInitIsALostLinkWithTheServersReason() {
    gamebots::Server server(officeWorld(), gamebots::defaultRobotClasses(),
                            gamebots::ServerOptions{QHostAddress::LocalHost, 0, 10, 1.0, 1.0, 2});
    QString error;
    QVERIFY(server.listen(&error));
    // A start pose inside the corridor's north wall.
    auto settings = LinkSettings::fromUri(QStringLiteral("usarsim:127.0.0.1:%1?robots=4@6,6.95,0").arg(server.port()), &error);
    QVERIFY(settings);
    settings->reconnectMinMs = 2000;
    Link link(*settings);
    link.start();
    QTRY_VERIFY_WITH_TIMEOUT(link.state() == LinkState::Lost, 5000);
    QVERIFY2(link.stateReason().contains("robot 4 not spawned") && link.stateReason().contains("wall"),
             qPrintable(link.stateReason()));
    link.stop();
  }
};

QTEST_GUILESS_MAIN(TestUsarsimLink)
#include "test_usarsim_link.moc"
