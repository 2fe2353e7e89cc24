#include "weft/proximity/bvh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <utility>

namespace weft::proximity {

Bvh::Bvh(const Vec3s& x, const Tris& triangles) {
  const int n = static_cast<int>(triangles.size());
  std::vector<Vec3> centroids(n);
  for (int f = 0; f < n; ++f) centroids[f] = (x[triangles[f][0]] + x[triangles[f][1]] + x[triangles[f][2]]) / 3.0;
  nodes_ = build_tree(centroids, kLeafSize, order_);
  slot_triangles_.resize(n);
  for (int k = 0; k < n; ++k) slot_triangles_[k] = triangles[order_[k]];
  boxes_.resize(n);
  refit(x, 0.0);
}

void Bvh::refit(const Vec3s& x, double pad) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, boxes_.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const Tri& t = slot_triangles_[k];
      Box3 b;
      for (int c = 0; c < 3; ++c) b.extend(x[t[c]]);
      b.min().array() -= pad;
      b.max().array() += pad;
      boxes_[k] = b;
    }
  });
  fit_boxes(boxes_, nodes_);
}

std::vector<std::pair<int, int>> Bvh::overlapping_pairs(const std::function<bool(int, int)>& keep) const {
  if (nodes_.empty()) return {};
  const std::vector<std::pair<int, int>> tasks = traversal_tasks(nodes_);  // each task's pairs to its own list
  std::vector<std::vector<std::pair<int, int>>> found(tasks.size());
  tbb::parallel_for(size_t(0), tasks.size(), [&](size_t t) {
    run_task(
        nodes_, tasks[t], [&](int i) -> const Box3& { return boxes_[i]; },
        [&](int i, int j) {
          const int f = std::min(order_[i], order_[j]), g = std::max(order_[i], order_[j]);
          if (!keep || keep(f, g)) found[t].emplace_back(f, g);
        });
  });
  std::vector<std::pair<int, int>> out;
  for (const auto& f : found) out.insert(out.end(), f.begin(), f.end());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace weft::proximity
