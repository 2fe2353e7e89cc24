#pragma once
// The tree shared by the hierarchies of bvh.hpp and mesh_bvh.hpp: median splits of item centroids, node boxes
// fitted bottom-up, and the split of a self-traversal into independent parallel tasks.
#include <cstdint>
#include <utility>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::proximity {

/// Whether two boxes overlap: Box3::intersects without its early outs, the six comparisons in one expression, so
/// the many tests of a traversal that go either way cost no mispredicted branches.
inline bool touch(const Box3& a, const Box3& b) {
  const double *a0 = a.min().data(), *a1 = a.max().data(), *b0 = b.min().data(), *b1 = b.max().data();
  return (a0[0] <= b1[0]) & (b0[0] <= a1[0]) & (a0[1] <= b1[1]) & (b0[1] <= a1[1]) & (a0[2] <= b1[2]) &
         (b0[2] <= a1[2]);
}

struct TreeNode {
  Box3 box;
  int left = -1, right = -1;  ///< children; -1 for a leaf
  int first = 0, count = 0;   ///< leaf: items at tree positions [first, first + count)
};

/// Nodes in pre-order (a child's index is larger than its parent's), splitting at the median of the centroids along
/// their widest spread, ties broken by index (deterministic), at most `leaf_size` items per leaf. `order` gets the
/// item at each tree position. Boxes are left empty: see fit_boxes.
std::vector<TreeNode> build_tree(const std::vector<Vec3>& centroids, int leaf_size, std::vector<int>& order);

/// Node boxes from the box of the item at each tree position, children first.
void fit_boxes(const std::vector<Box3>& by_position, std::vector<TreeNode>& nodes);
/// The same for the nodes above the tree positions flagged in `changed` only; the others keep their boxes.
void fit_boxes(const std::vector<Box3>& by_position, const std::vector<char>& changed, std::vector<TreeNode>& nodes);

/// A self-traversal cut a few levels down into independent tasks: (a, b) for the pairs between two subtrees, (a, a)
/// for the pairs within one. Their union is every pair of the tree, each once.
std::vector<std::pair<int, int>> traversal_tasks(const std::vector<TreeNode>& nodes);

/// Runs one task of traversal_tasks: calls visit(i, j) for every pair of tree positions of two overlapping leaves
/// (i < j within one leaf) whose boxes, box_of(i) and box_of(j), overlap. Between two nodes the larger box is split
/// first (a leaf never splits).
template <class BoxOf, class Visit>
void run_task(const std::vector<TreeNode>& nodes, const std::pair<int, int>& task, const BoxOf& box_of,
              const Visit& visit) {
  struct Walk {
    const std::vector<TreeNode>& nodes;
    const BoxOf& box_of;
    const Visit& visit;
    // The pairs of two leaves' items (or of one leaf's, i < j) whose boxes overlap: the tests first, into bits, as
    // whether two neighbouring items' boxes overlap is hard to predict and a branch each would cost more.
    void items(const TreeNode& na, const TreeNode& nb, bool is_same) const {
      if (na.count * nb.count > 64) {
        for (int i = na.first; i < na.first + na.count; ++i)
          for (int j = is_same ? i + 1 : nb.first; j < nb.first + nb.count; ++j)
            if (touch(box_of(i), box_of(j))) visit(i, j);
        return;
      }
      uint64_t bits = 0;
      for (int a = 0; a < na.count; ++a)
        for (int b = is_same ? a + 1 : 0; b < nb.count; ++b)
          bits |= uint64_t(touch(box_of(na.first + a), box_of(nb.first + b))) << (a * nb.count + b);
      for (; bits != 0; bits &= bits - 1) {
        const int k = __builtin_ctzll(bits);
        visit(na.first + k / nb.count, nb.first + k % nb.count);
      }
    }
    void between(int a, int b) const {
      const TreeNode &na = nodes[a], &nb = nodes[b];
      if (!touch(na.box, nb.box)) return;
      if (na.left < 0 && nb.left < 0) {
        items(na, nb, false);
      } else if (nb.left < 0 || (na.left >= 0 && na.box.volume() >= nb.box.volume())) {
        between(na.left, b);
        between(na.right, b);
      } else {
        between(a, nb.left);
        between(a, nb.right);
      }
    }
    void within(int node) const {
      const TreeNode& n = nodes[node];
      if (n.left < 0) {
        items(n, n, true);
        return;
      }
      within(n.left);
      within(n.right);
      between(n.left, n.right);
    }
  };
  const Walk walk{nodes, box_of, visit};
  if (task.first == task.second)
    walk.within(task.first);
  else
    walk.between(task.first, task.second);
}

}  // namespace weft::proximity
