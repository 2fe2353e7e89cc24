#include "weft/proximity/mesh_bvh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cstdint>

namespace weft::proximity {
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
  // Ownership: the first triangle (in slot order) that holds a vertex or an edge owns it. Vertices and edges are
  // stored (ranked) in the order of their owners, so the features a triangle owns sit next to it in memory and a
  // traversal reads them in order.
  const auto edge_index = [&](int a, int b) {
    const Edge e{std::min(a, b), std::max(a, b)};
    const auto it = std::lower_bound(edges_.begin(), edges_.end(), e, [](const Edge& p, const Edge& q) {
      return p[1] != q[1] ? p[1] < q[1] : p[0] < q[0];
    });
    return static_cast<int>(it - edges_.begin());
  };
  const int vertex_count = static_cast<int>(x.size());
  vertex_rank_.assign(vertex_count, -1);
  std::vector<int> edge_rank(edges_.size(), -1);  // per edge index, while ranking
  owned_vertex_start_.assign(1, 0);
  owned_edge_start_.assign(1, 0);
  for (int k = 0; k < n; ++k) {
    const Tri& t = slot_triangles_[k];
    for (int c = 0; c < 3; ++c) {
      if (vertex_rank_[t[c]] < 0) {
        vertex_rank_[t[c]] = static_cast<int>(vertex_at_.size());
        vertex_at_.push_back(t[c]);
      }
      const int e = edge_index(t[c], t[(c + 1) % 3]);
      if (edge_rank[e] < 0) {
        edge_rank[e] = static_cast<int>(edge_at_.size());
        edge_at_.push_back(e);
      }
    }
    owned_vertex_start_.push_back(static_cast<int>(vertex_at_.size()));
    owned_edge_start_.push_back(static_cast<int>(edge_at_.size()));
  }
  for (int v = 0; v < vertex_count; ++v)  // in no triangle: stored, never tested
    if (vertex_rank_[v] < 0) {
      vertex_rank_[v] = static_cast<int>(vertex_at_.size());
      vertex_at_.push_back(v);
    }
  for (int e : edge_at_) {
    ranked_edges_.push_back(edges_[e]);
    edge_end_ranks_.push_back({vertex_rank_[edges_[e][0]], vertex_rank_[edges_[e][1]]});
  }
  for (const Tri& t : slot_triangles_)
    slot_corner_ranks_.push_back({vertex_rank_[t[0]], vertex_rank_[t[1]], vertex_rank_[t[2]]});
  incidence(ranked_edges_, vertex_count, vertex_edge_start_, vertex_edge_ranks_);
  incidence(slot_triangles_, vertex_count, vertex_slot_start_, vertex_slots_);
  vertex_box_.resize(x.size());
  edge_box_.resize(edges_.size());
  triangle_box_.resize(n);
  refit(x, 0.0);
}

void MeshBvh::refit(const Vec3s& x, double pad) {
  for (size_t v = 0; v < x.size(); ++v) vertex_box_[vertex_rank_[v]] = Box3(x[v].array() - pad, x[v].array() + pad);
  refit_nodes();
}

void MeshBvh::refit(const Vec3s& x0, const Vec3s& x1, double pad) {
  for (size_t v = 0; v < x0.size(); ++v)
    vertex_box_[vertex_rank_[v]] = Box3(x0[v].cwiseMin(x1[v]).array() - pad, x0[v].cwiseMax(x1[v]).array() + pad);
  refit_nodes();
}

void MeshBvh::refit(const std::vector<Box3>& vertex_boxes) {
  for (size_t v = 0; v < vertex_boxes.size(); ++v) vertex_box_[vertex_rank_[v]] = vertex_boxes[v];
  refit_nodes();
}

void MeshBvh::refit(const std::vector<int>& vertices, const std::vector<Box3>& boxes) {
  for (size_t k = 0; k < vertices.size(); ++k) vertex_box_[vertex_rank_[vertices[k]]] = boxes[k];
  // Edges on one side, triangles and nodes on the other, side by side: each fit is a few scattered reads, which two
  // cores' caches serve faster than one. An edge or triangle of two moved vertices is fit twice, to the same box.
  tbb::parallel_invoke(
      [&] {
        for (int v : vertices)
          for (int k = vertex_edge_start_[v]; k < vertex_edge_start_[v + 1]; ++k) edge_fit(vertex_edge_ranks_[k]);
      },
      [&] {
        std::vector<char> changed(slot_triangles_.size(), 0);
        for (int v : vertices)
          for (int k = vertex_slot_start_[v]; k < vertex_slot_start_[v + 1]; ++k) {
            triangle_fit(vertex_slots_[k]);
            changed[vertex_slots_[k]] = 1;
          }
        fit_boxes(triangle_box_, changed, nodes_);
      });
}

void MeshBvh::edge_fit(int rank) {
  edge_box_[rank] = vertex_box_[edge_end_ranks_[rank][0]].merged(vertex_box_[edge_end_ranks_[rank][1]]);
}

void MeshBvh::triangle_fit(int slot) {
  const std::array<int, 3>& c = slot_corner_ranks_[slot];
  triangle_box_[slot] = vertex_box_[c[0]].merged(vertex_box_[c[1]]).merged(vertex_box_[c[2]]);
}

void MeshBvh::refit_nodes() {
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(edges_.size()), 4096),
                    [&](const tbb::blocked_range<int>& r) {
                      for (int e = r.begin(); e < r.end(); ++e) edge_fit(e);
                    });
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(slot_triangles_.size()), 4096),
                    [&](const tbb::blocked_range<int>& r) {
                      for (int f = r.begin(); f < r.end(); ++f) triangle_fit(f);
                    });
  fit_boxes(triangle_box_, nodes_);
}

// One task's triangle pairs (from run_task), then the features each triangle owns. Triangles are
// named by slot (position in tree order); the result names them by index.
struct MeshBvh::Visit {
  const MeshBvh& bvh;
  const PairTest& vertex_face;
  const PairTest& edge_edge;
  FeaturePairs out;

  void vertex_against(int rank, int f) {  // the vertex of that rank against triangle f
    const int p = bvh.vertex_at_[rank];
    if (has_vertex(bvh.slot_triangles_[f], p) || !touch(bvh.vertex_box_[rank], bvh.triangle_box_[f])) return;
    ++out.vertex_face_candidates;
    if (vertex_face(p, bvh.order_[f])) out.vertex_face.emplace_back(p, bvh.order_[f]);
  }

  void triangles(int f, int g) {  // two triangles whose boxes overlap
    for (int r = bvh.owned_vertex_start_[f]; r < bvh.owned_vertex_start_[f + 1]; ++r) vertex_against(r, g);
    for (int r = bvh.owned_vertex_start_[g]; r < bvh.owned_vertex_start_[g + 1]; ++r) vertex_against(r, f);
    // Only edges whose boxes reach the other triangle can meet its edges (edges by rank).
    int near_f[3], near_g[3], nf = 0, ng = 0;
    for (int a = bvh.owned_edge_start_[f]; a < bvh.owned_edge_start_[f + 1]; ++a)
      if (touch(bvh.edge_box_[a], bvh.triangle_box_[g])) near_f[nf++] = a;
    if (nf == 0) return;
    for (int b = bvh.owned_edge_start_[g]; b < bvh.owned_edge_start_[g + 1]; ++b)
      if (touch(bvh.edge_box_[b], bvh.triangle_box_[f])) near_g[ng++] = b;
    for (int ia = 0; ia < nf; ++ia) {
      const int ra = near_f[ia];
      const Edge& ea = bvh.ranked_edges_[ra];
      for (int ib = 0; ib < ng; ++ib) {
        const int rb = near_g[ib];
        if (shares_vertex(ea, bvh.ranked_edges_[rb]) || !touch(bvh.edge_box_[ra], bvh.edge_box_[rb])) continue;
        ++out.edge_edge_candidates;
        const int a = bvh.edge_at_[ra], b = bvh.edge_at_[rb];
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
  Box3 box_v;  ///< the query vertex's

  // Whether v is the smallest dirty vertex of the pair's four.
  bool is_first(int v, int a, int b, int c, int d) const {
    for (int u : {a, b, c, d})
      if (u < v && dirty[u]) return false;
    return true;
  }

  void run(int v, std::vector<int>& stack) {
    faces.clear();
    sides.clear();
    box_v = bvh.vertex_box_[bvh.vertex_rank_[v]];
    Box3 reach = box_v;
    // A triangle or an edge with a smaller dirty vertex than v takes its pairs in that vertex's query, so is left out
    // of v's, and out of the box the query searches.
    const auto taken_before = [&](int u) { return u < v && dirty[u]; };
    for (int k = bvh.vertex_slot_start_[v]; k < bvh.vertex_slot_start_[v + 1]; ++k) {
      const int f = bvh.vertex_slots_[k];
      const Tri& t = bvh.slot_triangles_[f];
      if (taken_before(t[0]) || taken_before(t[1]) || taken_before(t[2])) continue;
      faces.push_back({t, bvh.triangle_box_[f], f});
      reach.extend(bvh.triangle_box_[f]);
    }
    for (int k = bvh.vertex_edge_start_[v]; k < bvh.vertex_edge_start_[v + 1]; ++k) {
      const int r = bvh.vertex_edge_ranks_[k];
      const Edge& e = bvh.ranked_edges_[r];
      if (taken_before(e[0]) || taken_before(e[1])) continue;
      sides.push_back({e, bvh.edge_box_[r], bvh.edge_at_[r]});
      reach.extend(sides.back().box);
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
      static_assert(kLeafSize <= 64, "a leaf's tests fill one word");
      uint64_t bits = 0;  // as in each_touching
      for (int k = 0; k < node.count; ++k) bits |= uint64_t(touch(bvh.triangle_box_[node.first + k], reach)) << k;
      for (; bits != 0; bits &= bits - 1) against(v, node.first + __builtin_ctzll(bits), reach);
    }
  }

  void against(int v, int g, const Box3& reach) {
    const Tri& tg = bvh.slot_triangles_[g];
    const Box3& box_g = bvh.triangle_box_[g];
    if (touch(box_v, box_g) && !has_vertex(tg, v) && is_first(v, v, tg[0], tg[1], tg[2])) {
      ++out.vertex_face_candidates;
      if (vertex_face(v, bvh.order_[g])) out.vertex_face.emplace_back(v, bvh.order_[g]);
    }
    for (int r = bvh.owned_vertex_start_[g]; r < bvh.owned_vertex_start_[g + 1]; ++r) {
      const Box3& box_p = bvh.vertex_box_[r];
      if (!touch(box_p, reach)) continue;
      const int p = bvh.vertex_at_[r];
      each_touching(faces, box_p, [&](const Face& f) {
        if (has_vertex(f.t, p) || !is_first(v, p, f.t[0], f.t[1], f.t[2])) return;
        ++out.vertex_face_candidates;
        if (vertex_face(p, bvh.order_[f.slot])) out.vertex_face.emplace_back(p, bvh.order_[f.slot]);
      });
    }
    for (int r = bvh.owned_edge_start_[g]; r < bvh.owned_edge_start_[g + 1]; ++r) {
      const Box3& box_b = bvh.edge_box_[r];
      if (!touch(box_b, reach)) continue;
      const Edge& eb = bvh.ranked_edges_[r];
      const int b = bvh.edge_at_[r];
      each_touching(sides, box_b, [&](const Side& a) {
        if (shares_vertex(a.e, eb) || !is_first(v, a.e[0], a.e[1], eb[0], eb[1])) return;
        ++out.edge_edge_candidates;
        const int lo = std::min(a.index, b), hi = std::max(a.index, b);
        if (edge_edge(lo, hi)) out.edge_edge.emplace_back(lo, hi);
      });
    }
  }

  // Calls visit(item) for each of `items` whose box touches `box`, in order. The tests go first, into bits, without
  // a branch each: which of a vertex's few triangles or edges a box touches is hard to predict.
  template <class Items, class Visit>
  static void each_touching(const Items& items, const Box3& box, const Visit& visit) {
    for (size_t base = 0; base < items.size(); base += 64) {
      const size_t end = std::min(items.size(), base + 64);
      uint64_t bits = 0;
      for (size_t i = base; i < end; ++i) bits |= uint64_t(touch(items[i].box, box)) << (i - base);
      for (; bits != 0; bits &= bits - 1) visit(items[base + __builtin_ctzll(bits)]);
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
                                  VertexQuery{*this, vertex_face, edge_edge, *dirty, {}, {}, {}, {}});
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
        nodes_, tasks[t], [&](int i) -> const Box3& { return triangle_box_[i]; },
        [&](int i, int j) { visits[t].triangles(i, j); });
  });
  return merged(visits);
}

}  // namespace weft::proximity
