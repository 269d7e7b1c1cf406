#include "widgets/module_settings_widget.h"

#include "widgets/confirm_guard.h"

#include "protocol/command_hazard.h"

#include <QComboBox>
#include <QDateTime>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QFrame>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

namespace cairn::widgets {

ModuleSettingsWidget::ModuleSettingsWidget(QWidget *parent) : QWidget(parent) {
  moduleChooser_ = new QComboBox(this);
  moduleChooser_->setObjectName(QStringLiteral("moduleChooser"));
  moduleChooser_->setMinimumContentsLength(22);
  robotLabel_ = new QLabel(this);
  auto *top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Module"), this));
  top->addWidget(moduleChooser_);
  top->addWidget(robotLabel_, 1);

  formHost_ = new QWidget;
  form_ = new QFormLayout(formHost_);
  form_->setFieldGrowthPolicy(QFormLayout::FieldsStayAtSizeHint);
  auto *scroll = new QScrollArea;
  scroll->setWidgetResizable(true);
  scroll->setWidget(formHost_);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->viewport()->setAutoFillBackground(false);
  formHost_->setAutoFillBackground(false);

  get_ = new QPushButton(tr("Get"), this);
  get_->setObjectName(QStringLiteral("getButton"));
  get_->setToolTip(tr("Read the module's settings from the robot"));
  update_ = new QPushButton(tr("Update"), this);
  update_->setObjectName(QStringLiteral("updateButton"));
  update_->setToolTip(tr("Send the form to the robot; it stores them in EEPROM and the console reads them back"));
  defaults_ = new QPushButton(tr("Default"), this);
  defaults_->setObjectName(QStringLiteral("defaultButton"));
  defaults_->setToolTip(tr("Restore the module's default settings on the robot"));
  getData_ = new QPushButton(tr("GetData"), this);
  getData_->setObjectName(QStringLiteral("getDataButton"));
  getData_->setToolTip(tr("Ask the robot for a data report of the module now"));
  auto *buttons = new QHBoxLayout;
  for (QPushButton *b : {get_, update_, defaults_, getData_}) buttons->addWidget(b);
  buttons->addStretch(1);

  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("requestStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  mismatches_ = new QLabel(this);
  mismatches_->setObjectName(QStringLiteral("mismatches"));
  mismatches_->setWordWrap(true);
  mismatches_->hide();

  auto *settingsBox = new QGroupBox(tr("Settings"), this);
  auto *settingsLayout = new QVBoxLayout(settingsBox);
  settingsLayout->addWidget(scroll, 1);
  settingsLayout->addLayout(buttons);
  settingsLayout->addWidget(status_);
  settingsLayout->addWidget(mismatches_);

  auto *dataBox = new QGroupBox(tr("Data report"), this);
  dataTitle_ = new QLabel(tr("no data report yet"), dataBox);
  dataTable_ = new QTableWidget(0, 3, dataBox);
  dataTable_->setObjectName(QStringLiteral("moduleDataTable"));
  dataTable_->setHorizontalHeaderLabels({tr("Field"), tr("Value"), tr("Unit")});
  dataTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  dataTable_->verticalHeader()->hide();
  dataTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  dataTable_->horizontalHeader()->setMinimumSectionSize(110);
  dataTable_->horizontalHeader()->setStretchLastSection(true);
  auto *dataLayout = new QVBoxLayout(dataBox);
  dataLayout->addWidget(dataTitle_);
  dataLayout->addWidget(dataTable_, 1);

  auto *splitter = new QSplitter(Qt::Horizontal, this);
  splitter->addWidget(settingsBox);
  splitter->addWidget(dataBox);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 1);

  auto *layout = new QVBoxLayout(this);
  layout->addLayout(top);
  layout->addWidget(splitter, 1);

  connect(moduleChooser_, &QComboBox::currentIndexChanged, this, [this] {
    rebuildForm();
    emit moduleChanged(currentModule());
  });
  connect(get_, &QPushButton::clicked, this, [this] { emit getRequested(currentModule()); });
  confirmUpdate_ = new ConfirmGuard(update_, this);
  confirmDefaults_ = new ConfirmGuard(defaults_, this);
  connect(update_, &QPushButton::clicked, this, [this] {
    const FieldInputs inputs = currentInputs();
    const auto hazard = settingsLayout_ ? commandHazard(*settingsLayout_, inputs, layout_.get()) : std::nullopt;
    const QString words = hazard ? QString::fromStdString(*hazard) : QString();
    if (!confirmUpdate_->pass(QStringLiteral("update %1/%2").arg(robot_).arg(currentModule()), words)) {
      showStatus(
          tr("This Update %1. Click Update again within %2 s to send it.").arg(words).arg(ConfirmGuard::kConfirmWindowMs / 1000),
          false);
      return;
    }
    emit updateRequested(currentModule(), inputs, words);
  });
  connect(defaults_, &QPushButton::clicked, this, [this] {
    const PacketLayout *defaults = layout_ ? layout_->findByName("DefaultModuleSettings") : nullptr;
    const FieldInputs inputs{{"module", {double(currentModule())}}};
    const auto hazard = defaults ? commandHazard(*defaults, inputs, layout_.get()) : std::nullopt;
    const QString words = hazard ? QString::fromStdString(*hazard) : QString();
    if (!confirmDefaults_->pass(QStringLiteral("defaults %1/%2").arg(robot_).arg(currentModule()), words)) {
      showStatus(tr("Default %1 on robot %2. Click Default again within %3 s to do it.")
                     .arg(words)
                     .arg(robot_)
                     .arg(ConfirmGuard::kConfirmWindowMs / 1000),
                 false);
      return;
    }
    emit defaultsRequested(currentModule(), words);
  });
  connect(getData_, &QPushButton::clicked, this, [this] { emit dataRequested(currentModule()); });
  setRobot(-1, nullptr);
}

void ModuleSettingsWidget::setRobot(int robot, ProtocolLayoutPtr layout) {
  const int previousModule = currentModule();
  robot_ = layout ? robot : -1;
  robotLabel_->setText(robot_ < 0 ? tr("no robot selected")
                                  : tr("robot %1, layout %2").arg(robot_).arg(QString::fromStdString(layout->name)));
  if (layout != layout_) {
    layout_ = std::move(layout);
    const QSignalBlocker block(moduleChooser_);
    moduleChooser_->clear();
    if (layout_)
      for (const ModuleLayout &m : layout_->modules())
        moduleChooser_->addItem(QStringLiteral("%1  (%2)").arg(QString::fromStdString(m.title)).arg(m.id), int(m.id));
    const int keep = moduleChooser_->findData(previousModule);
    moduleChooser_->setCurrentIndex(keep >= 0 ? keep : 0);
  }
  rebuildForm();
}

int ModuleSettingsWidget::currentModule() const { return moduleChooser_->count() ? moduleChooser_->currentData().toInt() : -1; }

void ModuleSettingsWidget::setCurrentModule(int module) {
  const int index = moduleChooser_->findData(module);
  if (index >= 0) moduleChooser_->setCurrentIndex(index);
}

void ModuleSettingsWidget::setSystemTickMs(int ms) {
  tickSeconds_ = ms / 1000.0;
  for (SettingsFieldEditor *e : editors_) e->setTickSeconds(tickSeconds_);
}

void ModuleSettingsWidget::rebuildForm() {
  for (ConfirmGuard *guard : {confirmUpdate_, confirmDefaults_})
    if (guard) guard->reset();  // a confirmation is for the module it was asked on
  qDeleteAll(editors_);         // the editor deletes nothing itself; its label and box go with the rows
  editors_.clear();
  while (form_->rowCount() > 0) form_->removeRow(0);
  settingsKnown_ = false;
  settingsLayout_ = nullptr;
  mismatches_->hide();
  status_->clear();
  dataTable_->setRowCount(0);
  dataTitle_->setText(tr("no data report yet"));
  lastDataMs_ = 0;

  const int module = currentModule();
  if (layout_ && module >= 0)
    settingsLayout_ = layout_->find(PacketKind::Command, static_cast<uint8_t>(packet_type::kUpdateSettingsBase + module));
  if (settingsLayout_) {
    const std::size_t general = generalModuleSettings().size();
    for (std::size_t i = 0; i < settingsLayout_->fields.size(); ++i) {
      const FieldSpec &spec = settingsLayout_->fields[i];
      if (i == general) {
        auto *line = new QFrame(formHost_);
        line->setFrameShape(QFrame::HLine);
        line->setFrameShadow(QFrame::Sunken);
        form_->addRow(line);
      }
      if (spec.isRepeated() || spec.isGroup()) {
        form_->addRow(QString::fromStdString(spec.name), new QLabel(tr("(array: not editable in this form)"), formHost_));
        continue;
      }
      auto *editor = new SettingsFieldEditor(spec, formHost_);
      connect(editor, &SettingsFieldEditor::editedChanged, this, &ModuleSettingsWidget::updateButtons);
      auto *row = new QHBoxLayout;
      editor->setTickSeconds(tickSeconds_);
      row->addWidget(editor->input());
      if (!spec.description.empty()) {
        auto *description = new QLabel(QString::fromStdString(spec.description), formHost_);
        description->setStyleSheet(QStringLiteral("color: palette(mid);"));
        row->addWidget(description);
      }
      row->addStretch(1);
      form_->addRow(editor->label(), row);
      editors_.append(editor);
    }
  } else if (robot_ >= 0) {
    form_->addRow(new QLabel(tr("This module has no settings packet in the robot's layout."), formHost_));
  }
  updateButtons();
}

void ModuleSettingsWidget::updateButtons() {
  const bool haveModule = robot_ >= 0 && currentModule() >= 0;
  get_->setEnabled(haveModule && settingsLayout_);
  defaults_->setEnabled(haveModule && settingsLayout_);
  getData_->setEnabled(haveModule);
  // Update sends every field: only once the robot's values are known, so nothing goes out by guess.
  update_->setEnabled(haveModule && settingsLayout_ && settingsKnown_);
  if (!confirmUpdate_->armed())
    update_->setText(editedFields().isEmpty() ? tr("Update") : tr("Update (%1 edited)").arg(editedFields().size()));
}

void ModuleSettingsWidget::showSettings(int module, const DecodedPayload &settings) {
  if (module != currentModule()) return;
  for (SettingsFieldEditor *editor : editors_)
    if (const FieldValue *v = settings.find(editor->spec().name)) editor->setRobotValue(v->value());
  settingsKnown_ = true;
  mismatches_->hide();
  updateButtons();
}

void ModuleSettingsWidget::showRequestResult(const QString &action, const RequestResult &result) {
  if (result.module != currentModule() || result.robot != robot_) return;
  if (!result.settings.fields.empty()) {
    for (SettingsFieldEditor *editor : editors_) {
      const FieldValue *v = result.settings.find(editor->spec().name);
      if (!v) continue;
      editor->setRobotValueKeepingEdit(v->value());
      editor->setMismatch(false);
    }
    settingsKnown_ = true;
  }
  if (result.mismatches.isEmpty()) {
    mismatches_->hide();
  } else {
    for (SettingsFieldEditor *editor : editors_)
      for (const QString &m : result.mismatches)
        if (m == editor->name() || m.startsWith(editor->name() + QLatin1Char(':'))) editor->setMismatch(true);
    mismatches_->setText(tr("Not taken by the robot:\n") + result.mismatches.join(QLatin1Char('\n')));
    mismatches_->setStyleSheet(QStringLiteral("color: #c01010;"));
    mismatches_->show();
  }
  showStatus(QStringLiteral("%1: %2").arg(action, result.message), result.ok);
  updateButtons();
}

void ModuleSettingsWidget::showData(int module, const DecodedPayload &data, qint64 receivedAtMs) {
  if (module != currentModule()) return;
  lastDataMs_ = receivedAtMs;
  dataTitle_->setText(
      tr("received %1").arg(QDateTime::fromMSecsSinceEpoch(receivedAtMs).toString(QStringLiteral("HH:mm:ss.zzz"))));
  dataTable_->setRowCount(static_cast<int>(data.fields.size()));
  int row = 0;
  for (const FieldValue &field : data.fields) {
    QString value;
    if (field.repeated) {
      QStringList parts;
      for (double v : field.values)
        parts << (field.spec ? QString::fromStdString(formatValue(*field.spec, v)) : QString::number(v));
      value = parts.join(QStringLiteral(", "));
    } else {
      value = field.spec ? QString::fromStdString(formatValue(*field.spec, field.value())) : QString::number(field.value());
    }
    const QString texts[3] = {QString::fromStdString(field.name), value,
                              field.spec ? QString::fromStdString(field.spec->unit) : QString()};
    for (int column = 0; column < 3; ++column) {
      QTableWidgetItem *item = dataTable_->item(row, column);
      if (!item) {
        item = new QTableWidgetItem;
        if (column == 1) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        dataTable_->setItem(row, column, item);
      }
      if (item->text() != texts[column]) item->setText(texts[column]);
    }
    ++row;
  }
}

void ModuleSettingsWidget::showBusy(const QString &what) {
  status_->setStyleSheet(QString());
  status_->setText(what + QStringLiteral(" …"));
}

QString ModuleSettingsWidget::statusText() const { return status_->text(); }

void ModuleSettingsWidget::showStatus(const QString &text, bool ok) {
  status_->setStyleSheet(ok ? QStringLiteral("color: #207020;") : QStringLiteral("color: #c01010;"));
  status_->setText(text);
}

QStringList ModuleSettingsWidget::editedFields() const {
  QStringList names;
  for (const SettingsFieldEditor *editor : editors_)
    if (editor->isEdited()) names << editor->name();
  return names;
}

FieldInputs ModuleSettingsWidget::currentInputs() const {
  FieldInputs inputs;
  for (const SettingsFieldEditor *editor : editors_) inputs[editor->spec().name] = {editor->value()};
  return inputs;
}

SettingsFieldEditor *ModuleSettingsWidget::editor(const QString &fieldName) const {
  for (SettingsFieldEditor *editor : editors_)
    if (editor->name() == fieldName) return editor;
  return nullptr;
}

}  // namespace cairn::widgets
