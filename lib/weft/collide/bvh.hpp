#pragma once
// A bounding volume hierarchy of axis-aligned boxes over triangles (Bridson, Fedkiw, Anderson 2002, Sec. 5), built
// by median splits, and its self-overlap traversal: the broad phase of the audit and of self-collision.
#include <utility>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::collide {

class Bvh {
 public:
  /// Boxes of `triangles` over `x`, each grown by `pad` (m) on every side.
  Bvh(const Vec3s& x, const Tris& triangles, double pad);

  /// Every pair (f, g), f < g, of triangles whose padded boxes overlap, sorted. The traversal runs in parallel; the
  /// result does not depend on the thread count.
  std::vector<std::pair<int, int>> overlapping_pairs() const;

  int node_count() const { return static_cast<int>(nodes_.size()); }

  /// Triangles per leaf at most.
  static constexpr int kLeafSize = 4;

 private:
  struct Node {
    Box3 box;
    int left = -1, right = -1;  ///< children; -1 for a leaf
    int first = 0, count = 0;   ///< leaf: triangles order_[first, first + count)
  };
  int build(int first, int count, const std::vector<Vec3>& centroids);
  void pairs_within(int node, std::vector<std::pair<int, int>>& out) const;
  void pairs_between(int a, int b, std::vector<std::pair<int, int>>& out) const;

  std::vector<Box3> boxes_;  ///< per triangle
  std::vector<int> order_;   ///< triangle indices, grouped by leaf
  std::vector<Node> nodes_;  ///< root at 0
};

}  // namespace weft::collide
