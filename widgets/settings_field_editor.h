#pragma once
// Label and spin box for one settings field, with range, unit and decimals taken from
// its FieldSpec. Remembers the value the robot holds, so an edit not yet sent is marked.
// An on/off field (an integer 0 … 1) is shown as a check box bound to the spin box; an
// interval counted in system ticks shows its length in seconds beside the ticks.

#include "protocol/protocol_layout.h"

#include <QObject>

#include <optional>

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QWidget;

namespace cairn::widgets {

class SettingsFieldEditor : public QObject {
  Q_OBJECT
 public:
  /// Creates the label and the spin box as children of `parent`; `spec` must outlive the editor.
  SettingsFieldEditor(const FieldSpec &spec, QWidget *parent);

  const FieldSpec &spec() const { return spec_; }
  QString name() const;
  QLabel *label() const { return label_; }
  QDoubleSpinBox *spinBox() const { return box_; }
  /// What the form shows: the check box of an on/off field, else the spin box (with the
  /// seconds of an interval beside it).
  QWidget *input() const { return input_; }
  QCheckBox *checkBox() const { return check_; }
  /// The robots' system tick, for the seconds an interval in ticks lasts.
  void setTickSeconds(double seconds);
  QString secondsText() const;
  /// An integer field 0 … 1: on/off.
  static bool isOnOff(const FieldSpec &spec);
  /// A count of system ticks (the general settings' intervals: "… ticks between …").
  static bool isTickInterval(const FieldSpec &spec);

  double value() const;
  /// Shows what the robot holds and forgets any edit.
  void setRobotValue(double value);
  /// Records what the robot holds but keeps the user's edit, if there is one.
  void setRobotValueKeepingEdit(double value);
  std::optional<double> robotValue() const { return robotValue_; }
  /// True when the shown value differs from the robot's (or the robot's is unknown and the user typed).
  bool isEdited() const;
  /// Marks a field the robot did not take as sent.
  void setMismatch(bool mismatch);

  /// Decimals a scale carries: 0.01 → 2, 1 → 0; f32 gets 6.
  static int decimalsFor(const FieldSpec &spec);

 signals:
  void editedChanged(bool edited);

 private:
  void updateMark();
  /// The check box and the seconds from the spin box's value.
  void showValue();

  const FieldSpec &spec_;
  QLabel *label_ = nullptr;
  QDoubleSpinBox *box_ = nullptr;
  QCheckBox *check_ = nullptr;   ///< on/off fields only
  QLabel *seconds_ = nullptr;    ///< tick intervals only
  QWidget *input_ = nullptr;
  double tickSeconds_ = 0.02;
  std::optional<double> robotValue_;  ///< as rounded by the spin box, so comparisons are exact
  bool touched_ = false;              ///< the user changed the value since the robot's arrived
  bool mismatch_ = false;
  bool markedEdited_ = false;
};

}  // namespace cairn::widgets
