#include "slam/feature_index.h"

#include <nanoflann.hpp>

namespace cairn::slam {

struct FeatureIndex::Tree {
  using Kd = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, FeatureIndex>, FeatureIndex, -1, size_t>;
  Tree(int dim, const FeatureIndex &data) : kd(static_cast<size_t>(dim), data, nanoflann::KDTreeSingleIndexAdaptorParams(8)) {}
  Kd kd;
};

FeatureIndex::FeatureIndex(int dimension) : dimension_(dimension) {}
FeatureIndex::~FeatureIndex() = default;

void FeatureIndex::rebuild(std::vector<double> coordinates, std::vector<int> keys) {
  tree_.reset();
  coordinates_ = std::move(coordinates);
  keys_ = std::move(keys);
  if (!keys_.empty()) tree_ = std::make_unique<Tree>(dimension_, *this);
}

std::vector<int> FeatureIndex::within(const double *query, double radius) const {
  std::vector<int> out;
  if (!tree_) return out;
  std::vector<std::pair<size_t, double>> hits;
  // nanoflann's L2 metric works on squared distances.
  tree_->kd.radiusSearch(query, radius * radius, hits, nanoflann::SearchParams(32, 0.0f, false));
  out.reserve(hits.size());
  for (const auto &h : hits) out.push_back(keys_[h.first]);
  return out;
}

}  // namespace cairn::slam
