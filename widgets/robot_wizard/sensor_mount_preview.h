#pragma once
// Top view of a robot and its sensors for the wizard's sensor page: the footprint (x
// forward to the right, y to the left = up), the wheels of a ground robot, each sensor
// at its mount position with a ray along its yaw. Only draws what it is handed.

#include "fleet/robot_definition.h"

#include <QWidget>

namespace cairn::widgets {

class SensorMountPreview : public QWidget {
  Q_OBJECT
 public:
  explicit SensorMountPreview(QWidget *parent = nullptr);

  void showRobot(const RobotDefinition &robot, int selectedSensor = -1);
  QSize sizeHint() const override { return {320, 260}; }

 protected:
  void paintEvent(QPaintEvent *event) override;

 private:
  RobotDefinition robot_;
  int selected_ = -1;
};

}  // namespace cairn::widgets
