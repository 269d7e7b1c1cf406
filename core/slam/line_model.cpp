#include "slam/line_model.h"

#include "slam/angle.h"

#include <cmath>
#include <numbers>

namespace cairn::slam {

LineModel::Prediction LineModel::predict(const Eigen::Vector3d &robot, const Feature &line) {
  const double rho = line(0);
  const double alpha = line(1);
  const double c = std::cos(alpha);
  const double s = std::sin(alpha);
  const double x = robot(0);
  const double y = robot(1);
  Prediction p;
  double rhoL = rho - (x * c + y * s);
  double alphaL = alpha - robot(2);
  p.Hr << -c, -s, 0, 0, 0, -1;
  p.Hf << 1, x * s - y * c, 0, 1;
  if (rhoL < 0) {
    rhoL = -rhoL;
    alphaL += std::numbers::pi;
    p.Hr.row(0) *= -1.0;
    p.Hf.row(0) *= -1.0;
    p.flipped = true;
  }
  p.z << rhoL, normaliseAngle(alphaL);
  return p;
}

LineModel::Inverse LineModel::inverse(const Eigen::Vector3d &robot, const Measurement &z) {
  const double x = robot(0);
  const double y = robot(1);
  double alpha = z(1) + robot(2);
  const double c = std::cos(alpha);
  const double s = std::sin(alpha);
  double rho = z(0) + x * c + y * s;
  const double lever = -x * s + y * c;
  Inverse g;
  g.Gr << c, s, lever, 0, 0, 1;
  g.Gz << 1, lever, 0, 1;
  if (rho < 0) {
    rho = -rho;
    alpha += std::numbers::pi;
    g.Gr.row(0) *= -1.0;
    g.Gz.row(0) *= -1.0;
  }
  g.feature << rho, normaliseAngle(alpha);
  return g;
}

LineModel::Measurement LineModel::residual(const Measurement &z, const Measurement &predicted) {
  return {z(0) - predicted(0), normaliseAngle(z(1) - predicted(1))};
}

LineModel::Feature LineModel::normalise(const Feature &line) {
  if (line(0) < 0) return {-line(0), normaliseAngle(line(1) + std::numbers::pi)};
  return {line(0), normaliseAngle(line(1))};
}

}  // namespace cairn::slam
