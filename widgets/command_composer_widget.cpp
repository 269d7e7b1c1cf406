#include "widgets/command_composer_widget.h"

#include "widgets/confirm_guard.h"
#include "widgets/settings_field_editor.h"

#include "protocol/command_hazard.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QVBoxLayout>

#include <algorithm>
#include <set>

namespace cairn::widgets {

CommandComposerWidget::CommandComposerWidget(QWidget *parent) : QWidget(parent) {
  robotChooser_ = new QComboBox(this);
  robotChooser_->setObjectName(QStringLiteral("composerRobot"));
  commandChooser_ = new QComboBox(this);
  commandChooser_->setObjectName(QStringLiteral("composerCommand"));
  commandChooser_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  robotChooser_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  description_ = new QLabel(this);
  description_->setWordWrap(true);
  formHost_ = new QWidget(this);
  form_ = new QFormLayout(formHost_);
  auto *scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setWidget(formHost_);
  send_ = new QPushButton(tr("Send"), this);
  send_->setObjectName(QStringLiteral("composerSend"));
  result_ = new QLabel(this);
  result_->setObjectName(QStringLiteral("composerResult"));
  result_->setWordWrap(true);

  auto *top = new QFormLayout;
  top->addRow(tr("Robot"), robotChooser_);
  top->addRow(tr("Command"), commandChooser_);
  auto *layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("<b>Compose a command</b>"), this));
  layout->addLayout(top);
  layout->addWidget(description_);
  layout->addWidget(scroll, 1);
  layout->addWidget(send_);
  layout->addWidget(result_);

  connect(robotChooser_, &QComboBox::currentIndexChanged, this, [this] { rebuildCommands(); });
  connect(commandChooser_, &QComboBox::currentIndexChanged, this, [this] {
    confirm_->reset();
    rebuildForm();
    if (packet_) emit commandChosen(robot(), commandName());
  });
  confirm_ = new ConfirmGuard(send_, this);
  connect(send_, &QPushButton::clicked, this, [this] {
    QString error;
    const auto values = inputs(&error);
    if (!values) {
      confirm_->reset();
      showResult(error, false);
      return;
    }
    const ProtocolLayoutPtr layout = currentLayout();
    const auto hazard = packet_ ? commandHazard(*packet_, *values, layout.get()) : std::nullopt;
    const QString words = hazard ? QString::fromStdString(*hazard) : QString();
    // The armed action is the whole command: a changed field or robot asks again.
    QString action = QStringLiteral("%1/%2").arg(robot()).arg(commandName());
    for (const auto &[key, v] : *values)
      for (double x : v) action += QStringLiteral("/%1=%2").arg(QString::fromStdString(key)).arg(x);
    if (!confirm_->pass(action, words)) {
      showResult(tr("%1 to robot %2 %3. Click Send again within %4 s to confirm.")
                     .arg(commandName())
                     .arg(robot())
                     .arg(words)
                     .arg(ConfirmGuard::kConfirmWindowMs / 1000),
                 false);
      return;
    }
    emit sendRequested(robot(), commandName(), *values, words);
  });
  rebuildForm();
}

void CommandComposerWidget::setRobots(const QList<QPair<int, ProtocolLayoutPtr>> &robots) {
  QList<int> ids, shown;
  for (const auto &r : robots) ids << r.first;
  for (int i = 0; i < robotChooser_->count(); ++i) shown << robotChooser_->itemData(i).toInt();
  bool layoutsChanged = robots.size() != robots_.size();
  for (qsizetype i = 0; !layoutsChanged && i < robots.size(); ++i) layoutsChanged = robots[i] != robots_[i];
  robots_ = robots;
  if (ids == shown && !layoutsChanged) return;
  const int keep = robot();
  const QSignalBlocker block(robotChooser_);
  robotChooser_->clear();
  for (int id : ids) robotChooser_->addItem(tr("Robot %1").arg(id), id);
  robotChooser_->setCurrentIndex(std::max(0, robotChooser_->findData(keep)));
  rebuildCommands();
}

int CommandComposerWidget::robot() const { return robotChooser_->count() ? robotChooser_->currentData().toInt() : -1; }
QString CommandComposerWidget::commandName() const { return packet_ ? QString::fromStdString(packet_->name) : QString(); }

bool CommandComposerWidget::selectRobot(int robot) {
  const int i = robotChooser_->findData(robot);
  if (i < 0) return false;
  robotChooser_->setCurrentIndex(i);
  return true;
}

bool CommandComposerWidget::selectCommand(const QString &name) {
  const int i = commandChooser_->findText(name);
  if (i < 0) return false;
  commandChooser_->setCurrentIndex(i);
  return true;
}

ProtocolLayoutPtr CommandComposerWidget::currentLayout() const {
  const int id = robot();
  for (const auto &r : robots_)
    if (r.first == id) return r.second;
  return nullptr;
}

void CommandComposerWidget::rebuildCommands() {
  const QString keep = commandChooser_->currentText();
  const QSignalBlocker block(commandChooser_);
  commandChooser_->clear();
  // No command until one is chosen: a form opened on the first packet of the layout
  // (UpdateCommunicationSettings, all zero) was one click from switching a robot off.
  commandChooser_->addItem(tr("Choose a command…"), -1);
  if (const ProtocolLayoutPtr layout = currentLayout())
    for (const PacketLayout &p : layout->packets())
      if (p.kind == PacketKind::Command) commandChooser_->addItem(QString::fromStdString(p.name), int(p.type));
  const int i = commandChooser_->findText(keep);
  commandChooser_->setCurrentIndex(i >= 0 ? i : 0);
  rebuildForm();
}

void CommandComposerWidget::rebuildForm() {
  while (form_->rowCount() > 0) form_->removeRow(0);
  inputs_.clear();
  const ProtocolLayoutPtr layout = currentLayout();
  packet_ = layout && commandChooser_->currentIndex() > 0
                ? layout->findByName(commandChooser_->currentText().toStdString())
                : nullptr;
  send_->setEnabled(packet_ != nullptr);
  if (!packet_) {
    description_->setText(layout ? tr("choose the command to send") : tr("no robot with a layout yet"));
    return;
  }
  description_->setText(
      tr("type 0x%1, %2 field(s)%3")
          .arg(packet_->type, 2, 16, QLatin1Char('0'))
          .arg(packet_->fields.size())
          .arg(packet_->description.empty() ? QString() : QStringLiteral(" — ") + QString::fromStdString(packet_->description)));
  // Count fields follow from the arrays they count: the form leaves them out.
  std::set<std::string> counts;
  for (const FieldSpec &f : packet_->fields)
    if (f.count == FieldCount::ByField) counts.insert(f.countField);

  auto addScalar = [&](const QString &key, const FieldSpec &spec) {
    QWidget *editor = nullptr;
    const QString unit = QString::fromStdString(spec.unit);
    if (!spec.enumNames.empty()) {
      auto *box = new QComboBox(formHost_);
      for (const auto &[raw, name] : spec.enumNames)
        box->addItem(QStringLiteral("%1 (%2)").arg(QString::fromStdString(name)).arg(raw), double(raw) * spec.scale);
      editor = box;
    } else if (key == QLatin1String("module") && !layout->modules().empty()) {
      auto *box = new QComboBox(formHost_);
      box->addItem(tr("0 (every module)"), 0.0);
      for (const ModuleLayout &m : layout->modules())
        box->addItem(QStringLiteral("%1 (%2)").arg(m.id).arg(QString::fromStdString(m.title)), double(m.id));
      editor = box;
    } else {
      auto *box = new QDoubleSpinBox(formHost_);
      const auto [lo, hi] = rawRange(spec.type);
      const double a = lo * spec.scale, b = hi * spec.scale;
      box->setRange(spec.min.value_or(std::min(a, b)), spec.max.value_or(std::max(a, b)));
      box->setDecimals(SettingsFieldEditor::decimalsFor(spec));
      box->setSingleStep(std::max(std::abs(spec.scale), 0.001) * (spec.type == FieldType::F32 ? 100 : 1));
      if (!unit.isEmpty()) box->setSuffix(QLatin1Char(' ') + unit);
      box->setValue(std::clamp(0.0, box->minimum(), box->maximum()));
      editor = box;
    }
    editor->setObjectName(QStringLiteral("composer_%1").arg(key));
    const QString range = spec.min || spec.max ? tr(" [%1 … %2]").arg(spec.min.value_or(0)).arg(spec.max.value_or(0)) : QString();
    editor->setToolTip(QString::fromStdString(spec.description) + range);
    form_->addRow(key + QStringLiteral(" (%1)").arg(QString::fromUtf8(toString(spec.type).data())), editor);
    inputs_.append({key, &spec, editor, false});
  };
  auto addArray = [&](const QString &key, const FieldSpec &spec) {
    auto *edit = new QLineEdit(formHost_);
    edit->setObjectName(QStringLiteral("composer_%1").arg(key));
    edit->setPlaceholderText(
        tr("comma-separated values%1").arg(spec.unit.empty() ? QString() : tr(" in %1").arg(QString::fromStdString(spec.unit))));
    edit->setToolTip(QString::fromStdString(spec.description));
    form_->addRow(key + QStringLiteral(" [%1]").arg(QString::fromUtf8(toString(spec.type).data())), edit);
    inputs_.append({key, &spec, edit, true});
  };
  for (const FieldSpec &f : packet_->fields) {
    if (counts.count(f.name)) continue;
    const QString name = QString::fromStdString(f.name);
    if (f.isGroup())
      for (const FieldSpec &c : f.children) addArray(name + QLatin1Char('.') + QString::fromStdString(c.name), c);
    else if (f.isRepeated())
      addArray(name, f);
    else
      addScalar(name, f);
  }
}

void CommandComposerWidget::fillFrom(const FieldInputs &values) {
  for (const Input &in : inputs_) {
    const auto it = values.find(in.key.toStdString());
    if (it == values.end()) continue;
    QStringList parts;
    for (double x : it->second) parts << QString::number(x, 'g', 10);
    if (auto *combo = qobject_cast<QComboBox *>(in.editor)) {
      if (!it->second.empty())
        if (const int i = combo->findData(it->second.front()); i >= 0) combo->setCurrentIndex(i);
    } else {
      setFieldText(in.key, parts.join(QStringLiteral(", ")));
    }
  }
}

bool CommandComposerWidget::setFieldText(const QString &field, const QString &text) {
  for (const Input &in : inputs_) {
    if (in.key != field) continue;
    if (auto *edit = qobject_cast<QLineEdit *>(in.editor))
      edit->setText(text);
    else if (auto *box = qobject_cast<QDoubleSpinBox *>(in.editor))
      box->setValue(text.toDouble());
    else if (auto *combo = qobject_cast<QComboBox *>(in.editor)) {
      int i = combo->findText(text, Qt::MatchStartsWith);
      if (i < 0) i = combo->findData(text.toDouble());
      if (i < 0) return false;
      combo->setCurrentIndex(i);
    }
    return true;
  }
  return false;
}

std::optional<FieldInputs> CommandComposerWidget::inputs(QString *error) const {
  FieldInputs values;
  for (const Input &in : inputs_) {
    std::vector<double> v;
    if (auto *edit = qobject_cast<QLineEdit *>(in.editor)) {
      for (const QString &part : edit->text().split(QLatin1Char(','), Qt::SkipEmptyParts)) {
        bool ok = false;
        const double x = part.trimmed().toDouble(&ok);
        if (!ok) {
          if (error) *error = tr("%1: '%2' is not a number").arg(in.key, part.trimmed());
          return std::nullopt;
        }
        v.push_back(x);
      }
    } else if (auto *box = qobject_cast<QDoubleSpinBox *>(in.editor)) {
      v.push_back(box->value());
    } else if (auto *combo = qobject_cast<QComboBox *>(in.editor)) {
      v.push_back(combo->currentData().toDouble());
    }
    values[in.key.toStdString()] = std::move(v);
  }
  if (packet_) {
    const auto problems = rangeViolations(*packet_, values);
    if (!problems.empty()) {
      if (error) *error = QString::fromStdString(problems.front());
      return std::nullopt;
    }
    const auto encoded = encodePayload(*packet_, values);
    if (!encoded.ok()) {
      if (error) *error = QString::fromStdString(encoded.error);
      return std::nullopt;
    }
  }
  return values;
}

void CommandComposerWidget::showResult(const QString &text, bool ok) {
  result_->setText(text);
  result_->setStyleSheet(ok ? QString() : QStringLiteral("color: #c01010;"));
}

QString CommandComposerWidget::resultText() const { return result_->text(); }

}  // namespace cairn::widgets
