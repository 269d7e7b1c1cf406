#pragma once
// Robot → Add robot… / Edit robot…: opens the robot wizard on the team as the window
// knows it (the coordinator's robots and the team database), stores the result, and
// makes it live at once — the coordinator decodes the robot by its layout from its next
// packet, the window opens its link if no open link has that URI. At start the stored
// team robots are registered the same way, so they decode after a restart too.
// The database is opened per operation (a few small queries).
// Thread affinity: the GUI thread.

#include "fleet/robot_definition.h"
#include "store/store_settings.h"

#include <QObject>
#include <QPointer>

class QMenuBar;

namespace cairn::widgets {
class RobotWizard;
}

namespace cairn::console {

class MainWindow;

class RobotWizardWiring : public QObject {
  Q_OBJECT
 public:
  /// Uses the default team database (<data folder>/cairn.db) until setStore().
  explicit RobotWizardWiring(MainWindow *window);

  void setStore(const StoreSettings &store) { store_ = store; }
  const StoreSettings &store() const { return store_; }
  /// Adds the Robot menu.
  void addMenu(QMenuBar *bar);

  /// Registers every stored team robot with the coordinator and opens its link. Returns an
  /// error message (the database could not be read), empty on success.
  QString loadTeam();
  /// Opens the wizard (not modal) for a new robot.
  widgets::RobotWizard *openAddWizard();
  /// Opens it for robot `robot`: the stored definition, else what the coordinator knows.
  widgets::RobotWizard *openEditWizard(int robot);
  /// The wizard's Finish: stores, then registers and opens the link. Error message or empty.
  QString commit(const RobotDefinition &robot, int replacing);
  /// Who is on the team now; `editing` is the robot being edited (0: none).
  TeamRoster roster(int editing, QString *error = nullptr) const;

 signals:
  /// A robot was stored and is live.
  void robotCommitted(int robot);

 private:
  widgets::RobotWizard *openWizard(const RobotDefinition &initial, const TeamRoster &roster);
  /// Coordinator layout and name, and the link.
  void makeLive(const RobotDefinition &robot);

  MainWindow *window_;
  StoreSettings store_;
  QPointer<widgets::RobotWizard> wizard_;
};

}  // namespace cairn::console
