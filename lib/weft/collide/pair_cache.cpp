#include "weft/collide/pair_cache.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace weft::collide {
namespace {

Vec3 mean(const Vec3s& x) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : x) sum += p;  // in index order: the same at any thread count
  return x.empty() ? sum : Vec3(sum / double(x.size()));
}

}  // namespace

PairCache::PairCache(Tris triangles, const Vec3s& x, double margin) : bvh_(std::move(triangles), x), margin_(margin) {}

void PairCache::cover(const Vec3s& x0, const Vec3s& x1, double pad) {
  const Vec3 c0 = mean(x0), c1 = mean(x1);
  const size_t n = x0.size();
  now_.resize(n);
  const bool is_new = room_.size() != n;
  std::vector<char> left(n, 0);  // vertices whose box of this step left their room
  size_t left_count = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = x0[i] - c0, b = x1[i] - c1;
    now_[i] = Box3(a.cwiseMin(b).array() - pad, a.cwiseMax(b).array() + pad);
    left[i] = is_new || !room_[i].contains(now_[i]);
    left_count += left[i];
  }
  if (left_count == 0) return;
  const PairTest any = [](int, int) { return true; };
  ++searches_;
  // Few vertices out of room: keep the pairs of the others (their rooms did not change) and search only for the
  // pairs of those that left, visiting only the subtrees that hold them.
  if (!is_new && left_count * kPartialShare < n) {
    for (size_t i = 0; i < n; ++i)
      if (left[i]) room_[i] = Box3(now_[i].min().array() - margin_, now_[i].max().array() + margin_);
    bvh_.refit(room_);
    const Tris& triangles = bvh_.triangles();
    const std::vector<Edge>& edges = bvh_.edges();
    FeaturePairs kept;
    for (const auto& [p, f] : list_.vertex_face)
      if (!(left[p] || left[triangles[f][0]] || left[triangles[f][1]] || left[triangles[f][2]]))
        kept.vertex_face.emplace_back(p, f);
    for (const auto& [a, b] : list_.edge_edge)
      if (!(left[edges[a][0]] || left[edges[a][1]] || left[edges[b][0]] || left[edges[b][1]]))
        kept.edge_edge.emplace_back(a, b);
    const FeaturePairs found = bvh_.pairs(any, any, &left);
    kept.vertex_face.insert(kept.vertex_face.end(), found.vertex_face.begin(), found.vertex_face.end());
    kept.edge_edge.insert(kept.edge_edge.end(), found.edge_edge.begin(), found.edge_edge.end());
    list_ = std::move(kept);
    index_list();
    return;
  }
  room_.resize(n);
  for (size_t i = 0; i < n; ++i) room_[i] = Box3(now_[i].min().array() - margin_, now_[i].max().array() + margin_);
  bvh_.refit(room_);
  list_ = bvh_.pairs(any, any);
  index_list();
}

void PairCache::index_list() {
  const Tris& triangles = bvh_.triangles();
  const std::vector<Edge>& edges = bvh_.edges();
  const size_t nvf = list_.vertex_face.size(), total = size();
  quads_.resize(total);
  for (size_t k = 0; k < nvf; ++k) {
    const Tri& t = triangles[list_.vertex_face[k].second];
    quads_[k] = {list_.vertex_face[k].first, t[0], t[1], t[2]};
  }
  for (size_t k = nvf; k < total; ++k) {
    const Edge &a = edges[list_.edge_edge[k - nvf].first], &b = edges[list_.edge_edge[k - nvf].second];
    quads_[k] = {a[0], a[1], b[0], b[1]};
  }
  // Entries by vertex (compressed rows), for selections of the pairs of a few dirty vertices.
  const size_t n = room_.size();
  first_entry_.assign(n + 1, 0);
  for (const auto& q : quads_)
    for (int v : q) ++first_entry_[v + 1];
  for (size_t v = 0; v < n; ++v) first_entry_[v + 1] += first_entry_[v];
  entries_.resize(first_entry_[n]);
  std::vector<size_t> fill(first_entry_.begin(), first_entry_.end() - 1);
  for (size_t k = 0; k < total; ++k)
    for (int v : quads_[k]) entries_[fill[v]++] = static_cast<int>(k);
}

FeaturePairs PairCache::select(const std::vector<char>* dirty, const SkipPair& skip, const PairTest& vertex_face,
                               const PairTest& edge_edge) const {
  const size_t nvf = list_.vertex_face.size(), total = size();
  std::vector<char> state(total, dirty ? 0 : 1);  // 1: to look at, 2: boxes overlap, 3: and the test holds
  if (dirty)
    for (size_t v = 0; v < dirty->size(); ++v)
      if ((*dirty)[v])
        for (size_t e = first_entry_[v]; e < first_entry_[v + 1]; ++e) state[entries_[e]] = 1;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, total, 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      if (!state[k]) continue;
      state[k] = 0;
      const std::array<int, 4>& q = quads_[k];
      const bool overlap = k < nvf ? now_[q[0]].intersects(now_[q[1]].merged(now_[q[2]]).merged(now_[q[3]]))
                                   : now_[q[0]].merged(now_[q[1]]).intersects(now_[q[2]].merged(now_[q[3]]));
      if (!overlap || (skip && skip(q))) continue;
      state[k] = 2;
      const bool holds = k < nvf ? vertex_face(list_.vertex_face[k].first, list_.vertex_face[k].second)
                                 : edge_edge(list_.edge_edge[k - nvf].first, list_.edge_edge[k - nvf].second);
      if (holds) state[k] = 3;
    }
  });
  FeaturePairs out;
  for (size_t k = 0; k < nvf; ++k) {
    out.vertex_face_candidates += state[k] > 1;
    if (state[k] == 3) out.vertex_face.push_back(list_.vertex_face[k]);
  }
  for (size_t k = nvf; k < total; ++k) {
    out.edge_edge_candidates += state[k] > 1;
    if (state[k] == 3) out.edge_edge.push_back(list_.edge_edge[k - nvf]);
  }
  return out;
}

StepCollisions PairCache::collisions(const Vec3s& x0, const Vec3s& x1, double min_distance,
                                     const std::vector<char>* dirty, const SkipPair& skip) const {
  const Tris& triangles = bvh_.triangles();
  const std::vector<Edge>& edges = bvh_.edges();
  StepCollisions out = select(
      dirty, skip, [&](int p, int f) { return vertex_face_meets(x0, x1, p, triangles[f], min_distance); },
      [&](int i, int j) { return edge_edge_meets(x0, x1, edges[i], edges[j], min_distance); });
  std::sort(out.vertex_face.begin(), out.vertex_face.end());
  std::sort(out.edge_edge.begin(), out.edge_edge.end());
  return out;
}

}  // namespace weft::collide
