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
  // The boxes of the step per triangle and per edge, for select().
  const Tris& triangles = bvh_.triangles();
  const std::vector<Edge>& edges = bvh_.edges();
  triangle_now_.resize(triangles.size());
  edge_now_.resize(edges.size());
  for (size_t f = 0; f < triangles.size(); ++f)
    triangle_now_[f] = now_[triangles[f][0]].merged(now_[triangles[f][1]]).merged(now_[triangles[f][2]]);
  for (size_t e = 0; e < edges.size(); ++e) edge_now_[e] = now_[edges[e][0]].merged(now_[edges[e][1]]);
  if (left_count == 0) return;
  room_.resize(n);
  for (size_t i = 0; i < n; ++i)
    if (left[i]) room_[i] = Box3(now_[i].min().array() - margin_, now_[i].max().array() + margin_);
  bvh_.refit(room_);
  const PairTest any = [](int, int) { return true; };
  ++searches_;
  // Few vertices out of room: the pairs of the others stay (their rooms did not change); those of the vertices that
  // left are dropped and searched again, visiting only the subtrees that hold them.
  if (!is_new && left_count * kPartialShare < n) {
    for (size_t v = 0; v < n; ++v) {
      if (!left[v]) continue;
      for (int e : of_vertex_[v])
        if (entries_[e].is_alive) {
          entries_[e].is_alive = false;
          ++dead_;
        }
    }
    add(bvh_.pairs(any, any, &left));
    if (4 * dead_ > entries_.size()) compact();
    return;
  }
  for (size_t i = 0; i < n; ++i) room_[i] = Box3(now_[i].min().array() - margin_, now_[i].max().array() + margin_);
  bvh_.refit(room_);
  entries_.clear();
  dead_ = 0;
  of_vertex_.assign(n, {});
  add(bvh_.pairs(any, any));
}

void PairCache::add(const FeaturePairs& found) {
  const Tris& triangles = bvh_.triangles();
  const std::vector<Edge>& edges = bvh_.edges();
  const auto push = [&](int first, int second, bool is_vertex_face, const std::array<int, 4>& quad) {
    for (int v : quad) of_vertex_[v].push_back(static_cast<int>(entries_.size()));
    entries_.push_back({first, second, is_vertex_face, quad, true});
  };
  for (const auto& [p, f] : found.vertex_face) {
    const Tri& t = triangles[f];
    push(p, f, true, {p, t[0], t[1], t[2]});
  }
  for (const auto& [i, j] : found.edge_edge) push(i, j, false, {edges[i][0], edges[i][1], edges[j][0], edges[j][1]});
}

void PairCache::compact() {
  std::vector<Entry> alive;
  alive.reserve(entries_.size() - dead_);
  for (const Entry& e : entries_)
    if (e.is_alive) alive.push_back(e);
  entries_ = std::move(alive);
  dead_ = 0;
  for (auto& list : of_vertex_) list.clear();
  for (size_t k = 0; k < entries_.size(); ++k)
    for (int v : entries_[k].quad) of_vertex_[v].push_back(static_cast<int>(k));
}

FeaturePairs PairCache::select(const std::vector<char>* dirty, const SkipPair& skip, const PairTest& vertex_face,
                               const PairTest& edge_edge) const {
  const size_t total = entries_.size();
  std::vector<char> state(total, 0);  // 1: to look at, 2: boxes overlap, 3: and the test holds
  if (dirty) {
    for (size_t v = 0; v < dirty->size(); ++v)
      if ((*dirty)[v])
        for (int e : of_vertex_[v]) state[e] = entries_[e].is_alive;
  } else {
    for (size_t k = 0; k < total; ++k) state[k] = entries_[k].is_alive;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, total, 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      if (!state[k]) continue;
      state[k] = 0;
      const Entry& e = entries_[k];
      const bool overlap = e.is_vertex_face ? now_[e.first].intersects(triangle_now_[e.second])
                                            : edge_now_[e.first].intersects(edge_now_[e.second]);
      if (!overlap || (skip && skip(e.quad))) continue;
      state[k] = 2;
      if (e.is_vertex_face ? vertex_face(e.first, e.second) : edge_edge(e.first, e.second)) state[k] = 3;
    }
  });
  FeaturePairs out;
  for (size_t k = 0; k < total; ++k) {
    const Entry& e = entries_[k];
    (e.is_vertex_face ? out.vertex_face_candidates : out.edge_edge_candidates) += state[k] > 1;
    if (state[k] == 3) (e.is_vertex_face ? out.vertex_face : out.edge_edge).emplace_back(e.first, e.second);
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
