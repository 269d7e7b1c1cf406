#include "widgets/robot_wizard/robot_wizard_pages.h"

#include "widgets/robot_wizard/layout_editor_widget.h"
#include "widgets/robot_wizard/robot_wizard.h"
#include "widgets/robot_wizard/sensor_mount_preview.h"

#include "links/link.h"
#include "protocol/layout_loader.h"
#include "fleet/model_file_probe.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <numbers>

namespace cairn::widgets {

namespace {
constexpr double kDegree = std::numbers::pi / 180;

QDoubleSpinBox *metres(QWidget *parent, const char *name, double hi, const QString &suffix, int decimals = 3) {
  auto *box = new QDoubleSpinBox(parent);
  box->setObjectName(QLatin1String(name));
  box->setRange(0, hi);
  box->setDecimals(decimals);
  box->setSingleStep(hi > 100 ? 1 : 0.01);
  box->setSuffix(suffix);
  return box;
}

QPushButton *button(const QString &text, const char *name, QWidget *parent) {
  auto *b = new QPushButton(text, parent);
  b->setObjectName(QLatin1String(name));
  return b;
}

QString linkDescription(const LinkSettings &s) {
  switch (s.kind) {
    case LinkKind::Serial: return QObject::tr("serial port %1 at %2 baud").arg(s.serialPort).arg(s.baudRate);
    case LinkKind::Udp:
      return s.port ? QObject::tr("UDP: listen on %1, send to %2:%3").arg(s.localPort).arg(s.host).arg(s.port)
                    : QObject::tr("UDP: listen on %1, answer whoever sends").arg(s.localPort);
    case LinkKind::TcpClient: return QObject::tr("TCP client to %1:%2").arg(s.host).arg(s.port);
    default: break;
  }
  return s.uri();
}
}  // namespace

RobotWizardPage::RobotWizardPage(RobotWizard *wizard, const QString &title, const QString &subtitle) : wizard_(wizard) {
  setTitle(title);
  setSubTitle(subtitle);
  problemLabel_ = new QLabel(this);
  problemLabel_->setObjectName(QStringLiteral("pageProblem"));
  problemLabel_->setWordWrap(true);
  problemLabel_->setStyleSheet(QStringLiteral("color: #c01010;"));
}

void RobotWizardPage::refresh() {
  problemLabel_->setText(problem());
  emit completeChanged();
}

QString RobotWizardPage::problemText() const { return problemLabel_->text(); }

// ---------------------------------------------------------------- identity

IdentityPage::IdentityPage(RobotWizard *wizard)
    : RobotWizardPage(wizard, QObject::tr("Robot"),
                      QObject::tr("The radio ID must be unique in the team; the name is shown everywhere.")) {
  id_ = new QSpinBox(this);
  id_->setObjectName(QStringLiteral("robotId"));
  id_->setRange(0, 255);
  name_ = new QLineEdit(this);
  name_->setObjectName(QStringLiteral("robotName"));
  class_ = new QComboBox(this);
  class_->setObjectName(QStringLiteral("robotClass"));
  class_->addItems(robot_checks::robotClasses());
  kinematics_ = new QComboBox(this);
  kinematics_->setObjectName(QStringLiteral("kinematics"));
  auto *form = new QFormLayout(this);
  form->addRow(QObject::tr("Radio ID"), id_);
  form->addRow(QObject::tr("Name"), name_);
  form->addRow(QObject::tr("Class"), class_);
  form->addRow(QObject::tr("Kinematics"), kinematics_);
  form->addRow(problemLabel_);
  QObject::connect(id_, &QSpinBox::valueChanged, this, [this] { refresh(); });
  QObject::connect(name_, &QLineEdit::textChanged, this, [this] { refresh(); });
  QObject::connect(class_, &QComboBox::currentTextChanged, this, [this](const QString &c) {
    const QString keep = kinematics_->currentText();
    kinematics_->clear();
    kinematics_->addItems(robot_checks::kinematicsOf(c));
    if (kinematics_->findText(keep) >= 0) kinematics_->setCurrentText(keep);
    refresh();
  });
  QObject::connect(kinematics_, &QComboBox::currentTextChanged, this, [this] { refresh(); });
}

QString IdentityPage::problem() const { return robot_checks::identity(wizard_->definition(), wizard_->roster()); }

void IdentityPage::load(const RobotDefinition &r) {
  id_->setValue(r.networkId);
  id_->setEnabled(!wizard_->editing() || !wizard_->roster().heard.contains(r.networkId));  // a robot on the air keeps its ID
  name_->setText(r.name);
  class_->setCurrentText(r.robotClass);
  kinematics_->clear();
  kinematics_->addItems(robot_checks::kinematicsOf(r.robotClass));
  kinematics_->setCurrentText(r.kinematics);
}

void IdentityPage::store(RobotDefinition &r) const {
  r.networkId = id_->value();
  r.name = name_->text().trimmed();
  r.robotClass = class_->currentText();
  r.kinematics = kinematics_->currentText();
}

// ---------------------------------------------------------------- physical

PhysicalPage::PhysicalPage(RobotWizard *wizard)
    : RobotWizardPage(wizard, QObject::tr("Physical parameters"),
                      QObject::tr("Used by odometry, the planners and the map views. Wheels only for ground robots.")) {
  wheelDiameter_ = metres(this, "wheelDiameter", 10, QObject::tr(" m"));
  wheelBase_ = metres(this, "wheelBase", 50, QObject::tr(" m"));
  ticks_ = new QSpinBox(this);
  ticks_->setObjectName(QStringLiteral("encoderTicks"));
  ticks_->setRange(0, 10'000'000);
  maxLinear_ = metres(this, "maxLinearSpeed", 100, QObject::tr(" m/s"), 2);
  maxAngular_ = metres(this, "maxAngularSpeed", 100, QObject::tr(" rad/s"), 2);
  mass_ = metres(this, "mass", 10000, QObject::tr(" kg"), 2);
  length_ = metres(this, "length", 50, QObject::tr(" m"));
  width_ = metres(this, "width", 50, QObject::tr(" m"));
  height_ = metres(this, "height", 50, QObject::tr(" m"));
  auto *form = new QFormLayout(this);
  form->addRow(QObject::tr("Wheel diameter"), wheelDiameter_);
  form->addRow(QObject::tr("Wheel base (track)"), wheelBase_);
  form->addRow(QObject::tr("Encoder ticks per wheel revolution"), ticks_);
  form->addRow(QObject::tr("Maximum linear speed"), maxLinear_);
  form->addRow(QObject::tr("Maximum angular speed"), maxAngular_);
  form->addRow(QObject::tr("Mass"), mass_);
  form->addRow(QObject::tr("Length (x)"), length_);
  form->addRow(QObject::tr("Width (y)"), width_);
  form->addRow(QObject::tr("Height (z)"), height_);
  form->addRow(problemLabel_);
  for (QDoubleSpinBox *box : {wheelDiameter_, wheelBase_, maxLinear_, maxAngular_, mass_, length_, width_, height_})
    QObject::connect(box, &QDoubleSpinBox::valueChanged, this, [this] { refresh(); });
  QObject::connect(ticks_, &QSpinBox::valueChanged, this, [this] { refresh(); });
}

void PhysicalPage::initializePage() {
  const bool wheeled = wizard_->definition().robotClass == QLatin1String("ground");
  for (QWidget *w : {static_cast<QWidget *>(wheelDiameter_), static_cast<QWidget *>(wheelBase_), static_cast<QWidget *>(ticks_)})
    w->setEnabled(wheeled);
  refresh();
}

QString PhysicalPage::problem() const { return robot_checks::physical(wizard_->definition()); }

void PhysicalPage::load(const RobotDefinition &r) {
  const PhysicalParameters &p = r.physical;
  wheelDiameter_->setValue(p.wheelDiameterM);
  wheelBase_->setValue(p.wheelBaseM);
  ticks_->setValue(p.encoderTicksPerRev);
  maxLinear_->setValue(p.maxLinearSpeed);
  maxAngular_->setValue(p.maxAngularSpeed);
  mass_->setValue(p.massKg);
  length_->setValue(p.lengthM);
  width_->setValue(p.widthM);
  height_->setValue(p.heightM);
}

void PhysicalPage::store(RobotDefinition &r) const {
  PhysicalParameters &p = r.physical;
  p.wheelDiameterM = wheelDiameter_->value();
  p.wheelBaseM = wheelBase_->value();
  p.encoderTicksPerRev = ticks_->value();
  p.maxLinearSpeed = maxLinear_->value();
  p.maxAngularSpeed = maxAngular_->value();
  p.massKg = mass_->value();
  p.lengthM = length_->value();
  p.widthM = width_->value();
  p.heightM = height_->value();
}

// ---------------------------------------------------------------- sensors

SensorsPage::SensorsPage(RobotWizard *wizard)
    : RobotWizardPage(
          wizard, QObject::tr("Sensors"),
          QObject::tr("Each sensor's mount on the robot: x forward, y left, z up in metres; roll, pitch, yaw in degrees.")) {
  table_ = new QTableWidget(0, ColumnCount, this);
  table_->setObjectName(QStringLiteral("sensorTable"));
  table_->setHorizontalHeaderLabels({QObject::tr("Type"), QObject::tr("Name"), QObject::tr("x (m)"), QObject::tr("y (m)"),
                                     QObject::tr("z (m)"), QObject::tr("roll (°)"), QObject::tr("pitch (°)"),
                                     QObject::tr("yaw (°)")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  preview_ = new SensorMountPreview(this);
  auto *add = button(QObject::tr("Add sensor"), "sensorAdd", this);
  auto *remove = button(QObject::tr("Remove sensor"), "sensorRemove", this);
  auto *buttons = new QHBoxLayout;
  buttons->addWidget(add);
  buttons->addWidget(remove);
  buttons->addStretch(1);
  auto *left = new QVBoxLayout;
  left->addWidget(table_, 1);
  left->addLayout(buttons);
  auto *row = new QHBoxLayout;
  row->addLayout(left, 3);
  row->addWidget(preview_, 2);
  auto *layout = new QVBoxLayout(this);
  layout->addLayout(row, 1);
  layout->addWidget(problemLabel_);
  QObject::connect(add, &QPushButton::clicked, this, [this] {
    addSensor({QStringLiteral("ultrasonic"), QStringLiteral("sensor %1").arg(table_->rowCount() + 1), {}});
  });
  QObject::connect(remove, &QPushButton::clicked, this, [this] {
    if (table_->currentRow() >= 0) table_->removeRow(table_->currentRow());
    updatePreview();
  });
  QObject::connect(table_, &QTableWidget::cellChanged, this, [this] {
    if (!filling_) updatePreview();
  });
  QObject::connect(table_, &QTableWidget::currentCellChanged, this, [this] { updatePreview(); });
}

void SensorsPage::initializePage() { updatePreview(); }

void SensorsPage::addSensor(const SensorDefinition &s) {
  filling_ = true;
  const int row = table_->rowCount();
  table_->insertRow(row);
  auto *type = new QComboBox(table_);
  type->addItems(robot_checks::sensorTypes());
  if (type->findText(s.type) < 0) type->addItem(s.type);
  type->setCurrentText(s.type);
  QObject::connect(type, &QComboBox::currentTextChanged, this, [this] { updatePreview(); });
  table_->setCellWidget(row, TypeCol, type);
  table_->setItem(row, NameCol, new QTableWidgetItem(s.name));
  const double values[] = {
      s.mount.x, s.mount.y, s.mount.z, s.mount.roll / kDegree, s.mount.pitch / kDegree, s.mount.yaw / kDegree};
  for (int c = XCol; c < ColumnCount; ++c)
    table_->setItem(row, c, new QTableWidgetItem(QString::number(values[c - XCol], 'g', 10)));
  filling_ = false;
  updatePreview();
}

void SensorsPage::load(const RobotDefinition &r) {
  table_->setRowCount(0);
  for (const SensorDefinition &s : r.sensors) addSensor(s);
}

void SensorsPage::store(RobotDefinition &r) const {
  r.sensors.clear();
  for (int row = 0; row < table_->rowCount(); ++row) {
    SensorDefinition s;
    if (auto *type = qobject_cast<QComboBox *>(table_->cellWidget(row, TypeCol))) s.type = type->currentText();
    s.name = table_->item(row, NameCol) ? table_->item(row, NameCol)->text().trimmed() : QString();
    double v[6] = {};
    for (int c = XCol; c < ColumnCount; ++c)
      v[c - XCol] = table_->item(row, c) ? table_->item(row, c)->text().trimmed().toDouble() : 0;
    s.mount = {v[0], v[1], v[2], v[3] * kDegree, v[4] * kDegree, v[5] * kDegree};
    r.sensors.append(s);
  }
}

// A cell that is not a number would silently become 0 in store(): say so instead.
QString SensorsPage::parseProblem() const {
  static const QStringList columns{{},
                                   {},
                                   QStringLiteral("x"),
                                   QStringLiteral("y"),
                                   QStringLiteral("z"),
                                   QStringLiteral("roll"),
                                   QStringLiteral("pitch"),
                                   QStringLiteral("yaw")};
  for (int row = 0; row < table_->rowCount(); ++row)
    for (int c = XCol; c < ColumnCount; ++c) {
      const QString text = table_->item(row, c) ? table_->item(row, c)->text().trimmed() : QString();
      bool ok = false;
      text.toDouble(&ok);
      if (!ok)
        return QObject::tr("sensor %1 ('%2'): %3 '%4' is not a number")
            .arg(row + 1)
            .arg(table_->item(row, NameCol) ? table_->item(row, NameCol)->text() : QString(), columns[c], text);
    }
  return {};
}

QString SensorsPage::problem() const {
  const QString parse = parseProblem();
  return parse.isEmpty() ? robot_checks::sensors(wizard_->definition()) : parse;
}

void SensorsPage::updatePreview() {
  preview_->showRobot(wizard_->definition(), table_->currentRow());
  refresh();
}

// ---------------------------------------------------------------- layout

LayoutPage::LayoutPage(RobotWizard *wizard)
    : RobotWizardPage(
          wizard, QObject::tr("Protocol layout"),
          QObject::tr(
              "The fields of every packet the robot sends and takes, by type and direction. "
              "Starts from the robot's layout (or Cairn's built-in one); an edited layout needs its own name or version.")) {
  editor_ = new LayoutEditorWidget(this);
  auto *load = button(QObject::tr("Load layout file…"), "layoutLoadFile", this);
  auto *reset = button(QObject::tr("Built-in layout"), "layoutBuiltin", this);
  auto *buttons = new QHBoxLayout;
  buttons->addWidget(load);
  buttons->addWidget(reset);
  buttons->addStretch(1);
  auto *layout = new QVBoxLayout(this);
  layout->addWidget(editor_, 1);
  layout->addLayout(buttons);
  layout->addWidget(problemLabel_);
  QObject::connect(editor_, &LayoutEditorWidget::changed, this, [this] { refresh(); });
  QObject::connect(load, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, QObject::tr("Protocol layout"), {}, QObject::tr("Layouts (*.json)"));
    if (path.isEmpty()) return;
    QFile file(path);
    const QString error = !file.open(QIODevice::ReadOnly) ? QStringLiteral("%1: %2").arg(path, file.errorString())
                                                          : editor_->setLayoutJson(file.readAll());
    if (!error.isEmpty()) problemLabel_->setText(QObject::tr("Not loaded — %1").arg(error));
  });
  QObject::connect(reset, &QPushButton::clicked, this, [this] { editor_->setLayoutJson(layoutToJson(*builtinRobotLayout())); });
}

QString LayoutPage::problem() const {
  const LayoutLoadResult &result = editor_->result();
  if (!result.ok()) return QObject::tr("Invalid layout — %1").arg(result.error);
  // One (name, version) is one layout for good: data recorded with it must stay decodable.
  const LayoutLoadResult original = parseLayout(wizard_->originalLayoutJson());
  if (original.ok() && original.layout->name == result.layout->name && original.layout->version == result.layout->version &&
      layoutToJson(*original.layout) != layoutToJson(*result.layout))
    return QObject::tr(
               "The layout was edited: give it another name or version than '%1' version %2, "
               "so robots and recordings using that one keep it")
        .arg(QString::fromStdString(result.layout->name))
        .arg(result.layout->version);
  return {};
}

void LayoutPage::load(const RobotDefinition &r) {
  const QByteArray json = r.layoutJson.isEmpty() ? layoutToJson(*builtinRobotLayout()) : r.layoutJson;
  if (const QString error = editor_->setLayoutJson(json); !error.isEmpty()) {
    editor_->setLayoutJson(layoutToJson(*builtinRobotLayout()));
    problemLabel_->setText(QObject::tr("The stored layout does not parse (%1); showing the built-in one").arg(error));
  }
}

void LayoutPage::store(RobotDefinition &r) const { r.layoutJson = editor_->layoutJson(); }

// ---------------------------------------------------------------- model

ModelPage::ModelPage(RobotWizard *wizard)
    : RobotWizardPage(wizard, QObject::tr("3D model"),
                      QObject::tr("An OBJ, STL or PLY file drawn at the robot's pose in the map views (metres, x forward, z up). "
                                  "Empty: the default model of its class.")) {
  path_ = new QLineEdit(this);
  path_->setObjectName(QStringLiteral("modelPath"));
  auto *browse = button(QObject::tr("Browse…"), "modelBrowse", this);
  summary_ = new QLabel(this);
  summary_->setObjectName(QStringLiteral("modelSummary"));
  auto *row = new QHBoxLayout;
  row->addWidget(path_, 1);
  row->addWidget(browse);
  auto *layout = new QVBoxLayout(this);
  layout->addLayout(row);
  layout->addWidget(summary_);
  layout->addWidget(problemLabel_);
  layout->addStretch(1);
  QObject::connect(path_, &QLineEdit::textChanged, this, [this](const QString &path) {
    summary_->setText(path.trimmed().isEmpty() ? QObject::tr("default model") : probeModelFile(path.trimmed()).summary());
    refresh();
  });
  QObject::connect(browse, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(this, QObject::tr("3D model"), {}, QObject::tr("Models (*.obj *.stl *.ply)"));
    if (!path.isEmpty()) path_->setText(path);
  });
}

QString ModelPage::problem() const { return robot_checks::model(wizard_->definition()); }
void ModelPage::load(const RobotDefinition &r) {
  path_->setText(r.modelPath);
  summary_->setText(r.modelPath.isEmpty() ? QObject::tr("default model") : probeModelFile(r.modelPath).summary());
}
void ModelPage::store(RobotDefinition &r) const { r.modelPath = path_->text().trimmed(); }

// ---------------------------------------------------------------- link

LinkPage::LinkPage(RobotWizard *wizard, const QStringList &knownLinks)
    : RobotWizardPage(wizard, QObject::tr("Link"),
                      QObject::tr("How the console reaches the robot: serial:/dev/ttyUSB0@57600, udp:LOCALPORT[>HOST:PORT] or "
                                  "tcp:HOST:PORT. A link not open yet is opened on Finish.")) {
  uri_ = new QComboBox(this);
  uri_->setObjectName(QStringLiteral("linkUri"));
  uri_->setEditable(true);
  uri_->addItems(knownLinks);
  parsed_ = new QLabel(this);
  parsed_->setObjectName(QStringLiteral("linkParsed"));
  auto *form = new QFormLayout(this);
  form->addRow(QObject::tr("Link URI"), uri_);
  form->addRow(QString(), parsed_);
  form->addRow(problemLabel_);
  QObject::connect(uri_, &QComboBox::currentTextChanged, this, [this](const QString &text) {
    const auto settings = LinkSettings::fromUri(text.trimmed());
    parsed_->setText(settings ? linkDescription(*settings) : QString());
    refresh();
  });
}

QString LinkPage::problem() const { return robot_checks::link(wizard_->definition()); }
void LinkPage::load(const RobotDefinition &r) { uri_->setCurrentText(r.linkUri); }
void LinkPage::store(RobotDefinition &r) const { r.linkUri = uri_->currentText().trimmed(); }

// ---------------------------------------------------------------- summary

SummaryPage::SummaryPage(RobotWizard *wizard)
    : RobotWizardPage(wizard, QObject::tr("Summary"),
                      QObject::tr("Finish stores the robot in the team database and decodes it from now on.")) {
  text_ = new QLabel(this);
  text_->setObjectName(QStringLiteral("summaryText"));
  text_->setWordWrap(true);
  text_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  problemLabel_->setObjectName(QStringLiteral("commitProblem"));
  auto *layout = new QVBoxLayout(this);
  layout->addWidget(text_);
  layout->addWidget(problemLabel_);
  layout->addStretch(1);
  setFinalPage(true);
}

void SummaryPage::initializePage() {
  const RobotDefinition r = wizard_->definition();
  const LayoutLoadResult layout = parseLayout(r.layoutJson);
  QStringList sensors;
  for (const SensorDefinition &s : r.sensors)
    sensors << QStringLiteral("%1 (%2) at %3, %4, %5 m, yaw %6°")
                   .arg(s.name, s.type)
                   .arg(s.mount.x)
                   .arg(s.mount.y)
                   .arg(s.mount.z)
                   .arg(s.mount.yaw / kDegree, 0, 'f', 0);
  const PhysicalParameters &p = r.physical;
  text_->setText(QObject::tr("<b>%1</b> — radio ID %2, %3 robot, %4 kinematics<br>"
                             "%5 × %6 × %7 m, %8 kg; wheels Ø %9 m, base %10 m, %11 ticks/rev; up to %12 m/s, %13 rad/s<br>"
                             "Sensors: %14<br>Layout: %15<br>Model: %16<br>Link: %17")
                     .arg(r.name.toHtmlEscaped())
                     .arg(r.networkId)
                     .arg(r.robotClass, r.kinematics)
                     .arg(p.lengthM)
                     .arg(p.widthM)
                     .arg(p.heightM)
                     .arg(p.massKg)
                     .arg(p.wheelDiameterM)
                     .arg(p.wheelBaseM)
                     .arg(p.encoderTicksPerRev)
                     .arg(p.maxLinearSpeed)
                     .arg(p.maxAngularSpeed)
                     .arg(sensors.isEmpty() ? QObject::tr("none") : sensors.join(QStringLiteral("; ")).toHtmlEscaped())
                     .arg(layout.ok() ? QStringLiteral("%1 version %2, %3 packets")
                                            .arg(QString::fromStdString(layout.layout->name))
                                            .arg(layout.layout->version)
                                            .arg(layout.layout->packets().size())
                                      : layout.error.toHtmlEscaped())
                     .arg(r.modelPath.isEmpty() ? QObject::tr("default") : r.modelPath.toHtmlEscaped())
                     .arg(r.linkUri.toHtmlEscaped()));
  problemLabel_->clear();
}

void SummaryPage::showCommitProblem(const QString &message) { problemLabel_->setText(message); }

}  // namespace cairn::widgets
