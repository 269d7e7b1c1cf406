#pragma once
// Synthetic depth frames for the plane pipeline: a pinhole depth camera (x forward, y left,
// z up) looking into a room of known planes, range noise along each ray from the
// DepthNoiseModel, and a fraction of outliers anywhere in the view.

#include "slam/plane_extractor.h"

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace cairn::slam::test {

struct TruePlane {
  Eigen::Vector3d normal;  ///< unit, n·p = rho in the frame the cloud is made in
  double rho = 0.0;
};

struct DepthCamera {
  int width = 160;
  int height = 120;
  double hfov = 58.0 * 3.14159265358979323846 / 180.0;
  Eigen::Vector3d ray(int u, int v) const {
    const double f = 0.5 * width / std::tan(0.5 * hfov);
    return Eigen::Vector3d(1.0, -(u + 0.5 - 0.5 * width) / f, -(v + 0.5 - 0.5 * height) / f).normalized();
  }
};

/// One frame; `hit[i]` is the index of the plane pixel i sees (−1 for an outlier or no hit).
inline std::vector<Eigen::Vector3f> depthFrame(const DepthCamera &cam, const std::vector<TruePlane> &planes,
                                               const DepthNoiseModel &noise, double outlierFraction, std::mt19937_64 &rng,
                                               std::vector<int> *hit = nullptr, double maxRange = 5.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3f> cloud;
  cloud.reserve(static_cast<size_t>(cam.width * cam.height));
  if (hit) hit->clear();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d = cam.ray(u, v);
      double best = std::numeric_limits<double>::infinity();
      int which = -1;
      for (size_t k = 0; k < planes.size(); ++k) {
        const double c = planes[k].normal.dot(d);
        if (c <= 1e-9) continue;
        const double t = planes[k].rho / c;
        if (t > 0 && t < best) {
          best = t;
          which = static_cast<int>(k);
        }
      }
      if (which < 0 || best > maxRange) {
        cloud.emplace_back(nan, nan, nan);
        if (hit) hit->push_back(-1);
        continue;
      }
      double r = best + noise.sigma(best) * g(rng);
      if (u01(rng) < outlierFraction) {
        r = 0.3 + (maxRange - 0.3) * u01(rng);
        which = -1;
      }
      cloud.push_back((r * d).cast<float>());
      if (hit) hit->push_back(which);
    }
  return cloud;
}

/// A room seen by a sensor at the origin: front wall (tilted), left and right walls, floor
/// and ceiling.
inline std::vector<TruePlane> roomInSensorFrame() {
  auto n = [](double theta, double phi) {
    return Eigen::Vector3d(std::cos(theta) * std::sin(phi), std::sin(theta) * std::sin(phi), std::cos(phi));
  };
  const double deg = 3.14159265358979323846 / 180.0;
  return {{n(-20 * deg, 85 * deg), 3.2},  // front wall, turned and leaning a little
          {n(90 * deg, 90 * deg), 1.4},   // left wall
          {n(-90 * deg, 90 * deg), 1.8},  // right wall
          {n(0, 180 * deg), 0.8},         // floor, 0.8 m below the sensor
          {n(0, 0), 1.6}};                // ceiling
}

}  // namespace cairn::slam::test
