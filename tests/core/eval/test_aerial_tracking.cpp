// The aerial–ground experiment runner (core/eval/aerial_tracking.h) on one seed of the
// office: the tour completes, the quad-rotor stays over the ground robot, the tracking
// observations beat its IMU alone, and a square that runs into a wall or a missing world is
// an error, not a run.
#include <QtTest>

#include "eval/aerial_tracking.h"

using namespace cairn::eval;

namespace {

AerialTrackingOptions office() {
  AerialTrackingOptions o;
  o.worldPath = CAIRN_SOURCE_DIR "/resources/maps/office.xml";
  o.seed = 4;
  o.laps = 1;
  return o;
}

}  // namespace

class TestAerialTracking : public QObject {
  Q_OBJECT
 private slots:
  void theQuadRotorTracksTheGroundRobot() {
    const AerialTrackingFigures f = runAerialTracking(office());
    QVERIFY2(f.error.empty(), f.error.c_str());
    QVERIFY(f.tourCompleted);
    QVERIFY2(f.inViewShare > 0.95, qPrintable(QString::number(f.inViewShare)));
    QVERIFY2(f.aerialAteTracked < 0.5 * f.aerialAteImu,
             qPrintable(QString("tracked %1 m, IMU %2 m").arg(f.aerialAteTracked).arg(f.aerialAteImu)));
    QVERIFY(f.sightingsUsed > 0.8 * f.sightings);
    QVERIFY(f.groundAteWithout < 0.1);
  }

  void aSquareIntoAWallOrNoWorldIsAnError() {
    AerialTrackingOptions o = office();
    o.squareSide = 6.0;  // the room is 4.7 m wide
    const AerialTrackingFigures f = runAerialTracking(o);
    QVERIFY(f.error.find("wall") != std::string::npos);
    o.worldPath = "/nonexistent/world.xml";
    QVERIFY(!runAerialTracking(o).error.empty());
  }
};

QTEST_APPLESS_MAIN(TestAerialTracking)
#include "test_aerial_tracking.moc"
