#pragma once
// Compose and send any command packet of a robot's layout: pick the robot and the
// command; the form is built from the layout's fields (units, ranges, enum names,
// module names; arrays and groups as comma-separated values). No command is chosen until
// the operator picks one, and a command protocol/command_hazard.h calls hazardous (comms
// off, factory defaults, manual mode) goes out only on a second click. Emits what to send;
// the owner sends it and hands back the outcome.

#include "protocol/payload_codec.h"
#include "protocol/protocol_layout.h"

#include <QList>
#include <QPair>
#include <QWidget>

#include <optional>

class QComboBox;
class QFormLayout;
class QLabel;
class QPushButton;

namespace cairn::widgets {

class ConfirmGuard;

class CommandComposerWidget : public QWidget {
  Q_OBJECT
 public:
  explicit CommandComposerWidget(QWidget *parent = nullptr);

  /// The robots to choose from with their layouts; the chosen robot and command are kept.
  void setRobots(const QList<QPair<int, ProtocolLayoutPtr>> &robots);
  int robot() const;
  QString commandName() const;
  bool selectCommand(const QString &name);
  bool selectRobot(int robot);

  /// Sets a field's text or value: "0.25", an enum name, or "1, 2, 3" for arrays.
  bool setFieldText(const QString &field, const QString &text);
  /// The values of the form; empty with `error` set when one does not parse or is out of range.
  std::optional<FieldInputs> inputs(QString *error) const;
  void showResult(const QString &text, bool ok);
  QString resultText() const;
  /// The form's values, as the robot holds them (a settings read-back) or as last sent;
  /// fields the values do not name keep theirs.
  void fillFrom(const FieldInputs &values);

 signals:
  /// `hazard` is what the operator confirmed (empty for a routine command).
  void sendRequested(int robot, const QString &command, const cairn::FieldInputs &inputs, const QString &hazard);
  /// A command was chosen: the owner may fill the form with the robot's values (fillFrom).
  void commandChosen(int robot, const QString &command);

 private:
  struct Input {
    QString key;  ///< FieldInputs key ("v", "waypoint.x")
    const FieldSpec *spec;
    QWidget *editor;  ///< QDoubleSpinBox, QComboBox (enum, module) or QLineEdit (arrays)
    bool array = false;
  };
  void rebuildCommands();
  void rebuildForm();
  ProtocolLayoutPtr currentLayout() const;

  QList<QPair<int, ProtocolLayoutPtr>> robots_;
  const PacketLayout *packet_ = nullptr;
  QList<Input> inputs_;
  QComboBox *robotChooser_ = nullptr;
  QComboBox *commandChooser_ = nullptr;
  QWidget *formHost_ = nullptr;
  QFormLayout *form_ = nullptr;
  QLabel *description_ = nullptr;
  QPushButton *send_ = nullptr;
  QLabel *result_ = nullptr;
  ConfirmGuard *confirm_ = nullptr;
};

}  // namespace cairn::widgets
