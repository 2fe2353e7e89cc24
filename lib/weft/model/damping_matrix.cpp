#include "weft/model/damping_matrix.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "weft/core/check.hpp"

namespace weft::model {
namespace {

// K_ab (N/m) with D_ab = A tau F K_ab F^T: the membrane stress of a unit strain rate pattern g_b, seen
// through g_a: with F-dot = v_b g_b^T in membrane_damping_forces (membrane.hpp), f_a = -A tau F K_ab F^T v_b.
Mat2 corner_stiffness(const TriangleRest& t, const Vec2& ga, const Vec2& gb) {
  Mat2 k;
  k << t.k_stretch * ga.x() * gb.x() + t.k_shear * ga.y() * gb.y(), t.k_shear * ga.y() * gb.x(),
      t.k_shear * ga.x() * gb.y(), t.k_shear * ga.x() * gb.x() + t.k_stretch * ga.y() * gb.y();
  return k;
}

// Compresses per-owner lists into start offsets and one flat array.
template <class T>
void flatten(const std::vector<std::vector<T>>& lists, std::vector<int>& start, std::vector<T>& flat) {
  start.assign(lists.size() + 1, 0);
  for (size_t k = 0; k < lists.size(); ++k) {
    start[k + 1] = start[k] + int(lists[k].size());
    flat.insert(flat.end(), lists[k].begin(), lists[k].end());
  }
}

}  // namespace

DampingMatrix::DampingMatrix(const ClothSystem& s, bool has_hinges) : system_(s) {
  const int n = s.vertex_count;
  std::vector<std::vector<Neighbour>> rows(n);
  std::map<std::pair<int, int>, int> edge_of;  // links: the edges, then wing-tip pairs no edge joins
  std::vector<std::pair<int, int>> links;
  const auto link = [&](int a, int b, bool is_edge) {
    if (!is_edge && (edge_of.count({a, b}) || edge_of.count({b, a}))) return;
    const int e = int(links.size());
    links.push_back({a, b});
    rows[a].push_back({b, e, true});
    rows[b].push_back({a, e, false});
    edge_of[{a, b}] = e;
  };
  for (const Edge& e : s.edges) link(e.a, e.b, true);
  if (has_hinges)
    for (const Hinge& h : s.hinges) link(h.v[0], h.v[1], false);
  // Greedy colouring in vertex order: deterministic, three colours on a regular triangle grid.
  std::vector<int> color(n, -1);
  for (int i = 0; i < n; ++i) {
    std::vector<char> is_taken(colors_.size() + 1, 0);
    for (const Neighbour& q : rows[i])
      if (color[q.vertex] >= 0) is_taken[color[q.vertex]] = 1;
    color[i] = int(std::find(is_taken.begin(), is_taken.end(), 0) - is_taken.begin());
    if (color[i] == int(colors_.size())) colors_.emplace_back();
    colors_[color[i]].push_back(i);
  }
  row_split_.resize(n);
  for (int i = 0; i < n; ++i) {
    std::sort(rows[i].begin(), rows[i].end(), [&](const Neighbour& x, const Neighbour& y) {
      return std::make_pair(color[x.vertex], x.vertex) < std::make_pair(color[y.vertex], y.vertex);
    });
    row_split_[i] = int(
        std::count_if(rows[i].begin(), rows[i].end(), [&](const Neighbour& q) { return color[q.vertex] < color[i]; }));
  }
  flatten(rows, row_start_, row_);
  for (int i = 0; i < n; ++i) row_split_[i] += row_start_[i];

  // Each element's corner pairs (a, b), sorted to the block they add to and flattened: the vertex's diagonal block
  // when both corners are that vertex, else the link joining them ((vb, va) is its transpose).
  const auto split = [&](int elements, int corners, const auto& vertex_of, std::vector<int>& diagonal_start,
                         std::vector<Term>& diagonal, std::vector<int>& link_start, std::vector<Term>& link) {
    std::vector<std::vector<Term>> on_diagonal(n), on_link(links.size());
    for (int e = 0; e < elements; ++e)
      for (int a = 0; a < corners; ++a)
        for (int b = 0; b < corners; ++b) {
          const int va = vertex_of(e, a), vb = vertex_of(e, b);
          if (va == vb)
            on_diagonal[va].push_back({e, a, b});
          else if (auto it = edge_of.find({va, vb}); it != edge_of.end())
            on_link[it->second].push_back({e, a, b});
        }
    flatten(on_diagonal, diagonal_start, diagonal);
    flatten(on_link, link_start, link);
  };
  split(
      int(s.triangles.size()), 3, [&](int t, int a) { return s.triangles[t][a]; }, diagonal_terms_start_,
      diagonal_terms_, edge_terms_start_, edge_terms_);
  if (has_hinges)
    split(
        int(s.hinges.size()), 4, [&](int h, int a) { return s.hinges[h].v[a]; }, diagonal_hinge_start_,
        diagonal_hinge_terms_, link_hinge_start_, link_hinge_terms_);
  diagonal_.assign(n, Mat3::Zero());
  edge_block_.assign(links.size(), Mat3::Zero());
}

void DampingMatrix::assemble(const std::vector<Mat32>& deformation, double stiffness_time,
                             const std::vector<HingeModes>* hinges) {
  const ClothSystem& s = system_;
  WEFT_CHECK(hinges == nullptr || !diagonal_hinge_start_.empty());
  // Hinge weight d + h c cos(theta/2) / 2: the damping of seed equation 3.20, and h times the Gauss-Newton part
  // c (d sin(theta/2) / d theta) u u^T of the stiffness of 3.19 (the curvature term c sin u' is left out: it is
  // indefinite, and small while hinges bend little in a step).
  auto sum_hinges = [&](const std::vector<int>& start, const std::vector<Term>& terms, size_t k) {
    Mat3 sum = Mat3::Zero();
    if (hinges == nullptr) return sum;
    for (int c = start[k]; c < start[k + 1]; ++c) {
      const Term& q = terms[c];
      const HingeModes& m = (*hinges)[q.element];
      if (m.is_degenerate) continue;
      const Hinge& h = s.hinges[q.element];
      const double cos_half = std::sqrt(std::max(0.0, 1.0 - m.sin_half * m.sin_half));
      sum.noalias() += (h.damping + stiffness_time * 0.5 * h.stiffness * cos_half) * (m.u[q.a] * m.u[q.b].transpose());
    }
    return sum;
  };
  auto sum_terms = [&](const std::vector<int>& start, const std::vector<Term>& terms, size_t k) {
    Mat3 sum = Mat3::Zero();
    for (int c = start[k]; c < start[k + 1]; ++c) {
      const Term& q = terms[c];
      const TriangleRest& t = s.tri_rest[q.element];
      const Vec2 g1 = t.dm_inv.row(0).transpose(), g2 = t.dm_inv.row(1).transpose();
      const Vec2 g[3] = {-(g1 + g2), g1, g2};
      const Mat32& f = deformation[q.element];
      const Mat32 fk = (t.area * (t.damping + stiffness_time)) * (f * corner_stiffness(t, g[q.a], g[q.b]));
      sum.noalias() += fk * f.transpose();
    }
    return sum;
  };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, diagonal_.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k)
      diagonal_[k] = sum_terms(diagonal_terms_start_, diagonal_terms_, k) +
                     sum_hinges(diagonal_hinge_start_, diagonal_hinge_terms_, k);
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, edge_block_.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k)
      edge_block_[k] =
          sum_terms(edge_terms_start_, edge_terms_, k) + sum_hinges(link_hinge_start_, link_hinge_terms_, k);
  });
}

void DampingMatrix::multiply(const Vec3s& v, Vec3s& out) const {
  out.resize(v.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, system_.vertex_count, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) out[i] = row_times(i, v);
  });
}

}  // namespace weft::model
