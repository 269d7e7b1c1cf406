#include "slam/internal/feature_map.h"

#include "slam/angle.h"
#include "slam/chi_square.h"
#include "slam/internal/gating.h"
#include "slam/plane_boundary.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace cairn::slam::internal {

int FeatureMap::count(FeatureKind kind) const {
  return static_cast<int>(std::count_if(features_.begin(), features_.end(), [&](const auto &f) { return f.kind == kind; }));
}

FeatureRecord *FeatureMap::bySignature(int signature) {
  const auto it = signatureToFeature_.find(signature);
  if (signature < 0 || it == signatureToFeature_.end()) return nullptr;
  return &byId(it->second);
}

void FeatureMap::dropStaleTentatives(double time) {
  const auto before = tentatives_.size();
  std::erase_if(tentatives_,
                [&](const TentativeFeature &t) { return time - t.lastSeen > options_.association.tentativeTimeout; });
  stats_.tentativesDropped += static_cast<long>(before - tentatives_.size());
}

void FeatureMap::eraseConsumedTentatives() {
  std::erase_if(tentatives_, [](const TentativeFeature &t) { return t.observations < 0; });
}

void FeatureMap::embed(const FeatureRecord &f, double *out) const {
  embedFeature(f.kind, state_.mean().segment(f.offset, featureDimension(f.kind)), out);
}

void FeatureMap::refreshIndex(FeatureKind kind) {
  const int s = slot(kind);
  if (!indexDirty_[s] && shiftSinceBuild_[s] < options_.association.indexMargin) return;
  const int dim = featureDimension(kind);
  const int edim = indices_[s].dimension();
  std::vector<double> coords;
  std::vector<int> keys;
  double maxVar = 0.0;
  for (const auto &f : features_) {
    if (f.kind != kind) continue;
    const size_t at = coords.size();
    coords.resize(at + static_cast<size_t>(edim));
    embedFeature(kind, state_.mean().segment(f.offset, dim), coords.data() + at);
    keys.push_back(f.id);
    double trace = 0.0;
    for (int k = 0; k < dim; ++k) trace += state_.covariance(f.offset + k, f.offset + k);
    maxVar = std::max(maxVar, trace);
  }
  indices_[s].rebuild(std::move(coords), std::move(keys));
  ++stats_.indexRebuilds;
  maxFeatureVariance_[s] = maxVar;
  indexDirty_[s] = false;
  shiftSinceBuild_[s] = 0.0;
}

void FeatureMap::rebuildAngleIndices() {
  angleIndices_.clear();
  for (const auto &r : robots_) angleIndices_.push_back(r.offset + 2);
  for (const auto &f : features_)
    if (f.kind != FeatureKind::Point) angleIndices_.push_back(f.offset + 1);
}

int FeatureMap::appendRecord(FeatureKind kind, int offset, int signature) {
  FeatureRecord rec;
  rec.id = nextFeatureId_++;
  rec.kind = kind;
  rec.offset = offset;
  rec.signature = signature;
  rec.observations = 1;
  featureById_[rec.id] = static_cast<int>(features_.size());
  features_.push_back(rec);
  if (signature >= 0) signatureToFeature_[signature] = rec.id;
  indexDirty_[slot(kind)] = true;
  rebuildAngleIndices();
  ++stats_.featuresAugmented;
  return rec.id;
}

int FeatureMap::addFeature(FeatureKind kind, const Eigen::VectorXd &params, const Eigen::MatrixXd &covariance, int signature,
                           const LineSegment &segment) {
  const int offset = state_.appendUncorrelated(params, covariance);
  const int id = appendRecord(kind, offset, signature);
  if (kind == FeatureKind::Line) features_.back().segment = segment.projectedOnto(params(0), params(1));
  return id;
}

void FeatureMap::removeAt(int index) {
  const FeatureRecord rec = features_[static_cast<size_t>(index)];
  const int dim = featureDimension(rec.kind);
  state_.removeBlock(rec.offset, dim);
  features_.erase(features_.begin() + index);
  for (auto &f : features_)
    if (f.offset > rec.offset) f.offset -= dim;
  for (auto &r : robots_)
    if (r.offset > rec.offset) r.offset -= dim;
  featureById_.clear();
  for (size_t i = 0; i < features_.size(); ++i) featureById_[features_[i].id] = static_cast<int>(i);
  if (rec.signature >= 0) {
    const auto it = signatureToFeature_.find(rec.signature);
    if (it != signatureToFeature_.end() && it->second == rec.id) signatureToFeature_.erase(it);
  }
  indexDirty_[slot(rec.kind)] = true;
  rebuildAngleIndices();
}

UpdateResult FeatureMap::update(const std::vector<LinearisedObservation> &observations, const std::vector<int> &touchedOffsets) {
  const UpdateResult result = state_.update(observations, options_.covarianceForm, angleIndices_);
  noteUpdate(result, touchedOffsets);
  return result;
}

void FeatureMap::normaliseParameters() {
  // Keep lines and planes at ρ ≥ 0 (SPEC §7): flipping the normal is a reparametrisation
  // whose Jacobian is a sign change of ρ (and of φ for planes).
  auto &x = state_.mean();
  for (const auto &f : features_) {
    if (f.kind == FeatureKind::Point || x(f.offset) >= 0.0) continue;
    state_.negateEntry(f.offset);
    x(f.offset + 1) = normaliseAngle(x(f.offset + 1) + std::numbers::pi);
    if (f.kind == FeatureKind::Plane) {
      state_.negateEntry(f.offset + 2);
      x(f.offset + 2) += std::numbers::pi;  // −φ + π
    }
  }
}

void FeatureMap::noteUpdate(const UpdateResult &result, const std::vector<int> &touchedOffsets) {
  ++stats_.updates;
  if (!result.ok) {
    ++stats_.failedUpdates;
    stats_.lastError = result.error;
    return;
  }
  for (double &s : shiftSinceBuild_) s += result.maxCorrection;
  normaliseParameters();
  if (!options_.checkConsistency) return;
  for (const int o : touchedOffsets) {
    for (int k = 0; k < 2; ++k) {
      const double v = state_.covariance(o + k, o + k);
      if (!(v > 0.0) || !std::isfinite(v) || !std::isfinite(state_.mean()(o + k))) {
        ++stats_.consistencyFailures;
        stats_.lastError = "covariance lost positivity at state index " + std::to_string(o + k);
        return;
      }
    }
  }
}

Eigen::MatrixXd FeatureMap::comparedRows(FeatureKind kind, const Eigen::VectorXd &params) const {
  // A floor's θ is the azimuth of a vertical normal: two floors are compared (and fused) by
  // ρ and φ alone, like their sightings (PlaneTraits::linearise).
  if (kind == FeatureKind::Plane && std::abs(std::cos(params(2))) > std::cos(options_.planePolarAngle)) {
    Eigen::MatrixXd sel = Eigen::MatrixXd::Zero(2, 3);
    sel(0, 0) = 1.0;
    sel(1, 2) = 1.0;
    return sel;
  }
  const int dim = featureDimension(kind);
  return Eigen::MatrixXd::Identity(dim, dim);
}

bool FeatureMap::fuse(int keepIndex, int dropIndex) {
  const FeatureRecord keep = features_[static_cast<size_t>(keepIndex)];
  const FeatureRecord drop = features_[static_cast<size_t>(dropIndex)];
  const int dim = featureDimension(keep.kind);
  // Pseudo-measurement f_keep − f_drop = 0 with (almost) no noise, then forget f_drop.
  LinearisedObservation L;
  Eigen::VectorXd diff = state_.mean().segment(keep.offset, dim) - state_.mean().segment(drop.offset, dim);
  if (keep.kind != FeatureKind::Point) diff(1) = normaliseAngle(diff(1));
  const Eigen::MatrixXd sel = comparedRows(keep.kind, state_.mean().segment(keep.offset, dim));
  L.innovation = -sel * diff;
  L.noise = 1e-9 * Eigen::MatrixXd::Identity(sel.rows(), sel.rows());
  L.blocks[0] = {keep.offset, sel};
  L.blocks[1] = {drop.offset, -sel};
  L.blockCount = 2;
  const UpdateResult result = update({L}, {keep.offset, drop.offset});
  if (!result.ok) return false;
  auto &k = features_[static_cast<size_t>(keepIndex)];
  k.observations += drop.observations;
  if (k.signature < 0 && drop.signature >= 0) {
    k.signature = drop.signature;
    signatureToFeature_[drop.signature] = k.id;
  }
  if (k.kind == FeatureKind::Line) {
    const Eigen::VectorXd params = state_.mean().segment(k.offset, dim);
    k.segment = LineSegment::merged(k.segment, drop.segment, params(0), params(1));
  }
  if (k.kind == FeatureKind::Plane) k.boundary = mergedBoundary(k.boundary, drop.boundary, state_.mean().segment<3>(k.offset));
  removeAt(dropIndex);
  ++stats_.duplicatesMerged;
  return true;
}

bool FeatureMap::isDuplicate(const FeatureRecord &f, const FeatureRecord &g) const {
  const int dim = featureDimension(f.kind);
  const double gate = chiSquareQuantile(dim, options_.association.duplicateProbability);
  if (g.id == f.id || g.kind != f.kind) return false;
  if (f.signature >= 0 && g.signature >= 0 && f.signature != g.signature) return false;
  Eigen::VectorXd diff = state_.mean().segment(f.offset, dim) - state_.mean().segment(g.offset, dim);
  if (f.kind != FeatureKind::Point) diff(1) = normaliseAngle(diff(1));
  if ((comparedRows(f.kind, state_.mean().segment(f.offset, dim)) * diff).norm() > options_.association.lostSearchRadius)
    return false;
  if (f.kind == FeatureKind::Line && !f.segment.overlaps(g.segment, options_.association.segmentOverlapTolerance)) return false;
  if (f.kind == FeatureKind::Plane && !boundariesOverlap(f.boundary, g.boundary, state_.mean().segment<3>(f.offset),
                                                         options_.association.segmentOverlapTolerance))
    return false;
  LinearisedObservation L;
  const Eigen::MatrixXd sel = comparedRows(f.kind, state_.mean().segment(f.offset, dim));
  L.innovation = -sel * diff;
  L.noise = Eigen::MatrixXd::Zero(sel.rows(), sel.rows());
  L.blocks[0] = {f.offset, sel};
  L.blocks[1] = {g.offset, -sel};
  L.blockCount = 2;
  const auto &ao = options_.association;
  const bool sameWall = f.kind == FeatureKind::Line && ao.lineDuplicateRho > 0.0 && std::abs(diff(0)) < ao.lineDuplicateRho &&
                        std::abs(diff(1)) < ao.lineDuplicateAlpha;
  return sameWall || !(mahalanobis2(state_, L) >= gate);  // NaN counts as inside, as before
}

int FeatureMap::tryMergeAround(int featureIndex) {
  const FeatureRecord f = features_[static_cast<size_t>(featureIndex)];
  for (size_t j = 0; j < features_.size(); ++j) {
    const auto &g = features_[j];
    if (!isDuplicate(f, g)) continue;
    // Keep the older, better-observed feature.
    const bool keepOther = g.observations >= f.observations;
    if (fuse(keepOther ? static_cast<int>(j) : featureIndex, keepOther ? featureIndex : static_cast<int>(j))) return 1;
    return 0;
  }
  return 0;
}

int FeatureMap::mergeDuplicates() {
  int merged = 0;
  for (bool again = true; again;) {
    again = false;
    for (size_t i = 0; i < features_.size(); ++i) {
      if (tryMergeAround(static_cast<int>(i)) > 0) {
        ++merged;
        again = true;
        break;
      }
    }
  }
  return merged;
}

}  // namespace cairn::slam::internal
