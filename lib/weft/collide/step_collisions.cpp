#include "weft/collide/step_collisions.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "weft/collide/bvh.hpp"
#include "weft/collide/ccd.hpp"

namespace weft::collide {
namespace {

Box3 swept(const Vec3s& x0, const Vec3s& x1, std::initializer_list<int> vertices, double pad) {
  Box3 b;
  for (int v : vertices) {
    b.extend(x0[v]);
    b.extend(x1[v]);
  }
  b.min().array() -= pad;
  b.max().array() += pad;
  return b;
}

}  // namespace

std::vector<Edge> unique_edges(const Tris& triangles) {
  std::vector<Edge> edges;
  edges.reserve(3 * triangles.size());
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) edges.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a[1] != b[1] ? a[1] < b[1] : a[0] < b[0]; });
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

StepCollisions step_collisions(const Vec3s& x0, const Vec3s& x1, const Tris& triangles, const std::vector<Edge>& edges,
                               double min_distance) {
  StepCollisions out;
  // Vertex-face: each vertex's swept box against a hierarchy of the triangles' swept boxes, padded by the distance.
  std::vector<Box3> face_boxes(triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f) {
    const Tri& t = triangles[f];
    face_boxes[f] = swept(x0, x1, {t[0], t[1], t[2]}, min_distance);
  }
  const Bvh faces(std::move(face_boxes));
  std::vector<std::vector<std::pair<int, int>>> vf(x0.size());
  std::vector<long long> vf_candidates(x0.size(), 0);
  tbb::parallel_for(size_t(0), x0.size(), [&](size_t v) {
    std::vector<int> near;
    faces.query(swept(x0, x1, {int(v)}, 0.0), near);
    for (int f : near) {
      const Tri& t = triangles[f];
      if (t[0] == int(v) || t[1] == int(v) || t[2] == int(v)) continue;
      ++vf_candidates[v];
      if (vertex_face_ccd({x0[v], x0[t[0]], x0[t[1]], x0[t[2]]}, {x1[v], x1[t[0]], x1[t[1]], x1[t[2]]}, min_distance,
                          nullptr))
        vf[v].emplace_back(int(v), f);
    }
  });
  // Edge-edge: all overlapping pairs of the edges' swept boxes.
  std::vector<Box3> edge_boxes(edges.size());
  for (size_t e = 0; e < edges.size(); ++e)
    edge_boxes[e] = swept(x0, x1, {edges[e][0], edges[e][1]}, 0.5 * min_distance);
  const std::vector<std::pair<int, int>> pairs = Bvh(std::move(edge_boxes)).overlapping_pairs();
  std::vector<char> hit(pairs.size(), 0), shares(pairs.size(), 0);
  tbb::parallel_for(size_t(0), pairs.size(), [&](size_t k) {
    const Edge &a = edges[pairs[k].first], &b = edges[pairs[k].second];
    if (a[0] == b[0] || a[0] == b[1] || a[1] == b[0] || a[1] == b[1]) {
      shares[k] = 1;
      return;
    }
    hit[k] = edge_edge_ccd({x0[a[0]], x0[a[1]], x0[b[0]], x0[b[1]]}, {x1[a[0]], x1[a[1]], x1[b[0]], x1[b[1]]},
                           min_distance, nullptr);
  });
  for (size_t v = 0; v < vf.size(); ++v) {
    std::sort(vf[v].begin(), vf[v].end());
    out.vertex_face.insert(out.vertex_face.end(), vf[v].begin(), vf[v].end());
    out.vertex_face_candidates += vf_candidates[v];
  }
  for (size_t k = 0; k < pairs.size(); ++k) {
    out.edge_edge_candidates += !shares[k];
    if (hit[k]) out.edge_edge.push_back(pairs[k]);
  }
  return out;
}

}  // namespace weft::collide
