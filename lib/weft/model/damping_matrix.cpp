#include "weft/model/damping_matrix.hpp"

#include <algorithm>
#include <tbb/parallel_for.h>

namespace weft::model {
namespace {

// K_ab (N/m) with D_ab = A tau F K_ab F^T: the membrane stress of a unit strain rate pattern g_b, seen
// through g_a (derivation in membrane.hpp, membrane_damping_diagonal).
Mat2 corner_stiffness(const TriangleRest& t, const Vec2& ga, const Vec2& gb) {
  Mat2 k;
  k << t.k_stretch * ga.x() * gb.x() + t.k_shear * ga.y() * gb.y(), t.k_shear * ga.y() * gb.x(),
      t.k_shear * ga.x() * gb.y(), t.k_shear * ga.x() * gb.x() + t.k_stretch * ga.y() * gb.y();
  return k;
}

}  // namespace

DampingMatrix::DampingMatrix(const ClothSystem& s) : system_(s) {
  const int n = s.vertex_count;
  std::vector<std::vector<int>> neighbours(n);
  for (int i = 0; i < n; ++i) neighbours[i].push_back(i);
  for (const Edge& e : s.edges) {
    neighbours[e.a].push_back(e.b);
    neighbours[e.b].push_back(e.a);
  }
  row_start_.assign(n + 1, 0);
  diagonal_.resize(n);
  for (int i = 0; i < n; ++i) {
    std::sort(neighbours[i].begin(), neighbours[i].end());
    row_start_[i + 1] = row_start_[i] + int(neighbours[i].size());
    for (int j : neighbours[i]) {
      if (j == i) diagonal_[i] = int(column_.size());
      column_.push_back(j);
    }
  }
  auto block_of = [&](int i, int j) {
    const auto first = column_.begin() + row_start_[i], last = column_.begin() + row_start_[i + 1];
    return int(std::lower_bound(first, last, j) - column_.begin());
  };
  // Every (triangle, a, b) lands in exactly one block; list them per block, in triangle order.
  std::vector<std::vector<Contribution>> per_block(column_.size());
  for (int t = 0; t < int(s.triangles.size()); ++t)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) per_block[block_of(s.triangles[t][a], s.triangles[t][b])].push_back({t, a, b});
  contribution_start_.assign(column_.size() + 1, 0);
  for (size_t k = 0; k < per_block.size(); ++k) {
    contribution_start_[k + 1] = contribution_start_[k] + int(per_block[k].size());
    contributions_.insert(contributions_.end(), per_block[k].begin(), per_block[k].end());
  }
  blocks_.assign(column_.size(), Mat3::Zero());
}

void DampingMatrix::assemble(const std::vector<Mat32>& deformation) {
  const ClothSystem& s = system_;
  // F K F^T = sum_pq K_pq F_p F_q^T: the outer products once per triangle, then 4 scaled sums per block.
  outer_.resize(deformation.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, deformation.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t != r.end(); ++t) {
      const Vec3 f1 = deformation[t].col(0), f2 = deformation[t].col(1);
      const double scale = s.tri_rest[t].area * s.tri_rest[t].damping;
      outer_[t] = {scale * f1 * f1.transpose(), scale * f2 * f2.transpose(), scale * f1 * f2.transpose()};
    }
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks_.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k) {
      Mat3 sum = Mat3::Zero();
      for (int c = contribution_start_[k]; c < contribution_start_[k + 1]; ++c) {
        const Contribution& q = contributions_[c];
        const TriangleRest& t = s.tri_rest[q.triangle];
        const Vec2 g1 = t.dm_inv.row(0).transpose(), g2 = t.dm_inv.row(1).transpose();
        const Vec2 g[3] = {-(g1 + g2), g1, g2};
        const Mat2 k = corner_stiffness(t, g[q.a], g[q.b]);
        const std::array<Mat3, 3>& o = outer_[q.triangle];
        sum.noalias() += k(0, 0) * o[0] + k(1, 1) * o[1] + k(0, 1) * o[2] + k(1, 0) * o[2].transpose();
      }
      blocks_[k] = sum;
    }
  });
}

void DampingMatrix::multiply(const Vec3s& v, Vec3s& out) const {
  out.resize(v.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, system_.vertex_count, 256), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) out[i] = row_times(i, v);
  });
}

}  // namespace weft::model
