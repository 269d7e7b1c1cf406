#include "PlaneExtractor.h"

#include "PlaneBoundary.h"

#include <Eigen/Eigenvalues>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace cairn::slam {

namespace {

constexpr double kPi = std::numbers::pi;

// Weighted centroid and scatter; weights from the ray noise projected on `normal` (all 1 when
// normal is zero, the first pass).
struct Moments {
    double w = 0.0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero(); ///< expected noise part of S: Σ w σ² u uᵀ
};

Moments moments(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &idx,
                const Eigen::Vector3d &normal, double rho, const DepthNoiseModel &noise)
{
    const bool weighted = normal.squaredNorm() > 0.5;
    std::vector<double> w(idx.size(), 1.0), var(idx.size(), 0.0);
    Moments m;
    for (size_t k = 0; k < idx.size(); ++k) {
        const Eigen::Vector3d p = cloud[static_cast<size_t>(idx[k])].cast<double>();
        if (weighted) {
            // σ⊥ = σ(r) |u·n| with r where the ray meets the first-pass plane: the weight must
            // not depend on the point's own noise, or the fit is pulled towards the sensor.
            const double cosIncidence = std::max(std::abs(p.normalized().dot(normal)), 0.2); // grazing rays capped
            const double r = std::min(std::abs(rho) / cosIncidence, 1e3);
            const double s = noise.sigma(r) * cosIncidence;
            w[k] = 1.0 / (s * s);
            var[k] = noise.sigma(r) * noise.sigma(r);
        }
        m.w += w[k];
        m.c += w[k] * p;
    }
    m.c /= m.w;
    for (size_t k = 0; k < idx.size(); ++k) {
        const Eigen::Vector3d p = cloud[static_cast<size_t>(idx[k])].cast<double>();
        const Eigen::Vector3d d = p - m.c;
        m.S.noalias() += w[k] * d * d.transpose();
        if (weighted) {
            const Eigen::Vector3d u = p.normalized();
            m.N.noalias() += w[k] * var[k] * u * u.transpose();
        }
    }
    return m;
}

double cross2(const Eigen::Vector2d &o, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

} // namespace

Eigen::Vector3d planeParameters(const Eigen::Vector3d &normal, double rho)
{
    Eigen::Vector3d n = normal.normalized();
    if (rho < 0) {
        n = -n;
        rho = -rho;
    }
    const double phi = std::acos(std::clamp(n.z(), -1.0, 1.0));
    const double theta = (std::abs(n.x()) < 1e-15 && std::abs(n.y()) < 1e-15) ? 0.0 : std::atan2(n.y(), n.x());
    return {rho, theta, phi};
}

Eigen::Vector3d planeNormal(const Eigen::Vector3d &params)
{
    return {std::cos(params(1)) * std::sin(params(2)), std::sin(params(1)) * std::sin(params(2)),
            std::cos(params(2))};
}

PlaneFitResult fitPlane(const std::vector<Eigen::Vector3f> &cloud, const std::vector<int> &indices,
                        const DepthNoiseModel &noise)
{
    PlaneFitResult r;
    if (indices.size() < 3)
        return r;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    double rho0 = 0.0;
    Moments m;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    for (int pass = 0; pass < 2; ++pass) {
        m = moments(cloud, indices, n, rho0, noise);
        // Noise along the rays is not along the normal: E[S] = S_true + Σ w σ² u uᵀ, whose
        // in-plane part tilts the smallest eigenvector towards the viewing direction (biased
        // total least squares). Subtracting the expected noise scatter removes that bias.
        es.computeDirect(pass == 0 ? m.S : Eigen::Matrix3d(m.S - m.N));
        n = es.eigenvectors().col(0); // smallest eigenvalue first
        rho0 = n.dot(m.c);
    }
    const Eigen::Vector3d e1 = es.eigenvectors().col(2), e2 = es.eigenvectors().col(1);
    const double l1 = es.eigenvalues()(2), l2 = es.eigenvalues()(1);
    if (!(l2 > 0) || !std::isfinite(l1))
        return r;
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
    J << e1.dot(m.c), e2.dot(m.c), 1.0, e1.dot(tTheta) / s2, e2.dot(tTheta) / s2, 0.0, e1.dot(tPhi),
        e2.dot(tPhi), 0.0;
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
    double sq = 0.0;
    for (const int i : indices) {
        const double d = n.dot(cloud[static_cast<size_t>(i)].cast<double>()) - rho;
        sq += d * d;
    }
    r.rms = std::sqrt(sq / static_cast<double>(indices.size()));
    r.chi2PerDof = es.eigenvalues()(0) / static_cast<double>(std::max<size_t>(indices.size() - 3, 1));
    r.ok = r.covariance.allFinite();
    return r;
}

std::vector<Eigen::Vector3d> planeBoundary(const std::vector<Eigen::Vector3f> &cloud,
                                           const std::vector<int> &indices, const Eigen::Vector3d &normal,
                                           double rho)
{
    std::vector<Eigen::Vector3d> out;
    if (indices.size() < 3)
        return out;
    Eigen::Vector3d e1, e2;
    planeBasis(normal, e1, e2);
    std::vector<Eigen::Vector2d> q;
    q.reserve(indices.size());
    for (const int i : indices) {
        const Eigen::Vector3d p = cloud[static_cast<size_t>(i)].cast<double>();
        q.emplace_back(e1.dot(p), e2.dot(p));
    }
    // Akl–Toussaint: points inside the octagon of the eight extremes cannot be on the hull,
    // which leaves a few hundred of tens of thousands for the sort.
    const std::array<Eigen::Vector2d, 8> dirs = {Eigen::Vector2d(1, 0),  Eigen::Vector2d(1, 1),
                                                 Eigen::Vector2d(0, 1),  Eigen::Vector2d(-1, 1),
                                                 Eigen::Vector2d(-1, 0), Eigen::Vector2d(-1, -1),
                                                 Eigen::Vector2d(0, -1), Eigen::Vector2d(1, -1)};
    std::array<Eigen::Vector2d, 8> ext;
    for (size_t d = 0; d < 8; ++d) {
        double best = -std::numeric_limits<double>::infinity();
        for (const auto &p : q)
            if (const double v = p.dot(dirs[d]); v > best) {
                best = v;
                ext[d] = p;
            }
    }
    std::vector<Eigen::Vector2d> cand;
    for (const auto &p : q) {
        bool inside = true;
        for (size_t d = 0; d < 8 && inside; ++d)
            inside = cross2(ext[d], ext[(d + 1) % 8], p) > 1e-12;
        if (!inside)
            cand.push_back(p);
    }
    const auto hull = convexHull2d(std::move(cand));
    if (hull.size() < 3)
        return out;
    for (const auto &h : hull)
        out.push_back(rho * normal + h.x() * e1 + h.y() * e2);
    return out;
}

PlaneExtractor::PlaneExtractor(PlaneExtractionOptions options) : options_(options), rng_(options.seed)
{
    if (options_.method == PlaneMethod::RandomizedHough)
        setUpAccumulator();
}

void PlaneExtractor::setUpAccumulator()
{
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

int PlaneExtractor::houghCell(const Hypothesis &h) const
{
    const Eigen::Vector3d p = planeParameters(h.normal, h.rho);
    const int r = static_cast<int>(p(0) / options_.houghRhoStep);
    if (r < 0 || r >= rhoBins_)
        return -1;
    const int k = std::min(phiBins_ - 1, static_cast<int>(p(2) / kPi * phiBins_));
    const int cells = ringCells_[static_cast<size_t>(k)];
    const int t = std::min(cells - 1, static_cast<int>((p(1) + kPi) / (2.0 * kPi) * cells));
    return r * ballCells_ + ringStart_[static_cast<size_t>(k)] + t;
}

void PlaneExtractor::buildGrid(const std::vector<Eigen::Vector3f> &cloud)
{
    remaining_.clear();
    alive_.assign(cloud.size(), 0);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d p = cloud[i].cast<double>();
        const double r = p.norm();
        if (!p.allFinite() || r < 0.05 || r > options_.maxRange)
            continue;
        remaining_.push_back(static_cast<int>(i));
        alive_[i] = 1;
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    stats_.validPoints += static_cast<long>(remaining_.size());
    if (remaining_.empty())
        return;
    cellSize_ = options_.sampleRadius;
    const Eigen::Vector3d ext = hi - lo;
    // At most 160 cells a side (4 M cells); a larger scene gets coarser cells.
    cellSize_ = std::max(cellSize_, ext.maxCoeff() / 160.0);
    gridOrigin_ = lo;
    nx_ = static_cast<int>(ext.x() / cellSize_) + 1;
    ny_ = static_cast<int>(ext.y() / cellSize_) + 1;
    nz_ = static_cast<int>(ext.z() / cellSize_) + 1;
    const size_t cells = static_cast<size_t>(nx_) * static_cast<size_t>(ny_) * static_cast<size_t>(nz_);
    cellStart_.assign(cells + 1, 0);
    pointCell_.assign(cloud.size(), -1);
    for (const int i : remaining_) {
        const Eigen::Vector3d g = (cloud[static_cast<size_t>(i)].cast<double>() - gridOrigin_) / cellSize_;
        const int c = (static_cast<int>(g.z()) * ny_ + static_cast<int>(g.y())) * nx_ + static_cast<int>(g.x());
        pointCell_[static_cast<size_t>(i)] = c;
        ++cellStart_[static_cast<size_t>(c) + 1];
    }
    for (size_t c = 0; c < cells; ++c)
        cellStart_[c + 1] += cellStart_[c];
    cellPoints_.assign(remaining_.size(), 0);
    std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (const int i : remaining_)
        cellPoints_[static_cast<size_t>(fill[static_cast<size_t>(pointCell_[static_cast<size_t>(i)])]++)] = i;
}

bool PlaneExtractor::sampleTriple(const std::vector<Eigen::Vector3f> &cloud, Hypothesis &h)
{
    ++stats_.samples;
    const size_t n = remaining_.size();
    const int i1 = remaining_[static_cast<size_t>(rng_() % n)];
    const Eigen::Vector3d p1 = cloud[static_cast<size_t>(i1)].cast<double>();
    const int c = pointCell_[static_cast<size_t>(i1)];
    const int cx = c % nx_, cy = (c / nx_) % ny_, cz = c / (nx_ * ny_);
    const double R = options_.sampleRadius;
    Eigen::Vector3d q[2];
    int found = 0, other = -1;
    for (int attempt = 0; attempt < 24 && found < 2; ++attempt) {
        const std::uint64_t bits = rng_();
        const int x = cx + static_cast<int>(bits % 3) - 1, y = cy + static_cast<int>((bits >> 8) % 3) - 1,
                  z = cz + static_cast<int>((bits >> 16) % 3) - 1;
        if (x < 0 || y < 0 || z < 0 || x >= nx_ || y >= ny_ || z >= nz_)
            continue;
        const size_t cell = static_cast<size_t>((z * ny_ + y) * nx_ + x);
        const int begin = cellStart_[cell], count = cellStart_[cell + 1] - begin;
        if (count == 0)
            continue;
        const int j = cellPoints_[static_cast<size_t>(begin + static_cast<int>((bits >> 24) % static_cast<std::uint64_t>(count)))];
        if (!alive_[static_cast<size_t>(j)] || j == i1 || j == other)
            continue;
        const Eigen::Vector3d p = cloud[static_cast<size_t>(j)].cast<double>();
        const double d = (p - p1).norm();
        if (d > R || d < 0.2 * R)
            continue;
        q[found++] = p;
        other = j;
    }
    if (found < 2) {
        ++stats_.degenerateSamples;
        return false;
    }
    Eigen::Vector3d nrm = (q[0] - p1).cross(q[1] - p1);
    const double area2 = nrm.norm();
    // Nearly collinear triples give a badly conditioned normal.
    if (area2 < 0.15 * (q[0] - p1).norm() * (q[1] - p1).norm()) {
        ++stats_.degenerateSamples;
        return false;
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

int PlaneExtractor::collectInliers(const std::vector<Eigen::Vector3f> &cloud, const Hypothesis &h,
                                   std::vector<int> &out) const
{
    out.clear();
    const Eigen::Vector3f n = h.normal.cast<float>();
    const float rho = static_cast<float>(h.rho);
    const float base = static_cast<float>(options_.distanceThreshold);
    const float s0 = static_cast<float>(3.0 * options_.noise.sigma0);
    const float s2 = static_cast<float>(3.0 * options_.noise.sigmaPerSquareMetre);
    for (const int i : remaining_) {
        const Eigen::Vector3f &p = cloud[static_cast<size_t>(i)];
        const float d = std::abs(n.dot(p) - rho);
        if (d <= base) {
            out.push_back(i);
            continue;
        }
        // 3σ⊥: the ray noise projected on the normal, so a floor seen at grazing angles keeps
        // a narrow band and does not swallow the foot of the wall behind it.
        const float r2 = p.squaredNorm();
        const float cosIncidence = std::max(std::abs(n.dot(p)) / std::sqrt(r2), 0.2f);
        if (d <= (s0 + s2 * r2) * cosIncidence)
            out.push_back(i);
    }
    return static_cast<int>(out.size());
}

bool PlaneExtractor::acceptPlane(const std::vector<Eigen::Vector3f> &cloud, Hypothesis h,
                                 std::vector<ExtractedPlane> &planes)
{
    ++stats_.candidates;
    // A hypothesis from three points (or a Hough cell centre) is coarse: take a wider band,
    // refit, then the real band and refit again.
    // The far end of a big plane only joins once the near part has tilted the fit right, so
    // the real band is repeated while it keeps gaining points (at most 4 times).
    PlaneFitResult fit;
    const double base = options_.distanceThreshold;
    int previous = 0;
    for (const double widen : {2.5, 1.0, 1.0, 1.0, 1.0}) {
        options_.distanceThreshold = base * widen;
        const int count = collectInliers(cloud, h, inlierScratch_);
        options_.distanceThreshold = base;
        if (count < minPoints_) {
            ++stats_.rejectedCandidates;
            return false;
        }
        fit = fitPlane(cloud, inlierScratch_, options_.noise);
        if (!fit.ok) {
            ++stats_.rejectedCandidates;
            return false;
        }
        h.normal = fit.normal;
        h.rho = fit.params(0);
        if (widen == 1.0 && previous > 0 && count <= previous + previous / 100)
            break; // converged
        previous = widen == 1.0 ? count : 0;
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
    for (const int i : inlierScratch_)
        alive_[static_cast<size_t>(i)] = 0;
    compactRemaining();
    planes.push_back(std::move(p));
    ++stats_.planes;
    return true;
}

void PlaneExtractor::compactRemaining()
{
    std::erase_if(remaining_, [&](int i) { return !alive_[static_cast<size_t>(i)]; });
}

void PlaneExtractor::extractRansac(const std::vector<Eigen::Vector3f> &cloud, std::vector<ExtractedPlane> &planes)
{
    std::vector<int> score;
    while (static_cast<int>(planes.size()) < options_.maxPlanes && static_cast<int>(remaining_.size()) >= minPoints_) {
        score.clear();
        const size_t ns = std::min(remaining_.size(), static_cast<size_t>(options_.ransacScoreSamples));
        for (size_t k = 0; k < ns; ++k)
            score.push_back(remaining_[static_cast<size_t>(rng_() % remaining_.size())]);
        Hypothesis best{};
        int bestCount = 0;
        int needed = options_.ransacIterations;
        for (int it = 0; it < needed; ++it) {
            Hypothesis h;
            if (!sampleTriple(cloud, h))
                continue;
            const Eigen::Vector3f n = h.normal.cast<float>();
            const float rho = static_cast<float>(h.rho);
            const float band = static_cast<float>(options_.distanceThreshold);
            int count = 0;
            for (const int i : score)
                count += std::abs(n.dot(cloud[static_cast<size_t>(i)]) - rho) <= band ? 1 : 0;
            if (count > bestCount) {
                bestCount = count;
                best = h;
                // 99 % chance that one sample came from this plane's points: the three points
                // are local, so one good first point is what counts.
                const double w = static_cast<double>(count) / static_cast<double>(ns);
                if (w > 0.999)
                    needed = std::min(needed, it + 1);
                else
                    needed = std::min(options_.ransacIterations,
                                      static_cast<int>(std::ceil(std::log(0.01) / std::log(1.0 - w))) + it);
            }
        }
        const double expected = static_cast<double>(bestCount) / static_cast<double>(std::max<size_t>(ns, 1)) *
                                static_cast<double>(remaining_.size());
        if (bestCount == 0 || expected < 0.5 * minPoints_ || !acceptPlane(cloud, best, planes))
            break;
    }
}

void PlaneExtractor::extractHough(const std::vector<Eigen::Vector3f> &cloud, std::vector<ExtractedPlane> &planes)
{
    const int threshold = std::clamp(options_.houghThreshold, 1, 255);
    int trials = 0;
    auto reset = [&]() {
        for (const int c : touched_)
            accumulator_[static_cast<size_t>(c)] = 0;
        stats_.accumulatorResets += static_cast<long>(touched_.size());
        touched_.clear();
    };
    while (static_cast<int>(planes.size()) < options_.maxPlanes &&
           static_cast<int>(remaining_.size()) >= minPoints_ && trials < options_.houghMaxTrials) {
        ++trials;
        Hypothesis h;
        if (!sampleTriple(cloud, h))
            continue;
        const int cell = houghCell(h);
        if (cell < 0)
            continue;
        std::uint8_t &votes = accumulator_[static_cast<size_t>(cell)];
        if (votes == 0)
            touched_.push_back(cell);
        if (++votes < threshold)
            continue;
        // A maximum above the threshold: the cell's centre is the candidate.
        const int r = cell / ballCells_, ball = cell % ballCells_;
        const int k = static_cast<int>(std::upper_bound(ringStart_.begin(), ringStart_.end(), ball) - ringStart_.begin()) - 1;
        const int cells = ringCells_[static_cast<size_t>(k)];
        const double phi = (k + 0.5) * kPi / phiBins_;
        const double theta = -kPi + (ball - ringStart_[static_cast<size_t>(k)] + 0.5) * 2.0 * kPi / cells;
        Hypothesis c;
        c.normal = planeNormal({0.0, theta, phi});
        c.rho = (r + 0.5) * options_.houghRhoStep;
        if (acceptPlane(cloud, c, planes)) {
            reset(); // the remaining points vote afresh
            trials = 0;
        } else {
            votes = 0;
        }
    }
    reset();
}

std::vector<ExtractedPlane> PlaneExtractor::extract(const std::vector<Eigen::Vector3f> &cloud)
{
    ++stats_.frames;
    stats_.points += static_cast<long>(cloud.size());
    std::vector<ExtractedPlane> planes;
    buildGrid(cloud);
    minPoints_ = std::max(options_.minInliers,
                          static_cast<int>(options_.minInlierFraction * static_cast<double>(remaining_.size())));
    if (remaining_.size() < 3 || static_cast<int>(remaining_.size()) < minPoints_)
        return planes;
    if (options_.method == PlaneMethod::Ransac)
        extractRansac(cloud, planes);
    else
        extractHough(cloud, planes);
    std::sort(planes.begin(), planes.end(), [](const auto &a, const auto &b) { return a.inliers > b.inliers; });
    return planes;
}

} // namespace cairn::slam
