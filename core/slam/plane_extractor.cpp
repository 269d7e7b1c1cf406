#include "slam/plane_extractor.h"

#include "slam/plane_boundary.h"

#include <Eigen/Eigenvalues>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cairn::slam {

namespace {

constexpr double kPi = std::numbers::pi;

// Weighted centroid and scatter; weights from the ray noise projected on `normal` (all 1 when
// normal is zero, the first pass).
struct Moments {
  double w = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();   ///< expected noise part of S: Σ w σ² u uᵀ
  Eigen::Vector3d cu = Eigen::Vector3d::Zero();  ///< unweighted centroid and scatter (for the RMS)
  Eigen::Matrix3d Su = Eigen::Matrix3d::Zero();
};

// Upper triangle of a symmetric 3×3 sum, accumulated by hand (6 products instead of Eigen's 9,
// and no temporaries in the loop over 10⁵ points).
struct Sym3 {
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  void add(double w, double x, double y, double z) {
    const double wx = w * x, wy = w * y;
    xx += wx * x;
    xy += wx * y;
    xz += wx * z;
    yy += wy * y;
    yz += wy * z;
    zz += w * z * z;
  }
  Eigen::Matrix3d matrix() const {
    Eigen::Matrix3d m;
    m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return m;
  }
};

Moments moments(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &idx, const Eigen::Vector3d &normal, double rho,
                const DepthNoiseModel &noise) {
  // One pass: sums about a reference point (the first point, so the sums stay small and the
  // shift formula S = Σw d dᵀ − (Σw d)(Σw d)ᵀ / Σw loses no precision in double).
  const bool weighted = normal.squaredNorm() > 0.5;
  Moments m;
  const Eigen::Vector3d ref = cloud[static_cast<size_t>(idx.front())].cast<double>();
  const double nx = normal.x(), ny = normal.y(), nz = normal.z(), absRho = std::abs(rho);
  double w1x = 0, w1y = 0, w1z = 0, u1x = 0, u1y = 0, u1z = 0, sw = 0;
  Sym3 s2, u2, nn;
  for (const int i : idx) {
    const Eigen::Vector3f &pf = cloud[static_cast<size_t>(i)];
    const double px = pf.x(), py = pf.y(), pz = pf.z();
    const double dx = px - ref.x(), dy = py - ref.y(), dz = pz - ref.z();
    double w = 1.0;
    if (weighted) {
      // σ⊥ = σ(r) |u·n| with r where the ray meets the first-pass plane: the weight must
      // not depend on the point's own noise, or the fit is pulled towards the sensor.
      // In squares, without the square root, and with the two divisions that depend only on
      // the point first: the chain sqrt → divide → divide → divide per point was the
      // latency that bounded this loop (a 100,000-point fit per plane).
      // c² = cos² of the incidence = (p·n)² / |p|², grazing rays capped at 0.2²;
      // r² = ρ² / c²; w = 1 / (σ(r)² c²); the noise scatter adds w σ² u uᵀ = p pᵀ / (c² |p|²).
      const double r2p = px * px + py * py + pz * pz;
      const double pn = px * nx + py * ny + pz * nz;
      const double invR2p = 1.0 / r2p, invPn2 = 1.0 / (pn * pn);
      const double invC2 = std::min(r2p * invPn2, 25.0);
      const double r2 = std::min(absRho * absRho * invC2, 1e6);  // r ≤ 1 km
      const double sigma = noise.sigma0 + noise.sigmaPerSquareMetre * r2;
      w = invC2 / (sigma * sigma);
      nn.add(invC2 * invR2p, px, py, pz);
      u1x += dx;
      u1y += dy;
      u1z += dz;
      u2.add(1.0, dx, dy, dz);
    }
    sw += w;
    w1x += w * dx;
    w1y += w * dy;
    w1z += w * dz;
    s2.add(w, dx, dy, dz);
  }
  const Eigen::Vector3d s1(w1x, w1y, w1z);
  m.w = sw;
  m.c = ref + s1 / m.w;
  m.S = s2.matrix() - s1 * s1.transpose() / m.w;
  m.N = nn.matrix();
  if (weighted) {
    const double count = static_cast<double>(idx.size());
    const Eigen::Vector3d su(u1x, u1y, u1z);
    m.cu = ref + su / count;
    m.Su = u2.matrix() - su * su.transpose() / count;
  } else {
    m.cu = m.c;
    m.Su = m.S;
  }
  return m;
}

}  // namespace

Eigen::Vector3d planeParameters(const Eigen::Vector3d &normal, double rho) {
  Eigen::Vector3d n = normal.normalized();
  if (rho < 0) {
    n = -n;
    rho = -rho;
  }
  const double phi = std::acos(std::clamp(n.z(), -1.0, 1.0));
  const double theta = (std::abs(n.x()) < 1e-15 && std::abs(n.y()) < 1e-15) ? 0.0 : std::atan2(n.y(), n.x());
  return {rho, theta, phi};
}

Eigen::Vector3d planeNormal(const Eigen::Vector3d &params) {
  return {std::cos(params(1)) * std::sin(params(2)), std::sin(params(1)) * std::sin(params(2)), std::cos(params(2))};
}

namespace {

// The weighted pass of fitPlane, weights from the plane (normal, rho0).
PlaneFitResult fitPlaneWeighted(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &indices,
                                const DepthNoiseModel &noise, const Eigen::Vector3d &normal0, double rho0) {
  PlaneFitResult r;
  const Moments m = moments(cloud, indices, normal0, rho0, noise);
  // Noise along the rays is not along the normal: E[S] = S_true + Σ w σ² u uᵀ, whose
  // in-plane part tilts the smallest eigenvector towards the viewing direction (biased
  // total least squares). Subtracting the expected noise scatter removes that bias.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(Eigen::Matrix3d(m.S - m.N));
  Eigen::Vector3d n = es.eigenvectors().col(0);  // smallest eigenvalue first
  const Eigen::Vector3d e1 = es.eigenvectors().col(2), e2 = es.eigenvectors().col(1);
  const double l1 = es.eigenvalues()(2), l2 = es.eigenvalues()(1);
  if (!(l2 > 0) || !std::isfinite(l1)) return r;
  double rho = n.dot(m.c);
  if (rho < 0) {
    n = -n;
    rho = -rho;
  }
  r.params = planeParameters(n, rho);
  r.normal = n;
  r.centroid = m.c;
  // First-order covariance: δn = a e1 + b e2 (var 1/λ1, 1/λ2), offset at the centroid d
  // (var 1/Σw), all independent; δρ = δn·c + d, δθ = δn·t_θ / sin²φ, δφ = δn·t_φ.
  const double th = r.params(1), ph = r.params(2);
  const double s2 = std::max(std::sin(ph) * std::sin(ph), 1e-6);
  const Eigen::Vector3d tTheta(-std::sin(th) * std::sin(ph), std::cos(th) * std::sin(ph), 0.0);
  const Eigen::Vector3d tPhi(std::cos(th) * std::cos(ph), std::sin(th) * std::cos(ph), -std::sin(ph));
  Eigen::Matrix3d J;
  J << e1.dot(m.c), e2.dot(m.c), 1.0, e1.dot(tTheta) / s2, e2.dot(tTheta) / s2, 0.0, e1.dot(tPhi), e2.dot(tPhi), 0.0;
  const Eigen::Vector3d var(1.0 / l1, 1.0 / l2, 1.0 / m.w);
  r.covariance = J * var.asDiagonal() * J.transpose();
  r.covariance = 0.5 * (r.covariance + r.covariance.transpose()).eval();
  // Near a pole (floor, ceiling) var θ grows as 1/sin²φ without bound; an angle's variance
  // beyond π² says nothing more and only hurts the conditioning of P, so row and column θ
  // are scaled down to σ_θ = π (the matrix stays positive semi-definite).
  if (r.covariance(1, 1) > kPi * kPi) {
    const double f = kPi / std::sqrt(r.covariance(1, 1));
    r.covariance.row(1) *= f;
    r.covariance.col(1) *= f;
  }
  // Unweighted point-to-plane RMS from the unweighted moments: mean d² = nᵀ S_u n / N + (n·c_u − ρ)².
  const double count = static_cast<double>(indices.size());
  const double offset = n.dot(m.cu) - rho;
  r.rms = std::sqrt(std::max(0.0, n.dot(m.Su * n) / count + offset * offset));
  r.chi2PerDof = es.eigenvalues()(0) / static_cast<double>(std::max<size_t>(indices.size() - 3, 1));
  r.ok = r.covariance.allFinite();
  return r;
}

}  // namespace

PlaneFitResult fitPlane(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &indices,
                        const DepthNoiseModel &noise) {
  if (indices.size() < 3) return {};
  // First pass unweighted (for the weights' incidence angles), then the weighted fit.
  const Moments m = moments(cloud, indices, Eigen::Vector3d::Zero(), 0.0, noise);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m.S);
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  return fitPlaneWeighted(cloud, indices, noise, n, n.dot(m.c));
}

namespace {

std::vector<Eigen::Vector2d> polygonOf(std::vector<Eigen::Vector2d> ext) {
  ext.erase(std::unique(ext.begin(), ext.end()), ext.end());
  while (ext.size() > 1 && ext.front() == ext.back()) ext.pop_back();
  return ext;
}

// The edges of a filter polygon as origin and direction, so the test of a point is four
// products an edge (it runs for every inlier: with a modulo and the vertex lookups per edge
// it was most of planeBoundary's time). The test is the sign of (a − o) × (p − o).
struct Edge {
  double ox, oy, dx, dy;
};

std::vector<Edge> edgesOf(const std::vector<Eigen::Vector2d> &poly) {
  std::vector<Edge> edges;
  if (poly.size() < 3) return edges;  // no area: nothing is strictly inside
  for (size_t d = 0; d < poly.size(); ++d) {
    const Eigen::Vector2d &o = poly[d], &a = poly[d + 1 == poly.size() ? 0 : d + 1];
    edges.push_back({o.x(), o.y(), a.x() - o.x(), a.y() - o.y()});
  }
  return edges;
}

bool strictlyInside(const std::vector<Edge> &edges, const Eigen::Vector2d &p) {
  if (edges.empty()) return false;
  for (const Edge &e : edges)
    if (e.dx * (p.y() - e.oy) - e.dy * (p.x() - e.ox) <= 1e-12) return false;
  return true;
}

}  // namespace

std::vector<Eigen::Vector3d> planeBoundary(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &indices,
                                           const Eigen::Vector3d &normal, double rho) {
  std::vector<Eigen::Vector3d> out;
  if (indices.size() < 3) return out;
  Eigen::Vector3d e1, e2;
  planeBasis(normal, e1, e2);
  // The projections are kept in a per-thread buffer: a fresh 10⁵-point vector per plane cost
  // more in page faults than the hull itself.
  thread_local std::vector<Eigen::Vector2d> q;
  q.resize(indices.size());
  // Akl–Toussaint: a point strictly inside the polygon of the extremes in K directions cannot
  // be on the hull. First the octagon of the extremes of x, y, x + y, x − y (both ways) over
  // all points, then 32 directions over the survivors: a plane cut by the range limit has an
  // arc for a border, and the strip between the arc and an octagon holds thousands of points,
  // the 32-gon's a few hundred. Exact: the extremes themselves are kept (they lie on the
  // polygon, not strictly inside it).
  // The eight extremes as maxima and minima of x, y, x + y, y − x (the first point reaching
  // each, in scalars the compiler keeps in registers; −x − y = −(x + y) exactly).
  constexpr double inf = std::numeric_limits<double>::infinity();
  double hiX = -inf, hiS = -inf, hiY = -inf, hiT = -inf, loX = inf, loS = inf, loY = inf, loT = inf;
  size_t aHiX = 0, aHiS = 0, aHiY = 0, aHiT = 0, aLoX = 0, aLoS = 0, aLoY = 0, aLoT = 0;
  const double e1x = e1.x(), e1y = e1.y(), e1z = e1.z(), e2x = e2.x(), e2y = e2.y(), e2z = e2.z();
  for (size_t j = 0; j < indices.size(); ++j) {
    const Eigen::Vector3f &pf = cloud[static_cast<size_t>(indices[j])];
    const double px = pf.x(), py = pf.y(), pz = pf.z();
    const double x = e1x * px + e1y * py + e1z * pz, y = e2x * px + e2y * py + e2z * pz;
    q[j] = Eigen::Vector2d(x, y);
    const double sum = x + y, diff = y - x;
    if (x > hiX) {
      hiX = x;
      aHiX = j;
    }
    if (x < loX) {
      loX = x;
      aLoX = j;
    }
    if (y > hiY) {
      hiY = y;
      aHiY = j;
    }
    if (y < loY) {
      loY = y;
      aLoY = j;
    }
    if (sum > hiS) {
      hiS = sum;
      aHiS = j;
    }
    if (sum < loS) {
      loS = sum;
      aLoS = j;
    }
    if (diff > hiT) {
      hiT = diff;
      aHiT = j;
    }
    if (diff < loT) {
      loT = diff;
      aLoT = j;
    }
  }
  const std::array<size_t, 8> arg = {aHiX, aHiS, aHiY, aHiT, aLoX, aLoS, aLoY, aLoT};  // CCW directions
  std::vector<Eigen::Vector2d> ext8;
  for (const size_t j : arg) ext8.push_back(q[j]);
  const auto oct = edgesOf(polygonOf(std::move(ext8)));
  std::vector<Eigen::Vector2d> cand;
  if (oct.empty()) {
    cand.assign(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(indices.size()));
  } else {
    // The octagon test for every inlier: eight edges always (a polygon with fewer corners
    // repeats its first edge, the same test twice), all evaluated and the smallest value
    // compared once, so there is one well-predicted branch a point instead of eight.
    std::array<Edge, 8> e8;
    for (size_t d = 0; d < 8; ++d) e8[d] = oct[d < oct.size() ? d : 0];
    for (size_t j = 0; j < indices.size(); ++j) {
      const double px = q[j].x(), py = q[j].y();
      double m = std::numeric_limits<double>::infinity();
      for (const Edge &e : e8) m = std::min(m, e.dx * (py - e.oy) - e.dy * (px - e.ox));
      if (!(m > 1e-12)) cand.push_back(q[j]);
    }
  }
  if (cand.size() > 256) {
    constexpr int K = 32;
    std::vector<Eigen::Vector2d> ext(K);
    for (int d = 0; d < K; ++d) {
      const Eigen::Vector2d dir(std::cos(2.0 * kPi * d / K), std::sin(2.0 * kPi * d / K));
      double b = -std::numeric_limits<double>::infinity();
      for (const auto &p : cand)
        if (const double v = p.dot(dir); v > b) {
          b = v;
          ext[static_cast<size_t>(d)] = p;
        }
    }
    const auto poly = edgesOf(polygonOf(std::move(ext)));
    std::erase_if(cand, [&](const Eigen::Vector2d &p) { return strictlyInside(poly, p); });
  }
  const auto hull = convexHull2d(std::move(cand));
  if (hull.size() < 3) return out;
  for (const auto &h : hull) out.push_back(rho * normal + h.x() * e1 + h.y() * e2);
  return out;
}

PlaneExtractor::PlaneExtractor(PlaneExtractionOptions options) : options_(options), rng_(options.seed) {
  if (options_.method == PlaneMethod::RandomizedHough) setUpAccumulator();
}

void PlaneExtractor::setUpAccumulator() {
  // SPEC: ρ 1 cm steps to 5 m, θ 1° over −180…180°, φ 1° over 0…180°. With 360 θ cells in
  // every φ row, the cells shrink to nothing at the poles and a floor's votes (normal near
  // φ = 0 or π, θ arbitrary) would scatter over a whole row. So each φ ring gets
  // ⌈360 sin φ⌉ θ cells (a "ball" accumulator, Borrmann et al. 2011): 1° × 1° at the equator
  // as specified, cells of about equal area elsewhere, one cell at each pole.
  const double step = options_.houghAngleStep;
  phiBins_ = std::max(1, static_cast<int>(std::lround(kPi / step)));
  ringStart_.assign(static_cast<size_t>(phiBins_), 0);
  ringCells_.assign(static_cast<size_t>(phiBins_), 1);
  ballCells_ = 0;
  for (int k = 0; k < phiBins_; ++k) {
    const double phiMid = (k + 0.5) * kPi / phiBins_;
    const int cells = std::max(1, static_cast<int>(std::ceil(2.0 * kPi * std::sin(phiMid) / step - 1e-9)));
    ringStart_[static_cast<size_t>(k)] = ballCells_;
    ringCells_[static_cast<size_t>(k)] = cells;
    ballCells_ += cells;
  }
  rhoBins_ = std::max(1, static_cast<int>(std::ceil(options_.maxRange / options_.houghRhoStep)));
  accumulator_.assign(static_cast<size_t>(rhoBins_) * static_cast<size_t>(ballCells_), 0);
}

int PlaneExtractor::houghCell(const Hypothesis &h) const {
  const Eigen::Vector3d p = planeParameters(h.normal, h.rho);
  const int r = static_cast<int>(p(0) / options_.houghRhoStep);
  if (r < 0 || r >= rhoBins_) return -1;
  const int k = std::min(phiBins_ - 1, static_cast<int>(p(2) / kPi * phiBins_));
  const int cells = ringCells_[static_cast<size_t>(k)];
  const int t = std::min(cells - 1, static_cast<int>((p(1) + kPi) / (2.0 * kPi) * cells));
  // Ball cell major, ρ minor: the votes of one plane spread over a few ρ bins of a few dozen
  // angle cells, and with the ρ bins of an angle cell side by side those share cache lines
  // (64 bins a line) instead of lying 41,000 cells apart, a cache miss per vote.
  return (ringStart_[static_cast<size_t>(k)] + t) * rhoBins_ + r;
}

void PlaneExtractor::prepare(const std::vector<Eigen::Vector3f> &cloud) {
  remaining_.clear();
  alive_.assign(cloud.size(), 0);
  valid_.assign(cloud.size(), 0);
  const float minR2 = 0.05f * 0.05f;
  const float maxR2 = static_cast<float>(options_.maxRange * options_.maxRange);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const float r2 = cloud[i].squaredNorm();  // NaN and ∞ fail both comparisons
    if (!(r2 >= minR2 && r2 <= maxR2)) continue;
    remaining_.push_back(static_cast<int>(i));
    alive_[i] = 1;
    valid_[i] = 1;
  }
  stats_.validPoints += static_cast<long>(remaining_.size());
  work_.clear();
  workIndex_.clear();
  workCell_.clear();
  workRemaining_.clear();
  if (remaining_.empty()) return;
  // Every k-th valid point. A regular stride keeps the density uniform over the image (the
  // working set is a thinned copy of the same surfaces), unlike a random draw.
  const size_t n = remaining_.size();
  const size_t stride = options_.workingPoints > 0 ? std::max<size_t>(1, (n + static_cast<size_t>(options_.workingPoints) - 1) /
                                                                             static_cast<size_t>(options_.workingPoints))
                                                   : 1;
  std::vector<int> picked;
  picked.reserve(n / stride + 1);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  for (size_t k = 0; k < n; k += stride) {
    const int i = remaining_[k];
    picked.push_back(i);
    lo = lo.cwiseMin(cloud[static_cast<size_t>(i)]);
    hi = hi.cwiseMax(cloud[static_cast<size_t>(i)]);
  }
  stats_.workingPoints += static_cast<long>(picked.size());
  const Eigen::Vector3d ext = (hi - lo).cast<double>();
  // At most 160 cells a side (4 M cells); a larger scene gets coarser cells.
  cellSize_ = std::max(options_.sampleRadius, ext.maxCoeff() / 160.0);
  gridOrigin_ = lo.cast<double>();
  nx_ = static_cast<int>(ext.x() / cellSize_) + 1;
  ny_ = static_cast<int>(ext.y() / cellSize_) + 1;
  nz_ = static_cast<int>(ext.z() / cellSize_) + 1;
  const size_t cells = static_cast<size_t>(nx_) * static_cast<size_t>(ny_) * static_cast<size_t>(nz_);
  cellStart_.assign(cells + 1, 0);
  std::vector<int> cellOf(picked.size());
  for (size_t k = 0; k < picked.size(); ++k) {
    const Eigen::Vector3d g = (cloud[static_cast<size_t>(picked[k])].cast<double>() - gridOrigin_) / cellSize_;
    const int c = (static_cast<int>(g.z()) * ny_ + static_cast<int>(g.y())) * nx_ + static_cast<int>(g.x());
    cellOf[k] = c;
    ++cellStart_[static_cast<size_t>(c) + 1];
  }
  for (size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  work_.resize(picked.size());
  workIndex_.resize(picked.size());
  workCell_.resize(picked.size());
  std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (size_t k = 0; k < picked.size(); ++k) {
    const int slot = fill[static_cast<size_t>(cellOf[k])]++;
    work_[static_cast<size_t>(slot)] = cloud[static_cast<size_t>(picked[k])];
    workIndex_[static_cast<size_t>(slot)] = picked[k];
    workCell_[static_cast<size_t>(slot)] = cellOf[k];
    cellOf[k] = slot;  // from here on: the slot of picked[k]
  }
  workRemaining_.resize(picked.size());
  for (size_t k = 0; k < picked.size(); ++k) workRemaining_[k] = static_cast<int>(k);
  // Hough on an organised cloud draws ~16,000 triples a frame, and each sampled point's 3×3
  // window was read where it lies in the 3.7 MB cloud (27 scattered cache lines a triple).
  // So every working point's window is read once here, in image order, and the sampler takes
  // the stored mean. RANSAC draws a few hundred triples and reads the windows as it goes.
  smooth_.clear();
  if (width_ > 0 && options_.method == PlaneMethod::RandomizedHough) {
    smooth_.resize(picked.size());
    for (size_t k = 0; k < picked.size(); ++k) {
      SmoothedPoint &sp = smooth_[static_cast<size_t>(cellOf[k])];
      sp.smoothed = smoothedPoint(picked[k], sp.point);
    }
  }
}

void PlaneExtractor::compactWorkingSet() {
  // Slots keep their order (cell by cell), so the cells stay contiguous; only live points
  // remain, and the sampler never draws a removed one.
  size_t m = 0;
  for (size_t k = 0; k < work_.size(); ++k) {
    if (!alive_[static_cast<size_t>(workIndex_[k])]) continue;
    work_[m] = work_[k];
    workIndex_[m] = workIndex_[k];
    workCell_[m] = workCell_[k];
    if (!smooth_.empty()) smooth_[m] = smooth_[k];
    ++m;
  }
  work_.resize(m);
  workIndex_.resize(m);
  workCell_.resize(m);
  if (!smooth_.empty()) smooth_.resize(m);
  std::fill(cellStart_.begin(), cellStart_.end(), 0);
  for (const int c : workCell_) ++cellStart_[static_cast<size_t>(c) + 1];
  for (size_t c = 0; c + 1 < cellStart_.size(); ++c) cellStart_[c + 1] += cellStart_[c];
  workRemaining_.resize(m);
  for (size_t k = 0; k < m; ++k) workRemaining_[k] = static_cast<int>(k);
}

namespace {

// A uniform integer in [0, n) from 32 random bits by multiply and shift (Lemire): the 64-bit
// modulo it replaces was a division of ~40 cycles, several per sample.
inline size_t below(std::uint64_t bits32, size_t n) {
  return static_cast<size_t>(((bits32 & 0xffffffffULL) * static_cast<std::uint64_t>(n)) >> 32);
}

// The inlier test of a plane, one definition for the working-set refits, the full-cloud pass
// and RANSAC's scoring: |n·p − ρ| within `base`, or within 3σ⊥, the ray noise projected on the
// normal (3σ(r) cos incidence, grazing rays capped at cos 0.2), so a floor seen at grazing
// angles keeps a narrow band and does not swallow the foot of the wall behind it, while a far
// wall keeps the points its noise spreads. Squared, without a square root or a division:
// d² r² ≤ (s0 + s2 r²)² max((n·p)², 0.04 r²). Branch-free, so the loops over it vectorise;
// NaN points compare false.
struct InlierBand {
  float nx, ny, nz, rho, base, s0, s2;
  InlierBand(const Eigen::Vector3d &normal, double planeRho, double band, const DepthNoiseModel &noise)
      : nx(static_cast<float>(normal.x())),
        ny(static_cast<float>(normal.y())),
        nz(static_cast<float>(normal.z())),
        rho(static_cast<float>(planeRho)),
        base(static_cast<float>(band)),
        s0(static_cast<float>(3.0 * noise.sigma0)),
        s2(static_cast<float>(3.0 * noise.sigmaPerSquareMetre)) {}
  bool contains(float x, float y, float z) const {
    const float np = nx * x + ny * y + nz * z;
    const float d = std::abs(np - rho);
    const float r2 = x * x + y * y + z * z;
    const float sr = s0 + s2 * r2;
    const float c2 = std::max(np * np, 0.04f * r2);  // cos² · r²
    return (d <= base) | (d * d * r2 <= sr * sr * c2);
  }
  bool contains(const Eigen::Vector3f &p) const { return contains(p.x(), p.y(), p.z()); }
};

}  // namespace

bool PlaneExtractor::sampleTriple(Hypothesis &h) {
  ++stats_.samples;
  const size_t n = workRemaining_.size();
  const int i1 = workRemaining_[below(rng_() >> 32, n)];
  Eigen::Vector3d p1 = work_[static_cast<size_t>(i1)].cast<double>();
  const int c = workCell_[static_cast<size_t>(i1)];
  const int cx = c % nx_, cy = (c / nx_) % ny_, cz = c / (nx_ * ny_);
  const double R = options_.sampleRadius;
  // The 3×3×3 cells around p1's cell hold every point within R (cell ≥ R). Cells are stored
  // x fastest, so each (y, z) row of three cells is one run of slots: the other two points are
  // drawn uniformly from the points of the (up to) nine runs, never from an empty cell.
  std::array<int, 9> runBegin{}, runEnd{};  // runEnd: cumulative count up to and with this run
  int runs = 0, total = 0;
  const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx_ - 1);
  for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
      const size_t row = static_cast<size_t>((z * ny_ + y) * nx_);
      const int begin = cellStart_[row + static_cast<size_t>(x0)];
      const int end = cellStart_[row + static_cast<size_t>(x1) + 1];
      if (end <= begin) continue;
      total += end - begin;
      runBegin[static_cast<size_t>(runs)] = begin;
      runEnd[static_cast<size_t>(runs)] = total;
      ++runs;
    }
  Eigen::Vector3d q[2];
  int found = 0, other = -1, j0 = -1;
  for (int attempt = 0; attempt < 24 && found < 2; ++attempt) {
    const int t = static_cast<int>(below(rng_() >> 32, static_cast<size_t>(total)));
    int run = 0;
    while (t >= runEnd[static_cast<size_t>(run)]) ++run;
    const int j = runBegin[static_cast<size_t>(run)] + t - (run > 0 ? runEnd[static_cast<size_t>(run) - 1] : 0);
    if (j == i1 || j == other) continue;
    const Eigen::Vector3d p = work_[static_cast<size_t>(j)].cast<double>();
    const double d = (p - p1).norm();
    if (d > R || d < 0.2 * R) continue;
    q[found++] = p;
    if (found == 1) j0 = j;
    other = j;
  }
  if (found < 2) {
    ++stats_.degenerateSamples;
    return false;
  }
  Eigen::Vector3d nrm = (q[0] - p1).cross(q[1] - p1);
  double area2 = nrm.norm();
  // Nearly collinear triples give a badly conditioned normal.
  if (area2 < 0.15 * (q[0] - p1).norm() * (q[1] - p1).norm()) {
    ++stats_.degenerateSamples;
    return false;
  }
  if (width_ > 0) {
    const auto smoothed = [&](int slot) {
      Eigen::Vector3d p;
      if (smooth_.empty()) {
        stats_.smoothedPoints += smoothedPoint(workIndex_[static_cast<size_t>(slot)], p) ? 1 : 0;
      } else {
        const SmoothedPoint &sp = smooth_[static_cast<size_t>(slot)];
        p = sp.point;
        stats_.smoothedPoints += sp.smoothed ? 1 : 0;
      }
      return p;
    };
    p1 = smoothed(i1);
    q[0] = smoothed(j0);
    q[1] = smoothed(other);
    nrm = (q[0] - p1).cross(q[1] - p1);
    area2 = nrm.norm();
    if (!(area2 > 0)) {
      ++stats_.degenerateSamples;
      return false;
    }
  }
  nrm /= area2;
  double rho = nrm.dot(p1);
  if (rho < 0) {
    nrm = -nrm;
    rho = -rho;
  }
  h.normal = nrm;
  h.rho = rho;
  return true;
}

bool PlaneExtractor::smoothedPoint(int idx, Eigen::Vector3d &out) const {
  const std::vector<Eigen::Vector3f> &cloud = *cloud_;
  const Eigen::Vector3d centre = cloud[static_cast<size_t>(idx)].cast<double>();
  out = centre;
  const int u = idx % width_, v = idx / width_;
  if (u == 0 || v == 0 || u == width_ - 1 || v == height_ - 1) return false;
  // The 3×3 window is used only when all nine returns are valid and the depths are smooth:
  // along each row and column the second difference x₋ + x₊ − 2x₀ of the depth x (zero on a
  // plane up to a curvature far below the noise over two pixels) stays within 3 σ of its noise
  // (√6 σ(r); the ray noise projected on the axis is smaller, so the test errs on keeping).
  // An outlier, a depth edge or a missing return anywhere in the window fails one of the six
  // tests, and the sample keeps its own point.
  std::array<double, 9> r{};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const size_t k = static_cast<size_t>(idx + dv * width_ + du);
      if (!valid_[k]) return false;
      const Eigen::Vector3d p = cloud[k].cast<double>();
      r[static_cast<size_t>((dv + 1) * 3 + du + 1)] = p.x();  // depth along the optical axis
      sum += p;
    }
  const double limit = 3.0 * std::sqrt(6.0) * options_.noise.sigma(r[4]);
  for (int k = 0; k < 3; ++k) {
    const size_t row = static_cast<size_t>(3 * k), col = static_cast<size_t>(k);
    if (std::abs(r[row] + r[row + 2] - 2.0 * r[row + 1]) > limit || std::abs(r[col] + r[col + 6] - 2.0 * r[col + 3]) > limit)
      return false;
  }
  out = sum / 9.0;
  return true;
}

int PlaneExtractor::collectInliers(const std::vector<Eigen::Vector3f> &points, const std::vector<int> &candidates,
                                   const Hypothesis &h, double band, std::vector<int> &out) const {
  out.clear();
  const InlierBand in(h.normal, h.rho, band, options_.noise);
  for (const int i : candidates)
    if (in.contains(points[static_cast<size_t>(i)])) out.push_back(i);
  return static_cast<int>(out.size());
}

int PlaneExtractor::collectAliveInliers(const std::vector<Eigen::Vector3f> &cloud, const Hypothesis &h, double band,
                                        std::vector<int> &out) const {
  // The same test as collectInliers, over the whole cloud in memory order with the alive mask
  // and without branches, so the compiler vectorises it (dead and invalid points fail the mask;
  // NaN points compare false).
  out.resize(cloud.size());
  const InlierBand in(h.normal, h.rho, band, options_.noise);
  const float *xyz = cloud.data()->data();
  const std::uint8_t *alive = alive_.data();
  int *dst = out.data();
  size_t k = 0;
  const size_t n = cloud.size();
  for (size_t i = 0; i < n; ++i) {
    const bool inside = (alive[i] != 0) & in.contains(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    dst[k] = static_cast<int>(i);
    k += inside ? 1 : 0;
  }
  out.resize(k);
  return static_cast<int>(k);
}

bool PlaneExtractor::acceptPlane(const std::vector<Eigen::Vector3f> &cloud, Hypothesis h, std::vector<ExtractedPlane> &planes) {
  ++stats_.candidates;
  // A hypothesis from three points (or a Hough cell centre) is coarse: take a wider band,
  // refit, then the real band and refit again. The far end of a big plane only joins once
  // the near part has tilted the fit right, so the real band is repeated while it keeps
  // gaining points (at most 8 times: with 4, one plain-cloud RANSAC frame in 400 stopped with
  // the wall's far end outside the band and reported it as a second plane). All of that on
  // the working set …
  PlaneFitResult fit;
  const double base = options_.distanceThreshold;
  int previous = 0;
  for (const double widen : {2.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0}) {
    const int count = collectInliers(work_, workRemaining_, h, base * widen, workInliers_);
    if (count < minWorking_) {
      ++stats_.rejectedCandidates;
      return false;
    }
    fit = fitPlane(work_, workInliers_, options_.noise);
    if (!fit.ok) {
      ++stats_.rejectedCandidates;
      return false;
    }
    h.normal = fit.normal;
    h.rho = fit.params(0);
    if (widen == 1.0 && previous > 0 && count <= previous + previous / 100) break;  // converged
    previous = widen == 1.0 ? count : 0;
  }
  // … then on all remaining points: the band of the working-set plane, and the weighted fit
  // with weights from that plane (it is already a weighted fit, so fitPlane's unweighted first
  // pass would only repeat it). The reported plane, its covariance, inliers and boundary are
  // those of the full cloud. A second full round was measured to move ρ by < 0.1 mm and the
  // normal by < 0.005° on the test room, below a tenth of their σ, at a third of the cost.
  {
    const int count = collectAliveInliers(cloud, h, base, inlierScratch_);
    if (count < minPoints_) {
      ++stats_.rejectedCandidates;
      return false;
    }
    fit = fitPlaneWeighted(cloud, inlierScratch_, options_.noise, h.normal, h.rho);
    if (!fit.ok) {
      ++stats_.rejectedCandidates;
      return false;
    }
  }
  ExtractedPlane p;
  p.params = fit.params;
  p.covariance = fit.covariance;
  p.normal = fit.normal;
  p.centroid = fit.centroid;
  p.inliers = static_cast<int>(inlierScratch_.size());
  p.rms = fit.rms;
  p.chi2PerDof = fit.chi2PerDof;
  p.boundary = planeBoundary(cloud, inlierScratch_, fit.normal, fit.params(0));
  for (const int i : inlierScratch_) alive_[static_cast<size_t>(i)] = 0;
  std::erase_if(remaining_, [&](int i) { return !alive_[static_cast<size_t>(i)]; });
  compactWorkingSet();  // the working copies of the removed points go too
  planes.push_back(std::move(p));
  ++stats_.planes;
  return true;
}

void PlaneExtractor::extractRansac(const std::vector<Eigen::Vector3f> &cloud, std::vector<ExtractedPlane> &planes) {
  std::vector<int> &score = scoreScratch_;
  while (static_cast<int>(planes.size()) < options_.maxPlanes && static_cast<int>(remaining_.size()) >= minPoints_ &&
         static_cast<int>(workRemaining_.size()) >= 3) {
    score.clear();
    const size_t ns = std::min(workRemaining_.size(), static_cast<size_t>(options_.ransacScoreSamples));
    for (size_t k = 0; k < ns; ++k) score.push_back(workRemaining_[static_cast<size_t>(rng_() % workRemaining_.size())]);
    Hypothesis best{};
    int bestCount = 0;
    int needed = options_.ransacIterations;
    for (int it = 0; it < needed; ++it) {
      Hypothesis h;
      if (!sampleTriple(h)) continue;
      // Scored with the band the plane will be refitted with: with a plain 2 cm band a far
      // wall (σ 3–6 cm) counted fewer points than the floor in front of it, the order of
      // the two planes was chance, and whichever came first took the other's foot.
      const InlierBand in(h.normal, h.rho, options_.distanceThreshold, options_.noise);
      int count = 0;
      for (const int i : score) count += in.contains(work_[static_cast<size_t>(i)]) ? 1 : 0;
      if (count > bestCount) {
        bestCount = count;
        best = h;
        // 99 % chance that one sample came from this plane's points: the three points
        // are local, so one good first point is what counts.
        const double w = static_cast<double>(count) / static_cast<double>(ns);
        if (w > 0.999)
          needed = std::min(needed, it + 1);
        else
          needed = std::min(options_.ransacIterations, static_cast<int>(std::ceil(std::log(0.01) / std::log(1.0 - w))) + it);
      }
    }
    const double expected = static_cast<double>(bestCount) / static_cast<double>(std::max<size_t>(ns, 1)) *
                            static_cast<double>(workRemaining_.size());
    if (bestCount == 0 || expected < 0.5 * minWorking_ || !acceptPlane(cloud, best, planes)) break;
  }
}

void PlaneExtractor::extractHough(const std::vector<Eigen::Vector3f> &cloud, std::vector<ExtractedPlane> &planes) {
  const int threshold = std::clamp(options_.houghThreshold, 1, 255);
  const int maxTrials = width_ > 0 ? options_.houghMaxTrialsOrganised : options_.houghMaxTrials;
  int trials = 0;
  auto reset = [&]() {
    for (const int c : touched_) accumulator_[static_cast<size_t>(c)] = 0;
    stats_.accumulatorResets += static_cast<long>(touched_.size());
    touched_.clear();
  };
  // A vote is a read of one byte somewhere in 20 MB, nearly always a cache miss. So each
  // sample's counter is prefetched and the sample votes one round later, after the next
  // triple has been drawn (which takes about as long as the miss). A sample drawn before a
  // plane was taken is dropped unvoted: its points may be that plane's.
  int pending = -1;
  while (static_cast<int>(planes.size()) < options_.maxPlanes && static_cast<int>(remaining_.size()) >= minPoints_ &&
         static_cast<int>(workRemaining_.size()) >= 3 && trials < maxTrials) {
    ++trials;
    Hypothesis h;
    const int next = sampleTriple(h) ? houghCell(h) : -1;
    if (next >= 0) __builtin_prefetch(&accumulator_[static_cast<size_t>(next)], 1);
    const int cell = pending;
    pending = next;
    if (cell < 0) continue;
    std::uint8_t &votes = accumulator_[static_cast<size_t>(cell)];
    if (votes == 0) touched_.push_back(cell);
    if (++votes < threshold) continue;
    // A maximum above the threshold: the cell's centre is the candidate.
    const int r = cell % rhoBins_, ball = cell / rhoBins_;
    const int k = static_cast<int>(std::upper_bound(ringStart_.begin(), ringStart_.end(), ball) - ringStart_.begin()) - 1;
    const int cells = ringCells_[static_cast<size_t>(k)];
    const double phi = (k + 0.5) * kPi / phiBins_;
    const double theta = -kPi + (ball - ringStart_[static_cast<size_t>(k)] + 0.5) * 2.0 * kPi / cells;
    Hypothesis c;
    c.normal = planeNormal({0.0, theta, phi});
    c.rho = (r + 0.5) * options_.houghRhoStep;
    if (acceptPlane(cloud, c, planes)) {
      reset();  // the remaining points vote afresh
      trials = 0;
      pending = -1;
    } else {
      votes = 0;
    }
  }
  reset();
}

std::vector<ExtractedPlane> PlaneExtractor::extract(const std::vector<Eigen::Vector3f> &cloud) {
  width_ = height_ = 0;
  return run(cloud);
}

std::vector<ExtractedPlane> PlaneExtractor::extract(const std::vector<Eigen::Vector3f> &cloud, int width) {
  if (width <= 0 || cloud.size() % static_cast<size_t>(width) != 0)
    throw std::invalid_argument("PlaneExtractor::extract: an organised cloud of " + std::to_string(cloud.size()) +
                                " points cannot have rows of " + std::to_string(width));
  width_ = width;
  height_ = static_cast<int>(cloud.size() / static_cast<size_t>(width));
  auto planes = run(cloud);
  width_ = height_ = 0;
  return planes;
}

std::vector<ExtractedPlane> PlaneExtractor::run(const std::vector<Eigen::Vector3f> &cloud) {
  cloud_ = &cloud;
  ++stats_.frames;
  stats_.points += static_cast<long>(cloud.size());
  std::vector<ExtractedPlane> planes;
  prepare(cloud);
  minPoints_ =
      std::max(options_.minInliers, static_cast<int>(options_.minInlierFraction * static_cast<double>(remaining_.size())));
  // The working set holds the same fraction of every surface; 10 % slack so that a plane at
  // the limit is decided on the full cloud, not by the thinning.
  minWorking_ = std::max(3, static_cast<int>(0.9 * minPoints_ * static_cast<double>(work_.size()) /
                                             static_cast<double>(std::max<size_t>(remaining_.size(), 1))));
  if (remaining_.size() < 3 || static_cast<int>(remaining_.size()) < minPoints_) return planes;
  if (options_.method == PlaneMethod::Ransac)
    extractRansac(cloud, planes);
  else
    extractHough(cloud, planes);
  std::sort(planes.begin(), planes.end(), [](const auto &a, const auto &b) { return a.inliers > b.inliers; });
  return planes;
}

}  // namespace cairn::slam
