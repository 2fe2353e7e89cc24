// The median-split tree: built with its halves in parallel, it is the same tree at any thread count, in pre-order,
// and each item sits in exactly one leaf.
#include "weft/proximity/tree.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <random>

namespace weft::proximity {
namespace {

// Enough items that the top splits run in parallel (tree.cpp builds halves of more than 2048 items at once).
std::vector<Vec3> scattered(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> c(n);
  for (Vec3& p : c) p = Vec3(u(rng), 0.01 * u(rng), u(rng));
  for (int k = 0; k < n; k += 97) c[k] = c[0];  // ties, broken by index
  return c;
}

struct Built {
  std::vector<TreeNode> nodes;
  std::vector<int> order;
};

Built build(const std::vector<Vec3>& centroids, int threads) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Built b;
  b.nodes = build_tree(centroids, 4, b.order);
  return b;
}

TEST(Tree, IsTheSameAtAnyThreadCount) {
  const std::vector<Vec3> c = scattered(20000);
  const Built one = build(c, 1), four = build(c, 4);
  EXPECT_EQ(one.order, four.order);
  ASSERT_EQ(one.nodes.size(), four.nodes.size());
  for (size_t i = 0; i < one.nodes.size(); ++i) {
    const TreeNode &a = one.nodes[i], &b = four.nodes[i];
    EXPECT_TRUE(a.left == b.left && a.right == b.right && a.first == b.first && a.count == b.count) << "node " << i;
  }
}

// Walks the subtree at `node`, checking that it is laid out in pre-order (the left child next, the right child just
// after the left subtree); returns the index just after the subtree.
int walk(const std::vector<TreeNode>& nodes, int node, std::vector<int>& leaf_of) {
  const TreeNode& n = nodes.at(node);
  if (n.left < 0) {
    EXPECT_GT(n.count, 0) << "empty leaf " << node;
    EXPECT_LE(n.count, 4) << "leaf " << node;
    for (int k = n.first; k < n.first + n.count; ++k) {
      EXPECT_EQ(leaf_of.at(k), -1) << "position " << k << " in two leaves";
      leaf_of.at(k) = node;
    }
    return node + 1;
  }
  EXPECT_EQ(n.left, node + 1) << "node " << node;
  const int after_left = walk(nodes, n.left, leaf_of);
  EXPECT_EQ(n.right, after_left) << "node " << node;
  return walk(nodes, n.right, leaf_of);
}

TEST(Tree, IsInPreOrderWithEveryItemInOneLeaf) {
  const std::vector<Vec3> c = scattered(20000);
  const Built t = build(c, 4);
  std::vector<int> leaf_of(c.size(), -1);
  EXPECT_EQ(walk(t.nodes, 0, leaf_of), static_cast<int>(t.nodes.size())) << "nodes outside the tree";
  for (size_t k = 0; k < c.size(); ++k) EXPECT_GE(leaf_of[k], 0) << "position " << k << " in no leaf";
  std::vector<int> sorted = t.order;
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], static_cast<int>(k)) << "order is a permutation";
}

}  // namespace
}  // namespace weft::proximity
