// The settings form is generated from the layout, marks edits not yet sent, and emits
// the whole form as FieldInputs on Update.
#include "support/report_builder.h"
#include "widgets/module_settings_widget.h"

#include "protocol/layout_loader.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>

using namespace cairn;
using cairn::widgets::ModuleSettingsWidget;

namespace {
constexpr int kCompass = 6;

DecodedPayload compassSettings(const ProtocolLayout &layout, double declination) {
  const PacketLayout *settings = layout.find(PacketKind::Report, packet_type::kModuleSettingsBase + kCompass);
  const FieldInputs inputs{{"enable", {1}},           {"scan_interval", {5}},    {"auto_report", {1}},
                           {"report_interval", {50}}, {"field_threshold", {20}}, {"declination", {declination}}};
  const EncodedPayload encoded = encodePayload(*settings, inputs);
  return decodePayload(*settings, encoded.bytes);
}
// Robot 3's compass page, holding the robot's settings (declination −2.5°).
void showCompassOfRobot3(ModuleSettingsWidget &w, const ProtocolLayoutPtr &layout) {
  w.setRobot(3, layout);
  w.setCurrentModule(kCompass);
  w.showSettings(kCompass, compassSettings(*layout, -2.5));
}
}  // namespace

class TestModuleSettingsWidget : public QObject {
  Q_OBJECT
 private slots:
  void formFollowsTheLayout();
  void editIsMarkedAndEmitted();
  void mismatchAfterUpdateKeepsTheEdit();
  void buttonsAskForTheChosenModule();
  void defaultAndSwitchingOffAskOnce();
  void onOffIsACheckBoxAndTicksShowSeconds();
  void dataReportIsShown();

 private:
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
};

void TestModuleSettingsWidget::formFollowsTheLayout() {
  ModuleSettingsWidget w;
  w.setRobot(3, layout_);
  auto *chooser = w.findChild<QComboBox *>(QStringLiteral("moduleChooser"));
  QVERIFY(chooser);
  QCOMPARE(chooser->count(), int(layout_->modules().size()));
  w.setCurrentModule(kCompass);
  QCOMPARE(w.currentModule(), kCompass);

  // The general four come first, then the compass's own settings.
  for (const char *name : {"enable", "scan_interval", "auto_report", "report_interval", "field_threshold", "declination"})
    QVERIFY2(w.editor(QString::fromLatin1(name)), name);
  QDoubleSpinBox *declination = w.editor(QStringLiteral("declination"))->spinBox();
  QCOMPARE(declination->decimals(), 2);  // scale 0.01
  QCOMPARE(declination->minimum(), -180.0);
  QCOMPARE(declination->maximum(), 180.0);
  QCOMPARE(declination->suffix(), QStringLiteral(" deg"));
  QCOMPARE(w.editor(QStringLiteral("scan_interval"))->spinBox()->decimals(), 0);
  QCOMPARE(w.editor(QStringLiteral("scan_interval"))->spinBox()->minimum(), 1.0);

  // Nothing is sent by guess: Update waits for the robot's values.
  auto *update = w.findChild<QPushButton *>(QStringLiteral("updateButton"));
  QVERIFY(!update->isEnabled());
  w.showSettings(kCompass, compassSettings(*layout_, -2.5));
  QVERIFY(update->isEnabled());
  QCOMPARE(declination->value(), -2.5);
  QVERIFY(w.editedFields().isEmpty());
}

void TestModuleSettingsWidget::editIsMarkedAndEmitted() {
  ModuleSettingsWidget w;
  showCompassOfRobot3(w, layout_);

  widgets::SettingsFieldEditor *editor = w.editor(QStringLiteral("declination"));
  QVERIFY(!editor->label()->font().bold());
  editor->spinBox()->setValue(12.34);
  QVERIFY(editor->isEdited());
  QVERIFY(editor->label()->font().bold());
  QCOMPARE(w.editedFields(), QStringList{QStringLiteral("declination")});
  QVERIFY(!w.editor(QStringLiteral("enable"))->label()->font().bold());

  int module = -1;
  FieldInputs sent;
  connect(&w, &ModuleSettingsWidget::updateRequested, this, [&](int m, const FieldInputs &inputs) {
    module = m;
    sent = inputs;
  });
  QTest::mouseClick(w.findChild<QPushButton *>(QStringLiteral("updateButton")), Qt::LeftButton);
  QCOMPARE(module, kCompass);
  QCOMPARE(sent.size(), std::size_t(6));
  QCOMPARE(sent.at("declination"), std::vector<double>{12.34});
  QCOMPARE(sent.at("report_interval"), std::vector<double>{50});
  // What was emitted encodes as the update command of the layout.
  const PacketLayout *command = layout_->find(PacketKind::Command, packet_type::kUpdateSettingsBase + kCompass);
  QVERIFY(encodePayload(*command, sent).ok());

  // The robot read back what was sent: the mark goes away.
  RequestResult result;
  result.robot = 3;
  result.module = kCompass;
  result.ok = true;
  result.message = QStringLiteral("robot 3 holds the new compass settings");
  result.settings = compassSettings(*layout_, 12.34);
  w.showRequestResult(QStringLiteral("Update"), result);
  QVERIFY(!editor->isEdited());
  QVERIFY(!editor->label()->font().bold());
  QVERIFY(w.statusText().contains(QStringLiteral("holds the new compass settings")));
}

void TestModuleSettingsWidget::mismatchAfterUpdateKeepsTheEdit() {
  ModuleSettingsWidget w;
  showCompassOfRobot3(w, layout_);
  widgets::SettingsFieldEditor *editor = w.editor(QStringLiteral("declination"));
  editor->spinBox()->setValue(99);

  RequestResult result;
  result.robot = 3;
  result.module = kCompass;
  result.ok = false;
  result.message = QStringLiteral("robot 3 holds other compass settings than were sent");
  result.settings = compassSettings(*layout_, -2.5);
  result.mismatches = {QStringLiteral("declination: sent 99.00, robot holds -2.50")};
  w.showRequestResult(QStringLiteral("Update"), result);
  QCOMPARE(editor->spinBox()->value(), 99.0);  // the user's value stays, still marked
  QVERIFY(editor->isEdited());
  QCOMPARE(*editor->robotValue(), -2.5);
  auto *mismatches = w.findChild<QLabel *>(QStringLiteral("mismatches"));
  QVERIFY(!mismatches->isHidden());
  QVERIFY(mismatches->text().contains(QStringLiteral("robot holds -2.50")));
}

void TestModuleSettingsWidget::buttonsAskForTheChosenModule() {
  ModuleSettingsWidget w;
  w.setRobot(1, layout_);
  w.setCurrentModule(2);
  QList<QPair<QString, int>> asked;
  connect(&w, &ModuleSettingsWidget::getRequested, this, [&](int m) { asked.append({QStringLiteral("get"), m}); });
  connect(&w, &ModuleSettingsWidget::defaultsRequested, this, [&](int m) { asked.append({QStringLiteral("default"), m}); });
  connect(&w, &ModuleSettingsWidget::dataRequested, this, [&](int m) { asked.append({QStringLiteral("data"), m}); });
  auto *defaults = w.findChild<QPushButton *>(QStringLiteral("defaultButton"));
  w.findChild<QPushButton *>(QStringLiteral("getButton"))->click();
  defaults->click();  // arms: the robot's settings would be overwritten
  QCOMPARE(asked.size(), 1);
  QVERIFY2(w.statusText().contains(QStringLiteral("Dead reckoning")), qPrintable(w.statusText()));
  QVERIFY2(w.statusText().contains(QStringLiteral("again")), qPrintable(w.statusText()));
  defaults->click();  // the second click confirms
  w.findChild<QPushButton *>(QStringLiteral("getDataButton"))->click();
  const QList<QPair<QString, int>> expected{
      {QStringLiteral("get"), 2}, {QStringLiteral("default"), 2}, {QStringLiteral("data"), 2}};
  QCOMPARE(asked, expected);

  w.setRobot(-1, nullptr);  // no robot: nothing to ask
  QVERIFY(!w.findChild<QPushButton *>(QStringLiteral("getButton"))->isEnabled());
}

void TestModuleSettingsWidget::defaultAndSwitchingOffAskOnce() {
  ModuleSettingsWidget w;
  w.setRobot(1, layout_);
  w.setCurrentModule(2);
  int defaults = 0;
  connect(&w, &ModuleSettingsWidget::defaultsRequested, this, [&] { ++defaults; });
  auto *button = w.findChild<QPushButton *>(QStringLiteral("defaultButton"));
  button->click();
  QCOMPARE(defaults, 0);
  QCOMPARE(button->text(), QStringLiteral("Click again to confirm"));
  w.setCurrentModule(kCompass);  // another module: the first click does not count for it
  QCOMPARE(button->text(), QStringLiteral("Default"));
  button->click();
  QCOMPARE(defaults, 0);
  button->click();
  QCOMPARE(defaults, 1);

  // Update with the communication module's "enable" off cuts the robot off: it asks too.
  w.setCurrentModule(1);
  const FieldInputs comms{{"enable", {1}},   {"scan_interval", {1}},      {"auto_report", {1}},
                          {"report_interval", {5}}, {"robot_id", {1}}, {"report_destination", {254}},
                          {"ack_destination", {254}}, {"auto_ack", {1}}, {"tick_ms", {20}}};
  const DecodedReport held = testing::makeReport(layout_, 1, "CommunicationSettings", comms, 0);
  QVERIFY2(held.values.ok(), held.values.error.c_str());
  w.showSettings(1, held.values);
  QList<FieldInputs> updates;
  connect(&w, &ModuleSettingsWidget::updateRequested, this, [&](int, const FieldInputs &in) { updates.append(in); });
  QVERIFY(w.editor(QStringLiteral("enable")));
  w.editor(QStringLiteral("enable"))->spinBox()->setValue(0);
  auto *update = w.findChild<QPushButton *>(QStringLiteral("updateButton"));
  QVERIFY(update->isEnabled());
  update->click();
  QVERIFY(updates.isEmpty());
  QVERIFY2(w.statusText().contains(QStringLiteral("communication off")), qPrintable(w.statusText()));
  update->click();
  QCOMPARE(updates.size(), 1);
  QCOMPARE(updates.first().at("enable").front(), 0.0);
  // Switching it on again is routine: one click.
  w.editor(QStringLiteral("enable"))->spinBox()->setValue(1);
  update->click();
  QCOMPARE(updates.size(), 2);
}

void TestModuleSettingsWidget::onOffIsACheckBoxAndTicksShowSeconds() {
  ModuleSettingsWidget w;
  w.setSystemTickMs(20);
  w.setRobot(1, layout_);
  w.setCurrentModule(kCompass);
  widgets::SettingsFieldEditor *enable = w.editor(QStringLiteral("enable"));
  QVERIFY(enable && enable->checkBox());
  QVERIFY(enable->spinBox()->isHidden());
  enable->setRobotValue(1);  // the robot's value arrives (the spin box's signals blocked) …
  QVERIFY(enable->checkBox()->isChecked());  // … and the box shows it
  w.editor(QStringLiteral("report_interval"))->setRobotValue(25);
  QCOMPARE(w.editor(QStringLiteral("report_interval"))->secondsText(), QStringLiteral("= 0.5 s"));
  enable->checkBox()->setChecked(false);
  QCOMPARE(enable->spinBox()->value(), 0.0);
  QVERIFY(enable->isEdited() || enable->robotValue() == std::nullopt);
  widgets::SettingsFieldEditor *interval = w.editor(QStringLiteral("report_interval"));
  QVERIFY(interval && !interval->checkBox());
  interval->spinBox()->setValue(50);
  QCOMPARE(interval->secondsText(), QStringLiteral("= 1 s"));  // 50 ticks of 20 ms
  w.setSystemTickMs(10);
  QCOMPARE(interval->secondsText(), QStringLiteral("= 0.5 s"));
  QVERIFY(!w.editor(QStringLiteral("declination"))->checkBox());  // a value with a unit stays a number
}

void TestModuleSettingsWidget::dataReportIsShown() {
  ModuleSettingsWidget w;
  w.setRobot(1, layout_);
  w.setCurrentModule(kCompass);
  const DecodedReport report = testing::makeReport(layout_, 1, "CompassData", testing::compassData(123.45), 1000);
  w.showData(kCompass, report.values, report.receivedAtMs);
  QTableWidget *table = w.dataTable();
  QCOMPARE(table->rowCount(), 6);
  QCOMPARE(table->item(0, 0)->text(), QStringLiteral("heading"));
  QCOMPARE(table->item(0, 1)->text(), QStringLiteral("123.45"));
  QCOMPARE(table->item(0, 2)->text(), QStringLiteral("deg"));
  w.showData(2, report.values, report.receivedAtMs);  // another module's data does not replace it
  QCOMPARE(table->item(0, 0)->text(), QStringLiteral("heading"));
}

QTEST_MAIN(TestModuleSettingsWidget)
#include "test_module_settings_widget.moc"
