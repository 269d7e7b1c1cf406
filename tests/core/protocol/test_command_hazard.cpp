// Which commands must be confirmed: checked against the robot's own layout, so a renamed or
// re-numbered packet in the layout file would show up here.
#include "protocol/command_hazard.h"
#include "protocol/layout_loader.h"

#include <QtTest>

using namespace cairn;

class TestCommandHazard : public QObject {
  Q_OBJECT
  ProtocolLayoutPtr layout_ = builtinRobotLayout();

  std::optional<std::string> hazardOf(const char *packet, const FieldInputs &inputs) {
    const PacketLayout *p = layout_->findByName(packet);
    if (!p) qFatal("no packet %s in the built-in layout", packet);
    return commandHazard(*p, inputs, layout_.get());
  }

 private slots:
  void communicationOffIsAHazardOnIsNot() {
    const auto off = hazardOf("UpdateCommunicationSettings", {{"enable", {0}}, {"tick_ms", {5}}});
    QVERIFY(off);
    QVERIFY2(QString::fromStdString(*off).contains("communication off"), off->c_str());
    QVERIFY(!hazardOf("UpdateCommunicationSettings", {{"enable", {1}}, {"tick_ms", {20}}}));
  }

  void anotherModuleOffNamesTheModule() {
    const auto off = hazardOf("UpdateLaserSettings", {{"enable", {0}}});
    QVERIFY(off);
    QVERIFY2(QString::fromStdString(*off).contains("Laser scanner"), off->c_str());
    QVERIFY(!hazardOf("UpdateLaserSettings", {{"enable", {1}}}));
  }

  void defaultsAlwaysAsk() {
    const auto one = hazardOf("DefaultModuleSettings", {{"module", {2}}});
    QVERIFY(one);
    QVERIFY2(QString::fromStdString(*one).contains("Dead reckoning"), one->c_str());
    const auto all = hazardOf("DefaultModuleSettings", {{"module", {0}}});
    QVERIFY(all);
    QVERIFY2(QString::fromStdString(*all).contains("every module"), all->c_str());
  }

  void manualModeAsksOtherModesDoNot() {
    QVERIFY(hazardOf("Mode", {{"mode", {0}}}));
    QVERIFY(!hazardOf("Mode", {{"mode", {1}}}));
    QVERIFY(!hazardOf("Mode", {{"mode", {2}}}));
  }

  void routineCommandsAndReportsPass() {
    QVERIFY(!hazardOf("Velocity", {{"v", {0.3}}, {"w", {0}}}));
    QVERIFY(!hazardOf("GetModuleSettings", {{"module", {1}}}));
    // A report never goes out from the console: no hazard, whatever its fields say.
    QVERIFY(!hazardOf("CommunicationSettings", {{"enable", {0}}}));
  }
};

QTEST_GUILESS_MAIN(TestCommandHazard)
#include "test_command_hazard.moc"
