#include "weft/collide/mesh_bvh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace weft::collide {
namespace {

bool shares_vertex(const Edge& a, const Edge& b) {
  return a[0] == b[0] || a[0] == b[1] || a[1] == b[0] || a[1] == b[1];
}

bool has_vertex(const Tri& t, int v) { return t[0] == v || t[1] == v || t[2] == v; }

// Per item, the vertices it holds, as CSR lists per vertex: start (#V + 1) and the items.
template <class Items>
void incidence(const Items& items, int vertex_count, std::vector<int>& start, std::vector<int>& of) {
  start.assign(vertex_count + 1, 0);
  for (const auto& item : items)
    for (int v : item) ++start[v + 1];
  for (int v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  of.resize(start.back());
  std::vector<int> next(start.begin(), start.end() - 1);
  for (int k = 0; k < static_cast<int>(items.size()); ++k)
    for (int v : items[k]) of[next[v]++] = k;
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

MeshBvh::MeshBvh(Tris triangles, const Vec3s& x) : triangles_(std::move(triangles)), edges_(unique_edges(triangles_)) {
  const int n = static_cast<int>(triangles_.size());
  std::vector<Vec3> centroids(n);
  for (int f = 0; f < n; ++f) centroids[f] = (x[triangles_[f][0]] + x[triangles_[f][1]] + x[triangles_[f][2]]) / 3.0;
  nodes_ = build_tree(centroids, kLeafSize, order_);
  // Per-triangle data is kept in tree order (slots), so a leaf's triangles sit side by side in memory.
  slot_triangles_.resize(n);
  for (int k = 0; k < n; ++k) slot_triangles_[k] = triangles_[order_[k]];
  // Ownership: the first triangle (in slot order) that holds a vertex or an edge owns it.
  std::vector<char> vertex_taken(x.size(), 0), edge_taken(edges_.size(), 0);
  owned_vertices_.assign(n, {-1, -1, -1});
  owned_edges_.assign(n, {-1, -1, -1});
  const auto edge_index = [&](int a, int b) {
    const Edge e{std::min(a, b), std::max(a, b)};
    const auto it = std::lower_bound(edges_.begin(), edges_.end(), e, [](const Edge& p, const Edge& q) {
      return p[1] != q[1] ? p[1] < q[1] : p[0] < q[0];
    });
    return static_cast<int>(it - edges_.begin());
  };
  for (int k = 0; k < n; ++k) {
    const Tri& t = slot_triangles_[k];
    for (int c = 0; c < 3; ++c) {
      if (!vertex_taken[t[c]]) owned_vertices_[k][c] = t[c];
      vertex_taken[t[c]] = 1;
      const int e = edge_index(t[c], t[(c + 1) % 3]);
      if (!edge_taken[e]) owned_edges_[k][c] = e;
      edge_taken[e] = 1;
    }
  }
  const int vertex_count = static_cast<int>(x.size());
  incidence(edges_, vertex_count, vertex_edge_start_, vertex_edges_);
  incidence(slot_triangles_, vertex_count, vertex_slot_start_, vertex_slots_);
  vertex_box_.resize(x.size());
  edge_box_.resize(edges_.size());
  triangle_box_.resize(n);
  refit(x, 0.0);
}

void MeshBvh::refit(const Vec3s& x, double pad) {
  for (size_t v = 0; v < x.size(); ++v) vertex_box_[v] = Box3(x[v].array() - pad, x[v].array() + pad);
  refit_nodes();
}

void MeshBvh::refit(const Vec3s& x0, const Vec3s& x1, double pad) {
  for (size_t v = 0; v < x0.size(); ++v)
    vertex_box_[v] = Box3(x0[v].cwiseMin(x1[v]).array() - pad, x0[v].cwiseMax(x1[v]).array() + pad);
  refit_nodes();
}

void MeshBvh::refit(std::vector<Box3> vertex_boxes) {
  vertex_box_ = std::move(vertex_boxes);
  refit_nodes();
}

void MeshBvh::refit(const std::vector<int>& vertices, const std::vector<Box3>& boxes) {
  for (size_t k = 0; k < vertices.size(); ++k) vertex_box_[vertices[k]] = boxes[k];
  std::vector<char> changed(slot_triangles_.size(), 0);
  for (int v : vertices) {
    for (int k = vertex_edge_start_[v]; k < vertex_edge_start_[v + 1]; ++k) {
      const Edge& e = edges_[vertex_edges_[k]];
      edge_box_[vertex_edges_[k]] = vertex_box_[e[0]].merged(vertex_box_[e[1]]);
    }
    for (int k = vertex_slot_start_[v]; k < vertex_slot_start_[v + 1]; ++k) {
      const Tri& t = slot_triangles_[vertex_slots_[k]];
      triangle_box_[vertex_slots_[k]] = vertex_box_[t[0]].merged(vertex_box_[t[1]]).merged(vertex_box_[t[2]]);
      changed[vertex_slots_[k]] = 1;
    }
  }
  fit_boxes(triangle_box_, changed, nodes_);
}

void MeshBvh::refit_nodes() {
  const auto edge_boxes = [&](const tbb::blocked_range<size_t>& r) {
    for (size_t e = r.begin(); e < r.end(); ++e)
      edge_box_[e] = vertex_box_[edges_[e][0]].merged(vertex_box_[edges_[e][1]]);
  };
  const auto triangle_boxes = [&](const tbb::blocked_range<size_t>& r) {
    for (size_t f = r.begin(); f < r.end(); ++f) {
      const Tri& t = slot_triangles_[f];
      triangle_box_[f] = vertex_box_[t[0]].merged(vertex_box_[t[1]]).merged(vertex_box_[t[2]]);
    }
  };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, edges_.size(), 4096), edge_boxes);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, slot_triangles_.size(), 4096), triangle_boxes);
  fit_boxes(triangle_box_, nodes_);
}

// One task's triangle pairs (from run_task), then the features each triangle owns. Triangles are
// named by slot (position in tree order); the result names them by index.
struct MeshBvh::Visit {
  const MeshBvh& bvh;
  const PairTest& vertex_face;
  const PairTest& edge_edge;
  FeaturePairs out;

  void vertex_against(int p, int f) {
    if (p < 0 || has_vertex(bvh.slot_triangles_[f], p) || !touch(bvh.vertex_box_[p], bvh.triangle_box_[f])) return;
    ++out.vertex_face_candidates;
    if (vertex_face(p, bvh.order_[f])) out.vertex_face.emplace_back(p, bvh.order_[f]);
  }

  void triangles(int f, int g) {
    if (!touch(bvh.triangle_box_[f], bvh.triangle_box_[g])) return;
    for (int p : bvh.owned_vertices_[f]) vertex_against(p, g);
    for (int p : bvh.owned_vertices_[g]) vertex_against(p, f);
    // Only edges whose boxes reach the other triangle can meet its edges.
    int near_f[3], near_g[3], nf = 0, ng = 0;
    for (int a : bvh.owned_edges_[f])
      if (a >= 0 && touch(bvh.edge_box_[a], bvh.triangle_box_[g])) near_f[nf++] = a;
    if (nf == 0) return;
    for (int b : bvh.owned_edges_[g])
      if (b >= 0 && touch(bvh.edge_box_[b], bvh.triangle_box_[f])) near_g[ng++] = b;
    for (int ia = 0; ia < nf; ++ia) {
      const int a = near_f[ia];
      const Edge& ea = bvh.edges_[a];
      for (int ib = 0; ib < ng; ++ib) {
        const int b = near_g[ib];
        const Edge& eb = bvh.edges_[b];
        if (shares_vertex(ea, eb) || !touch(bvh.edge_box_[a], bvh.edge_box_[b])) continue;
        ++out.edge_edge_candidates;
        if (edge_edge(std::min(a, b), std::max(a, b))) out.edge_edge.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  }
};

// The pairs with a dirty vertex, by one query per dirty vertex v with the box of the triangles around it: v's
// features (v itself, the triangles and the edges that hold it) against the features of each triangle found (the
// triangle itself, and the vertices and edges it owns, so each feature comes once). A pair is taken only in the
// query of its smallest dirty vertex: each once, and a few dirty vertices cost their own queries, not a traversal.
struct MeshBvh::VertexQuery {
  const MeshBvh& bvh;
  const PairTest& vertex_face;
  const PairTest& edge_edge;
  const std::vector<char>& dirty;
  FeaturePairs out;
  // The query vertex's triangles and edges with their boxes, side by side: every triangle found is tested against
  // all of them.
  struct Face {
    Tri t;
    Box3 box;
    int slot;
  };
  struct Side {
    Edge e;
    Box3 box;
    int index;
  };
  std::vector<Face> faces;
  std::vector<Side> sides;

  // Whether v is the smallest dirty vertex of the pair's four.
  bool is_first(int v, int a, int b, int c, int d) const {
    for (int u : {a, b, c, d})
      if (u < v && dirty[u]) return false;
    return true;
  }

  void run(int v, std::vector<int>& stack) {
    faces.clear();
    sides.clear();
    Box3 reach = bvh.vertex_box_[v];
    for (int k = bvh.vertex_slot_start_[v]; k < bvh.vertex_slot_start_[v + 1]; ++k) {
      const int f = bvh.vertex_slots_[k];
      faces.push_back({bvh.slot_triangles_[f], bvh.triangle_box_[f], f});
      reach.extend(bvh.triangle_box_[f]);
    }
    for (int k = bvh.vertex_edge_start_[v]; k < bvh.vertex_edge_start_[v + 1]; ++k) {
      const int a = bvh.vertex_edges_[k];
      sides.push_back({bvh.edges_[a], bvh.edge_box_[a], a});
    }
    stack.assign(1, 0);
    while (!stack.empty()) {
      const TreeNode& node = bvh.nodes_[stack.back()];
      stack.pop_back();
      if (!touch(node.box, reach)) continue;
      if (node.left >= 0) {
        stack.push_back(node.right);
        stack.push_back(node.left);
        continue;
      }
      for (int g = node.first; g < node.first + node.count; ++g)
        if (touch(bvh.triangle_box_[g], reach)) against(v, g, reach);
    }
  }

  void against(int v, int g, const Box3& reach) {
    const Tri& tg = bvh.slot_triangles_[g];
    const Box3& box_g = bvh.triangle_box_[g];
    if (touch(bvh.vertex_box_[v], box_g) && !has_vertex(tg, v) && is_first(v, v, tg[0], tg[1], tg[2])) {
      ++out.vertex_face_candidates;
      if (vertex_face(v, bvh.order_[g])) out.vertex_face.emplace_back(v, bvh.order_[g]);
    }
    for (int p : bvh.owned_vertices_[g]) {
      if (p < 0) continue;
      const Box3& box_p = bvh.vertex_box_[p];
      if (!touch(box_p, reach)) continue;
      for (const Face& f : faces) {
        if (!touch(box_p, f.box) || has_vertex(f.t, p) || !is_first(v, p, f.t[0], f.t[1], f.t[2])) continue;
        ++out.vertex_face_candidates;
        if (vertex_face(p, bvh.order_[f.slot])) out.vertex_face.emplace_back(p, bvh.order_[f.slot]);
      }
    }
    for (int b : bvh.owned_edges_[g]) {
      if (b < 0) continue;
      const Edge& eb = bvh.edges_[b];
      const Box3& box_b = bvh.edge_box_[b];
      if (!touch(box_b, reach)) continue;
      for (const Side& a : sides) {
        if (!touch(a.box, box_b) || shares_vertex(a.e, eb) || !is_first(v, a.e[0], a.e[1], eb[0], eb[1])) continue;
        ++out.edge_edge_candidates;
        const int lo = std::min(a.index, b), hi = std::max(a.index, b);
        if (edge_edge(lo, hi)) out.edge_edge.emplace_back(lo, hi);
      }
    }
  }
};

FeaturePairs MeshBvh::pairs(const PairTest& vertex_face, const PairTest& edge_edge,
                            const std::vector<char>* dirty) const {
  if (nodes_.empty()) return {};
  const auto merged = [](const auto& parts) {  // in the parts' fixed order: the same at any thread count
    FeaturePairs all;
    for (const auto& part : parts) {
      all.vertex_face.insert(all.vertex_face.end(), part.out.vertex_face.begin(), part.out.vertex_face.end());
      all.edge_edge.insert(all.edge_edge.end(), part.out.edge_edge.begin(), part.out.edge_edge.end());
      all.vertex_face_candidates += part.out.vertex_face_candidates;
      all.edge_edge_candidates += part.out.edge_edge_candidates;
    }
    return all;
  };
  if (dirty) {
    std::vector<int> queries;
    for (int v = 0; v < vertex_count(); ++v)
      if ((*dirty)[v]) queries.push_back(v);
    constexpr size_t kChunk = 4;  // queries per task, fixed
    std::vector<VertexQuery> runs((queries.size() + kChunk - 1) / kChunk,
                                  VertexQuery{*this, vertex_face, edge_edge, *dirty, {}, {}, {}});
    tbb::parallel_for(size_t(0), runs.size(), [&](size_t c) {
      std::vector<int> stack;
      for (size_t q = c * kChunk; q < std::min(queries.size(), (c + 1) * kChunk); ++q) runs[c].run(queries[q], stack);
    });
    return merged(runs);
  }
  const std::vector<std::pair<int, int>> tasks = traversal_tasks(nodes_);
  std::vector<Visit> visits(tasks.size(), Visit{*this, vertex_face, edge_edge, {}});
  tbb::parallel_for(size_t(0), tasks.size(), [&](size_t t) {
    run_task(
        nodes_, tasks[t], [](int, int) { return false; }, [&](int i, int j) { visits[t].triangles(i, j); });
  });
  return merged(visits);
}

}  // namespace weft::collide
