#include "widgets/fleet_settings_widget.h"

#include "widgets/confirm_guard.h"

#include "protocol/command_hazard.h"

#include <QBrush>
#include <QColor>
#include <QComboBox>
#include <QFont>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace cairn::widgets {

namespace {
const QColor kDiffers(0xFF, 0xD8, 0x8A);  // amber: not what would be pushed
const QColor kTaken(0xD6, 0xF0, 0xD0);    // the push was read back as sent
const QColor kFailed(0xF6, 0xC6, 0xC6);

bool sameValue(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}); }
QString valueText(double v) { return QString::number(v, 'g', 10); }
}  // namespace

FleetSettingsWidget::FleetSettingsWidget(QWidget *parent) : QWidget(parent) {
  robotChooser_ = new QListWidget(this);
  robotChooser_->setObjectName(QStringLiteral("fleetRobots"));
  robotChooser_->setMaximumWidth(160);
  moduleChooser_ = new QComboBox(this);
  moduleChooser_->setObjectName(QStringLiteral("fleetModule"));
  moduleChooser_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  copyChooser_ = new QComboBox(this);
  copyChooser_->setObjectName(QStringLiteral("fleetCopyFrom"));
  copyChooser_->setToolTip(tr("Fill the push column with this robot's read-back values"));
  read_ = new QPushButton(tr("Read from robots"), this);
  read_->setObjectName(QStringLiteral("fleetRead"));
  read_->setToolTip(tr("Ask every checked robot for this module's settings"));
  push_ = new QPushButton(tr("Push to checked robots"), this);
  push_->setObjectName(QStringLiteral("fleetPush"));
  push_->setToolTip(tr("Send the push column to every checked robot; each is confirmed by the robot's read-back"));
  confirmPush_ = new ConfirmGuard(push_, this);
  table_ = new QTableWidget(0, FixedColumnCount, this);
  table_->setObjectName(QStringLiteral("fleetTable"));
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("fleetStatus"));
  status_->setWordWrap(true);

  auto *top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Module"), this));
  top->addWidget(moduleChooser_);
  top->addWidget(read_);
  top->addSpacing(16);
  top->addWidget(new QLabel(tr("Push values from"), this));
  top->addWidget(copyChooser_);
  top->addWidget(push_);
  top->addStretch(1);
  auto *left = new QVBoxLayout;
  left->addWidget(new QLabel(tr("Robots"), this));
  left->addWidget(robotChooser_, 1);
  auto *body = new QHBoxLayout;
  body->addLayout(left);
  body->addWidget(table_, 1);
  auto *layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("<b>Settings across the fleet</b> — one module, every checked robot; amber: differs "
                                  "from the push column"),
                               this));
  layout->addLayout(top);
  layout->addLayout(body, 1);
  layout->addWidget(status_);

  connect(robotChooser_, &QListWidget::itemChanged, this, [this](QListWidgetItem *item) {
    if (filling_) return;
    checked_.insert(item->data(Qt::UserRole).toInt(), item->checkState() == Qt::Checked);
    confirmPush_->reset();
    rebuildModules();
  });
  connect(moduleChooser_, &QComboBox::currentIndexChanged, this, [this] {
    if (filling_) return;
    readBack_.clear();
    outcome_.clear();
    confirmPush_->reset();
    rebuildTable();
  });
  connect(copyChooser_, &QComboBox::activated, this, [this](int index) {
    if (const int robot = copyChooser_->itemData(index).toInt(); robot >= 0) copyFromRobot(robot);
  });
  connect(table_, &QTableWidget::itemChanged, this, [this] {
    if (filling_) return;
    confirmPush_->reset();
    markDifferences();
  });
  connect(read_, &QPushButton::clicked, this, [this] {
    const QList<int> robots = checkedRobots();
    if (robots.isEmpty() || currentModule() < 0) return showStatus(tr("check the robots to read first"), false);
    for (int r : robots) outcome_.insert(r, tr("asked…"));
    rebuildTable();
    showStatus(tr("reading module %1 from %2 robot(s)…").arg(currentModule()).arg(robots.size()), true);
    emit readRequested(currentModule(), robots);
  });
  connect(push_, &QPushButton::clicked, this, [this] {
    const QList<int> robots = checkedRobots();
    QString error;
    const auto values = pushValues(&error);
    if (robots.isEmpty() || !values) {
      confirmPush_->reset();
      return showStatus(robots.isEmpty() ? tr("check the robots to push to first") : error, false);
    }
    const ProtocolLayoutPtr layout = layoutOf(robots.first());
    const auto hazard = commandHazard(*update_, *values, layout.get());
    const QString words = hazard ? QString::fromStdString(*hazard) : QString();
    if (!confirmPush_->pass(QStringLiteral("push %1").arg(currentModule()), words)) {
      return showStatus(tr("This push %1 on %2 robot(s). Click Push again within %3 s to send it.")
                            .arg(words)
                            .arg(robots.size())
                            .arg(ConfirmGuard::kConfirmWindowMs / 1000),
                        false);
    }
    for (int r : robots) outcome_.insert(r, tr("pushed, awaiting read-back…"));
    markDifferences();
    showStatus(tr("pushing module %1 to %2 robot(s)…").arg(currentModule()).arg(robots.size()), true);
    emit pushRequested(currentModule(), robots, *values, words);
  });
  rebuildModules();
}

void FleetSettingsWidget::setRobots(const QList<QPair<int, ProtocolLayoutPtr>> &robots) {
  bool same = robots.size() == robots_.size();
  for (qsizetype i = 0; same && i < robots.size(); ++i) same = robots[i] == robots_[i];
  if (same) return;
  robots_ = robots;
  filling_ = true;
  robotChooser_->clear();
  for (const auto &[id, layout] : robots_) {
    if (!checked_.contains(id)) checked_.insert(id, true);
    auto *item = new QListWidgetItem(tr("Robot %1").arg(id), robotChooser_);
    item->setData(Qt::UserRole, id);
    item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
    item->setCheckState(checked_.value(id) ? Qt::Checked : Qt::Unchecked);
  }
  filling_ = false;
  rebuildModules();
}

ProtocolLayoutPtr FleetSettingsWidget::layoutOf(int robot) const {
  for (const auto &[id, layout] : robots_)
    if (id == robot) return layout;
  return nullptr;
}

QList<int> FleetSettingsWidget::checkedRobots() const {
  QList<int> out;
  for (const auto &[id, layout] : robots_)
    if (layout && checked_.value(id)) out << id;
  return out;
}

void FleetSettingsWidget::setRobotChecked(int robot, bool checked) {
  for (int i = 0; i < robotChooser_->count(); ++i)
    if (QListWidgetItem *item = robotChooser_->item(i); item->data(Qt::UserRole).toInt() == robot)
      item->setCheckState(checked ? Qt::Checked : Qt::Unchecked);  // itemChanged does the rest
}

int FleetSettingsWidget::currentModule() const { return moduleChooser_->count() ? moduleChooser_->currentData().toInt() : -1; }

bool FleetSettingsWidget::setCurrentModule(int module) {
  const int i = moduleChooser_->findData(module);
  if (i < 0) return false;
  moduleChooser_->setCurrentIndex(i);
  return true;
}

void FleetSettingsWidget::rebuildModules() {
  // Modules every checked robot has, by ID and name: a setting is compared only with itself.
  const QList<int> robots = checkedRobots();
  QList<QPair<int, QString>> common;
  if (!robots.isEmpty())
    for (const ModuleLayout &m : layoutOf(robots.first())->modules()) {
      bool everywhere = true;
      for (int r : robots) {
        const ModuleLayout *other = layoutOf(r)->module(m.id);
        everywhere = everywhere && other && other->name == m.name;
      }
      if (everywhere) common.append({m.id, QString::fromStdString(m.title)});
    }
  const int keep = currentModule();
  filling_ = true;
  moduleChooser_->clear();
  for (const auto &[id, title] : common) moduleChooser_->addItem(QStringLiteral("%1 — %2").arg(id).arg(title), id);
  moduleChooser_->setCurrentIndex(std::max(0, moduleChooser_->findData(keep)));
  filling_ = false;
  if (currentModule() != keep) {
    readBack_.clear();
    outcome_.clear();
  }
  rebuildTable();
}

void FleetSettingsWidget::rebuildTable() {
  // The push column survives a rebuild of the same module (a robot checked or unchecked).
  QHash<QString, QString> pushKept;
  for (int r = 0; r < table_->rowCount(); ++r)
    if (auto *f = table_->item(r, FieldColumn); f && table_->item(r, PushColumn))
      pushKept.insert(f->text(), table_->item(r, PushColumn)->text());
  const PacketLayout *previous = update_;

  shownRobots_ = checkedRobots();
  updateLayout_ = shownRobots_.isEmpty() ? nullptr : layoutOf(shownRobots_.first());
  const int module = currentModule();
  update_ = updateLayout_ && module >= 0
                ? updateLayout_->find(PacketKind::Command, static_cast<uint8_t>(packet_type::kUpdateSettingsBase + module))
                : nullptr;
  if (update_ != previous) pushKept.clear();
  read_->setEnabled(update_ != nullptr);
  push_->setEnabled(update_ != nullptr);

  filling_ = true;
  table_->clear();
  table_->setColumnCount(FixedColumnCount + int(shownRobots_.size()));
  QStringList headers{tr("Field"), tr("Push value")};
  for (int r : shownRobots_) headers << tr("Robot %1").arg(r);
  table_->setHorizontalHeaderLabels(headers);
  const int fields = update_ ? int(update_->fields.size()) : 0;
  table_->setRowCount(fields + 1);  // the last row: each robot's answer
  for (int row = 0; row < fields; ++row) {
    const FieldSpec &spec = update_->fields[std::size_t(row)];
    const QString name = QString::fromStdString(spec.name);
    auto *field =
        new QTableWidgetItem(spec.unit.empty() ? name : QStringLiteral("%1 (%2)").arg(name, QString::fromStdString(spec.unit)));
    field->setData(Qt::UserRole, name);
    field->setFlags(Qt::ItemIsEnabled);
    field->setToolTip(QString::fromStdString(spec.description));
    table_->setItem(row, FieldColumn, field);
    auto *push = new QTableWidgetItem(pushKept.value(field->text()));
    push->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsEditable);
    push->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, PushColumn, push);
    for (int c = 0; c < shownRobots_.size(); ++c) {
      const auto values = readBack_.value(shownRobots_[c]);
      auto *cell = new QTableWidgetItem(values.contains(name) ? valueText(values.value(name)) : QStringLiteral("—"));
      cell->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
      cell->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, FixedColumnCount + c, cell);
    }
  }
  auto *answer = new QTableWidgetItem(tr("answer"));
  answer->setFlags(Qt::ItemIsEnabled);
  QFont italic = answer->font();
  italic.setItalic(true);
  answer->setFont(italic);
  table_->setItem(fields, FieldColumn, answer);
  table_->setItem(fields, PushColumn, new QTableWidgetItem);
  table_->item(fields, PushColumn)->setFlags(Qt::NoItemFlags);
  for (int c = 0; c < shownRobots_.size(); ++c) {
    auto *cell = new QTableWidgetItem(outcome_.value(shownRobots_[c]));
    cell->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    table_->setItem(fields, FixedColumnCount + c, cell);
  }
  filling_ = false;

  filling_ = true;
  copyChooser_->clear();
  copyChooser_->addItem(tr("(choose a robot)"), -1);
  for (int r : shownRobots_) copyChooser_->addItem(tr("robot %1").arg(r), r);
  filling_ = false;
  markDifferences();
}

int FleetSettingsWidget::columnOf(int robot) const {
  const int i = int(shownRobots_.indexOf(robot));
  return i < 0 ? -1 : FixedColumnCount + i;
}

int FleetSettingsWidget::rowOf(const QString &field) const {
  for (int r = 0; r + 1 < table_->rowCount(); ++r)
    if (table_->item(r, FieldColumn)->data(Qt::UserRole).toString() == field) return r;
  return -1;
}

void FleetSettingsWidget::showSettings(int robot, int module, const DecodedPayload &settings) {
  if (module != currentModule() || !settings.ok()) return;
  QHash<QString, double> values;
  for (const FieldValue &f : settings.fields)
    if (!f.repeated && !f.values.empty()) values.insert(QString::fromStdString(f.name), f.values.front());
  readBack_.insert(robot, values);
  const int column = columnOf(robot);
  if (column < 0) return;
  filling_ = true;
  for (auto it = values.constBegin(); it != values.constEnd(); ++it)
    if (const int row = rowOf(it.key()); row >= 0) table_->item(row, column)->setText(valueText(it.value()));
  filling_ = false;
  markDifferences();
}

void FleetSettingsWidget::showOutcome(int robot, int module, bool ok, const QString &text) {
  if (module != currentModule()) return;
  outcome_.insert(robot, text);
  if (const int column = columnOf(robot); column >= 0) {
    QTableWidgetItem *cell = table_->item(table_->rowCount() - 1, column);
    cell->setText(text);
    cell->setToolTip(text);
    cell->setBackground(ok ? QBrush(kTaken) : QBrush(kFailed));
  }
  int waiting = 0;
  for (int r : shownRobots_) waiting += outcome_.value(r).endsWith(QStringLiteral("…"));
  if (waiting == 0) {
    int good = 0;
    for (int r : shownRobots_) good += outcome_.value(r).startsWith(tr("taken")) || outcome_.value(r).startsWith(tr("read"));
    showStatus(tr("%1 of %2 robot(s) answered as asked").arg(good).arg(shownRobots_.size()), good == shownRobots_.size());
  }
}

bool FleetSettingsWidget::copyFromRobot(int robot) {
  const auto it = readBack_.constFind(robot);
  if (it == readBack_.constEnd()) {
    showStatus(tr("robot %1 has not been read yet: Read from robots first").arg(robot), false);
    return false;
  }
  filling_ = true;
  for (auto v = it->constBegin(); v != it->constEnd(); ++v)
    if (const int row = rowOf(v.key()); row >= 0) table_->item(row, PushColumn)->setText(valueText(v.value()));
  filling_ = false;
  confirmPush_->reset();
  markDifferences();
  showStatus(tr("push column: robot %1's settings").arg(robot), true);
  return true;
}

bool FleetSettingsWidget::setPushValue(const QString &field, double value) {
  const int row = rowOf(field);
  if (row < 0) return false;
  table_->item(row, PushColumn)->setText(valueText(value));  // itemChanged marks again
  return true;
}

std::optional<FieldInputs> FleetSettingsWidget::pushValues(QString *error) const {
  if (!update_) {
    if (error) *error = tr("no module to push");
    return std::nullopt;
  }
  FieldInputs values;
  for (int row = 0; row + 1 < table_->rowCount(); ++row) {
    const QString field = table_->item(row, FieldColumn)->data(Qt::UserRole).toString();
    const QString text = table_->item(row, PushColumn)->text().trimmed();
    bool ok = false;
    const double v = text.toDouble(&ok);
    if (!ok) {
      if (error)
        *error = text.isEmpty() ? tr("the push column has no value for %1: copy a robot's settings first").arg(field)
                                : tr("%1: '%2' is not a number").arg(field, text);
      return std::nullopt;
    }
    values[field.toStdString()] = {v};
  }
  if (const auto problems = rangeViolations(*update_, values); !problems.empty()) {
    if (error) *error = QString::fromStdString(problems.front());
    return std::nullopt;
  }
  return values;
}

void FleetSettingsWidget::markDifferences() {
  filling_ = true;
  const QFont plain = table_->font();
  QFont bold = plain;
  bold.setBold(true);
  for (int row = 0; row + 1 < table_->rowCount(); ++row) {
    bool pushOk = false;
    const double push = table_->item(row, PushColumn)->text().toDouble(&pushOk);
    std::optional<double> first;
    bool robotsDiffer = false;
    for (int c = 0; c < shownRobots_.size(); ++c) {
      QTableWidgetItem *cell = table_->item(row, FixedColumnCount + c);
      bool known = false;
      const double v = cell->text().toDouble(&known);
      cell->setBackground(known && pushOk && !sameValue(v, push) ? QBrush(kDiffers) : QBrush());
      if (!known) continue;
      if (first && !sameValue(*first, v)) robotsDiffer = true;
      if (!first) first = v;
    }
    table_->item(row, FieldColumn)->setFont(robotsDiffer ? bold : plain);
    table_->item(row, FieldColumn)->setToolTip(robotsDiffer ? tr("the robots hold different values") : QString());
  }
  filling_ = false;
}

QStringList FleetSettingsWidget::differingFields() const {
  QStringList out;
  for (int row = 0; row + 1 < table_->rowCount(); ++row) {
    bool differs = table_->item(row, FieldColumn)->font().bold();
    for (int c = 0; c < shownRobots_.size() && !differs; ++c)
      differs = table_->item(row, FixedColumnCount + c)->background().color() == kDiffers;
    if (differs) out << table_->item(row, FieldColumn)->data(Qt::UserRole).toString();
  }
  return out;
}

QString FleetSettingsWidget::cellText(const QString &field, int robot) const {
  const int row = rowOf(field), column = columnOf(robot);
  return row < 0 || column < 0 ? QString() : table_->item(row, column)->text();
}

QString FleetSettingsWidget::outcomeText(int robot) const { return outcome_.value(robot); }

void FleetSettingsWidget::showStatus(const QString &text, bool ok) {
  status_->setText(text);
  status_->setStyleSheet(ok ? QString() : QStringLiteral("color: #c01010;"));
}

QString FleetSettingsWidget::statusText() const { return status_->text(); }

}  // namespace cairn::widgets
