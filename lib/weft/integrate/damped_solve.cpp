#include "weft/integrate/damped_solve.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tbb/parallel_for.h>

namespace weft::integrate {
namespace {

// Fixed blocks, summed in block order: the same result whatever the number of threads.
constexpr int kBlock = 512;

// Runs body(i) for every vertex and returns the sums of the K values it returns, deterministically.
template <int K, class F>
std::array<double, K> for_each_vertex_sum(int n, F&& body) {
  const int blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::array<double, K>> partial(blocks);
  tbb::parallel_for(0, blocks, [&](int k) {
    std::array<double, K> sum{};
    for (int i = k * kBlock; i < std::min(n, (k + 1) * kBlock); ++i) {
      const std::array<double, K> value = body(i);
      for (int j = 0; j < K; ++j) sum[j] += value[j];
    }
    partial[k] = sum;
  });
  std::array<double, K> total{};
  for (const auto& p : partial)
    for (int j = 0; j < K; ++j) total[j] += p[j];
  return total;
}

// Greedy vertex colouring in index order: deterministic.
std::vector<std::vector<int>> vertex_colors(const model::ClothSystem& s) {
  std::vector<std::vector<int>> adjacent(s.vertex_count);
  for (const model::Edge& e : s.edges) {
    adjacent[e.a].push_back(e.b);
    adjacent[e.b].push_back(e.a);
  }
  std::vector<int> color(s.vertex_count, -1);
  std::vector<std::vector<int>> groups;
  for (int i = 0; i < s.vertex_count; ++i) {
    std::vector<char> is_taken(groups.size() + 1, 0);
    for (int j : adjacent[i])
      if (color[j] >= 0) is_taken[color[j]] = 1;
    int c = 0;
    while (is_taken[c]) ++c;
    if (c == int(groups.size())) groups.emplace_back();
    groups[c].push_back(i);
    color[i] = c;
  }
  return groups;
}

}  // namespace

SolveReport damped_half_step(const model::ClothSystem& s, model::InternalForces& forces, double h,
                             const Vec3s& v_in, const Vec3s& f_explicit, const Vec3& gravity,
                             const Vec3s& pinned_velocity, double tolerance, int max_iterations,
                             SolveWorkspace& w, Vec3s& warm_start, Vec3s& v_out) {
  const int n = s.vertex_count;
  SolveReport report;
  for (Vec3s* v : {&w.b, &w.r, &w.z, &w.p, &w.q, &v_out}) v->resize(n);
  const bool is_warm = int(warm_start.size()) == n;
  // Start from the explicit update (exact when damping is zero) plus the last solve's damping correction.
  tbb::parallel_for(0, n, [&](int i) {
    w.b[i] = s.mass[i] * v_in[i] + h * (f_explicit[i] + s.mass[i] * gravity);
    v_out[i] = s.is_pinned[i] ? pinned_velocity[i]
                              : Vec3(w.b[i] / s.mass[i] + (is_warm ? warm_start[i] : Vec3::Zero()));
  });
  // Block Jacobi: the 3x3 diagonal blocks of M + h D, inverted once per solve.
  const model::DampingMatrix& d = forces.damping_matrix();
  w.inverse.resize(n);
  tbb::parallel_for(0, n, [&](int i) {
    w.inverse[i] = s.is_pinned[i] ? Mat3::Zero() : Mat3((s.mass[i] * Mat3::Identity() + h * d.diagonal(i)).inverse());
  });
  if (w.colors.empty()) w.colors = vertex_colors(s);
  // Symmetric multi-colour block Gauss-Seidel on M + h D: z = M_sgs^-1 r.
  auto precondition = [&](Vec3s& z, const Vec3s& r) {
    tbb::parallel_for(0, n, [&](int i) { z[i] = Vec3::Zero(); });
    auto relax = [&](int i) {
      if (s.is_pinned[i]) return;
      const Vec3 off = h * (d.row_times(i, z) - d.diagonal(i) * z[i]);
      z[i] = w.inverse[i] * (r[i] - off);
    };
    for (const auto& group : w.colors)
      tbb::parallel_for(0, int(group.size()), [&](int k) { relax(group[k]); });
    for (int c = int(w.colors.size()) - 2; c >= 0; --c)
      tbb::parallel_for(0, int(w.colors[c].size()), [&](int k) { relax(w.colors[c][k]); });
  };
  // Residual of the start, r = b - (M + h D) v on free rows.
  for_each_vertex_sum<2>(n, [&](int i) -> std::array<double, 2> {
    if (s.is_pinned[i]) {
      w.r[i] = w.z[i] = w.p[i] = Vec3::Zero();
      return {0.0, 0.0};
    }
    w.r[i] = w.b[i] - (s.mass[i] * v_out[i] + h * d.row_times(i, v_out));
    return {0.0, 0.0};
  });
  precondition(w.z, w.r);
  precondition(w.q, w.b);
  const auto [rz_start, b_sq] = for_each_vertex_sum<2>(n, [&](int i) -> std::array<double, 2> {
    w.p[i] = w.z[i];
    return {w.r[i].dot(w.z[i]), w.b[i].dot(w.q[i])};
  });
  double rz = rz_start;
  const double target = tolerance * std::sqrt(b_sq);
  while (std::sqrt(std::max(rz, 0.0)) > target && report.iterations < max_iterations) {
    const double pq = for_each_vertex_sum<1>(n, [&](int i) -> std::array<double, 1> {
      w.q[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(s.mass[i] * w.p[i] + h * d.row_times(i, w.p));
      return {w.p[i].dot(w.q[i])};
    })[0];
    if (!(pq > 0.0)) break;  // a non-positive curvature: D lost definiteness (degenerate elements)
    const double alpha = rz / pq;
    const double rz_next = for_each_vertex_sum<1>(n, [&](int i) -> std::array<double, 1> {
      v_out[i] += alpha * w.p[i];
      w.r[i] -= alpha * w.q[i];
      return {0.0};
    })[0];
    (void)rz_next;
    precondition(w.z, w.r);
    const double rz_next2 = for_each_vertex_sum<1>(n, [&](int i) -> std::array<double, 1> { return {w.r[i].dot(w.z[i])}; })[0];
    const double beta = rz_next2 / rz;
    rz = rz_next2;
    tbb::parallel_for(0, n, [&](int i) { w.p[i] = w.z[i] + beta * w.p[i]; });
    ++report.iterations;
  }
  report.relative_residual = b_sq > 0.0 ? std::sqrt(std::max(rz, 0.0) / b_sq) : 0.0;
  report.is_converged = std::sqrt(std::max(rz, 0.0)) <= target || b_sq == 0.0;
  warm_start.resize(n);
  tbb::parallel_for(0, n, [&](int i) {
    warm_start[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(v_out[i] - w.b[i] / s.mass[i]);
  });
  return report;
}

}  // namespace weft::integrate
