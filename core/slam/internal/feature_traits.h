#pragma once
// Per-kind plumbing of the generic association and update (points, lines, planes): validity
// of a measurement, the embedding of a feature in the KD index, linearisation, the inverse
// model for augmentation, and the extent test (segments, plane boundaries).

#include "slam/internal/feature_record.h"
#include "slam/line_model.h"
#include "slam/linearised_observation.h"
#include "slam/plane_boundary.h"
#include "slam/plane_model.h"
#include "slam/range_bearing_model.h"
#include "slam/slam_observations.h"

#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace cairn::slam::internal {

struct InverseResult {
  Eigen::VectorXd feature;
  Eigen::MatrixXd Gr;
  Eigen::MatrixXd GzRGzT;
};

template <class Inv>
InverseResult toInverse(const Inv &g, const Eigen::MatrixXd &R) {
  return {g.feature, g.Gr, g.Gz * R * g.Gz.transpose()};
}

template <class Pred>
LinearisedObservation linearised(const Eigen::VectorXd &nu, const Eigen::MatrixXd &R, const Pred &p, int robotOffset,
                                 int featureOffset) {
  LinearisedObservation L;
  L.innovation = nu;
  L.noise = R;
  L.blocks[0] = {robotOffset, p.Hr};
  L.blocks[1] = {featureOffset, p.Hf};
  L.blockCount = 2;
  return L;
}

struct PointTraits {
  using Observation = PointObservation;
  static constexpr FeatureKind kind = FeatureKind::Point;
  static constexpr int dim = 2;

  static bool valid(const Observation &o) { return o.z.allFinite() && o.noise.allFinite() && o.z(0) >= 0.0; }
  static void embed(const Eigen::VectorXd &f, double *out) {
    out[0] = f(0);
    out[1] = f(1);
  }
  LinearisedObservation linearise(const Eigen::Vector3d &robot, int ro, const Eigen::VectorXd &f, int fo,
                                  const Observation &o) const {
    const auto p = RangeBearingModel::predict(robot, f.head<2>());
    return linearised(RangeBearingModel::residual(o.z, p.z), o.noise, p, ro, fo);
  }
  InverseResult inverse(const Eigen::Vector3d &robot, const Observation &o) const {
    return toInverse(RangeBearingModel::inverse(robot, o.z), o.noise);
  }
  static int signature(const Observation &o) { return o.signature; }
  bool extentCompatible(const FeatureRecord &, const Eigen::VectorXd &, const Observation &, const Eigen::Vector3d &,
                        double) const {
    return true;
  }
  static LineSegment globalSegment(const Observation &, const Eigen::Vector3d &, const Eigen::VectorXd &) { return {}; }
  std::vector<Eigen::Vector3d> globalBoundary(const Observation &, const Eigen::Vector3d &) const { return {}; }
};

struct LineTraits {
  using Observation = LineObservation;
  static constexpr FeatureKind kind = FeatureKind::Line;
  static constexpr int dim = 2;

  static bool valid(const Observation &o) {
    return o.z.allFinite() && o.noise.allFinite() && o.segment.a.allFinite() && o.segment.b.allFinite();
  }
  // (ρ, cos α, sin α): continuous across the ±π seam of α.
  static void embed(const Eigen::VectorXd &f, double *out) {
    out[0] = f(0);
    out[1] = std::cos(f(1));
    out[2] = std::sin(f(1));
  }
  LinearisedObservation linearise(const Eigen::Vector3d &robot, int ro, const Eigen::VectorXd &f, int fo,
                                  const Observation &o) const {
    const auto p = LineModel::predict(robot, f.head<2>());
    return linearised(LineModel::residual(o.z, p.z), o.noise, p, ro, fo);
  }
  InverseResult inverse(const Eigen::Vector3d &robot, const Observation &o) const {
    return toInverse(LineModel::inverse(robot, o.z), o.noise);
  }
  static int signature(const Observation &) { return -1; }
  static LineSegment globalSegment(const Observation &o, const Eigen::Vector3d &robot, const Eigen::VectorXd &f) {
    return o.segment.transformed(robot).projectedOnto(f(0), f(1));
  }
  bool extentCompatible(const FeatureRecord &mapped, const Eigen::VectorXd &f, const Observation &o, const Eigen::Vector3d &robot,
                        double tolerance) const {
    return globalSegment(o, robot, f).overlaps(mapped.segment.projectedOnto(f(0), f(1)), tolerance);
  }
  std::vector<Eigen::Vector3d> globalBoundary(const Observation &, const Eigen::Vector3d &) const { return {}; }
};

struct PlaneTraits {
  using Observation = PlaneObservation;
  static constexpr FeatureKind kind = FeatureKind::Plane;
  static constexpr int dim = 3;
  PlaneModel model;
  double polarAngle = 0.0;  ///< [rad] see EkfSlamOptions::planePolarAngle

  static bool valid(const Observation &o) { return o.z.allFinite() && o.noise.allFinite(); }
  // (ρ, n): the unit normal makes θ's seam and the poles harmless.
  static void embed(const Eigen::VectorXd &f, double *out) {
    out[0] = f(0);
    out[1] = std::cos(f(1)) * std::sin(f(2));
    out[2] = std::sin(f(1)) * std::sin(f(2));
    out[3] = std::cos(f(2));
  }
  LinearisedObservation linearise(const Eigen::Vector3d &robot, int ro, const Eigen::VectorXd &f, int fo,
                                  const Observation &o) const {
    const auto p = model.predict(robot, f.head<3>());
    LinearisedObservation L = linearised(PlaneModel::residual(o.z, p.z), o.noise, p, ro, fo);
    // A floor or ceiling (normal within polarAngle of ±z): θ is the azimuth of an almost
    // vertical normal, i.e. noise; fed to the filter it would make P confident about a
    // meaningless angle and later sightings would fail the gate. Only ρ and φ are used.
    if (std::abs(std::cos(o.z(2))) > std::cos(polarAngle) || std::abs(std::cos(p.z(2))) > std::cos(polarAngle)) {
      const int rows[2] = {0, 2};
      LinearisedObservation R;
      R.innovation = Eigen::Vector2d(L.innovation(0), L.innovation(2));
      R.noise = Eigen::Matrix2d::Zero();
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) R.noise(a, b) = L.noise(rows[a], rows[b]);
      for (int k = 0; k < 2; ++k) {
        R.blocks[k].offset = L.blocks[k].offset;
        R.blocks[k].H = Eigen::MatrixXd(2, L.blocks[k].H.cols());
        R.blocks[k].H.row(0) = L.blocks[k].H.row(0);
        R.blocks[k].H.row(1) = L.blocks[k].H.row(2);
      }
      R.blockCount = 2;
      return R;
    }
    return L;
  }
  InverseResult inverse(const Eigen::Vector3d &robot, const Observation &o) const {
    return toInverse(model.inverse(robot, o.z), o.noise);
  }
  static int signature(const Observation &) { return -1; }
  // Same (ρ, θ, φ) but apart in the plane (two tables, two walls of a corridor's ends):
  // different features, like collinear segments that do not overlap.
  bool extentCompatible(const FeatureRecord &mapped, const Eigen::VectorXd &f, const Observation &o, const Eigen::Vector3d &robot,
                        double tolerance) const {
    return boundariesOverlap(mapped.boundary, globalBoundary(o, robot), f.head<3>(), tolerance);
  }
  static LineSegment globalSegment(const Observation &, const Eigen::Vector3d &, const Eigen::VectorXd &) { return {}; }
  std::vector<Eigen::Vector3d> globalBoundary(const Observation &o, const Eigen::Vector3d &robot) const {
    return transformBoundary(o.boundary, robot, model.sensorHeight());
  }
};

/// The embedding of a feature of `kind` (what the KD index of that kind holds).
inline void embedFeature(FeatureKind kind, const Eigen::VectorXd &f, double *out) {
  switch (kind) {
    case FeatureKind::Point: PointTraits::embed(f, out); return;
    case FeatureKind::Line: LineTraits::embed(f, out); return;
    case FeatureKind::Plane: PlaneTraits::embed(f, out); return;
  }
}

}  // namespace cairn::slam::internal
