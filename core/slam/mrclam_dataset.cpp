#include "slam/mrclam_dataset.h"

#include "slam/angle.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace cairn::slam {

namespace {

// Reads whitespace-separated numeric rows, skipping '#' comments. Each row must have
// `columns` finite numbers; others are counted under "<file>: malformed or not finite".
bool readRows(const std::string &path, int columns, std::vector<std::vector<double>> &rows, std::map<std::string, long> &rejected,
              const std::string &label) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> row;
    std::string token;
    while (ss >> token) {
      try {
        row.push_back(std::stod(token));
      } catch (...) { row.push_back(std::nan("")); }
    }
    const bool finite = std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); });
    if (static_cast<int>(row.size()) < columns || !finite) {
      ++rejected[label + ": malformed or not finite"];
      continue;
    }
    rows.push_back(std::move(row));
  }
  return true;
}

// Drops rows whose time goes backwards (counted); the files are meant to be sorted.
template <class T>
void keepMonotonic(std::vector<T> &v, std::map<std::string, long> &rejected, const std::string &label) {
  std::vector<T> out;
  out.reserve(v.size());
  for (const auto &e : v) {
    if (!out.empty() && e.time < out.back().time) {
      ++rejected[label + ": timestamp going backwards"];
      continue;
    }
    out.push_back(e);
  }
  v.swap(out);
}

}  // namespace

std::optional<MrclamPose> MrclamDataset::interpolate(const std::vector<MrclamPose> &truth, double time, double maxGap) {
  if (truth.empty() || time < truth.front().time || time > truth.back().time) return std::nullopt;
  const auto it = std::lower_bound(truth.begin(), truth.end(), time, [](const MrclamPose &p, double t) { return p.time < t; });
  if (it == truth.begin()) return *it;
  const MrclamPose &b = *it;
  const MrclamPose &a = *(it - 1);
  if (b.time - a.time > maxGap) return std::nullopt;
  const double s = b.time > a.time ? (time - a.time) / (b.time - a.time) : 0.0;
  MrclamPose p;
  p.time = time;
  p.x = a.x + s * (b.x - a.x);
  p.y = a.y + s * (b.y - a.y);
  p.theta = normaliseAngle(a.theta + s * normaliseAngle(b.theta - a.theta));
  return p;
}

MrclamLoadResult loadMrclam(const std::string &directory, const std::vector<int> &robots) {
  MrclamLoadResult result;
  MrclamDataset d;
  std::vector<std::vector<double>> rows;
  if (!readRows(directory + "/Barcodes.dat", 2, rows, d.rejected, "Barcodes.dat")) {
    result.error = "cannot read " + directory + "/Barcodes.dat (is this an MRCLAM dataset folder?)";
    return result;
  }
  for (const auto &r : rows) d.barcodeToSubject[static_cast<int>(r[1])] = static_cast<int>(r[0]);
  rows.clear();
  if (!readRows(directory + "/Landmark_Groundtruth.dat", 3, rows, d.rejected, "Landmark_Groundtruth.dat")) {
    result.error = "cannot read " + directory + "/Landmark_Groundtruth.dat";
    return result;
  }
  for (const auto &r : rows) d.landmarks[static_cast<int>(r[0])] = Eigen::Vector2d(r[1], r[2]);

  for (const int id : robots) {
    if (id < 1 || id > 5) {
      result.error = "MRCLAM has robots 1 to 5, not " + std::to_string(id);
      return result;
    }
    MrclamRobotLog log;
    log.robot = id;
    const std::string base = directory + "/Robot" + std::to_string(id);
    const std::string odoName = "Robot" + std::to_string(id) + "_Odometry.dat";
    const std::string measName = "Robot" + std::to_string(id) + "_Measurement.dat";
    const std::string gtName = "Robot" + std::to_string(id) + "_Groundtruth.dat";
    rows.clear();
    if (!readRows(base + "_Odometry.dat", 3, rows, d.rejected, odoName)) {
      result.error = "cannot read " + base + "_Odometry.dat";
      return result;
    }
    for (const auto &r : rows) log.odometry.push_back({r[0], r[1], r[2]});
    rows.clear();
    if (!readRows(base + "_Measurement.dat", 4, rows, d.rejected, measName)) {
      result.error = "cannot read " + base + "_Measurement.dat";
      return result;
    }
    for (const auto &r : rows) {
      const auto it = d.barcodeToSubject.find(static_cast<int>(r[1]));
      if (it == d.barcodeToSubject.end()) {
        ++d.rejected[measName + ": unknown barcode"];
        continue;
      }
      if (r[2] < 0.0) {
        ++d.rejected[measName + ": negative range"];
        continue;
      }
      if (it->second == id) {
        ++d.rejected[measName + ": robot sees itself"];
        continue;
      }
      log.measurements.push_back({r[0], it->second, r[2], r[3]});
    }
    rows.clear();
    if (!readRows(base + "_Groundtruth.dat", 4, rows, d.rejected, gtName)) {
      result.error = "cannot read " + base + "_Groundtruth.dat";
      return result;
    }
    for (const auto &r : rows) log.groundTruth.push_back({r[0], r[1], r[2], r[3]});
    keepMonotonic(log.odometry, d.rejected, odoName);
    keepMonotonic(log.measurements, d.rejected, measName);
    keepMonotonic(log.groundTruth, d.rejected, gtName);
    if (log.odometry.empty() || log.groundTruth.empty()) {
      result.error = "robot " + std::to_string(id) + " has no odometry or no ground truth";
      return result;
    }
    d.robots.push_back(std::move(log));
  }
  result.dataset = std::move(d);
  return result;
}

}  // namespace cairn::slam
