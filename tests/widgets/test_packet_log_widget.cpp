// The packet log stores at any rate, shows on refresh(), filters by robot and packet
// name, keeps at most its capacity, pauses and counts per packet type.
#include "support/report_builder.h"
#include "widgets/packet_detail_widget.h"
#include "widgets/packet_log_widget.h"

#include "protocol/layout_loader.h"

#include <QPlainTextEdit>
#include <QSpinBox>
#include <QTextCursor>
#include <QTreeWidget>
#include <QTest>

using namespace cairn;
using cairn::widgets::PacketDetailWidget;
using cairn::widgets::PacketLogModel;
using cairn::widgets::PacketLogWidget;

class TestPacketLogWidget : public QObject {
  Q_OBJECT
 private slots:
  void reportsAndRejectionsAreShownOnRefresh();
  void filtersByRobotAndPacketName();
  void ringBufferKeepsTheNewest();
  void historySettingBoundsTheLog();
  void pauseHoldsTheView();
  void countsPerPacketType();
  void detailHighlightsTheBytesOfTheChosenField();

 private:
  void feedMixedTraffic(PacketLogWidget &w);
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
  const qint64 t0_ = 1'700'000'000'000;
};

void TestPacketLogWidget::feedMixedTraffic(PacketLogWidget &w) {
  w.addReport(testing::makeReport(layout_, 1, "BootUp", testing::bootUp(7), t0_));
  w.addReport(testing::makeReport(layout_, 2, "BootUp", testing::bootUp(3), t0_ + 1));
  for (int i = 0; i < 3; ++i) {
    w.addReport(testing::makeReport(layout_, 1, "CompassData", testing::compassData(10.0 + i), t0_ + 10 + i));
    w.addReport(testing::makeReport(layout_, 2, "CompassData", testing::compassData(20.0 + i), t0_ + 20 + i));
  }
  w.addRejection(QStringLiteral("sim robot 1"), Rejection{RejectReason::BadChecksum, 120, 11}, t0_ + 30);
  ReceivedPacket unknown;
  unknown.packet.src = 2;
  unknown.packet.type = 0x6F;
  unknown.receivedAtMs = t0_ + 31;
  w.addDecodeFailure(2, unknown, QStringLiteral("report type 0x6f is not in robot 2's layout"));
}

void TestPacketLogWidget::reportsAndRejectionsAreShownOnRefresh() {
  PacketLogWidget w;
  feedMixedTraffic(w);
  PacketLogModel *model = w.model();
  QCOMPARE(model->rowCount(), 0);  // stored, not drawn: the view catches up on the frame timer
  w.refresh(t0_ + 40);
  QCOMPARE(model->rowCount(), 10);

  const auto text = [&](int row, int column) { return model->data(model->index(row, column)).toString(); };
  QCOMPARE(text(0, PacketLogModel::NameColumn), QStringLiteral("BootUp"));
  QCOMPARE(text(0, PacketLogModel::TypeColumn), QStringLiteral("0x01"));
  QCOMPARE(text(0, PacketLogModel::DirectionColumn), QStringLiteral("in"));
  QVERIFY2(text(0, PacketLogModel::FieldsColumn).contains(QStringLiteral("boot_count=7")),
           qPrintable(text(0, PacketLogModel::FieldsColumn)));
  QVERIFY(text(0, PacketLogModel::FieldsColumn).contains(QStringLiteral("robot_class=0 (ground)")));
  QVERIFY(text(0, PacketLogModel::RawColumn).startsWith(QStringLiteral("2A 2A FE")));
  QCOMPARE(text(2, PacketLogModel::NameColumn), QStringLiteral("CompassData"));
  QVERIFY(text(2, PacketLogModel::FieldsColumn).startsWith(QStringLiteral("heading=10.00 deg, mx=20.5 uT")));
  QCOMPARE(text(8, PacketLogModel::NameColumn), QStringLiteral("rejected: bad_checksum"));
  QCOMPARE(text(8, PacketLogModel::RobotColumn), QStringLiteral("sim robot 1"));
  QVERIFY(text(8, PacketLogModel::FieldsColumn).contains(QStringLiteral("11 bytes at offset 120")));
  QVERIFY(text(9, PacketLogModel::FieldsColumn).contains(QStringLiteral("not in robot 2's layout")));
  QCOMPARE(text(9, PacketLogModel::TypeColumn), QStringLiteral("0x6f"));
}

void TestPacketLogWidget::filtersByRobotAndPacketName() {
  PacketLogWidget w;
  feedMixedTraffic(w);
  w.refresh(t0_ + 40);
  PacketLogModel *model = w.model();

  w.setRobotFilter(1);
  QCOMPARE(model->rowCount(), 4);  // its boot-up and three compass reports; rejections belong to no robot
  for (int row = 0; row < model->rowCount(); ++row) QCOMPARE(model->entryAt(row)->robot, 1);

  w.setPacketNameFilter(QStringLiteral("compass"));  // case-insensitive part of the name
  QCOMPARE(model->rowCount(), 3);
  w.setRobotFilter(-1);
  QCOMPARE(model->rowCount(), 6);
  w.setPacketNameFilter(QStringLiteral("rejected"));
  QCOMPARE(model->rowCount(), 1);

  // New entries pass the same filter.
  w.addReport(testing::makeReport(layout_, 1, "CompassData", testing::compassData(1), t0_ + 50));
  w.addRejection(QStringLiteral("sim robot 2"), Rejection{RejectReason::Garbage, 0, 4}, t0_ + 51);
  w.refresh(t0_ + 60);
  QCOMPARE(model->rowCount(), 2);
  w.setPacketNameFilter(QString());
  QCOMPARE(model->rowCount(), 12);
}

void TestPacketLogWidget::ringBufferKeepsTheNewest() {
  PacketLogWidget w(100);
  PacketLogModel *model = w.model();
  for (int i = 0; i < 60; ++i) w.addReport(testing::makeReport(layout_, 1, "CompassData", testing::compassData(i), t0_ + i));
  w.refresh(t0_ + 100);
  QCOMPARE(model->rowCount(), 60);
  for (int i = 60; i < 250; ++i)
    w.addReport(testing::makeReport(layout_, 1 + i % 2, "CompassData", testing::compassData(i), t0_ + i));
  w.refresh(t0_ + 300);
  QCOMPARE(model->storedCount(), std::size_t(100));
  QCOMPARE(model->rowCount(), 100);
  QCOMPARE(model->totalAppended(), quint64(250));
  QCOMPARE(model->entryAt(0)->timeMs, t0_ + 150);  // the oldest 150 are gone
  QCOMPARE(model->entryAt(99)->timeMs, t0_ + 249);

  w.setRobotFilter(2);  // refiltering sees only what the ring still holds
  QCOMPARE(model->rowCount(), 50);
}

void TestPacketLogWidget::historySettingBoundsTheLog() {
  PacketLogWidget w(1000);
  PacketLogModel *model = w.model();
  auto *keep = w.findChild<QSpinBox *>(QStringLiteral("packetHistory"));
  QVERIFY(keep);
  QCOMPARE(keep->value(), 1000);
  for (int i = 0; i < 250; ++i) w.addReport(testing::makeReport(layout_, 1, "CompassData", testing::compassData(i), t0_ + i));
  w.refresh(t0_ + 300);
  QCOMPARE(model->rowCount(), 250);
  // Fewer kept: the oldest go at once, in one removal.
  w.setHistoryLimit(120);
  QCOMPARE(model->capacity(), std::size_t(120));
  QCOMPARE(model->storedCount(), std::size_t(120));
  QCOMPARE(model->rowCount(), 120);
  QCOMPARE(model->entryAt(0)->timeMs, t0_ + 130);
  // More kept (from the spin box, as the operator does): the log grows to it.
  keep->setValue(300);
  QCOMPARE(w.historyLimit(), 300);
  for (int i = 250; i < 600; ++i) w.addReport(testing::makeReport(layout_, 1, "CompassData", testing::compassData(i), t0_ + i));
  w.refresh(t0_ + 700);
  QCOMPARE(model->storedCount(), std::size_t(300));
  QCOMPARE(model->entryAt(299)->timeMs, t0_ + 599);
}

void TestPacketLogWidget::pauseHoldsTheView() {
  PacketLogWidget w(50);
  PacketLogModel *model = w.model();
  for (int i = 0; i < 10; ++i) w.addReport(testing::makeReport(layout_, 1, "CompassData", testing::compassData(i), t0_ + i));
  w.refresh(t0_ + 20);
  w.setPaused(true);
  for (int i = 10; i < 200; ++i) w.addReport(testing::makeReport(layout_, 1, "CompassData", testing::compassData(i), t0_ + i));
  w.refresh(t0_ + 300);
  QCOMPARE(model->rowCount(), 10);
  QCOMPARE(model->entryAt(0)->timeMs, t0_);
  QVERIFY(model->storedCount() <= 100);  // while paused: the frozen view plus at most 50 newer
  w.setPaused(false);
  w.refresh(t0_ + 340);
  QCOMPARE(model->rowCount(), 50);
  QCOMPARE(model->entryAt(49)->timeMs, t0_ + 199);
}

void TestPacketLogWidget::countsPerPacketType() {
  PacketLogWidget w;
  feedMixedTraffic(w);
  w.refresh(t0_);
  w.refresh(t0_ + 1000);  // rates are computed once a second
  const auto counts = w.shownTypeCounts();
  QMap<QString, quint64> byName;
  for (const auto &[name, count] : counts) byName[name] = count;
  QCOMPARE(byName.value(QStringLiteral("CompassData")), quint64(6));
  QCOMPARE(byName.value(QStringLiteral("BootUp")), quint64(2));
  QCOMPARE(byName.value(QStringLiteral("rejected: bad_checksum")), quint64(1));
  QCOMPARE(byName.value(QStringLiteral("type 0x6f")), quint64(1));
  QCOMPARE(w.model()->typeCounts().value(QStringLiteral("CompassData")).perSecond, 6.0);
}

// BootUp: firmware_version u16, robot_class u8, module_mask u32, tick_ms u8, boot_count u16
// after the six bytes of header, dst, size, src and type (resources/protocol/cairn-robot.json).
void TestPacketLogWidget::detailHighlightsTheBytesOfTheChosenField() {
  PacketLogWidget w;
  w.resize(1200, 700);
  const DecodedReport boot = testing::makeReport(layout_, 3, "BootUp", testing::bootUp(7), t0_);
  w.addReport(boot);
  w.refresh(t0_ + 10);
  PacketDetailWidget *detail = w.detail();
  detail->showEntry(widgets::PacketLogEntry::fromReport(boot));
  QVERIFY(detail->text().contains(QStringLiteral("boot_count = 7")));
  QVERIFY(detail->text().contains(QStringLiteral("raw: ")));

  QVERIFY(detail->selectField(QStringLiteral("boot_count")));
  QCOMPARE(detail->highlightedBytes(), (QList<QPair<int, int>>{{14, 16}}));
  QVERIFY(detail->selectField(QStringLiteral("module_mask")));
  QCOMPARE(detail->highlightedBytes(), (QList<QPair<int, int>>{{9, 13}}));
  QVERIFY(detail->selectField(QStringLiteral("src")));
  QCOMPARE(detail->highlightedBytes(), (QList<QPair<int, int>>{{4, 5}}));
  QVERIFY(detail->selectField(QStringLiteral("checksum")));
  QCOMPARE(detail->highlightedBytes(), (QList<QPair<int, int>>{{16, 17}}));
  // The highlighted text is the byte itself: the source ID 03.
  QVERIFY(detail->selectField(QStringLiteral("src")));
  const QList<QTextEdit::ExtraSelection> marks = detail->bytesView()->extraSelections();
  QCOMPARE(marks.size(), 1);
  QCOMPARE(marks.front().cursor.selectedText(), QStringLiteral("03"));

  // A click on a byte picks its field: byte 11 is inside module_mask.
  QTextCursor c(detail->bytesView()->document());
  c.setPosition(6 + 3 * 11 + 1);  // inside byte 11
  detail->bytesView()->setTextCursor(c);
  QCOMPARE(detail->fieldTable()->currentItem()->text(PacketDetailWidget::FieldColumn), QStringLiteral("module_mask"));
  QCOMPARE(detail->highlightedBytes(), (QList<QPair<int, int>>{{9, 13}}));
}

QTEST_MAIN(TestPacketLogWidget)
#include "test_packet_log_widget.moc"
