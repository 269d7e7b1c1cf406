// The Pose Fusion tab (issue 16): a real filter stepped through a turn with a biased gyro,
// its trace with compass readings used and refused and late vision headings, shown by the
// widget. The plot must give headings and offsets their own panes with the sources as
// series (readings as dots, wrapped without a line across ±180°), the table the filter's
// estimates with 2σ in the shown units, the verdicts the filter's counts and the vision
// latency; a robot without an IMU shows no numbers, only why.
#include "widgets/pose_fusion_widget.h"

#include "fusion/pose_fusion_filter.h"

#include <QLocale>
#include <QTableWidget>
#include <QtTest>

#include <cmath>

using namespace cairn;
using namespace cairn::widgets;

namespace {

const PlotSeries *seriesNamed(const TimePlotWidget &plot, const QString &name, const QString &unit) {
  for (const PlotSeries &s : plot.series())
    if (s.name == name && s.unit == unit) return &s;
  return nullptr;
}

}  // namespace

class TestPoseFusionWidget : public QObject {
  Q_OBJECT

 private slots:
  void showsSourcesEstimatesAndVerdicts() {
    fusion::PoseFusionOptions options;
    options.useAccelerometer = false;
    fusion::PoseFusionFilter filter(options, 0, 0, 3.0, 0.0);
    fusion::HeadingTrace trace;
    const double w = 0.3, bias = 0.004, dt = 0.1, b = options.wheelBase;
    double gyro = 3.0;
    for (int k = 1; k <= 300; ++k) {
      const double t = k * dt, truth = 3.0 + w * t;
      fusion::MotionInput u;
      u.time = t;
      u.dt = dt;
      u.leftTravel = (0.2 - w * b / 2) * dt;
      u.rightTravel = (0.2 + w * b / 2) * dt;
      u.gyroRate = w + bias;
      u.hasAccel = false;
      QVERIFY(filter.step(u));
      gyro += u.gyroRate * dt;
      trace.addStep({t, truth, gyro, filter.heading()});
      if (k % 10 == 0) {
        const bool refuse = k == 150;  // one reading 20° off: the gate refuses it
        const double reading = std::remainder(truth + (refuse ? 0.35 : 0.0), 2 * M_PI);
        const bool used = filter.addCompass(t, reading, 50.0) == fusion::CompassVerdict::Accepted;
        QCOMPARE(used, !refuse);
        trace.addCompass({t, reading, used});
      }
      if (k % 5 == 0 && k > 5) {
        const double taken = t - 0.2;
        const double heading = std::remainder(3.0 + w * taken, 2 * M_PI);
        QCOMPARE(filter.addAbsoluteHeading(taken, heading), fusion::DelayedVerdict::Applied);
        trace.addVision({taken, heading, true, 0.2});
      }
    }

    PoseFusionWidget widget;
    widget.resize(1100, 700);
    widget.show();
    widget.showRobot(7, &trace, &filter, QStringLiteral("SLAM's motion input is the wheel odometry."), 4);
    QVERIFY(widget.headline().contains(QStringLiteral("Robot 7")));
    QVERIFY(widget.headline().contains(QStringLiteral("wheel odometry")));

    // Two panes: the headings and their offsets from the fused one.
    const TimePlotWidget &plot = *widget.plot();
    QCOMPARE(plot.paneUnits(), (QStringList{QStringLiteral("°"), QStringLiteral("° off fused")}));
    for (const char *name : {"wheels", "gyro (raw)", "fused", "compass (used)", "compass (refused)", "vision"})
      QVERIFY2(seriesNamed(plot, QLatin1String(name), QStringLiteral("°")), name);
    const PlotSeries *fused = seriesNamed(plot, QStringLiteral("fused"), QStringLiteral("°"));
    const PlotSeries *compass = seriesNamed(plot, QStringLiteral("compass (used)"), QStringLiteral("°"));
    const PlotSeries *refused = seriesNamed(plot, QStringLiteral("compass (refused)"), QStringLiteral("°"));
    QVERIFY(!fused->dots && compass->dots && refused->dots);
    QCOMPARE(refused->points.size(), std::size_t(1));
    // The last 60 s of the run, right edge = the trace's latest step.
    QCOMPARE(fused->points.back().x(), 0.0);
    QVERIFY(fused->points.front().x() >= -plot.timeSpan() * 1.06);
    // The heading passes +180° (3.0 rad + 0.3 rad/s): wrapped, with a gap, never a line across.
    int gaps = 0;
    for (std::size_t i = 1; i < fused->points.size(); ++i) {
      const QPointF a = fused->points[i - 1], c = fused->points[i];
      if (!std::isfinite(c.y())) ++gaps;
      if (std::isfinite(a.y()) && std::isfinite(c.y())) QVERIFY(std::fabs(c.y() - a.y()) < 30.0);
      if (std::isfinite(c.y())) QVERIFY(c.y() > -180.0 - 1e-9 && c.y() <= 180.0 + 1e-9);
    }
    QVERIFY(gaps >= 1);
    // Offsets: the raw gyro runs away by its bias, the refused reading stands 20° off.
    const PlotSeries *gyroOff = seriesNamed(plot, QStringLiteral("gyro (raw)"), QStringLiteral("° off fused"));
    QVERIFY(gyroOff);
    QVERIFY2(gyroOff->points.back().y() > 3.0, qPrintable(QString::number(gyroOff->points.back().y())));
    const PlotSeries *refusedOff = seriesNamed(plot, QStringLiteral("compass (refused)"), QStringLiteral("° off fused"));
    QVERIFY(refusedOff && std::fabs(refusedOff->points.front().y() - 20.0) < 2.0);

    // The estimates in the shown units, ± 2σ from the covariance.
    const QTableWidget &table = *widget.estimates();
    const QLocale locale;
    const double biasShown = filter.state()[fusion::kGyroBias] * 180.0 / M_PI;
    QCOMPARE(table.item(PoseFusionWidget::GyroBiasRow, PoseFusionWidget::EstimateColumn)->text(),
             locale.toString(biasShown, 'f', 4));
    QVERIFY2(std::fabs(biasShown - bias * 180 / M_PI) < 0.1, qPrintable(QString::number(biasShown)));
    const double twoSigma = 2 * std::sqrt(filter.covariance()(fusion::kLeftScale, fusion::kLeftScale)) * 100.0;
    QCOMPARE(table.item(PoseFusionWidget::LeftScaleRow, PoseFusionWidget::TwoSigmaColumn)->text(),
             locale.toString(twoSigma, 'f', 4));
    QCOMPARE(table.item(PoseFusionWidget::GyroBiasRow, PoseFusionWidget::UnitColumn)->text(), QStringLiteral("°/s"));
    QVERIFY(table.isRowHidden(PoseFusionWidget::AccelBiasRow));  // no accelerometer: nothing learnt
    QVERIFY(!table.isRowHidden(PoseFusionWidget::CompassBiasRow));

    // Verdicts: the filter's counts, the firmware's refusals, the vision latency.
    const QString verdicts = widget.verdicts();
    QVERIFY2(verdicts.contains(QStringLiteral("%1 used").arg(filter.counters().compassAccepted)), qPrintable(verdicts));
    QVERIFY(verdicts.contains(QStringLiteral("1 refused, too far from the estimate")));
    QVERIFY(verdicts.contains(QStringLiteral("4 refused by the firmware")));
    QVERIFY(verdicts.contains(QStringLiteral("200 ms last, 200 ms mean")));
    QVERIFY(verdicts.contains(QStringLiteral("%1 applied").arg(filter.counters().visionApplied)));

    // It renders (the dots and the gaps) without trouble.
    QImage image(widget.size(), QImage::Format_ARGB32);
    widget.render(&image);
    QVERIFY(!image.isNull());

    // A robot without an IMU: why there is nothing, and no stale numbers.
    widget.showRobot(8, nullptr, nullptr, QString(), 0);
    QVERIFY(widget.headline().contains(QStringLiteral("no IMU")));
    QVERIFY(widget.plot()->series().isEmpty());
    QCOMPARE(table.item(PoseFusionWidget::GyroBiasRow, PoseFusionWidget::EstimateColumn)->text(), QStringLiteral("—"));
    QVERIFY(widget.verdicts().isEmpty());
  }
};

QTEST_MAIN(TestPoseFusionWidget)
#include "test_pose_fusion_widget.moc"
