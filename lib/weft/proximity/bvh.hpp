#pragma once
// A bounding volume hierarchy over the triangles of a mesh (Bridson, Fedkiw, Anderson 2002, Sec. 5), built by
// median splits once and refit to new positions, and its self-overlap traversal: the broad phase of the audit.
#include <functional>
#include <utility>
#include <vector>

#include "weft/core/types.hpp"
#include "weft/proximity/tree.hpp"

namespace weft::proximity {

class Bvh {
 public:
  /// The tree over `triangles`, split by their centroids at x (m), with their boxes at x.
  Bvh(const Vec3s& x, const Tris& triangles);

  /// Each triangle's box at x, grown by `pad` (m) on every side; the tree keeps its shape. A cloth's triangles that
  /// were near each other where it was built stay near, so the boxes stay tight.
  void refit(const Vec3s& x, double pad);

  /// Every pair (f, g), f < g, of triangles whose boxes overlap and that `keep` (if given; called concurrently, so
  /// it must be pure) accepts, sorted. The traversal runs in parallel; the result does not depend on the thread
  /// count.
  std::vector<std::pair<int, int>> overlapping_pairs(const std::function<bool(int, int)>& keep = {}) const;

  int node_count() const { return static_cast<int>(nodes_.size()); }

  /// Triangles per leaf at most.
  static constexpr int kLeafSize = 4;

 private:
  std::vector<int> order_;       ///< triangle index per tree position
  Tris slot_triangles_;          ///< per tree position
  std::vector<Box3> boxes_;      ///< per tree position, so a leaf's boxes sit side by side
  std::vector<TreeNode> nodes_;  ///< root at 0
};

}  // namespace weft::proximity
