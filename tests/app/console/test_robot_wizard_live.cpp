// A robot added with the wizard is live at once: a real `cairn-robot` on a pseudo-terminal
// the window has no link to; Robot → Add robot… with its ID, a layout whose dead-reckoning
// field is renamed, and the terminal as its link. On Finish the window opens the link, the
// robot appears in the robot list, and its reports are decoded by the new layout (the sensor
// tab shows the renamed field) — no restart. A second window on the same database loads
// it at start. With CAIRN_TEST_SCREENSHOTS=DIR the layout page is saved there
// (docs/screenshot-wizard*.png come from test_robot_wizard).
#include "console/main_window.h"
#include "console/robot_wizard_wiring.h"
#include "runtime/team_runtime.h"
#include "fleet/robot_catalog.h"
#include "store/schema.h"
#include "widgets/robot_list_widget.h"
#include "widgets/robot_wizard/layout_editor_widget.h"
#include "widgets/robot_wizard/robot_wizard.h"
#include "widgets/sensor_data_widget.h"

#include "support/screenshots.h"
#include "support/team_harness.h"

#include <QAbstractButton>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPointer>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTest>

using namespace cairn;
using widgets::LayoutEditorWidget;
using widgets::RobotWizard;

namespace {
// The wizard page is saved after a shorter wait than the window's views.
void saveLook(QWidget &widget, const QString &view) { testing::saveLook(widget, view, 200); }

QString pageProblem(RobotWizard &wizard) {
  auto *label = wizard.currentPage()->findChild<QLabel *>(QStringLiteral("pageProblem"));
  return label ? label->text() : QString();
}
void next(RobotWizard &wizard) {
  const int before = wizard.currentId();
  wizard.button(QWizard::NextButton)->click();
  QVERIFY2(wizard.currentId() == before + 1,
           qPrintable(QStringLiteral("stuck on page %1: %2").arg(before).arg(pageProblem(wizard))));
}
}  // namespace

class TestRobotWizardLive : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void addedRobotIsDecodedWithoutRestart();
  void cleanupTestCase();

 private:
  testing::RobotProcess robot_{7};
};

void TestRobotWizardLive::initTestCase() {
  QStandardPaths::setTestModeEnabled(true);
  if (const QString problem = testing::robotProgramProblem(); !problem.isEmpty()) QSKIP(qPrintable(problem));
}

void TestRobotWizardLive::cleanupTestCase() { robot_.stop(3000); }

void TestRobotWizardLive::addedRobotIsDecodedWithoutRestart() {
  QCOMPARE(robot_.start(5000), QString());  // and its terminal is there
  const QString ptyLink = robot_.ptyPath();
  const StoreSettings store = StoreSettings::sqliteFile(robot_.filePath(QStringLiteral("team.db")));

  console::ConsoleOptions options;
  options.simulate = false;
  console::MainWindow window(options);
  window.robotWizard()->setStore(store);
  window.resize(1400, 900);
  window.show();
  window.start();
  QCOMPARE(window.links().size(), 0);
  QTest::qWait(300);
  QCOMPARE(window.robotList()->rowCount(), 0);

  QPointer<RobotWizard> wizard = window.robotWizard()->openAddWizard();  // deletes itself when closed
  QVERIFY(wizard);
  QVERIFY(QTest::qWaitForWindowExposed(wizard));
  wizard->findChild<QSpinBox *>(QStringLiteral("robotId"))->setValue(7);
  wizard->findChild<QLineEdit *>(QStringLiteral("robotName"))->setText(QStringLiteral("Scout"));
  next(*wizard);
  next(*wizard);
  next(*wizard);
  // The layout: DeadReckoningData's x becomes pos_x under a layout of its own name.
  LayoutEditorWidget *layout = wizard->layoutEditor();
  QVERIFY(layout->selectPacket(QStringLiteral("DeadReckoningData")));
  QCOMPARE(layout->fieldTable()->item(1, LayoutEditorWidget::NameCol)->text(), QStringLiteral("x"));
  layout->fieldTable()->item(1, LayoutEditorWidget::NameCol)->setText(QStringLiteral("pos_x"));
  wizard->findChild<QLineEdit *>(QStringLiteral("layoutName"))->setText(QStringLiteral("scout"));
  layout->fieldTable()->item(2, LayoutEditorWidget::TypeCol)->setText(QStringLiteral("i17"));  // and one mistake, for the picture
  QVERIFY(pageProblem(*wizard).contains(QStringLiteral("unknown type 'i17'")));
  layout->fieldTable()->setCurrentCell(2, LayoutEditorWidget::TypeCol);
  saveLook(*wizard, QStringLiteral("wizard-live"));
  QVERIFY(!wizard->button(QWizard::NextButton)->isEnabled());
  layout->fieldTable()->item(2, LayoutEditorWidget::TypeCol)->setText(QStringLiteral("i32"));
  next(*wizard);
  next(*wizard);
  wizard->findChild<QComboBox *>(QStringLiteral("linkUri"))->setCurrentText(QStringLiteral("serial:%1@57600").arg(ptyLink));
  next(*wizard);
  wizard->button(QWizard::FinishButton)->click();
  QTRY_VERIFY_WITH_TIMEOUT(!wizard || !wizard->isVisible(), 2000);

  // Live: the link is opened, the robot shows up and is decoded by its new layout.
  QCOMPARE(window.links().size(), 1);
  // Listed at once, greyed, as a team robot not heard yet; live once it is heard.
  QTRY_COMPARE_WITH_TIMEOUT(window.robotList()->rowCount(), 1, 10000);
  QCOMPARE(window.robotList()->cellText(0, widgets::RobotListWidget::IdColumn), QStringLiteral("7"));
  QTRY_VERIFY_WITH_TIMEOUT(!window.robotList()->rowIsSilentConfigured(0), 10000);
  const auto info = window.coordinator()->robot(7);
  QVERIFY(info);
  QCOMPARE(info->layout->name, std::string("scout"));
  QCOMPARE(info->name, QStringLiteral("Scout"));
  window.robotList()->selectRobot(7);
  QTRY_VERIFY_WITH_TIMEOUT(!window.sensorData()->valueText(QStringLiteral("DeadReckoningData.pos_x")).isEmpty(), 5000);
  QVERIFY(window.sensorData()->valueText(QStringLiteral("DeadReckoningData.x")).isEmpty());
  QCOMPARE(info->decodeErrors, quint64(0));

  // The same ID again: refused, heard and stored.
  RobotWizard *again = window.robotWizard()->openAddWizard();
  again->findChild<QSpinBox *>(QStringLiteral("robotId"))->setValue(7);
  QVERIFY2(pageProblem(*again).contains(QStringLiteral("robot ID 7 is already taken by 'Scout'")),
           qPrintable(pageProblem(*again)));
  QVERIFY(!again->button(QWizard::NextButton)->isEnabled());
  again->close();

  // Edit robot…: the stored definition comes back into the pages.
  RobotWizard *edit = window.robotWizard()->openEditWizard(7);
  QCOMPARE(edit->definition().name, QStringLiteral("Scout"));
  QCOMPARE(edit->problem(RobotWizard::IdentityStep), QString());
  QCOMPARE(parseLayout(edit->definition().layoutJson).layout->name, std::string("scout"));
  // … and a mount edited there reaches the running SLAM and grid (issue 15): the laser
  // 0.20 m ahead and turned 5°, the landmark reader and the depth camera elsewhere.
  RobotDefinition moved = edit->definition();
  moved.sensors = {{QStringLiteral("laser"), QStringLiteral("front laser"), {0.2, 0.0, 0.3, 0.0, 0.0, 5.0 * M_PI / 180.0}},
                   {QStringLiteral("range_bearing"), QStringLiteral("tag reader"), {-0.1, 0.05, 0.4, 0.0, 0.0, M_PI}},
                   {QStringLiteral("depth_camera"), QStringLiteral("kinect"), {0.15, 0.0, 0.45, 0.0, 0.1, 0.0}},
                   {QStringLiteral("ultrasonic"), QStringLiteral("ring"), {0.05, 0.0, 0.2, 0.0, 0.0, 0.0}}};
  edit->close();
  QCOMPARE(window.robotWizard()->commit(moved, 7), QString());
  const runtime::SlamFeed *slam = window.runtime()->slamFeed();
  QVERIFY(slam->laserMounts().value(7).isApprox(Eigen::Vector3d(0.2, 0.0, 5.0 * M_PI / 180.0)));
  QVERIFY(slam->rangeBearingMounts().value(7).isApprox(Eigen::Vector3d(-0.1, 0.05, M_PI)));
  QCOMPARE(slam->depthMounts().value(7).z, 0.45);
  QCOMPARE(slam->depthMounts().value(7).pitch, 0.1);
  QCOMPARE(window.runtime()->grid()->mount(7, runtime::RangeSensorKind::Laser).x, 0.2);
  QCOMPARE(window.runtime()->grid()->mount(7, runtime::RangeSensorKind::Ultrasonic).x, 0.05);
  window.close();

  // Another window on the same database decodes robot 7 by its layout from the start.
  console::MainWindow second(options);
  second.robotWizard()->setStore(store);
  second.start();
  QCOMPARE(second.links().size(), 1);
  QCOMPARE(second.coordinator()->layoutOf(7)->name, std::string("scout"));
  QTRY_COMPARE_WITH_TIMEOUT(second.robotList()->rowCount(), 1, 10000);
  second.close();
}

QTEST_MAIN(TestRobotWizardLive)
#include "test_robot_wizard_live.moc"
