#include "weft/proximity/tree.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <numeric>

namespace weft::proximity {
namespace {

// Nodes of a subtree over `count` items: median splits make its shape depend on the count alone, so every
// subtree's place in the pre-order array is known before it is built, and the two halves can be built at once.
int subtree_nodes(int count, int leaf_size) {
  return count <= leaf_size ? 1 : 1 + subtree_nodes(count / 2, leaf_size) + subtree_nodes(count - count / 2, leaf_size);
}

// Items per subtree above which its two halves are built in parallel.
constexpr int kParallelItems = 2048;

void split(int index, int first, int count, int leaf_size, const std::vector<Vec3>& centroids, std::vector<int>& order,
           std::vector<TreeNode>& nodes) {
  TreeNode& node = nodes[index];
  if (count <= leaf_size) {
    node.first = first;
    node.count = count;
    return;
  }
  Box3 spread;
  for (int k = first; k < first + count; ++k) spread.extend(centroids[order[k]]);
  int axis = 0;
  spread.sizes().maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order.begin() + first, order.begin() + first + half, order.begin() + first + count,
                   [&](int a, int b) {
                     return centroids[a][axis] != centroids[b][axis] ? centroids[a][axis] < centroids[b][axis] : a < b;
                   });
  node.left = index + 1;
  node.right = index + 1 + subtree_nodes(half, leaf_size);
  const auto left = [&] { split(node.left, first, half, leaf_size, centroids, order, nodes); };
  const auto right = [&] { split(node.right, first + half, count - half, leaf_size, centroids, order, nodes); };
  if (count > kParallelItems) {
    tbb::parallel_invoke(left, right);  // disjoint ranges of order and of nodes
  } else {
    left();
    right();
  }
}

}  // namespace

std::vector<TreeNode> build_tree(const std::vector<Vec3>& centroids, int leaf_size, std::vector<int>& order) {
  const int n = static_cast<int>(centroids.size());
  order.resize(n);
  std::iota(order.begin(), order.end(), 0);
  if (n == 0) return {};
  std::vector<TreeNode> nodes(subtree_nodes(n, leaf_size));
  split(0, 0, n, leaf_size, centroids, order, nodes);
  return nodes;
}

void fit_boxes(const std::vector<Box3>& by_position, std::vector<TreeNode>& nodes) {
  for (int i = static_cast<int>(nodes.size()) - 1; i >= 0; --i) {  // children first (pre-order)
    TreeNode& n = nodes[i];
    if (n.left >= 0) {
      n.box = nodes[n.left].box.merged(nodes[n.right].box);
      continue;
    }
    n.box = Box3();
    for (int k = n.first; k < n.first + n.count; ++k) n.box.extend(by_position[k]);
  }
}

void fit_boxes(const std::vector<Box3>& by_position, const std::vector<char>& changed, std::vector<TreeNode>& nodes) {
  std::vector<char> is_stale(nodes.size(), 0);
  for (int i = static_cast<int>(nodes.size()) - 1; i >= 0; --i) {
    TreeNode& n = nodes[i];
    if (n.left >= 0) {
      if (!(is_stale[i] = is_stale[n.left] || is_stale[n.right])) continue;
      n.box = nodes[n.left].box.merged(nodes[n.right].box);
      continue;
    }
    for (int k = n.first; k < n.first + n.count; ++k) is_stale[i] = is_stale[i] || changed[k];
    if (!is_stale[i]) continue;
    n.box = Box3();
    for (int k = n.first; k < n.first + n.count; ++k) n.box.extend(by_position[k]);
  }
}

std::vector<std::pair<int, int>> traversal_tasks(const std::vector<TreeNode>& nodes) {
  std::vector<std::pair<int, int>> tasks;
  if (nodes.empty()) return tasks;
  std::vector<int> frontier = {0};
  for (int level = 0; level < 6; ++level) {
    std::vector<int> next;
    for (int node : frontier) {
      const TreeNode& n = nodes[node];
      if (n.left < 0) {
        tasks.emplace_back(node, node);
        continue;
      }
      tasks.emplace_back(n.left, n.right);
      next.push_back(n.left);
      next.push_back(n.right);
    }
    frontier = std::move(next);
  }
  for (int node : frontier) tasks.emplace_back(node, node);
  return tasks;
}

}  // namespace weft::proximity
