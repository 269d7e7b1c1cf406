#pragma once
// The robot wizard (issue 6): adds or edits one robot of the team — ID and name, class
// and kinematics, physical parameters, sensors with mount poses, protocol layout, 3D
// model, link — and hands the result to a commit function (the console stores it and
// registers it with the coordinator). Every page shows what is wrong in words and keeps
// Next/Finish disabled until it is fixed; a failed commit is shown and the wizard stays.
// Thread affinity: the GUI thread.

#include "fleet/robot_definition.h"

#include <QWizard>

#include <functional>

class QLabel;

namespace cairn::widgets {

class LayoutEditorWidget;
class RobotWizardPage;

class RobotWizard : public QWizard {
  Q_OBJECT
 public:
  enum PageId { IdentityStep, PhysicalStep, SensorsStep, LayoutStep, ModelStep, LinkStep, SummaryStep };
  /// Stores the robot; returns an error message, empty on success.
  using Commit = std::function<QString(const RobotDefinition &robot, int replacing)>;

  /// `initial.networkId == roster.editing` (non-zero) edits that robot; else a new one.
  /// `knownLinks`: URIs offered on the link page. An empty layout starts from the built-in one.
  RobotWizard(const RobotDefinition &initial, const TeamRoster &roster, const QStringList &knownLinks = {},
              QWidget *parent = nullptr);

  void setCommit(Commit commit) { commit_ = std::move(commit); }
  bool editing() const { return roster_.editing != 0; }
  const TeamRoster &roster() const { return roster_; }
  /// What the pages hold now.
  RobotDefinition definition() const;
  /// The layout the wizard started from, to tell an edited layout from it.
  const QByteArray &originalLayoutJson() const { return originalLayout_; }
  /// The message the page shows (empty: the page is complete).
  QString problem(PageId page) const;
  /// The step list beside the pages ("Step 3 of 7", every title, the current one marked).
  QString stepText() const;
  LayoutEditorWidget *layoutEditor() const;

  void accept() override;

 signals:
  void robotCommitted(const cairn::RobotDefinition &robot);

 private:
  void showSteps(int current);
  RobotDefinition initial_;
  TeamRoster roster_;
  QByteArray originalLayout_;
  Commit commit_;
  QList<RobotWizardPage *> pages_;
  QLabel *steps_ = nullptr;
};

}  // namespace cairn::widgets
