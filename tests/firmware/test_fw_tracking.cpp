// The aerial robot's tracking controller (firmware/core/cr_tracking.h): it closes on a
// target it sees, prefers the camera to the pose estimates, feeds the target's motion
// forward, holds its offset in the target's frame, climbs to its altitude and respects its
// limits.
#include <QtTest>

#include <cmath>

#include "cr_tracking.h"

namespace {

cr_tracking_input hovering() {
  cr_tracking_input in{};
  in.altitude = 3.0f;
  return in;
}

}  // namespace

class TestFwTracking : public QObject {
  Q_OBJECT
 private slots:
  void closesOnASeenTarget() {
    const cr_tracking_settings *s = cr_tracking_defaults();
    cr_tracking_input in = hovering();
    in.seen = 1;
    in.seen_x = 0.5f;  // ahead and to the left
    in.seen_y = 0.2f;
    cr_tracking_command out{};
    cr_tracking_control(s, &in, &out);
    QVERIFY(std::fabs(out.forward - s->k_position * 0.5f) < 1e-5f);
    QVERIFY(std::fabs(out.lateral - s->k_position * 0.2f) < 1e-5f);
    QVERIFY(std::fabs(out.climb) < 1e-5f);
  }

  void theCameraWinsOverThePoseEstimates() {
    cr_tracking_input in = hovering();
    in.target_x = 5.0f;  // the estimates say 5 m ahead …
    in.seen = 1;         // … the camera says right below
    cr_tracking_command out{};
    cr_tracking_control(cr_tracking_defaults(), &in, &out);
    QVERIFY(std::fabs(out.forward) < 1e-5f && std::fabs(out.lateral) < 1e-5f);
    in.seen = 0;  // without a sighting it flies toward the estimate, within its speed limit
    cr_tracking_control(cr_tracking_defaults(), &in, &out);
    QVERIFY(std::fabs(std::hypot(out.forward, out.lateral) - cr_tracking_defaults()->max_speed) < 1e-4f);
    QVERIFY(out.forward > 0.0f);
  }

  void feedsTheTargetsMotionForward() {
    cr_tracking_input in = hovering();
    in.seen = 1;
    in.target_v = 0.4f;
    in.target_w = 0.2f;
    in.seen_heading = 1;
    in.seen_heading_difference = static_cast<float>(M_PI / 2);  // it drives to our left
    cr_tracking_command out{};
    cr_tracking_control(cr_tracking_defaults(), &in, &out);
    QVERIFY(std::fabs(out.forward) < 1e-5f);
    QVERIFY(std::fabs(out.lateral - 0.4f) < 1e-5f);
    // And turns toward its heading, plus its turn rate, within the limit.
    QVERIFY(std::fabs(out.yaw_rate - cr_tracking_defaults()->max_yaw_rate) < 1e-5f);
  }

  void holdsTheOffsetInTheTargetsFrame() {
    cr_tracking_settings s = *cr_tracking_defaults();
    s.offset_forward = 1.0f;  // hover 1 m ahead of the target
    cr_tracking_input in = hovering();
    in.seen = 1;
    in.seen_heading = 1;
    in.seen_heading_difference = static_cast<float>(M_PI);  // it faces us
    in.seen_x = 1.0f;                                       // 1 m ahead of us, facing us: we are 1 m ahead of it — in place
    cr_tracking_command out{};
    cr_tracking_control(&s, &in, &out);
    QVERIFY2(std::fabs(out.forward) < 1e-5f && std::fabs(out.lateral) < 1e-5f,
             qPrintable(QString("%1 %2").arg(out.forward).arg(out.lateral)));
  }

  void climbsToItsAltitudeWithinTheLimit() {
    cr_tracking_input in = hovering();
    in.altitude = 0.0f;
    cr_tracking_command out{};
    cr_tracking_control(cr_tracking_defaults(), &in, &out);
    QCOMPARE(out.climb, cr_tracking_defaults()->max_climb);
    in.altitude = 3.5f;
    cr_tracking_control(cr_tracking_defaults(), &in, &out);
    QVERIFY(out.climb < 0.0f);
  }
};

QTEST_APPLESS_MAIN(TestFwTracking)
#include "test_fw_tracking.moc"
