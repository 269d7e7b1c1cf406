#pragma once
// Depth pipeline (SPEC §7 Planes, thesis 3.3.2.2): planes in a point cloud of the depth
// sensor, by RANSAC or by the randomized Hough transform, each with its (ρ, θ, φ)
// covariance and boundary (convex hull of its inliers in the plane).
//
// Frames: the cloud is in the sensor frame of PlaneModel — x forward, y left, z up, origin
// at the sensor — so an ExtractedPlane's params are the measurement (ρ_L, θ_L, φ_L).
// Parametrisation: n = (cos θ sin φ, sin θ sin φ, cos φ), n·p = ρ, ρ ≥ 0 (the normal points
// away from the sensor), θ ∈ (−π, π], φ ∈ [0, π]. At the poles (floor, ceiling) θ is not
// defined: its variance grows as 1 / sin²φ and the Hough accumulator has one θ cell there.
//
// Thread affinity: an extractor is used by one thread at a time (it owns scratch buffers and
// the Hough accumulator); distinct extractors are independent.

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace cairn::slam {

/// Depth noise along the viewing ray: σ(r) = sigma0 + sigmaPerSquareMetre · r² (structured
/// light and stereo sensors lose accuracy with the square of the range).
struct DepthNoiseModel {
  double sigma0 = 0.003;                ///< [m]
  double sigmaPerSquareMetre = 0.0025;  ///< [1/m]
  double sigma(double range) const { return sigma0 + sigmaPerSquareMetre * range * range; }
};

struct PlaneFitResult {
  bool ok = false;
  Eigen::Vector3d params = Eigen::Vector3d::Zero();  ///< (ρ, θ, φ)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< weighted
  double chi2PerDof = 0.0;                             ///< weighted residuals against the noise model; 1 when it holds
  double rms = 0.0;                                    ///< [m] unweighted point-to-plane RMS
};

/// Weighted total least squares plane through cloud[indices] (weights 1/σ⊥², σ⊥ the ray noise
/// projected on the normal, from a first unweighted fit). First-order covariance: the normal
/// moves in the plane's two eigen directions with variance 1/λ_k (λ of the weighted scatter)
/// and the offset at the centroid with 1/Σw, mapped to (ρ, θ, φ).
PlaneFitResult fitPlane(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &indices, const DepthNoiseModel &noise);

/// (ρ, θ, φ) of a plane n·p = ρ, normalised to ρ ≥ 0.
Eigen::Vector3d planeParameters(const Eigen::Vector3d &normal, double rho);
Eigen::Vector3d planeNormal(const Eigen::Vector3d &params);

/// Convex hull of points lying near the plane (normal, ρ), computed in the plane and returned
/// as 3D points on it, counter-clockwise seen against the normal.
std::vector<Eigen::Vector3d> planeBoundary(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &indices,
                                           const Eigen::Vector3d &normal, double rho);

enum class PlaneMethod {
  Ransac,
  RandomizedHough,
};

struct PlaneExtractionOptions {
  PlaneMethod method = PlaneMethod::RandomizedHough;
  int maxPlanes = 8;                ///< SPEC: stop after 8 planes
  int minInliers = 400;             ///< a plane needs at least this many points …
  double minInlierFraction = 0.02;  ///< … and this fraction of the valid points
  double distanceThreshold = 0.02;  ///< [m] inlier band, widened to 3σ(r) far away
  double sampleRadius = 0.5;        ///< [m] the three points come from a circle of this radius
                                    ///< (smaller: noisier normals, votes spread over more cells)
  double maxRange = 5.0;            ///< [m] points beyond are ignored (the accumulator's ρ range)
  /// Hypotheses (samples, votes, scoring, the first refits) use every k-th valid point, k chosen
  /// so that at most this many remain (0: all points); each plane is then refitted twice on all
  /// points, so its parameters, covariance, inliers and boundary come from the full cloud.
  int workingPoints = 24000;
  DepthNoiseModel noise;
  // RANSAC
  int ransacIterations = 150;     ///< hypotheses per plane (fewer when the 99 % bound is reached)
  int ransacScoreSamples = 1500;  ///< hypotheses are scored on this many random points
  // Randomized Hough (SPEC: ρ 1 cm to 5 m, θ 1° over −180…180°, φ 1° over 0…180°)
  double houghRhoStep = 0.01;                              ///< [m]
  double houghAngleStep = 3.14159265358979323846 / 180.0;  ///< [rad], θ at the equator and φ
  int houghThreshold = 8;                                  ///< votes of a cell that make a candidate (≤ 255)
  int houghMaxTrials = 30000;                              ///< samples without a new plane before giving up
  /// The same for organised clouds (extract(cloud, width)): with 3×3 means a plane of the test
  /// room is found within 1,000–5,600 samples, against 8,000–22,000 from single points.
  int houghMaxTrialsOrganised = 8000;
  unsigned seed = 1;
};

struct ExtractedPlane {
  Eigen::Vector3d params = Eigen::Vector3d::Zero();  ///< (ρ_L, θ_L, φ_L), sensor frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> boundary;  ///< convex hull of the inliers, on the plane
  int inliers = 0;
  double rms = 0.0;
  double chi2PerDof = 0.0;
};

struct PlaneExtractionStats {
  long frames = 0;
  long points = 0;              ///< points handed in
  long validPoints = 0;         ///< finite, not at the origin, within maxRange
  long workingPoints = 0;       ///< of those, the subsample the hypotheses are made on
  long smoothedPoints = 0;      ///< organised clouds: sample points replaced by their 3×3 mean
  long samples = 0;             ///< three-point samples drawn
  long degenerateSamples = 0;   ///< collinear or too close
  long candidates = 0;          ///< hypotheses that were checked against all points
  long rejectedCandidates = 0;  ///< too few inliers after refitting
  long planes = 0;
  long accumulatorResets = 0;  ///< Hough: cells cleared (only the touched ones)
};

class PlaneExtractor {
 public:
  explicit PlaneExtractor(PlaneExtractionOptions options = {});

  const PlaneExtractionOptions &options() const { return options_; }
  /// Largest plane first. The cloud is in the sensor frame; NaN points are skipped.
  std::vector<ExtractedPlane> extract(const std::vector<Eigen::Vector3f> &cloud);
  /// The same for an organised cloud (a depth image: row-major, `width` points a row, NaN where
  /// there is no return). Each of the three sampled points is then the mean of its 3×3 pixel
  /// window (when the window is whole and smooth, see smoothedPoint), which cuts the noise of
  /// the hypothesis normal by 3: the Hough votes of one plane fall into far fewer cells.
  /// Throws std::invalid_argument when width ≤ 0 or the size is not a multiple of width.
  std::vector<ExtractedPlane> extract(const std::vector<Eigen::Vector3f> &cloud, int width);
  const PlaneExtractionStats &stats() const { return stats_; }

 private:
  struct Hypothesis {
    Eigen::Vector3d normal;
    double rho = 0.0;
  };
  std::vector<ExtractedPlane> run(const std::vector<Eigen::Vector3f> &cloud);
  void prepare(const std::vector<Eigen::Vector3f> &cloud);
  bool sampleTriple(Hypothesis &h);
  /// Drops the working slots whose points were taken by a plane (after each accepted plane).
  void compactWorkingSet();
  /// The 3×3 mean around cloud index idx when the window is whole and smooth (true), else the
  /// point itself (false).
  bool smoothedPoint(int idx, Eigen::Vector3d &out) const;
  /// Inliers of h among `points[candidates]` (indices into points) → out.
  int collectInliers(const std::vector<Eigen::Vector3f> &points, const std::vector<int> &candidates, const Hypothesis &h,
                     double band, std::vector<int> &out) const;
  /// Inliers of h among the alive points of the full cloud, in cloud order.
  int collectAliveInliers(const std::vector<Eigen::Vector3f> &cloud, const Hypothesis &h, double band,
                          std::vector<int> &out) const;
  bool acceptPlane(const std::vector<Eigen::Vector3f> &cloud, Hypothesis h, std::vector<ExtractedPlane> &planes);
  void extractRansac(const std::vector<Eigen::Vector3f> &cloud, std::vector<ExtractedPlane> &planes);
  void extractHough(const std::vector<Eigen::Vector3f> &cloud, std::vector<ExtractedPlane> &planes);
  int houghCell(const Hypothesis &h) const;
  void setUpAccumulator();

  PlaneExtractionOptions options_;
  PlaneExtractionStats stats_;
  /// SplitMix64: the sampler draws ~10⁶ numbers a frame and std::mt19937_64 was 7 % of it.
  struct SplitMix64 {
    std::uint64_t state;
    explicit SplitMix64(std::uint64_t seed) : state(seed) {}
    std::uint64_t operator()() {
      std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      return z ^ (z >> 31);
    }
  };
  SplitMix64 rng_;
  int minPoints_ = 0;                                    ///< full cloud
  int minWorking_ = 0;                                   ///< the same plane size in the working set
  const std::vector<Eigen::Vector3f> *cloud_ = nullptr;  ///< during extract()
  int width_ = 0, height_ = 0;                           ///< organised cloud, else 0
  // Full cloud: indices of the remaining valid points, alive flag per cloud index.
  std::vector<int> remaining_;
  std::vector<std::uint8_t> alive_, valid_;
  // Working set: copies of the subsampled points stored cell by cell of a uniform grid
  // (cell = sampleRadius), so the circular sampling reads a few cache lines and the whole set
  // stays in L2; workIndex_ maps back to the cloud. Slots of removed points are dropped after
  // each plane (compactWorkingSet), so workRemaining_ is 0 … size − 1.
  std::vector<Eigen::Vector3f> work_;
  std::vector<int> workIndex_, workCell_, workRemaining_;
  std::vector<int> cellStart_;
  /// Hough on organised clouds: each working slot's smoothedPoint, computed once a frame.
  struct SmoothedPoint {
    Eigen::Vector3d point;
    bool smoothed = false;
  };
  std::vector<SmoothedPoint> smooth_;
  Eigen::Vector3d gridOrigin_ = Eigen::Vector3d::Zero();
  double cellSize_ = 0.25;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> inlierScratch_, workInliers_, scoreScratch_;
  // Hough accumulator: ball cells (θ cells per φ ring ∝ sin φ) × ρ bins, ρ the fastest index.
  std::vector<std::uint8_t> accumulator_;
  std::vector<int> touched_;
  std::vector<int> ringStart_, ringCells_;
  int ballCells_ = 0, rhoBins_ = 0, phiBins_ = 0;
};

}  // namespace cairn::slam
