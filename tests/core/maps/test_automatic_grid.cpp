// Automatic grid from a plan (SPEC §6): a synthetic plan whose cells hold known white
// percentages, at and around both thresholds, with partial cells at two edges.
#include "maps/automatic_grid.h"

#include <QtTest>

#include <limits>

using namespace cairn::maps;

namespace {

constexpr CellState F = CellState::Free, O = CellState::Occupied, U = CellState::Unknown;

// White pixels per full 10 × 10 px cell and what free = 90 %, unknown = 50 % make of them.
struct Pattern {
  int white;
  CellState expected;
};
const Pattern kFullCell[] = {{100, F}, {90, F}, {89, U}, {50, U}, {49, O}, {0, O}};
// Partial cells hold 50, 50 or 25 pixels: all white, 60 % white, none white.
const std::pair<double, CellState> kPartialCell[] = {{1.0, F}, {0.6, U}, {0.0, O}};

}  // namespace

class TestAutomaticGrid : public QObject {
  Q_OBJECT
 private slots:
  void everyCellClassifiedAsExpected() {
    // 2 cm per pixel, 20 cm cells → 10 px cells; 205 × 95 px leaves a 5 px partial column
    // on the right and a 5 px partial row at the top (the plan's first image rows).
    const int width = 205, height = 95, cellPx = 10;
    const int cols = 21, rows = 10;
    cv::Mat plan(height, width, CV_8UC1, cv::Scalar(0));
    std::vector<CellState> expected(static_cast<std::size_t>(cols * rows));
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        // Cell (c, r) in image pixels: rows count from the bottom of the plan.
        const int x0 = c * cellPx, x1 = std::min(width, x0 + cellPx);
        const int yBottom = height - r * cellPx, yTop = std::max(0, yBottom - cellPx);
        const int n = (x1 - x0) * (yBottom - yTop);
        int white;
        CellState want;
        if (n == cellPx * cellPx) {
          const Pattern &p = kFullCell[(c + 7 * r) % 6];
          white = p.white;
          want = p.expected;
        } else {
          const auto &p = kPartialCell[(c + r) % 3];
          white = static_cast<int>(p.first * n + 0.5);
          want = p.second;
        }
        int k = 0;
        for (int y = yTop; y < yBottom; ++y)
          for (int x = x0; x < x1; ++x) plan.at<uint8_t>(y, x) = k++ < white ? 255 : 30;
        expected[static_cast<std::size_t>(r * cols + c)] = want;
      }
    }
    AutomaticGridOptions options;
    options.cellWidthCm = options.cellHeightCm = 20.0;
    options.cmPerPixel = 2.0;
    options.freePercent = 90.0;
    options.unknownPercent = 50.0;
    options.origin = {1.0, -2.0};
    const auto result = automaticGridFromPlan(plan, options);
    QVERIFY2(result.ok(), result.error().c_str());
    const OccupancyGrid &g = result.value();
    QCOMPARE(g.cols(), cols);
    QCOMPARE(g.rows(), rows);
    QCOMPARE(g.cellWidth(), 0.2);
    QCOMPARE(g.extentWidth(), 4.1);
    QCOMPARE(g.extentHeight(), 1.9);
    QCOMPARE(g.origin(), (WorldPoint{1.0, -2.0}));
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        if (g.at(c, r) != expected[static_cast<std::size_t>(r * cols + c)])
          QFAIL(qPrintable(QString("cell (%1, %2): got %3, expected %4")
                               .arg(c)
                               .arg(r)
                               .arg(int(g.at(c, r)))
                               .arg(int(expected[static_cast<std::size_t>(r * cols + c)]))));
  }

  void rectangularCellsAndOrientation() {
    // A black band along the plan's top edge must land in the grid's top row.
    cv::Mat plan(60, 90, CV_8UC1, cv::Scalar(255));
    plan.rowRange(0, 20).setTo(0);
    AutomaticGridOptions options;
    options.cellWidthCm = 30.0;
    options.cellHeightCm = 20.0;
    const auto g = automaticGridFromPlan(plan, options);
    QVERIFY2(g.ok(), g.error().c_str());
    QCOMPARE(g->cols(), 3);
    QCOMPARE(g->rows(), 3);
    for (int c = 0; c < 3; ++c) {
      QCOMPARE(g->at(c, 2), O);
      QCOMPARE(g->at(c, 1), F);
      QCOMPARE(g->at(c, 0), F);
    }
  }

  void badOptionsAreErrors() {
    const cv::Mat plan(10, 10, CV_8UC1, cv::Scalar(255));
    AutomaticGridOptions o;
    o.unknownPercent = 95.0;
    QVERIFY(automaticGridFromPlan(plan, o).error().find("unknown threshold (95 %) is above the free threshold") !=
            std::string::npos);
    o = {};
    o.cellWidthCm = 0.0;
    QVERIFY(!automaticGridFromPlan(plan, o).ok());
    o = {};
    o.freePercent = 120.0;
    QVERIFY(!automaticGridFromPlan(plan, o).ok());
    QVERIFY(!automaticGridFromPlan(cv::Mat(), {}).ok());
    QVERIFY(!automaticGridFromPlan(cv::Mat(5, 5, CV_8UC3), {}).ok());
  }

  // Issue 20: a cell a trillion times the plan (or a scale as small) gave 0 columns and an
  // out-of-bounds write; a tiny cell overflowed int. Each is an error naming the cell size.
  void absurdCellSizeOrScaleIsAnError_data() {
    QTest::addColumn<double>("cellCm");
    QTest::addColumn<double>("cmPerPixel");
    QTest::newRow("huge cell") << 1e12 << 1.0;
    QTest::newRow("tiny scale") << 50.0 << 1e-11;
    QTest::newRow("tiny cell") << 1e-12 << 1.0;
    QTest::newRow("huge scale") << 50.0 << 1e300;
    QTest::newRow("infinite cell") << std::numeric_limits<double>::infinity() << 1.0;
  }
  void absurdCellSizeOrScaleIsAnError() {
    QFETCH(double, cellCm);
    QFETCH(double, cmPerPixel);
    const cv::Mat plan(40, 60, CV_8UC1, cv::Scalar(255));
    AutomaticGridOptions o;
    o.cellWidthCm = o.cellHeightCm = cellCm;
    o.cmPerPixel = cmPerPixel;
    const auto g = automaticGridFromPlan(plan, o);
    QVERIFY(!g.ok());
    QVERIFY2(g.error().find("cell size") != std::string::npos, g.error().c_str());
  }

  void cellLargerThanPlanIsOneCell() {
    // A partial cell counts: a 10 m cell on a 60 × 40 cm plan is one free cell, not zero.
    const cv::Mat plan(40, 60, CV_8UC1, cv::Scalar(255));
    AutomaticGridOptions o;
    o.cellWidthCm = o.cellHeightCm = 1000.0;
    const auto g = automaticGridFromPlan(plan, o);
    QVERIFY2(g.ok(), g.error().c_str());
    QCOMPARE(g->cols(), 1);
    QCOMPARE(g->rows(), 1);
    QCOMPARE(g->at(0, 0), F);
  }
};

QTEST_GUILESS_MAIN(TestAutomaticGrid)
#include "test_automatic_grid.moc"
