#include "widgets/settings_field_editor.h"

#include "protocol/payload_codec.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QDoubleSpinBox>
#include <QFont>
#include <QLabel>
#include <QPalette>
#include <QSignalBlocker>

#include <algorithm>
#include <cmath>

namespace cairn::widgets {

namespace {
// An f32 without a declared range would make the spin box as wide as 3.4e38 in digits.
constexpr double kUnboundedFloatLimit = 1e9;
const QColor kEditedColour(0xB3, 0x59, 0x00);
const QColor kMismatchColour(0xC0, 0x10, 0x10);
}  // namespace

int SettingsFieldEditor::decimalsFor(const FieldSpec &spec) {
  if (spec.type == FieldType::F32 && spec.scale == 1.0) return 6;
  const double digits = std::ceil(-std::log10(std::abs(spec.scale)) - 1e-9);
  return digits > 0 ? static_cast<int>(std::min(digits, 9.0)) : 0;
}

SettingsFieldEditor::SettingsFieldEditor(const FieldSpec &spec, QWidget *parent) : QObject(parent), spec_(spec) {
  const QString fieldName = QString::fromStdString(spec.name);
  label_ = new QLabel(fieldName, parent);
  box_ = new QDoubleSpinBox(parent);
  box_->setObjectName(QStringLiteral("field_%1").arg(fieldName));
  box_->setDecimals(decimalsFor(spec));

  auto [lo, hi] = rawRange(spec.type);
  lo *= spec.scale;
  hi *= spec.scale;
  if (lo > hi) std::swap(lo, hi);
  if (spec.type == FieldType::F32) {
    lo = std::max(lo, -kUnboundedFloatLimit);
    hi = std::min(hi, kUnboundedFloatLimit);
  }
  box_->setRange(spec.min.value_or(lo), spec.max.value_or(hi));
  box_->setSingleStep(spec.type == FieldType::F32 ? 0.01 : std::abs(spec.scale));
  if (!spec.unit.empty()) box_->setSuffix(QLatin1Char(' ') + QString::fromStdString(spec.unit));
  box_->setAlignment(Qt::AlignRight);
  box_->setKeyboardTracking(false);

  QString tip = QString::fromStdString(spec.description);
  tip += (tip.isEmpty() ? QString() : QStringLiteral("\n")) +
         tr("%1, range %2 … %3")
             .arg(QString::fromUtf8(toString(spec.type).data()), QString::fromStdString(formatValue(spec, box_->minimum())),
                  QString::fromStdString(formatValue(spec, box_->maximum())));
  for (const auto &[raw, enumName] : spec.enumNames)
    tip += QStringLiteral("\n%1 = %2").arg(raw).arg(QString::fromStdString(enumName));
  label_->setToolTip(tip);
  box_->setToolTip(tip);
  label_->setBuddy(box_);

  connect(box_, &QDoubleSpinBox::valueChanged, this, [this] {
    touched_ = true;
    updateMark();
  });

  input_ = box_;
  if (isOnOff(spec)) {
    // The spin box stays the one value holder (and what tests and the form read); the
    // operator sees a check box.
    // Both in one host, so the form's row deletes the hidden spin box with the check box.
    auto *host = new QWidget(parent);
    auto *row = new QHBoxLayout(host);
    row->setContentsMargins(0, 0, 0, 0);
    check_ = new QCheckBox(tr("on"), host);
    check_->setObjectName(QStringLiteral("check_%1").arg(fieldName));
    check_->setToolTip(tip);
    check_->setChecked(box_->value() != 0.0);
    box_->setParent(host);
    box_->hide();
    row->addWidget(check_);
    input_ = host;
    label_->setBuddy(check_);
    connect(check_, &QCheckBox::toggled, box_, [this](bool on) { box_->setValue(on ? 1.0 : 0.0); });
    connect(box_, &QDoubleSpinBox::valueChanged, check_, [this](double v) {
      const QSignalBlocker block(check_);
      check_->setChecked(v != 0.0);
    });
  } else if (isTickInterval(spec)) {
    box_->setSuffix(tr(" ticks"));
    seconds_ = new QLabel(parent);
    seconds_->setObjectName(QStringLiteral("seconds_%1").arg(fieldName));
    seconds_->setMinimumWidth(seconds_->fontMetrics().horizontalAdvance(QStringLiteral("= 00.000 s")));
    auto *host = new QWidget(parent);
    auto *row = new QHBoxLayout(host);
    row->setContentsMargins(0, 0, 0, 0);
    box_->setParent(host);
    seconds_->setParent(host);
    row->addWidget(box_);
    row->addWidget(seconds_);
    input_ = host;
    connect(box_, &QDoubleSpinBox::valueChanged, seconds_, [this] { seconds_->setText(secondsText()); });
    seconds_->setText(secondsText());
  }
}

bool SettingsFieldEditor::isOnOff(const FieldSpec &spec) {
  return isInteger(spec.type) && spec.scale == 1.0 && spec.min == 0.0 && spec.max == 1.0 && spec.enumNames.empty();
}

bool SettingsFieldEditor::isTickInterval(const FieldSpec &spec) {
  return spec.unit.empty() && spec.description.find("ticks") != std::string::npos;
}

void SettingsFieldEditor::setTickSeconds(double seconds) {
  tickSeconds_ = seconds;
  if (seconds_) seconds_->setText(secondsText());
}

QString SettingsFieldEditor::secondsText() const {
  return seconds_ ? tr("= %1 s").arg(box_->value() * tickSeconds_, 0, 'g', 4) : QString();
}

QString SettingsFieldEditor::name() const { return QString::fromStdString(spec_.name); }

double SettingsFieldEditor::value() const { return box_->value(); }

void SettingsFieldEditor::setRobotValue(double value) {
  {
    const QSignalBlocker block(box_);
    box_->setValue(value);
  }
  robotValue_ = box_->value();
  touched_ = false;
  mismatch_ = false;
  showValue();
  updateMark();
}

void SettingsFieldEditor::showValue() {
  // The spin box's signals were blocked: the check box and the seconds follow by hand.
  if (check_) {
    const QSignalBlocker block(check_);
    check_->setChecked(box_->value() != 0.0);
  }
  if (seconds_) seconds_->setText(secondsText());
}

void SettingsFieldEditor::setRobotValueKeepingEdit(double value) {
  if (!isEdited()) {
    setRobotValue(value);
    return;
  }
  const double shown = box_->value();
  {
    const QSignalBlocker block(box_);
    box_->setValue(value);
    robotValue_ = box_->value();
    box_->setValue(shown);
  }
  showValue();
  updateMark();
}

bool SettingsFieldEditor::isEdited() const {
  if (!robotValue_) return touched_;
  return box_->value() != *robotValue_;
}

void SettingsFieldEditor::setMismatch(bool mismatch) {
  mismatch_ = mismatch;
  updateMark();
}

void SettingsFieldEditor::updateMark() {
  const bool edited = isEdited();
  QFont font = label_->font();
  font.setBold(edited || mismatch_);
  label_->setFont(font);
  box_->setFont(font);
  QPalette palette = label_->parentWidget() ? label_->parentWidget()->palette() : QPalette();
  if (mismatch_) {
    palette.setColor(QPalette::WindowText, kMismatchColour);
    palette.setColor(QPalette::Text, kMismatchColour);
  } else if (edited) {
    palette.setColor(QPalette::WindowText, kEditedColour);
    palette.setColor(QPalette::Text, kEditedColour);
  }
  label_->setPalette(palette);
  box_->setPalette(palette);
  label_->setText(edited ? name() + QStringLiteral(" *") : name());
  if (edited != markedEdited_) {
    markedEdited_ = edited;
    emit editedChanged(edited);
  }
}

}  // namespace cairn::widgets
