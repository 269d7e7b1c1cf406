#include "globalmap/map_alignment.h"

#include "globalmap/map_transform.h"
#include "slam/angle.h"
#include "slam/chi_square.h"
#include "slam/pose_composition.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <limits>
#include <tuple>
#include <unordered_set>

namespace cairn::globalmap {

namespace {

using slam::normaliseAngle;
using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

std::string format(const char *fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

/// Direction of a line modulo π (a wall has no sense of travel).
double undirectedDifference(double a, double b) {
  double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

struct Hypothesis {
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  Support support;
};

/// The first-order covariance of f(p) for p with covariance C (central differences: the
/// hypothesis functions are cheap and their analytic Jacobians would be four more pages).
template <typename F>
Eigen::Matrix3d propagate(const F &f, const Vector8d &p, const Matrix8d &C) {
  Eigen::Matrix<double, 3, 8> J;
  for (int i = 0; i < 8; ++i) {
    const double h = 1e-6;
    Vector8d a = p, b = p;
    a(i) += h;
    b(i) -= h;
    Eigen::Vector3d d = f(a) - f(b);
    d(2) = normaliseAngle(d(2));
    J.col(i) = d / (2 * h);
  }
  return J * C * J.transpose();
}

using Polygon = std::vector<Eigen::Vector2d>;

double cross(const Eigen::Vector2d &o, const Eigen::Vector2d &a, const Eigen::Vector2d &b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

/// Convex hull of the map's wall end points, counter-clockwise (Andrew's monotone chain):
/// the area the map's robots explored, as far as its walls tell.
Polygon convexHull(std::vector<Eigen::Vector2d> pts);

Polygon wallHull(const slam::SlamSnapshot &m) {
  std::vector<Eigen::Vector2d> pts;
  for (const auto &l : m.lines) {
    pts.push_back(l.segment.a);
    pts.push_back(l.segment.b);
  }
  return convexHull(std::move(pts));
}

/// Andrew's monotone chain, counter-clockwise; empty below three points.
Polygon convexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(),
            [](const auto &a, const auto &b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (pts.size() < 3) return {};
  Polygon h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

/// Inside the hull by at least `margin`.
bool insideBy(const Polygon &h, const Eigen::Vector2d &p, double margin) {
  if (h.size() < 3) return false;
  for (size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d &a = h[i], &b = h[(i + 1) % h.size()];
    const double len = (b - a).norm();
    if (len <= 0.0) continue;
    if (cross(a, b, p) / len < margin) return false;
  }
  return true;
}

class Aligner {
 public:
  Aligner(const slam::SlamSnapshot &ref, const slam::SlamSnapshot &other, const AlignmentOptions &o)
      : ref_(ref), other_(other), o_(o), refHull_(wallHull(ref)), otherHull_(wallHull(other)) {
    gate_ = slam::chiSquareQuantile(2, o.gateProbability);
    distinct_ = slam::chiSquareQuantile(3, o.distinctProbability);
  }

  /// Matches of `other` on `reference` under T with uncertainty Tcov; fills the support.
  void verify(const Eigen::Vector3d &T, const Eigen::Matrix3d &Tcov, Support &s, std::vector<LineMatch> *lines,
              std::vector<PointMatch> *points) const {
    s = {};
    std::vector<char> refUsed(ref_.lines.size(), 0), otherUsed(other_.lines.size(), 0);
    std::vector<Eigen::Vector2d> common;         // end points of matched walls (reference frame)
    std::vector<slam::LineSegment> conflicting;  // conflicting walls (reference frame)
    const double c = std::cos(T.z()), sn = std::sin(T.z());
    for (int i = 0; i < int(other_.lines.size()); ++i) {
      const auto &ol = other_.lines[i];
      const auto m = moveLine(T, ol.params);
      const Eigen::Matrix2d Cm = movedCovariance<2>(m, ol.covariance, Tcov);
      slam::LineSegment seg;
      seg.a = Eigen::Vector2d(c * ol.segment.a.x() - sn * ol.segment.a.y(), sn * ol.segment.a.x() + c * ol.segment.a.y()) +
              T.head<2>();
      seg.b = Eigen::Vector2d(c * ol.segment.b.x() - sn * ol.segment.b.y(), sn * ol.segment.b.x() + c * ol.segment.b.y()) +
              T.head<2>();
      LineMatch best;
      best.mahalanobis2 = gate_;
      for (int k = 0; k < int(ref_.lines.size()); ++k) {
        const auto &rl = ref_.lines[k];
        const auto res = lineResidual(m.params, rl.params);
        const Eigen::Matrix2d S = res.sign * Cm * res.sign + rl.covariance;
        // Cheap test on the angle alone before the 2×2 inverse.
        if (res.r(1) * res.r(1) > gate_ * S(1, 1)) continue;
        const double d2 = res.r.dot(S.inverse() * res.r);
        if (!(d2 < best.mahalanobis2)) continue;
        const double ov = overlapAlong(rl.segment, seg);
        if (ov < -o_.overlapTolerance) continue;
        best = {k, i, std::max(0.0, ov), d2};
      }
      if (best.referenceIndex < 0) {
        // A wall wholly inside the reference's explored area with nothing there: evidence against T.
        if (ol.segment.length() >= o_.minGeneratorLength && insideBy(refHull_, seg.a, o_.overlapTolerance) &&
            insideBy(refHull_, seg.b, o_.overlapTolerance)) {
          ++s.conflicts;
          conflicting.push_back(seg);
        }
        continue;
      }
      for (const auto &p : {seg.a, seg.b, ref_.lines[best.referenceIndex].segment.a, ref_.lines[best.referenceIndex].segment.b})
        common.push_back(p);
      s.overlapLength += best.overlap;
      if (!refUsed[best.referenceIndex]) ++s.walls;
      refUsed[best.referenceIndex] = 1;
      otherUsed[i] = 1;
      if (lines) lines->push_back(best);
    }
    // And the reference's unmatched walls inside the other's explored area (in its frame).
    const Eigen::Vector3d inv = slam::invertPose(T);
    for (int k = 0; k < int(ref_.lines.size()); ++k) {
      const auto &rl = ref_.lines[k];
      if (refUsed[k] || rl.segment.length() < o_.minGeneratorLength) continue;
      const slam::LineSegment back = rl.segment.transformed(inv);
      if (insideBy(otherHull_, back.a, o_.overlapTolerance) && insideBy(otherHull_, back.b, o_.overlapTolerance)) {
        ++s.conflicts;
        conflicting.push_back(rl.segment);
      }
    }
    const Polygon commonHull = convexHull(std::move(common));
    for (const auto &seg : conflicting)
      s.commonConflicts += insideBy(commonHull, seg.a, o_.overlapTolerance) && insideBy(commonHull, seg.b, o_.overlapTolerance);
    std::vector<char> refPointUsed(ref_.points.size(), 0);
    for (int i = 0; i < int(other_.points.size()); ++i) {
      const auto &op = other_.points[i];
      const auto m = movePoint(T, op.position);
      const Eigen::Matrix2d Cm = movedCovariance<2>(m, op.covariance, Tcov);
      PointMatch best;
      best.mahalanobis2 = gate_;
      bool sameTagElsewhere = false, otherTagHere = false;
      for (int k = 0; k < int(ref_.points.size()); ++k) {
        const auto &rp = ref_.points[k];
        const Eigen::Vector2d r = m.params - rp.position;
        const double d2 = r.dot((Cm + rp.covariance).inverse() * r);
        const bool bothTagged = rp.signature >= 0 && op.signature >= 0;
        if (bothTagged && rp.signature != op.signature) {
          otherTagHere = otherTagHere || d2 < gate_;
          continue;
        }
        if (bothTagged && !(d2 < gate_)) sameTagElsewhere = true;
        if (d2 < best.mahalanobis2) best = {k, i, d2};
      }
      if (best.referenceIndex < 0) {
        s.tagConflicts += sameTagElsewhere || otherTagHere;
        continue;
      }
      if (!refPointUsed[best.referenceIndex]) {
        ++s.points;
        s.tags += op.signature >= 0 && ref_.points[best.referenceIndex].signature >= 0;
      }
      refPointUsed[best.referenceIndex] = 1;
      if (points) points->push_back(best);
    }
  }

  /// Gauss–Newton on the matched lines' and points' residuals, weighted by their combined
  /// covariances; false when the matches do not fix all three unknowns.
  bool refine(Eigen::Vector3d &T, Eigen::Matrix3d &cov, const std::vector<LineMatch> &lines,
              const std::vector<PointMatch> &points) const {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int it = 0; it < o_.refineIterations; ++it) {
      H.setZero();
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (const auto &lm : lines) {
        const auto &ol = other_.lines[lm.otherIndex];
        const auto &rl = ref_.lines[lm.referenceIndex];
        const auto m = moveLine(T, ol.params);
        const auto res = lineResidual(m.params, rl.params);
        const Eigen::Matrix<double, 2, 3> J = res.sign * m.wrtTransform;
        const Eigen::Matrix2d Jf = res.sign * m.wrtFeature;
        const Eigen::Matrix2d W = (Jf * ol.covariance * Jf.transpose() + rl.covariance).inverse();
        H += J.transpose() * W * J;
        g += J.transpose() * W * res.r;
      }
      for (const auto &pm : points) {
        const auto &op = other_.points[pm.otherIndex];
        const auto &rp = ref_.points[pm.referenceIndex];
        const auto m = movePoint(T, op.position);
        const Eigen::Matrix2d W = (m.wrtFeature * op.covariance * m.wrtFeature.transpose() + rp.covariance).inverse();
        H += m.wrtTransform.transpose() * W * m.wrtTransform;
        g += m.wrtTransform.transpose() * W * (m.params - rp.position);
      }
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 1e-12 * H.trace()) return false;
      const Eigen::Vector3d step = -ldlt.solve(g);
      if (!step.allFinite()) return false;
      T += step;
      T.z() = normaliseAngle(T.z());
      if (step.head<2>().norm() < 1e-7 && std::abs(step.z()) < 1e-9) break;
    }
    const Eigen::LLT<Eigen::Matrix3d> llt(H);
    if (llt.info() != Eigen::Success) return false;
    cov = llt.solve(Eigen::Matrix3d::Identity());
    cov = 0.5 * (cov + cov.transpose());
    return cov.allFinite();
  }

  /// Verify → refine → verify again at the refined estimate, twice: the first refinement
  /// pulls in far walls the hypothesis' own uncertainty left just outside the gate.
  bool polish(Hypothesis &h, std::vector<LineMatch> &lines, std::vector<PointMatch> &points) const {
    bool ok = false;
    const Hypothesis start = h;
    for (int round = 0; round < 3; ++round) {
      lines.clear();
      points.clear();
      verify(h.T, h.cov, h.support, &lines, &points);
      Eigen::Vector3d T = h.T;
      Eigen::Matrix3d cov;
      // Walls along one direction leave the position along them free: no refinement (the
      // least squares would slide along them on the last digits of the angles).
      if (points.empty() && directionSpread(lines) < o_.minDirectionSpreadDeg * kDeg) break;
      if (!refine(T, cov, lines, points)) break;
      // A refinement that leaves the hypothesis' own uncertainty region went to another
      // solution: it is that solution's hypothesis' job to be verified.
      Hypothesis moved = start;
      moved.T = T;
      moved.cov.setZero();
      if (distinct(moved, start)) break;
      h.T = T;
      h.cov = cov;
      ok = true;
    }
    lines.clear();
    points.clear();
    verify(h.T, h.cov, h.support, &lines, &points);
    return ok;
  }

  /// Largest angle between any two matched walls' directions, modulo π.
  double directionSpread(const std::vector<LineMatch> &lines) const {
    double spread = 0.0;
    for (size_t i = 0; i < lines.size(); ++i)
      for (size_t j = i + 1; j < lines.size(); ++j)
        spread = std::max(spread, undirectedDifference(ref_.lines[lines[i].referenceIndex].params(1),
                                                       ref_.lines[lines[j].referenceIndex].params(1)));
    return spread;
  }

  bool distinct(const Hypothesis &a, const Hypothesis &b) const {
    Eigen::Vector3d d = a.T - b.T;
    d.z() = normaliseAngle(d.z());
    if (d.head<2>().norm() < o_.minDistinctTranslation && std::abs(d.z()) < o_.minDistinctHeadingDeg * kDeg) return false;
    const Eigen::Matrix3d S = a.cov + b.cov;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(S);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return true;
    return d.dot(ldlt.solve(d)) > distinct_;
  }

  std::vector<Hypothesis> generate(int &generated) const {
    std::vector<Hypothesis> out;
    generated = 0;
    const auto oGen = generators(other_);
    const auto rGen = generators(ref_);
    const double minAngle = o_.generatorMinAngleDeg * kDeg;
    std::unordered_set<long long> seen;
    auto keep = [&](Hypothesis h) {
      ++generated;
      // Hypotheses closer than minDistinct to one already kept are the same solution (the
      // kept one's polishing finds the refined pose): one verification per cell.
      const double cellT = o_.minDistinctTranslation, cellH = o_.minDistinctHeadingDeg * kDeg;
      const long long kx = std::llround(h.T.x() / cellT), ky = std::llround(h.T.y() / cellT),
                      kt = std::llround(normaliseAngle(h.T.z()) / cellH);
      const long long key = (kx * 1000003LL + ky) * 1000003LL + kt;
      if (!seen.insert(key).second) return;
      out.push_back(std::move(h));
    };
    for (size_t a = 0; a < oGen.size(); ++a)
      for (size_t b = a + 1; b < oGen.size(); ++b) {
        const auto &o1 = other_.lines[oGen[a]], &o2 = other_.lines[oGen[b]];
        const double betaO = undirectedDifference(o1.params(1), o2.params(1));
        if (betaO < minAngle) continue;
        for (size_t c = 0; c < rGen.size(); ++c)
          for (size_t d = 0; d < rGen.size(); ++d) {
            if (c == d) continue;
            const auto &r1 = ref_.lines[rGen[c]], &r2 = ref_.lines[rGen[d]];
            // Invariant: the angle between the two walls, within 3σ of the four directions.
            const double betaR = undirectedDifference(r1.params(1), r2.params(1));
            const double sigma = std::sqrt(o1.covariance(1, 1) + o2.covariance(1, 1) + r1.covariance(1, 1) + r2.covariance(1, 1));
            if (std::abs(betaO - betaR) > 3.0 * sigma) continue;
            for (int flip = 0; flip < 2; ++flip) {
              auto h = fromLines(o1, o2, r1, r2, flip);
              if (h) keep(std::move(*h));
            }
          }
      }
    pointHypotheses(keep);
    return out;
  }

 private:
  /// Indices of the longest lines able to generate hypotheses.
  std::vector<int> generators(const slam::SlamSnapshot &m) const {
    std::vector<int> idx;
    for (int i = 0; i < int(m.lines.size()); ++i)
      if (m.lines[i].segment.length() >= o_.minGeneratorLength) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return m.lines[a].segment.length() > m.lines[b].segment.length(); });
    if (int(idx.size()) > o_.maxGeneratorLines) idx.resize(o_.maxGeneratorLines);
    return idx;
  }

  /// T from o1 → r1 and o2 → r2; `flip` picks θ or θ + π for the first pair. The other
  /// discrete choices (the second pair's sense, each pair's normal sign) are fixed at the
  /// nominal values so the numeric covariance differentiates one smooth branch.
  std::optional<Hypothesis> fromLines(const slam::SlamSnapshot::Line &o1, const slam::SlamSnapshot::Line &o2,
                                      const slam::SlamSnapshot::Line &r1, const slam::SlamSnapshot::Line &r2, int flip) const {
    Vector8d p;
    p << o1.params, o2.params, r1.params, r2.params;
    const double theta1 = normaliseAngle(r1.params(1) - o1.params(1) + flip * kPi);
    const double off2 = std::abs(normaliseAngle(r2.params(1) - o2.params(1) - theta1)) > kPi / 2 ? kPi : 0.0;
    const auto solve = [&](const Vector8d &q, bool &ok) -> Eigen::Vector3d {
      const double t1 = q(4 + 1) - q(1) + flip * kPi;
      const double t2 = q(6 + 1) - q(3) + off2;
      const double theta = t1 + 0.5 * normaliseAngle(t2 - t1);
      Eigen::Matrix2d A;
      Eigen::Vector2d b;
      for (int k = 0; k < 2; ++k) {
        const double ao = q(2 * k + 1) + theta, ar = q(4 + 2 * k + 1);
        const double sg = std::cos(ao - ar) > 0 ? 1.0 : -1.0;
        A.row(k) << std::cos(ao), std::sin(ao);
        b(k) = sg * q(4 + 2 * k) - q(2 * k);
      }
      ok = std::abs(A.determinant()) > 1e-6;
      const Eigen::Vector2d t = ok ? Eigen::Vector2d(A.inverse() * b) : Eigen::Vector2d::Zero();
      return {t.x(), t.y(), normaliseAngle(theta)};
    };
    bool ok = false;
    Hypothesis h;
    h.T = solve(p, ok);
    if (!ok) return std::nullopt;
    // The generating walls themselves must overlap under T (the cheapest verification).
    const slam::LineSegment s1 = o1.segment.transformed(h.T), s2 = o2.segment.transformed(h.T);
    if (overlapAlong(r1.segment, s1) < -o_.overlapTolerance || overlapAlong(r2.segment, s2) < -o_.overlapTolerance)
      return std::nullopt;
    Matrix8d C = Matrix8d::Zero();
    C.block<2, 2>(0, 0) = o1.covariance;
    C.block<2, 2>(2, 2) = o2.covariance;
    C.block<2, 2>(4, 4) = r1.covariance;
    C.block<2, 2>(6, 6) = r2.covariance;
    h.cov = propagate(
        [&](const Vector8d &q) {
          bool k;
          return solve(q, k);
        },
        p, C);
    return h;
  }

  /// T from two point correspondences: equal signatures pair directly; unsigned points pair
  /// when their distance agrees within 3σ.
  template <typename Keep>
  void pointHypotheses(const Keep &keep) const {
    const auto &op = other_.points;
    const auto &rp = ref_.points;
    const int limit = o_.maxGeneratorLines;
    const auto solve = [](const Vector8d &q) -> Eigen::Vector3d {
      const Eigen::Vector2d o1 = q.segment<2>(0), o2 = q.segment<2>(2), r1 = q.segment<2>(4), r2 = q.segment<2>(6);
      const Eigen::Vector2d dO = o2 - o1, dR = r2 - r1;
      const double theta = std::atan2(dR.y(), dR.x()) - std::atan2(dO.y(), dO.x());
      const double c = std::cos(theta), s = std::sin(theta);
      const Eigen::Vector2d mo = 0.5 * (o1 + o2), mr = 0.5 * (r1 + r2);
      const Eigen::Vector2d t = mr - Eigen::Vector2d(c * mo.x() - s * mo.y(), s * mo.x() + c * mo.y());
      return {t.x(), t.y(), normaliseAngle(theta)};
    };
    const auto pairOk = [](const slam::SlamSnapshot::Point &a, const slam::SlamSnapshot::Point &b) {
      return a.signature < 0 || b.signature < 0 || a.signature == b.signature;
    };
    for (int a = 0; a < std::min<int>(op.size(), limit); ++a)
      for (int b = a + 1; b < std::min<int>(op.size(), limit); ++b)
        for (int c = 0; c < std::min<int>(rp.size(), limit); ++c)
          for (int d = 0; d < std::min<int>(rp.size(), limit); ++d) {
            if (c == d || !pairOk(op[a], rp[c]) || !pairOk(op[b], rp[d])) continue;
            const double dO = (op[b].position - op[a].position).norm(), dR = (rp[d].position - rp[c].position).norm();
            const double var =
                op[a].covariance.trace() + op[b].covariance.trace() + rp[c].covariance.trace() + rp[d].covariance.trace();
            // The pair must be long against its own noise, else the heading is undetermined.
            if (dO * dO < 100.0 * var || std::abs(dO - dR) > 3.0 * std::sqrt(var)) continue;
            Vector8d p;
            p << op[a].position, op[b].position, rp[c].position, rp[d].position;
            Matrix8d C = Matrix8d::Zero();
            C.block<2, 2>(0, 0) = op[a].covariance;
            C.block<2, 2>(2, 2) = op[b].covariance;
            C.block<2, 2>(4, 4) = rp[c].covariance;
            C.block<2, 2>(6, 6) = rp[d].covariance;
            Hypothesis h;
            h.T = solve(p);
            h.cov = propagate(solve, p, C);
            keep(std::move(h));
          }
  }

  const slam::SlamSnapshot &ref_;
  const slam::SlamSnapshot &other_;
  const AlignmentOptions &o_;
  Polygon refHull_, otherHull_;
  double gate_ = 0.0;
  double distinct_ = 0.0;
};

bool allParallel(const slam::SlamSnapshot &m, double minAngle) {
  for (size_t i = 0; i < m.lines.size(); ++i)
    for (size_t j = i + 1; j < m.lines.size(); ++j)
      if (undirectedDifference(m.lines[i].params(1), m.lines[j].params(1)) >= minAngle) return false;
  return true;
}

std::string supportWords(const Support &s) {
  if (s.points == 0) return format("%d walls", s.walls);
  return format("%d walls and %d points", s.walls, s.points);
}

void fillResult(Alignment &a, const Hypothesis &h, std::vector<LineMatch> lines, std::vector<PointMatch> points,
                const Aligner &aligner) {
  a.transform = h.T;
  a.covariance = h.cov;
  a.best = h.support;
  a.lines = std::move(lines);
  a.points = std::move(points);
  a.directionSpreadDeg = aligner.directionSpread(a.lines) / kDeg;
}

bool hasTags(const slam::SlamSnapshot &m) {
  return std::any_of(m.points.begin(), m.points.end(), [](const auto &p) { return p.signature >= 0; });
}

/// The acceptance rules shared by the search and the refit of a known estimate.
bool acceptSupport(Alignment &a, const AlignmentOptions &o) {
  if (a.best.score() < o.minWalls) {
    a.status = AlignmentStatus::NotEnoughOverlap;
    a.reason = format("overlap %s, need %d", supportWords(a.best).c_str(), o.minWalls);
    return false;
  }
  if (a.bothTagged && a.best.tags < o.minCommonTags) {
    a.status = AlignmentStatus::NotEnoughOverlap;
    a.reason = format("the maps share %d tag%s, need %d (walls alone repeat in a building; %s matched)", a.best.tags,
                      a.best.tags == 1 ? "" : "s", o.minCommonTags, supportWords(a.best).c_str());
    return false;
  }
  // One matched point fixes the position along parallel walls; two fix everything.
  if (a.directionSpreadDeg < o.minDirectionSpreadDeg && a.best.points == 0) {
    a.status = AlignmentStatus::Ambiguous;
    a.reason = "walls all parallel: position along them unknown";
    return false;
  }
  if (a.best.commonConflicts > o.maxConflictShare * a.best.score()) {
    a.status = AlignmentStatus::Ambiguous;
    a.reason = format("best placement contradicts the maps: %d walls land where the other map saw none (%s matched)",
                      a.best.commonConflicts, supportWords(a.best).c_str());
    return false;
  }
  if (a.best.overlapLength < o.minOverlapLength && a.best.points < 2) {
    a.status = AlignmentStatus::NotEnoughOverlap;
    a.reason = format("overlap %.1f m of walls, need %.1f m", a.best.overlapLength, o.minOverlapLength);
    return false;
  }
  return true;
}

/// Why an input gives nothing to align, or empty.
std::string emptyReason(const char *which, const slam::SlamSnapshot &m, const SanitiseCounts &removed) {
  if (!m.lines.empty() || !m.points.empty()) return {};
  if (removed.lines + removed.points > 0)
    return format("%s map: all %d features unusable (non-finite numbers, zero-length segments or bad covariances)", which,
                  removed.lines + removed.points);
  return format("%s map has no walls or points yet", which);
}

}  // namespace

const char *statusName(AlignmentStatus status) {
  switch (status) {
    case AlignmentStatus::Aligned: return "aligned";
    case AlignmentStatus::NotEnoughOverlap: return "not enough overlap";
    case AlignmentStatus::Ambiguous: return "ambiguous";
    case AlignmentStatus::InvalidInput: return "invalid input";
  }
  return "?";
}

Alignment alignMaps(const slam::SlamSnapshot &referenceIn, const slam::SlamSnapshot &otherIn, const AlignmentOptions &options) {
  Alignment result;
  SanitiseCounts removedRef, removedOther;
  const slam::SlamSnapshot reference = sanitise(referenceIn, &removedRef);
  const slam::SlamSnapshot other = sanitise(otherIn, &removedOther);
  for (const auto &[name, m, removed] :
       {std::tuple{"reference", &reference, &removedRef}, std::tuple{"other", &other, &removedOther}}) {
    const std::string why = emptyReason(name, *m, *removed);
    if (why.empty()) continue;
    result.status = removed->total() > 0 ? AlignmentStatus::InvalidInput : AlignmentStatus::NotEnoughOverlap;
    result.reason = why;
    return result;
  }

  const Aligner aligner(reference, other, options);
  std::vector<Hypothesis> hyps = aligner.generate(result.hypotheses);
  for (auto &h : hyps) aligner.verify(h.T, h.cov, h.support, nullptr, nullptr);
  result.verified = int(hyps.size());
  std::sort(hyps.begin(), hyps.end(), [](const Hypothesis &a, const Hypothesis &b) {
    if (a.support.net() != b.support.net()) return a.support.net() > b.support.net();
    return a.support.overlapLength > b.support.overlapLength;
  });
  const double minAngle = options.generatorMinAngleDeg * kDeg;
  if (hyps.empty() || hyps.front().support.net() <= 0) {
    if (allParallel(reference, minAngle) || allParallel(other, minAngle)) {
      result.status = AlignmentStatus::Ambiguous;
      result.reason = "walls all parallel: position along them unknown";
    } else {
      result.status = AlignmentStatus::NotEnoughOverlap;
      result.reason = format("no common walls found (%d hypotheses tried)", result.hypotheses);
    }
    return result;
  }

  // Polish the best hypothesis of each of the few best-supported distinct solutions (the
  // raw list repeats each solution many times), then compare polished with polished: a raw
  // hypothesis verifies with its own wide uncertainty and would out-count a refined one.
  std::vector<Hypothesis> polished;
  std::vector<char> refined;
  std::vector<std::vector<LineMatch>> polishedLines;
  std::vector<std::vector<PointMatch>> polishedPoints;
  for (const auto &raw : hyps) {
    if (int(polished.size()) >= options.polishedSolutions) break;
    if (raw.support.net() <= 0) break;
    if (std::any_of(polished.begin(), polished.end(), [&](const Hypothesis &p) { return !aligner.distinct(raw, p); })) continue;
    Hypothesis h = raw;
    std::vector<LineMatch> lm;
    std::vector<PointMatch> pm;
    refined.push_back(aligner.polish(h, lm, pm));
    polished.push_back(h);
    polishedLines.push_back(std::move(lm));
    polishedPoints.push_back(std::move(pm));
  }
  const auto better = [](const Hypothesis &a, const Hypothesis &b) {
    return a.support.net() > b.support.net() ||
           (a.support.net() == b.support.net() && a.support.overlapLength > b.support.overlapLength);
  };
  // Only a refined solution can win (its covariance is the least-squares one); an
  // unrefined one still counts as a rival.
  int bestIdx = 0;
  for (int i = 1; i < int(polished.size()); ++i)
    if ((refined[i] && !refined[bestIdx]) || (refined[i] == refined[bestIdx] && better(polished[i], polished[bestIdx])))
      bestIdx = i;
  const Hypothesis best = polished[bestIdx];
  fillResult(result, best, polishedLines[bestIdx], polishedPoints[bestIdx], aligner);

  // Second: the best polished solution still distinct from the winner after polishing.
  const Hypothesis *second = nullptr;
  // Two refined solutions resting mostly on the same wall pairs are one solution refined
  // twice (their covariances are too small to say so): not rivals.
  const auto sharedPairs = [&](int i) {
    int shared = 0;
    for (const auto &a : polishedLines[i])
      for (const auto &b : polishedLines[bestIdx]) shared += a.referenceIndex == b.referenceIndex && a.otherIndex == b.otherIndex;
    return 2 * shared >= int(std::min(polishedLines[i].size(), polishedLines[bestIdx].size())) && shared > 0;
  };
  for (int i = 0; i < int(polished.size()); ++i)
    if (i != bestIdx && aligner.distinct(polished[i], best) && !sharedPairs(i) && (!second || better(polished[i], *second)))
      second = &polished[i];
  if (second) {
    result.second = second->support;
    result.secondTransform = second->T;
    result.secondDistance = (second->T.head<2>() - best.T.head<2>()).norm();
    result.secondHeadingDeg = std::abs(normaliseAngle(second->T.z() - best.T.z())) / kDeg;
  }

  result.bothTagged = hasTags(reference) && hasTags(other);
  if (!acceptSupport(result, options)) return result;
  // Comparable: within the ratio, or fewer than minSupportMargin features behind (on small
  // overlaps the ratio alone lets one or two chance matches decide).
  const auto comparable = [&](int a, int b) { return b >= options.ambiguityRatio * a || a - b < options.minSupportMargin; };
  if (second && comparable(best.support.net(), second->support.net())) {
    result.status = AlignmentStatus::Ambiguous;
    const std::string apart = result.secondHeadingDeg >= options.minDistinctHeadingDeg
                                  ? format("%.1f m and %.0f° apart", result.secondDistance, result.secondHeadingDeg)
                                  : format("%.1f m apart", result.secondDistance);
    result.reason = format("two hypotheses %s (%d vs %d %s)", apart.c_str(), best.support.net(), second->support.net(),
                           best.support.points ? "features" : "walls");
    return result;
  }
  if (!refined[bestIdx] || best.cov.isZero() || !best.cov.allFinite()) {
    result.status = AlignmentStatus::Ambiguous;
    result.reason = "the matched walls do not fix the position";
    return result;
  }
  result.status = AlignmentStatus::Aligned;
  result.reason = format("aligned on %s, %.1f m of overlap, %d in conflict; next best %d", supportWords(best.support).c_str(),
                         best.support.overlapLength, best.support.conflicts, second ? second->support.net() : 0);
  return result;
}

Alignment refineAlignment(const slam::SlamSnapshot &referenceIn, const slam::SlamSnapshot &otherIn,
                          const Eigen::Vector3d &initial, const Eigen::Matrix3d &initialCov, const AlignmentOptions &options) {
  Alignment result;
  const slam::SlamSnapshot reference = sanitise(referenceIn);
  const slam::SlamSnapshot other = sanitise(otherIn);
  const Aligner aligner(reference, other, options);
  Hypothesis h;
  h.T = initial;
  h.cov = initialCov;
  std::vector<LineMatch> lm;
  std::vector<PointMatch> pm;
  result.hypotheses = result.verified = 1;
  const bool ok = aligner.polish(h, lm, pm);
  fillResult(result, h, std::move(lm), std::move(pm), aligner);
  result.bothTagged = hasTags(reference) && hasTags(other);
  if (!acceptSupport(result, options)) return result;
  if (!ok) {
    result.status = AlignmentStatus::Ambiguous;
    result.reason = "the matched walls do not fix the position";
    return result;
  }
  result.status = AlignmentStatus::Aligned;
  result.reason = format("refined on %s, %.1f m of overlap", supportWords(h.support).c_str(), h.support.overlapLength);
  return result;
}

Alignment alignByPairs(const slam::SlamSnapshot &reference, const slam::SlamSnapshot &other, const FeaturePair &first,
                       const FeaturePair &second) {
  Alignment result;
  result.status = AlignmentStatus::InvalidInput;
  std::vector<LineMatch> lines;
  std::vector<PointMatch> points;
  for (const FeaturePair *p : {&first, &second}) {
    const bool isLine = p->kind == FeaturePair::Kind::Line;
    const int nRef = isLine ? int(reference.lines.size()) : int(reference.points.size());
    const int nOther = isLine ? int(other.lines.size()) : int(other.points.size());
    if (p->referenceIndex < 0 || p->referenceIndex >= nRef || p->otherIndex < 0 || p->otherIndex >= nOther) {
      result.reason = "picked feature not in the map";
      return result;
    }
    if (isLine)
      lines.push_back({p->referenceIndex, p->otherIndex, 0.0, 0.0});
    else
      points.push_back({p->referenceIndex, p->otherIndex, 0.0});
  }
  // A sub-problem of two features: the aligner's refinement on just these pairs, started
  // from the rotation of the first pair (lines) or of the point pair.
  slam::SlamSnapshot ref, oth;
  for (const auto &l : lines) {
    ref.lines.push_back(reference.lines[l.referenceIndex]);
    oth.lines.push_back(other.lines[l.otherIndex]);
  }
  for (const auto &p : points) {
    ref.points.push_back(reference.points[p.referenceIndex]);
    oth.points.push_back(other.points[p.otherIndex]);
  }
  SanitiseCounts removed;
  ref = sanitise(ref, &removed);
  if (removed.total() > 0) {
    result.reason = "picked feature has unusable numbers";
    return result;
  }
  oth = sanitise(oth, &removed);
  if (removed.total() > 0) {
    result.reason = "picked feature has unusable numbers";
    return result;
  }
  for (int i = 0; i < int(lines.size()); ++i) lines[i] = {i, i, 0.0, 0.0};
  for (int i = 0; i < int(points.size()); ++i) points[i] = {i, i, 0.0};
  AlignmentOptions o;
  const Aligner aligner(ref, oth, o);
  // Start: rotation from a line pair's directions or the point pair's bearing, translation
  // from the Gauss–Newton steps (the problem is linear in t once θ is near).
  double theta0 = 0.0;
  if (!lines.empty()) {
    theta0 = normaliseAngle(ref.lines[0].params(1) - oth.lines[0].params(1));
  } else {
    const Eigen::Vector2d dO = oth.points[1].position - oth.points[0].position,
                          dR = ref.points[1].position - ref.points[0].position;
    theta0 = std::atan2(dR.y(), dR.x()) - std::atan2(dO.y(), dO.x());
  }
  // Two infinite lines fit θ and θ + π equally well (the normals just turn round): try both
  // senses, keep the one whose picked segments overlap most, then the smaller residual.
  double bestOverlap = -std::numeric_limits<double>::infinity(), bestCost = std::numeric_limits<double>::infinity();
  for (const double start : {theta0, theta0 + kPi}) {
    Eigen::Vector3d T(0.0, 0.0, normaliseAngle(start));
    if (!points.empty()) {
      const auto m = movePoint(T, oth.points[0].position);
      T.head<2>() = ref.points[0].position - m.params;
    }
    Eigen::Matrix3d cov;
    if (!aligner.refine(T, cov, lines, points)) continue;
    double cost = 0.0, overlap = 0.0;
    for (const auto &l : lines) {
      cost +=
          lineResidual(moveLine(T, oth.lines[l.otherIndex].params).params, ref.lines[l.referenceIndex].params).r.squaredNorm();
      overlap += overlapAlong(ref.lines[l.referenceIndex].segment, oth.lines[l.otherIndex].segment.transformed(T));
    }
    for (const auto &p : points)
      cost += (movePoint(T, oth.points[p.otherIndex].position).params - ref.points[p.referenceIndex].position).squaredNorm();
    if (overlap > bestOverlap || (overlap == bestOverlap && cost < bestCost)) {
      bestOverlap = overlap;
      bestCost = cost;
      result.transform = T;
      result.covariance = cov;
    }
  }
  if (!std::isfinite(bestCost)) {
    result.reason = lines.size() == 2 ? "the two picked walls are parallel: position along them unknown"
                                      : "the picked features do not fix the transform";
    return result;
  }
  result.status = AlignmentStatus::Aligned;
  result.best.walls = int(lines.size());
  result.best.points = int(points.size());
  result.reason = "anchored by hand on two feature pairs";
  return result;
}

}  // namespace cairn::globalmap
