// The Links tab as a connection manager, driven as an operator would (offscreen): the
// serial port details and the UDP/TCP forms, a replay added from a recorded SQLite file
// (its sessions listed, speed chosen) whose reports reach the window, pause, seek, and
// removing a link at runtime.

#include "console/connection_manager_wiring.h"
#include "console/main_window.h"

#include "links/link.h"
#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"
#include "store/report_writer.h"
#include "recording/session_recorder.h"
#include "widgets/connection_manager_widget.h"
#include "widgets/link_status_widget.h"
#include "widgets/robot_list_widget.h"

#include "support/report_builder.h"

#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

using namespace cairn;
using widgets::ConnectionManagerWidget;

namespace {

Packet odometryPacket(const ProtocolLayoutPtr &layout, uint8_t robot, int i) {
  return testing::reportPacket(layout, robot, "DeadReckoningData",
                               {{"time", {i * 0.05}},
                                {"x", {i * 0.01}},
                                {"y", {0.5}},
                                {"theta", {0.1}},
                                {"v", {0.2}},
                                {"w", {0}},
                                {"left_ticks", {double(i)}},
                                {"right_ticks", {double(i)}}});
}

}  // namespace

class TestConnectionManager : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString db_;
  const int packets_ = 120;  // two robots, 50 ms apart: a 6 s session
  ProtocolLayoutPtr layout_ = builtinRobotLayout();

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    dir_.setAutoRemove(!qEnvironmentVariableIsSet("CAIRN_TEST_KEEP_FILES"));  // keep the recording to look at it
    db_ = dir_.filePath(QStringLiteral("recorded.db"));
    const StoreSettings store = StoreSettings::sqliteFile(db_);
    ReportWriter writer(store);
    QCOMPARE(writer.start(), QString());
    SessionRecorder recorder(store, &writer);
    QCOMPARE(recorder.begin(QStringLiteral("two robots")), QString());
    for (int i = 0; i < packets_; ++i)
      recorder.recordPackets(QStringLiteral("radio"),
                             {ReceivedPacket{odometryPacket(layout_, i % 2 ? 7 : 6, i), 1700000000000 + i * 50}});
    QVERIFY(writer.flush(10000));
    recorder.end();
    if (!dir_.autoRemove()) qInfo("recorded session kept in %s", qPrintable(db_));
  }

  void serialUdpAndTcpFormsDescribeTheirLinks() {
    auto *status = new widgets::LinkStatusWidget;  // the manager lays it out and owns it
    ConnectionManagerWidget manager(status);
    widgets::SerialPortDetails usb;
    usb.name = QStringLiteral("ttyUSB0");
    usb.systemLocation = QStringLiteral("/dev/ttyUSB0");
    usb.description = QStringLiteral("FT232R USB UART");
    usb.manufacturer = QStringLiteral("FTDI");
    usb.serialNumber = QStringLiteral("A10K3XYZ");
    usb.vendorId = 0x0403;
    usb.productId = 0x6001;
    widgets::SerialPortDetails plain;
    plain.name = QStringLiteral("ttyS0");
    plain.systemLocation = QStringLiteral("/dev/ttyS0");
    manager.setSerialPorts({plain, usb});
    QTableWidget *ports = manager.serialTable();
    QCOMPARE(ports->rowCount(), 2);
    QCOMPARE(ports->item(1, ConnectionManagerWidget::VidPidColumn)->text(), QStringLiteral("0403:6001"));
    QCOMPARE(ports->item(1, ConnectionManagerWidget::ManufacturerColumn)->text(), QStringLiteral("FTDI"));
    QCOMPARE(ports->item(1, ConnectionManagerWidget::SerialNumberColumn)->text(), QStringLiteral("A10K3XYZ"));
    QCOMPARE(ports->item(0, ConnectionManagerWidget::VidPidColumn)->text(), QString());

    QString why;
    manager.kindTabs()->setCurrentIndex(ConnectionManagerWidget::SerialPage);
    QVERIFY(!manager.settingsFromForm(&why));
    QVERIFY2(why.contains(QLatin1String("serial port")), qPrintable(why));
    ports->selectRow(1);
    manager.baudCombo()->setCurrentText(QStringLiteral("115200"));
    auto s = manager.settingsFromForm(&why);
    QVERIFY2(s, qPrintable(why));
    QCOMPARE(s->uri(), QStringLiteral("serial:/dev/ttyUSB0@115200"));
    manager.baudCombo()->setCurrentText(QStringLiteral("fast"));
    QVERIFY(!manager.settingsFromForm(&why));

    manager.kindTabs()->setCurrentIndex(ConnectionManagerWidget::UdpPage);
    manager.udpLocalPort()->setValue(5611);
    QCOMPARE(manager.settingsFromForm(&why)->uri(), QStringLiteral("udp:5611"));
    manager.udpPeerHost()->setText(QStringLiteral("10.0.0.7"));
    QVERIFY(!manager.settingsFromForm(&why));  // a host without a port
    manager.udpPeerPort()->setValue(5601);
    QCOMPARE(manager.settingsFromForm(&why)->uri(), QStringLiteral("udp:5611>10.0.0.7:5601"));

    manager.kindTabs()->setCurrentIndex(ConnectionManagerWidget::TcpPage);
    manager.tcpHost()->setText(QStringLiteral("robot.lan"));
    manager.tcpPort()->setValue(7000);
    manager.linkName()->setText(QStringLiteral("lab robot"));
    s = manager.settingsFromForm(&why);
    QCOMPARE(s->uri(), QStringLiteral("tcp:robot.lan:7000"));
    QCOMPARE(s->name, QStringLiteral("lab robot"));
  }

  void replayFromARecordedFileReachesTheWindow() {
    console::ConsoleOptions options;
    options.simulate = false;
    console::MainWindow window(options);
    window.resize(1400, 900);
    window.show();
    window.start();
    QVERIFY(window.showTab(QStringLiteral("links")));
    ConnectionManagerWidget *manager = window.connectionManager()->widget();
    QCOMPARE(window.tabs()->currentWidget(), manager);
    int reports = 0;
    connect(window.coordinator(), &Coordinator::reportReceived, this, [&] { ++reports; });

    // A file that is no database: the session list says why.
    const QString junk = dir_.filePath(QStringLiteral("junk.db"));
    {
      QFile f(junk);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(QByteArray(2048, 'j'));
    }
    manager->kindTabs()->setCurrentIndex(ConnectionManagerWidget::ReplayPage);
    manager->chooseReplayDatabase(junk);
    QCOMPARE(manager->replaySessions()->count(), 0);
    QTest::mouseClick(manager->addButton(), Qt::LeftButton);
    QVERIFY2(manager->message()->text().contains(QLatin1String("no session")), qPrintable(manager->message()->text()));
    QCOMPARE(window.links().size(), 0);

    // The recorded file: one session, replayed as fast as possible.
    manager->chooseReplayDatabase(db_);
    QCOMPARE(manager->replaySessions()->count(), 1);
    QVERIFY2(manager->replaySessions()->currentText().contains(QStringLiteral("%1 packets").arg(packets_)),
             qPrintable(manager->replaySessions()->currentText()));
    manager->replaySpeed()->setCurrentIndex(manager->replaySpeed()->findData(0.0));
    manager->linkName()->setText(QStringLiteral("replay fast"));
    QTest::mouseClick(manager->addButton(), Qt::LeftButton);
    QCOMPARE(window.links().size(), 1);
    Link *fast = window.links().first();
    QVERIFY(fast->settings().kind == LinkKind::Replay);
    QTRY_COMPARE_WITH_TIMEOUT(reports, packets_, 10000);
    QTRY_VERIFY_WITH_TIMEOUT(fast->state() == LinkState::Closed, 5000);
    QVERIFY2(fast->stateReason().startsWith(QLatin1String("end of session")), qPrintable(fast->stateReason()));
    QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->rowCount(), 2, 3000);
    QTRY_VERIFY(manager->replayStatus()->text().contains(QLatin1String("end of session")));
    QVERIFY(manager->replayStatus()->text().contains(QStringLiteral("%1 packets").arg(packets_)));
    QCOMPARE(window.linkStatus()->rowCount(), 1);
    QTRY_COMPARE(window.linkStatus()->cellText(0, widgets::LinkStatusWidget::PacketsInColumn), QString::number(packets_));

    // The same session again at 1×: pause holds it, a seek jumps to the last second.
    manager->replaySpeed()->setCurrentIndex(manager->replaySpeed()->findData(1.0));
    manager->linkName()->setText(QStringLiteral("replay 1x"));
    QTest::mouseClick(manager->addButton(), Qt::LeftButton);
    QCOMPARE(window.links().size(), 2);
    Link *slow = window.links().last();
    const int before = reports;
    QTRY_VERIFY_WITH_TIMEOUT(reports >= before + 3, 5000);
    manager->window()->activateWindow();
    QTRY_COMPARE(manager->replayLinks()->count(), 2);
    manager->replayLinks()->setCurrentText(QStringLiteral("replay 1x"));
    QTRY_VERIFY(manager->pauseButton()->isEnabled());
    QTest::mouseClick(manager->pauseButton(), Qt::LeftButton);
    QTRY_VERIFY(slow->replayProgress().paused);
    QTRY_COMPARE(manager->pauseButton()->text(), QStringLiteral("Resume"));
    QTest::qWait(150);
    const int held = reports;
    QTest::qWait(400);  // eight packets' worth at 1×
    QCOMPARE(reports, held);
    manager->seekSlider()->setValue(manager->seekSlider()->maximum() * 5 / 6);  // 5 s into 6 s
    emit manager->seekSlider()->sliderReleased();
    QTest::mouseClick(manager->pauseButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(slow->state() == LinkState::Closed, 5000);
    // From 5.0 s on: the packets recorded at 5.00 s … 5.95 s.
    QCOMPARE(reports - held, packets_ - 100);

    // Remove the first replay at runtime.
    manager->openLinks()->setCurrentText(QStringLiteral("replay fast"));
    QTest::mouseClick(manager->removeButton(), Qt::LeftButton);
    QCOMPARE(window.links().size(), 1);
    QCOMPARE(window.links().first()->settings().name, QStringLiteral("replay 1x"));
    QCOMPARE(window.linkStatus()->rowCount(), 1);
    QTRY_COMPARE(manager->openLinks()->count(), 1);
  }

  void linkReplayUriOpensFromTheCommandLine() {
    console::ConsoleOptions options;
    options.simulate = false;
    options.linkUris = {QStringLiteral("replay:%1@max").arg(db_)};
    console::MainWindow window(options);
    window.start();
    QCOMPARE(window.links().size(), 1);
    QTRY_VERIFY_WITH_TIMEOUT(window.links().first()->replayProgress().finished, 10000);
    QCOMPARE(window.links().first()->replayProgress().packetsSent, quint64(packets_));
    QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->rowCount(), 2, 3000);
  }
};

QTEST_MAIN(TestConnectionManager)
#include "test_connection_manager.moc"
