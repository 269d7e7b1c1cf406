#pragma once
// The "Fleet Settings" tab: one module's settings across the team in one table — a row per
// field, a column per robot with the values each robot read back, cells that differ from
// the value to push marked — and a push of one robot's settings (or an edited set) to the
// checked robots at once. Every push is confirmed by the robot's own read-back, and the
// outcome is shown per robot (taken, held differently, no answer). Pushes that switch a
// module off ask for a second click (protocol/command_hazard.h). The widget emits what the
// operator asked for; the owner talks to the Coordinator and hands back each robot's answer.
// Thread affinity: the GUI thread.

#include "protocol/payload_codec.h"
#include "protocol/protocol_layout.h"

#include <QHash>
#include <QList>
#include <QPair>
#include <QWidget>

#include <optional>

class QComboBox;
class QLabel;
class QListWidget;
class QPushButton;
class QTableWidget;

namespace cairn::widgets {

class ConfirmGuard;

class FleetSettingsWidget : public QWidget {
  Q_OBJECT
 public:
  /// Columns before the robots' own.
  enum FixedColumn { FieldColumn, PushColumn, FixedColumnCount };

  explicit FleetSettingsWidget(QWidget *parent = nullptr);

  /// The team with each robot's layout; new robots start checked, the module is kept.
  void setRobots(const QList<QPair<int, ProtocolLayoutPtr>> &robots);
  QList<int> checkedRobots() const;
  void setRobotChecked(int robot, bool checked);
  int currentModule() const;
  bool setCurrentModule(int module);

  /// A robot's read-back of the shown module (Get, or after a push).
  void showSettings(int robot, int module, const DecodedPayload &settings);
  /// A robot's answer to a read or a push: `ok` false with why, `mismatches` after a push.
  void showOutcome(int robot, int module, bool ok, const QString &text);
  /// The push column starts from this robot's read-back ("Copy from").
  bool copyFromRobot(int robot);
  bool setPushValue(const QString &field, double value);
  /// Fields where a checked robot's value differs from the push value, and where robots differ among themselves.
  QStringList differingFields() const;
  QString cellText(const QString &field, int robot) const;
  QString outcomeText(int robot) const;
  QString statusText() const;

 signals:
  void readRequested(int module, const QList<int> &robots);
  /// `values`: every field of the module's Update command; `hazard`: what the operator
  /// confirmed by the second click (command_hazard.h), empty for a routine push.
  void pushRequested(int module, const QList<int> &robots, const cairn::FieldInputs &values, const QString &hazard);

 private:
  void rebuildModules();
  void rebuildTable();
  void markDifferences();
  int columnOf(int robot) const;
  int rowOf(const QString &field) const;
  std::optional<FieldInputs> pushValues(QString *error) const;
  ProtocolLayoutPtr layoutOf(int robot) const;
  void showStatus(const QString &text, bool ok);

  QList<QPair<int, ProtocolLayoutPtr>> robots_;
  QHash<int, bool> checked_;
  QList<int> shownRobots_;                       ///< the robot columns, in order
  QHash<int, QHash<QString, double>> readBack_;  ///< robot → field → value (shown module)
  QHash<int, QString> outcome_;
  const PacketLayout *update_ = nullptr;  ///< the shown module's Update command (in the first checked robot's layout)
  ProtocolLayoutPtr updateLayout_;        ///< keeps update_ alive
  QListWidget *robotChooser_ = nullptr;
  QComboBox *moduleChooser_ = nullptr;
  QComboBox *copyChooser_ = nullptr;
  QTableWidget *table_ = nullptr;
  QPushButton *read_ = nullptr;
  QPushButton *push_ = nullptr;
  ConfirmGuard *confirmPush_ = nullptr;
  QLabel *status_ = nullptr;
  bool filling_ = false;
};

}  // namespace cairn::widgets
