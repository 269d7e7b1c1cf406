#pragma once
// The pages of the robot wizard. Each loads its part of a RobotDefinition, writes it
// back, and shows the core check of that part (robot_checks) under its editors.

#include "fleet/robot_definition.h"

#include <QWizardPage>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;
class QTableWidget;

namespace cairn::widgets {

class LayoutEditorWidget;
class RobotWizard;
class SensorMountPreview;

class RobotWizardPage : public QWizardPage {
 public:
  RobotWizardPage(RobotWizard *wizard, const QString &title, const QString &subtitle);
  bool isComplete() const override { return problem().isEmpty(); }
  virtual QString problem() const = 0;
  virtual void load(const RobotDefinition &robot) = 0;
  virtual void store(RobotDefinition &robot) const = 0;
  /// Shows the current problem and tells the wizard whether Next/Finish may be pressed.
  void refresh();
  QString problemText() const;

 protected:
  RobotWizard *wizard_;
  QLabel *problemLabel_;
};

class IdentityPage : public RobotWizardPage {
 public:
  explicit IdentityPage(RobotWizard *wizard);
  QString problem() const override;
  void load(const RobotDefinition &robot) override;
  void store(RobotDefinition &robot) const override;

 private:
  QSpinBox *id_;
  QLineEdit *name_;
  QComboBox *class_;
  QComboBox *kinematics_;
};

class PhysicalPage : public RobotWizardPage {
 public:
  explicit PhysicalPage(RobotWizard *wizard);
  QString problem() const override;
  void load(const RobotDefinition &robot) override;
  void store(RobotDefinition &robot) const override;
  void initializePage() override;

 private:
  QDoubleSpinBox *wheelDiameter_, *wheelBase_, *maxLinear_, *maxAngular_, *mass_, *length_, *width_, *height_;
  QSpinBox *ticks_;
};

class SensorsPage : public RobotWizardPage {
 public:
  enum Column { TypeCol, NameCol, XCol, YCol, ZCol, RollCol, PitchCol, YawCol, ColumnCount };
  explicit SensorsPage(RobotWizard *wizard);
  QString problem() const override;
  void load(const RobotDefinition &robot) override;
  void store(RobotDefinition &robot) const override;
  void initializePage() override;
  /// Appends a sensor row (the Add button does the same with defaults).
  void addSensor(const SensorDefinition &sensor);

 private:
  QString parseProblem() const;
  void updatePreview();

  QTableWidget *table_;
  SensorMountPreview *preview_;
  bool filling_ = false;
};

class LayoutPage : public RobotWizardPage {
 public:
  explicit LayoutPage(RobotWizard *wizard);
  QString problem() const override;
  void load(const RobotDefinition &robot) override;
  void store(RobotDefinition &robot) const override;
  LayoutEditorWidget *editor() const { return editor_; }

 private:
  LayoutEditorWidget *editor_;
};

class ModelPage : public RobotWizardPage {
 public:
  explicit ModelPage(RobotWizard *wizard);
  QString problem() const override;
  void load(const RobotDefinition &robot) override;
  void store(RobotDefinition &robot) const override;

 private:
  QLineEdit *path_;
  QLabel *summary_;
};

class LinkPage : public RobotWizardPage {
 public:
  LinkPage(RobotWizard *wizard, const QStringList &knownLinks);
  QString problem() const override;
  void load(const RobotDefinition &robot) override;
  void store(RobotDefinition &robot) const override;

 private:
  QComboBox *uri_;
  QLabel *parsed_;
};

class SummaryPage : public RobotWizardPage {
 public:
  explicit SummaryPage(RobotWizard *wizard);
  QString problem() const override { return {}; }
  void load(const RobotDefinition &) override {}
  void store(RobotDefinition &) const override {}
  void initializePage() override;
  void showCommitProblem(const QString &message);

 private:
  QLabel *text_;
};

}  // namespace cairn::widgets
