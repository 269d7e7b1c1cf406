// The robot list (issue 21): a height that fits its rows, a mode column that does not jump,
// and team robots from the database listed greyed until they are heard.
#include "widgets/robot_list_widget.h"

#include "protocol/layout_loader.h"

#include <QHeaderView>
#include <QTableWidget>
#include <QTest>

using namespace cairn;
using cairn::widgets::RobotListWidget;

namespace {
RobotInfo heardRobot(int id) {
  RobotInfo r;
  r.id = uint8_t(id);
  r.linkName = QStringLiteral("radio");
  r.layout = builtinRobotLayout();
  r.lastHeardMs = 1'000;
  r.packets = 3;
  return r;
}
}  // namespace

class TestRobotListWidget : public QObject {
  Q_OBJECT
 private slots:
  void configuredRobotsAreGreyedUntilHeard() {
    RobotListWidget list;
    list.setConfiguredRobot(4, QStringLiteral("scout"), QStringLiteral("udp:47000"));
    list.setConfiguredRobot(9, QString(), QString());
    list.showRobots({heardRobot(2)}, {}, 1'500);
    QCOMPARE(list.rowCount(), 3);
    // Sorted by ID: the heard robot 2, then the two configured ones.
    QCOMPARE(list.cellText(0, RobotListWidget::IdColumn), QStringLiteral("2"));
    QVERIFY(!list.rowIsSilentConfigured(0));
    QCOMPARE(list.cellText(1, RobotListWidget::IdColumn), QStringLiteral("4"));
    QVERIFY(list.rowIsSilentConfigured(1));
    QCOMPARE(list.cellText(1, RobotListWidget::NameColumn), QStringLiteral("scout"));
    QCOMPARE(list.cellText(1, RobotListWidget::LinkColumn), QStringLiteral("udp:47000"));
    QCOMPARE(list.cellText(1, RobotListWidget::LinkStateColumn), QStringLiteral("not heard yet"));
    QCOMPARE(list.cellText(2, RobotListWidget::LinkColumn), QStringLiteral("no link set"));
    auto *table = list.findChild<QTableWidget *>(QStringLiteral("robotTable"));
    const QColor grey = list.palette().color(QPalette::Disabled, QPalette::Text);
    QCOMPARE(table->item(1, RobotListWidget::NameColumn)->foreground().color(), grey);
    QVERIFY(!table->item(1, RobotListWidget::IdColumn)->toolTip().isEmpty());

    // Robot 4 is heard: the same row, live, in the normal colour.
    RobotInfo four = heardRobot(4);
    four.name = QStringLiteral("scout");
    list.showRobots({heardRobot(2), four}, {}, 2'000);
    QCOMPARE(list.rowCount(), 3);
    QVERIFY(!list.rowIsSilentConfigured(1));
    QCOMPARE(list.cellText(1, RobotListWidget::LinkColumn), QStringLiteral("radio"));
    QCOMPARE(list.cellText(1, RobotListWidget::PacketsColumn), QStringLiteral("3"));
    QVERIFY(table->item(1, RobotListWidget::NameColumn)->foreground().style() == Qt::NoBrush);
    QVERIFY(list.rowIsSilentConfigured(2));
  }

  // The Clock column (issue 16): the console's estimate of each robot's clock; a robot
  // without one (firmware 1.1) shows "—"; a restarted estimate is said in the tooltip.
  void clocksAreShownPerRobot() {
    RobotListWidget list;
    list.noteClock(2, {80.4, 6.2, 12.3, 0});
    list.noteClock(5, {-20.0, std::numeric_limits<double>::infinity(), -0.2, 1});
    list.showRobots({heardRobot(2), heardRobot(3), heardRobot(5)}, {}, 1'500);
    QCOMPARE(list.cellText(0, RobotListWidget::ClockColumn), QStringLiteral("80 ± 6 ppm"));
    QCOMPARE(list.cellText(1, RobotListWidget::ClockColumn), QStringLiteral("—"));
    QCOMPARE(list.cellText(2, RobotListWidget::ClockColumn), QStringLiteral("measuring"));
    auto *table = list.findChild<QTableWidget *>(QStringLiteral("robotTable"));
    QCOMPARE(table->item(0, RobotListWidget::ClockColumn)->toolTip(),
             QStringLiteral("latest report 12 ms later than the fastest path"));
    QVERIFY(table->item(1, RobotListWidget::ClockColumn)->toolTip().isEmpty());
    QVERIFY(table->item(2, RobotListWidget::ClockColumn)->toolTip().contains(QStringLiteral("afresh 1 time")));
    QVERIFY(!table->horizontalHeaderItem(RobotListWidget::ClockColumn)->toolTip().isEmpty());
  }

  void heightFitsItsRowsAndModeWidthIsFixed() {
    RobotListWidget list;
    list.showRobots({heardRobot(1)}, {}, 1'500);
    const int one = list.sizeHint().height();
    list.showRobots({heardRobot(1), heardRobot(2)}, {}, 1'500);
    const int two = list.sizeHint().height();
    auto *table = list.findChild<QTableWidget *>(QStringLiteral("robotTable"));
    const int row = table->verticalHeader()->defaultSectionSize();
    QCOMPARE(two - one, row);  // one row more, one row taller
    // Far less than a fifth of a 1080-px screen for two robots.
    QVERIFY2(two < 150, qPrintable(QString::number(two)));
    QList<RobotInfo> many;
    for (int id = 1; id <= 20; ++id) many << heardRobot(id);
    list.showRobots(many, {}, 1'500);
    QCOMPARE(list.sizeHint().height(), one + (RobotListWidget::kMaxRowsShown - 1) * row);  // then it scrolls
    QCOMPARE(table->maximumHeight(), list.sizeHint().height());

    // The mode column keeps its width whatever the mode says.
    QCOMPARE(table->horizontalHeader()->sectionResizeMode(RobotListWidget::ModeColumn), QHeaderView::Interactive);
    const int width = table->columnWidth(RobotListWidget::ModeColumn);
    QVERIFY(width >= table->fontMetrics().horizontalAdvance(QStringLiteral("semi autonomous")));
    list.showRobots(many, {}, 1'600);
    QCOMPARE(table->columnWidth(RobotListWidget::ModeColumn), width);
  }
};

QTEST_MAIN(TestRobotListWidget)
#include "test_robot_list_widget.moc"
