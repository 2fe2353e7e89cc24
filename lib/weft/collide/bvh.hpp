#pragma once
// A bounding volume hierarchy of axis-aligned boxes (over triangles, edges or swept primitives) (Bridson, Fedkiw,
// Anderson 2002, Sec. 5), built by median splits, and its self-overlap traversal: the broad phase of the audit and of
// self-collision.
#include <functional>
#include <utility>
#include <vector>

#include "weft/collide/tree.hpp"
#include "weft/core/types.hpp"

namespace weft::collide {

class Bvh {
 public:
  /// A hierarchy over `boxes` (item i is boxes[i]).
  explicit Bvh(std::vector<Box3> boxes);
  /// Boxes of `triangles` over `x`, each grown by `pad` (m) on every side.
  Bvh(const Vec3s& x, const Tris& triangles, double pad);

  /// Every pair (f, g), f < g, of items whose boxes overlap and that `keep` (if given; called concurrently, so it
  /// must be pure) accepts, sorted. The traversal runs in parallel; the result does not depend on the thread count.
  std::vector<std::pair<int, int>> overlapping_pairs(const std::function<bool(int, int)>& keep = {}) const;

  /// Items whose boxes overlap `box`, appended to `out` in tree order (deterministic).
  void query(const Box3& box, std::vector<int>& out) const;

  int node_count() const { return static_cast<int>(nodes_.size()); }

  /// Triangles per leaf at most.
  static constexpr int kLeafSize = 4;

 private:
  void build_tree();

  std::vector<Box3> boxes_;      ///< per item
  std::vector<int> order_;       ///< item indices, grouped by leaf
  std::vector<TreeNode> nodes_;  ///< root at 0
};

}  // namespace weft::collide
