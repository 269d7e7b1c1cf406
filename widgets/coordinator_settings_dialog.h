#pragma once
// Edits the CoordinatorSettings: joystick limits and mapping, view update rate, speed of
// sound, system tick. Shows values and hands them back; the owner applies and saves.

#include "widgets/coordinator_settings.h"

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QSpinBox;

namespace cairn::widgets {

class CoordinatorSettingsDialog : public QDialog {
  Q_OBJECT
 public:
  explicit CoordinatorSettingsDialog(const CoordinatorSettings &settings, QWidget *parent = nullptr);

  CoordinatorSettings settings() const;
  void setSettings(const CoordinatorSettings &settings);

 private:
  QDoubleSpinBox *maxLinear_ = nullptr;
  QDoubleSpinBox *maxAngular_ = nullptr;
  QDoubleSpinBox *deadZone_ = nullptr;
  QComboBox *linearAxis_ = nullptr;
  QComboBox *angularAxis_ = nullptr;
  QComboBox *deadman_ = nullptr;
  QComboBox *switchButton_ = nullptr;
  QSpinBox *viewRate_ = nullptr;
  QDoubleSpinBox *speedOfSound_ = nullptr;
  QSpinBox *tick_ = nullptr;
  QSpinBox *plotSeconds_ = nullptr;
};

}  // namespace cairn::widgets
