// The robot wizard driven as an operator would: every page filled through its widgets,
// a taken ID and name refused in words, a bad sensor pose and an invalid layout field
// blocking Next, a broken model refused; Finish stores the robot in a real SQLite file
// and reading it back gives what the pages held. Also the core parts the pages use: the
// layout table round trip, the model probe, edits and sensor removal in the catalog.
#include "fleet/layout_table.h"
#include "fleet/model_file_probe.h"
#include "fleet/robot_catalog.h"
#include "store/schema.h"
#include "widgets/robot_wizard/layout_editor_widget.h"
#include "widgets/robot_wizard/robot_wizard.h"

#include "protocol/layout_loader.h"
#include "support/screenshots.h"

#include <QAbstractButton>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include <numbers>

using namespace cairn;
using widgets::LayoutEditorWidget;
using widgets::RobotWizard;

namespace {

QString pageProblem(RobotWizard &wizard) {
  auto *label = wizard.currentPage()->findChild<QLabel *>(QStringLiteral("pageProblem"));
  return label ? label->text() : QString();
}
bool nextEnabled(RobotWizard &wizard) { return wizard.button(QWizard::NextButton)->isEnabled(); }
void next(RobotWizard &wizard) {
  const int before = wizard.currentId();
  wizard.button(QWizard::NextButton)->click();
  QVERIFY2(wizard.currentId() == before + 1,
           qPrintable(QStringLiteral("stuck on page %1: %2").arg(before).arg(pageProblem(wizard))));
}
template <typename T>
T *child(RobotWizard &wizard, const char *name) {
  T *w = wizard.findChild<T *>(QLatin1String(name));
  if (!w) qFatal("no widget %s", name);
  return w;
}

RobotDefinition atlas() {
  RobotDefinition r;
  r.networkId = 5;
  r.name = QStringLiteral("Atlas");
  r.linkUri = QStringLiteral("udp:5600");
  r.sensors = {{QStringLiteral("laser"), QStringLiteral("front laser"), {0.1, 0, 0.3, 0, 0, 0}}};
  return r;
}

// With CAIRN_TEST_SCREENSHOTS=DIR the pages are saved there (docs/screenshot-wizard*.png).
void saveLook(QWidget &widget, const QString &view) { cairn::testing::saveLook(widget, view, 100); }

void writeFile(const QString &path, const QByteArray &bytes) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write(bytes);
}

}  // namespace

class TestRobotWizard : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase();
  void layoutTableRoundTrip();
  void modelProbe();
  void wizardStoresWhatThePagesHold();
  void catalogEditKeepsSensorsAndRefusesAChangedLayout();

 private:
  QTemporaryDir dir_;
};

void TestRobotWizard::initTestCase() { QVERIFY(dir_.isValid()); }

void TestRobotWizard::layoutTableRoundTrip() {
  const QByteArray builtin = layoutToJson(*builtinRobotLayout());
  QString error;
  auto table = LayoutTable::fromJson(builtin, &error);
  QVERIFY2(table, qPrintable(error));
  // Every module gives a settings and a data entry, every plain packet one.
  QCOMPARE(table->packets.size(), qsizetype(builtinRobotLayout()->modules().size() * 2 + 9));
  const LayoutLoadResult back = table->validate();
  QVERIFY2(back.ok(), qPrintable(back.error));
  QCOMPARE(layoutToJson(*back.layout), builtin);
  // The Waypoints group shows as rows "waypoint.x" and comes back as a group.
  const auto waypoints =
      std::find_if(table->packets.begin(), table->packets.end(), [](const auto &e) { return e.name == "Waypoints"; });
  QVERIFY(waypoints != table->packets.end());
  QVERIFY(std::any_of(waypoints->fields.begin(), waypoints->fields.end(), [](const auto &f) { return f.name == "waypoint.x"; }));
  // A bad cell: the parser's message, with the packet and the field named.
  waypoints->fields[0].type = QStringLiteral("u9");
  const LayoutLoadResult bad = table->validate();
  QVERIFY(!bad.ok());
  QVERIFY2(bad.error.contains(QStringLiteral("packet 'Waypoints' (command 0x55), field 1 'append'")) &&
               bad.error.contains(QStringLiteral("unknown type 'u9'")),
           qPrintable(bad.error));
}

void TestRobotWizard::modelProbe() {
  const ModelProbe obj = probeModelFile(QStringLiteral(CAIRN_SOURCE_DIR "/resources/models/wheeled_indoor.obj"));
  QVERIFY2(obj.ok() && obj.vertices == 652 && obj.faces > 0, qPrintable(obj.summary()));
  const ModelProbe ply = probeModelFile(QStringLiteral(CAIRN_SOURCE_DIR "/resources/models/tracked_outdoor.ply"));
  QVERIFY2(ply.ok() && ply.vertices == 920 && ply.faces == 380, qPrintable(ply.summary()));
  // A binary STL of one triangle, then the same cut short.
  QByteArray stl(80, ' ');
  const quint32 one = 1;
  stl.append(reinterpret_cast<const char *>(&one), 4).append(QByteArray(50, '\0'));
  writeFile(dir_.filePath(QStringLiteral("tri.stl")), stl);
  QVERIFY(probeModelFile(dir_.filePath(QStringLiteral("tri.stl"))).ok());
  writeFile(dir_.filePath(QStringLiteral("cut.stl")), stl.left(120));
  QVERIFY(probeModelFile(dir_.filePath(QStringLiteral("cut.stl"))).error.contains(QStringLiteral("neither ASCII STL")));
  writeFile(dir_.filePath(QStringLiteral("bad.obj")), "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  QVERIFY(probeModelFile(dir_.filePath(QStringLiteral("bad.obj"))).error.contains(QStringLiteral("line 3")));
  writeFile(dir_.filePath(QStringLiteral("short.ply")),
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n1\n");
  QVERIFY(probeModelFile(dir_.filePath(QStringLiteral("short.ply"))).error.contains(QStringLiteral("truncated")));
  QVERIFY(probeModelFile(dir_.filePath(QStringLiteral("robot.3ds"))).error.contains(QStringLiteral("cannot open")));
}

void TestRobotWizard::wizardStoresWhatThePagesHold() {
  const StoreSettings store = StoreSettings::sqliteFile(dir_.filePath(QStringLiteral("team.db")));
  StoreConnection connection(store);
  QCOMPARE(Schema::openAndMigrate(connection), QString());
  RobotCatalog catalog(connection);
  QVERIFY2(catalog.saveTeamRobot(atlas(), 0, 1.0).ok(), "Atlas");

  TeamRoster roster;
  roster.heard.insert(3, QStringLiteral("sim robot 3"));
  QCOMPARE(catalog.fillRoster(&roster), QString());
  RobotDefinition initial;
  initial.networkId = 5;  // what the operator types first: taken
  RobotWizard wizard(initial, roster);
  int commits = 0;
  wizard.setCommit([&](const RobotDefinition &robot, int replacing) {
    ++commits;
    return catalog.saveTeamRobot(robot, replacing, 2.0).error;
  });
  wizard.show();
  QVERIFY(QTest::qWaitForWindowExposed(&wizard));

  // Identity: a stored ID, a heard ID, a taken name — each refused in words.
  auto *id = child<QSpinBox>(wizard, "robotId");
  auto *name = child<QLineEdit>(wizard, "robotName");
  name->setText(QStringLiteral("Scout"));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("robot ID 5 is already taken by 'Atlas'")),
           qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  id->setValue(3);
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("hears it on sim robot 3")), qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  id->setValue(9);
  name->setText(QStringLiteral("Atlas"));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("'Atlas' is already used")), qPrintable(pageProblem(wizard)));
  name->setText(QStringLiteral("Scout"));
  child<QComboBox>(wizard, "robotClass")->setCurrentText(QStringLiteral("ground"));
  child<QComboBox>(wizard, "kinematics")->setCurrentText(QStringLiteral("skid_steer"));
  QCOMPARE(pageProblem(wizard), QString());
  QVERIFY2(wizard.stepText().contains(QStringLiteral("Step 1 of 7")), qPrintable(wizard.stepText()));
  next(wizard);
  // The step list beside the pages follows.
  QVERIFY2(wizard.stepText().contains(QStringLiteral("Step 2 of 7")), qPrintable(wizard.stepText()));

  // Physical parameters.
  child<QDoubleSpinBox>(wizard, "wheelDiameter")->setValue(0.125);
  child<QDoubleSpinBox>(wizard, "width")->setValue(0.2);
  child<QDoubleSpinBox>(wizard, "wheelBase")->setValue(0.3);
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("wider than the robot")), qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  child<QDoubleSpinBox>(wizard, "width")->setValue(0.42);
  child<QSpinBox>(wizard, "encoderTicks")->setValue(2048);
  child<QDoubleSpinBox>(wizard, "maxLinearSpeed")->setValue(1.25);
  child<QDoubleSpinBox>(wizard, "mass")->setValue(7.5);
  next(wizard);

  // Sensors: one added, its pose typed in; a cell that is not a number blocks.
  auto *sensors = child<QTableWidget>(wizard, "sensorTable");
  QCOMPARE(sensors->rowCount(), 0);
  child<QPushButton>(wizard, "sensorAdd")->click();
  child<QPushButton>(wizard, "sensorAdd")->click();
  QCOMPARE(sensors->rowCount(), 2);
  qobject_cast<QComboBox *>(sensors->cellWidget(0, 0))->setCurrentText(QStringLiteral("laser"));
  sensors->item(0, 1)->setText(QStringLiteral("front laser"));
  sensors->item(0, 2)->setText(QStringLiteral("0.15"));
  sensors->item(0, 4)->setText(QStringLiteral("0.3"));
  sensors->item(1, 1)->setText(QStringLiteral("sonar left"));
  sensors->item(1, 3)->setText(QStringLiteral("0.1"));
  sensors->item(1, 7)->setText(QStringLiteral("ninety"));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("yaw 'ninety' is not a number")), qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  sensors->item(1, 7)->setText(QStringLiteral("90"));
  sensors->item(1, 1)->setText(QStringLiteral("front laser"));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("two sensors are named 'front laser'")), qPrintable(pageProblem(wizard)));
  sensors->item(1, 1)->setText(QStringLiteral("sonar left"));
  QCOMPARE(pageProblem(wizard), QString());
  sensors->setCurrentCell(1, 1);
  saveLook(wizard, QStringLiteral("wizard-sensors"));
  next(wizard);

  // Layout: an invalid field is shown in words and blocks; an edit needs a new name.
  LayoutEditorWidget *layout = wizard.layoutEditor();
  QVERIFY(layout->selectPacket(QStringLiteral("Velocity")));
  QTableWidget *fields = layout->fieldTable();
  QCOMPARE(fields->item(0, LayoutEditorWidget::NameCol)->text(), QStringLiteral("v"));
  fields->item(0, LayoutEditorWidget::TypeCol)->setText(QStringLiteral("f64"));
  QVERIFY2(
      pageProblem(wizard).contains(QStringLiteral("packet 'Velocity' (command 0x53), field 1 'v', type: unknown type 'f64'")),
      qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  fields->setCurrentCell(0, LayoutEditorWidget::TypeCol);
  saveLook(wizard, QStringLiteral("wizard"));
  fields->item(0, LayoutEditorWidget::TypeCol)->setText(QStringLiteral("i16"));
  fields->item(0, LayoutEditorWidget::CountCol)->setText(QStringLiteral("speeds"));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("'speeds' must name an earlier single integer field")),
           qPrintable(pageProblem(wizard)));
  fields->item(0, LayoutEditorWidget::CountCol)->setText(QString());
  QVERIFY(layout->selectPacket(QStringLiteral("DeadReckoningData")));
  QCOMPARE(fields->item(1, LayoutEditorWidget::NameCol)->text(), QStringLiteral("x"));
  fields->item(1, LayoutEditorWidget::NameCol)->setText(QStringLiteral("pos_x"));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("give it another name or version")), qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  child<QLineEdit>(wizard, "layoutName")->setText(QStringLiteral("scout"));
  QCOMPARE(pageProblem(wizard), QString());
  QVERIFY(nextEnabled(wizard));
  next(wizard);

  // Model: a broken file is refused, the shipped one is counted.
  writeFile(dir_.filePath(QStringLiteral("broken.ply")),
            "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nend_header\n1\n");
  auto *model = child<QLineEdit>(wizard, "modelPath");
  model->setText(dir_.filePath(QStringLiteral("broken.ply")));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("truncated")), qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  model->setText(QStringLiteral(CAIRN_SOURCE_DIR "/resources/models/wheeled_indoor.obj"));
  QVERIFY2(child<QLabel>(wizard, "modelSummary")->text().startsWith(QStringLiteral("OBJ: 652 vertices")),
           qPrintable(child<QLabel>(wizard, "modelSummary")->text()));
  next(wizard);

  // Link.
  auto *link = child<QComboBox>(wizard, "linkUri");
  link->setCurrentText(QStringLiteral("serial:/dev/ttyUSB3@baud"));
  QVERIFY2(pageProblem(wizard).contains(QStringLiteral("'baud' is not a baud rate")), qPrintable(pageProblem(wizard)));
  QVERIFY(!nextEnabled(wizard));
  link->setCurrentText(QStringLiteral("serial:/dev/ttyUSB3@115200"));
  QCOMPARE(child<QLabel>(wizard, "linkParsed")->text(), QStringLiteral("serial port /dev/ttyUSB3 at 115200 baud"));
  next(wizard);

  // Finish stores; reading the file back gives what the pages held.
  QCOMPARE(wizard.currentId(), int(RobotWizard::SummaryStep));
  QVERIFY(child<QLabel>(wizard, "summaryText")
              ->text()
              .contains(QStringLiteral("scout version %1").arg(builtinRobotLayout()->version)));
  const RobotDefinition held = wizard.definition();
  wizard.button(QWizard::FinishButton)->click();
  QCOMPARE(commits, 1);
  QCOMPARE(wizard.result(), int(QDialog::Accepted));

  StoreConnection reader(store);
  QCOMPARE(reader.open(), QString());
  QString error;
  const auto stored = RobotCatalog(reader).teamRobot(9, &error);
  QVERIFY2(stored, qPrintable(error));
  QCOMPARE(stored->name, QStringLiteral("Scout"));
  QCOMPARE(stored->robotClass, QStringLiteral("ground"));
  QCOMPARE(stored->kinematics, QStringLiteral("skid_steer"));
  QCOMPARE(stored->physical, held.physical);
  QCOMPARE(stored->physical.wheelDiameterM, 0.125);
  QCOMPARE(stored->physical.encoderTicksPerRev, 2048);
  QCOMPARE(stored->physical.massKg, 7.5);
  QCOMPARE(stored->sensors, held.sensors);
  QCOMPARE(stored->sensors.size(), qsizetype(2));
  QCOMPARE(stored->sensors[0].type, QStringLiteral("laser"));
  QCOMPARE(stored->sensors[0].mount.x, 0.15);
  QCOMPARE(stored->sensors[1].mount.y, 0.1);
  QVERIFY(std::abs(stored->sensors[1].mount.yaw - std::numbers::pi / 2) < 1e-12);
  QCOMPARE(stored->modelPath, QStringLiteral(CAIRN_SOURCE_DIR "/resources/models/wheeled_indoor.obj"));
  QCOMPARE(stored->linkUri, QStringLiteral("serial:/dev/ttyUSB3@115200"));
  const LayoutLoadResult storedLayout = parseLayout(stored->layoutJson);
  QVERIFY2(storedLayout.ok(), qPrintable(storedLayout.error));
  QCOMPARE(storedLayout.layout->name, std::string("scout"));
  QVERIFY(storedLayout.layout->findByName("DeadReckoningData")->field("pos_x"));
  QCOMPARE(layoutToJson(*storedLayout.layout), layoutToJson(*parseLayout(held.layoutJson).layout));
  QCOMPARE(RobotCatalog(reader).teamRobots().size(), qsizetype(2));
}

void TestRobotWizard::catalogEditKeepsSensorsAndRefusesAChangedLayout() {
  StoreConnection connection(StoreSettings::sqliteFile(dir_.filePath(QStringLiteral("edit.db"))));
  QCOMPARE(Schema::openAndMigrate(connection), QString());
  RobotCatalog catalog(connection);
  RobotDefinition r = atlas();
  const IdResult first = catalog.saveTeamRobot(r, 0, 1.0);
  QVERIFY2(first.ok(), qPrintable(first.error));
  // A new ID and one more sensor: the same row, the laser keeps its sensor ID.
  r.networkId = 6;
  r.sensors.append({QStringLiteral("imu"), QStringLiteral("imu"), {}});
  const IdResult edited = catalog.saveTeamRobot(r, 5, 2.0);
  QVERIFY2(edited.ok(), qPrintable(edited.error));
  QCOMPARE(edited.id, first.id);
  QVERIFY(!catalog.teamRobot(5));
  QCOMPARE(catalog.teamRobot(6)->sensors.size(), qsizetype(2));
  // The same layout name and version with other fields is refused, nothing changes.
  auto table = LayoutTable::fromJson(layoutToJson(*builtinRobotLayout()));
  table->packets[0].fields[0].unit = QStringLiteral("furlong");
  r.layoutJson = table->toJson();
  r.name = QStringLiteral("Renamed");
  const IdResult refused = catalog.saveTeamRobot(r, 6, 3.0);
  QVERIFY2(
      refused.error.contains(
          QStringLiteral("a different layout 'cairn-robot' version %1 is already stored").arg(builtinRobotLayout()->version)),
      qPrintable(refused.error));
  QCOMPARE(catalog.teamRobot(6)->name, QStringLiteral("Atlas"));
  // A removed sensor goes.
  r = *catalog.teamRobot(6);
  r.sensors.removeFirst();
  QVERIFY(catalog.saveTeamRobot(r, 6, 4.0).ok());
  QCOMPARE(catalog.teamRobot(6)->sensors.size(), qsizetype(1));
  QCOMPARE(catalog.teamRobot(6)->sensors[0].name, QStringLiteral("imu"));
}

QTEST_MAIN(TestRobotWizard)
#include "test_robot_wizard.moc"
