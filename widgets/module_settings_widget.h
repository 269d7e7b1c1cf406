#pragma once
// The "Module Settings" tab: choose a module of the selected robot, see and edit its
// settings in a form built from the robot's layout, and ask for Get / Update / Default /
// GetData. Default, and an Update that switches the module off, go out only on a second
// click (protocol/command_hazard.h says why). The widget only emits what was asked; the
// owner talks to the Coordinator and hands back the results.

#include "widgets/settings_field_editor.h"
#include "team/coordinator.h"

#include <QList>
#include <QWidget>

class QComboBox;
class QFormLayout;
class QLabel;
class QPushButton;
class QTableWidget;

namespace cairn::widgets {

class ConfirmGuard;

class ModuleSettingsWidget : public QWidget {
  Q_OBJECT
 public:
  explicit ModuleSettingsWidget(QWidget *parent = nullptr);

  /// Lists the modules of a robot's layout (robot -1 or a null layout clears the tab).
  /// The chosen module is kept when the new layout has it too.
  void setRobot(int robot, ProtocolLayoutPtr layout);
  int robot() const { return robot_; }
  int currentModule() const;
  void setCurrentModule(int module);

  /// Fills the form with what the robot holds; edits not sent are dropped.
  void showSettings(int module, const DecodedPayload &settings);
  /// Outcome of a request: the message, mismatches after an Update, and the read-back
  /// settings (edits the robot did not take stay in the form, marked).
  void showRequestResult(const QString &action, const RequestResult &result);
  void showData(int module, const DecodedPayload &data, qint64 receivedAtMs);
  void showBusy(const QString &what);
  QString statusText() const;

  /// The robots' system tick: intervals in ticks are shown in seconds beside.
  void setSystemTickMs(int ms);
  QStringList editedFields() const;
  /// Every field of the form by name: what Update would send.
  FieldInputs currentInputs() const;
  SettingsFieldEditor *editor(const QString &fieldName) const;
  QTableWidget *dataTable() const { return dataTable_; }
  /// When the shown data report arrived (ms since the epoch), 0 before the first.
  qint64 lastDataTimeMs() const { return lastDataMs_; }

 signals:
  void moduleChanged(int module);
  void getRequested(int module);
  /// `hazard`: what the operator confirmed by the second click (command_hazard.h), empty for a routine Update.
  void updateRequested(int module, const cairn::FieldInputs &settings, const QString &hazard);
  void defaultsRequested(int module, const QString &hazard);
  void dataRequested(int module);

 private:
  void rebuildForm();
  void updateButtons();
  void showStatus(const QString &text, bool ok);

  int robot_ = -1;
  ProtocolLayoutPtr layout_;
  const PacketLayout *settingsLayout_ = nullptr;  ///< points into layout_
  QList<SettingsFieldEditor *> editors_;
  bool settingsKnown_ = false;
  double tickSeconds_ = 0.02;  ///< the robot's values arrived for the shown module
  qint64 lastDataMs_ = 0;

  QComboBox *moduleChooser_ = nullptr;
  QLabel *robotLabel_ = nullptr;
  QWidget *formHost_ = nullptr;
  QFormLayout *form_ = nullptr;
  QPushButton *get_ = nullptr;
  QPushButton *update_ = nullptr;
  QPushButton *defaults_ = nullptr;
  QPushButton *getData_ = nullptr;
  ConfirmGuard *confirmUpdate_ = nullptr;  ///< an Update that switches the module off asks first
  ConfirmGuard *confirmDefaults_ = nullptr;
  QLabel *status_ = nullptr;
  QLabel *mismatches_ = nullptr;
  QLabel *dataTitle_ = nullptr;
  QTableWidget *dataTable_ = nullptr;
};

}  // namespace cairn::widgets
