#pragma once
// KD-tree over feature parameters (nanoflann) so association looks at a few candidates
// instead of the whole map. Features move a little with every update: the owner rebuilds
// the tree when the map changed size or the accumulated correction exceeds the margin.

#include <memory>
#include <vector>

namespace cairn::slam {

class FeatureIndex {
 public:
  explicit FeatureIndex(int dimension);
  ~FeatureIndex();
  FeatureIndex(const FeatureIndex &) = delete;
  FeatureIndex &operator=(const FeatureIndex &) = delete;

  int dimension() const { return dimension_; }
  /// Replaces the indexed set: `coordinates` holds dimension() values per key.
  void rebuild(std::vector<double> coordinates, std::vector<int> keys);
  /// Keys whose embedded point lies within `radius` (Euclidean) of `query`.
  std::vector<int> within(const double *query, double radius) const;
  int count() const { return static_cast<int>(keys_.size()); }

  // nanoflann dataset adaptor interface
  size_t kdtree_get_point_count() const { return keys_.size(); }
  double kdtree_get_pt(size_t index, size_t dim) const { return coordinates_[index * static_cast<size_t>(dimension_) + dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox &) const {
    return false;
  }

 private:
  struct Tree;
  int dimension_;
  std::vector<double> coordinates_;
  std::vector<int> keys_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace cairn::slam
