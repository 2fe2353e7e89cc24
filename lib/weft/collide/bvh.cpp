#include "weft/collide/bvh.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>
#include <utility>

namespace weft::collide {

Bvh::Bvh(std::vector<Box3> boxes) : boxes_(std::move(boxes)) { build_tree(); }

Bvh::Bvh(const Vec3s& x, const Tris& triangles, double pad) {
  boxes_.resize(triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f) {
    Box3 b;
    for (int k = 0; k < 3; ++k) b.extend(x[triangles[f][k]]);
    b.min().array() -= pad;
    b.max().array() += pad;
    boxes_[f] = b;
  }
  build_tree();
}

void Bvh::build_tree() {
  const int n = static_cast<int>(boxes_.size());
  std::vector<Vec3> centroids(n);
  for (int f = 0; f < n; ++f) centroids[f] = boxes_[f].center();
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * (n / kLeafSize + 1));
  if (n > 0) build(0, n, centroids);
}

void Bvh::query(const Box3& box, std::vector<int>& out) const {
  if (nodes_.empty()) return;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const Node& n = nodes_[stack.back()];
    stack.pop_back();
    if (!n.box.intersects(box)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i)
        if (boxes_[order_[i]].intersects(box)) out.push_back(order_[i]);
      continue;
    }
    stack.push_back(n.right);
    stack.push_back(n.left);
  }
}

int Bvh::build(int first, int count, const std::vector<Vec3>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Box3 box, spread;
  for (int k = first; k < first + count; ++k) {
    box.extend(boxes_[order_[k]]);
    spread.extend(centroids[order_[k]]);
  }
  nodes_[index].box = box;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split along the widest spread of centroids; ties broken by index, so the tree is deterministic.
  int axis = 0;
  spread.sizes().maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int a, int b) {
                     return centroids[a][axis] != centroids[b][axis] ? centroids[a][axis] < centroids[b][axis] : a < b;
                   });
  const int left = build(first, half, centroids);
  const int right = build(first + half, count - half, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

void Bvh::pairs_between(int a, int b, std::vector<std::pair<int, int>>& out) const {
  const Node &na = nodes_[a], &nb = nodes_[b];
  if (!na.box.intersects(nb.box)) return;
  if (na.left < 0 && nb.left < 0) {
    for (int i = na.first; i < na.first + na.count; ++i)
      for (int j = nb.first; j < nb.first + nb.count; ++j)
        if (boxes_[order_[i]].intersects(boxes_[order_[j]]))
          out.emplace_back(std::min(order_[i], order_[j]), std::max(order_[i], order_[j]));
    return;
  }
  // Descend into the larger box (a leaf never splits).
  if (nb.left < 0 || (na.left >= 0 && na.box.volume() >= nb.box.volume())) {
    pairs_between(na.left, b, out);
    pairs_between(na.right, b, out);
  } else {
    pairs_between(a, nb.left, out);
    pairs_between(a, nb.right, out);
  }
}

void Bvh::pairs_within(int node, std::vector<std::pair<int, int>>& out) const {
  const Node& n = nodes_[node];
  if (n.left < 0) {
    for (int i = n.first; i < n.first + n.count; ++i)
      for (int j = i + 1; j < n.first + n.count; ++j)
        if (boxes_[order_[i]].intersects(boxes_[order_[j]]))
          out.emplace_back(std::min(order_[i], order_[j]), std::max(order_[i], order_[j]));
    return;
  }
  pairs_within(n.left, out);
  pairs_within(n.right, out);
  pairs_between(n.left, n.right, out);
}

std::vector<std::pair<int, int>> Bvh::overlapping_pairs() const {
  if (nodes_.empty()) return {};
  // Split the self-traversal into independent tasks a few levels down: each task's pairs go to its own list.
  std::vector<std::pair<int, int>> tasks;  // (a, b): pairs between a and b; (a, a): pairs within a
  std::vector<int> frontier = {0};
  for (int level = 0; level < 6; ++level) {
    std::vector<int> next;
    for (int node : frontier) {
      const Node& n = nodes_[node];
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
  std::vector<std::vector<std::pair<int, int>>> found(tasks.size());
  tbb::parallel_for(size_t(0), tasks.size(), [&](size_t t) {
    if (tasks[t].first == tasks[t].second)
      pairs_within(tasks[t].first, found[t]);
    else
      pairs_between(tasks[t].first, tasks[t].second, found[t]);
  });
  std::vector<std::pair<int, int>> out;
  for (const auto& f : found) out.insert(out.end(), f.begin(), f.end());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace weft::collide
