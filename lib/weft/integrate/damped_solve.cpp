#include "weft/integrate/damped_solve.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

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

// Runs body(i) over each colour group in turn (in reverse when asked), each group in parallel, and returns the
// sums of what it returns, deterministically: block order within a group, groups in sweep order.
template <int K, class F>
std::array<double, K> sweep_colors(const std::vector<std::vector<int>>& groups, bool is_reverse, F&& body) {
  std::array<double, K> total{};
  for (size_t c = 0; c < groups.size(); ++c) {
    const std::vector<int>& group = groups[is_reverse ? groups.size() - 1 - c : c];
    const std::array<double, K> sum = for_each_vertex_sum<K>(int(group.size()), [&](int k) { return body(group[k]); });
    for (int j = 0; j < K; ++j) total[j] += sum[j];
  }
  return total;
}

// The residual and verdict of a CG run that ended with r.z = rz, against b.z = b_sq and the target on sqrt(r.z).
void finish(double rz, double b_sq, double target, SolveReport& report) {
  report.relative_residual = b_sq > 0.0 ? std::sqrt(std::max(rz, 0.0) / b_sq) : 0.0;
  report.is_converged = std::sqrt(std::max(rz, 0.0)) <= target || b_sq == 0.0;
}

// Conjugate gradients on the free rows, preconditioned with symmetric Gauss-Seidel, from v_out; at most
// max_iterations.
SolveReport gauss_seidel_cg(const model::ClothSystem& s, const model::DampingMatrix& d, double h, double tolerance,
                            int max_iterations, SolveWorkspace& w, Vec3s& v_out) {
  const int n = s.vertex_count;
  SolveReport report;
  tbb::parallel_for(0, n, [&](int i) {
    w.inverse[i] = s.is_pinned[i] ? Mat3::Zero() : Mat3((s.mass[i] * Mat3::Identity() + h * d.diagonal(i)).inverse());
    w.r[i] = w.z[i] = w.p[i] = w.t[i] = w.u[i] = w.y[i] = w.c[i] = Vec3::Zero();
  });
  // Symmetric Gauss-Seidel, A = L + G + L^T with G the diagonal blocks and W = G + L, solved by conjugate
  // gradients on W^-1 A W^-T with the preconditioner G (Eisenstat 1981): the iterates of CG on A
  // preconditioned with W G^-1 W^T, at one product by L and one by L^T per iteration, about one by A.
  // r, z, p, u live in the transformed space; t = W^-T p is the search direction of v.
  const std::vector<std::vector<int>>& colors = d.colors();
  auto block = [&](int i, const Vec3& x) -> Vec3 { return s.mass[i] * x + h * (d.diagonal(i) * x); };  // G_i x
  // One forward sweep: the residual of the start on free rows, r = b - A v, then r^ = W^-1 r and, for the
  // tolerance, u = W^-1 b, so that r.M^-1.r = r^.G.r^ and b.M^-1.b = u.G.u.
  const auto [rz_start, b_sq] = sweep_colors<2>(colors, false, [&](int i) -> std::array<double, 2> {
    if (s.is_pinned[i]) return {0.0, 0.0};
    const Vec3 r = w.b[i] - (s.mass[i] * v_out[i] + h * d.row_times(i, v_out));
    w.r[i] = w.inverse[i] * (r - h * d.lower_times(i, w.r));
    w.u[i] = w.inverse[i] * (w.b[i] - h * d.lower_times(i, w.u));
    w.z[i] = block(i, w.r[i]);
    return {w.r[i].dot(w.z[i]), w.u[i].dot(block(i, w.u[i]))};
  });
  double rz = rz_start;
  double beta = 0.0;
  const double target = tolerance * std::sqrt(b_sq);
  while (std::sqrt(std::max(rz, 0.0)) > target && report.iterations < max_iterations) {
    // t = W^-T p in reverse colour order, with the direction update p = z + beta p fused in; y = h L^T t, so
    // that G t = p - y.
    sweep_colors<0>(colors, true, [&](int i) -> std::array<double, 0> {
      if (s.is_pinned[i]) return {};
      w.p[i] = w.z[i] + beta * w.p[i];
      w.y[i] = h * d.upper_times(i, w.t);
      w.t[i] = w.inverse[i] * (w.p[i] - w.y[i]);
      return {};
    });
    // q = W^-1 A W^-T p = t + u with u = W^-1 (p - G t) = W^-1 y, since A = W + W^T - G; c = G q = p - h L u.
    const double pq = sweep_colors<1>(colors, false, [&](int i) -> std::array<double, 1> {
      if (s.is_pinned[i]) return {0.0};
      const Vec3 lower = h * d.lower_times(i, w.u);
      w.u[i] = w.inverse[i] * (w.y[i] - lower);
      w.c[i] = w.p[i] - lower;
      return {w.p[i].dot(w.t[i] + w.u[i])};
    })[0];
    if (!(pq > 0.0)) break;  // a non-positive curvature: D lost definiteness (degenerate elements)
    const double alpha = rz / pq;
    // z = G r is updated alongside r, from c, instead of multiplied out again.
    const double rz_next = for_each_vertex_sum<1>(n, [&](int i) -> std::array<double, 1> {
      v_out[i] += alpha * w.t[i];
      w.r[i] -= alpha * (w.t[i] + w.u[i]);
      w.z[i] -= alpha * w.c[i];
      return {w.r[i].dot(w.z[i])};
    })[0];
    beta = rz_next / rz;
    rz = rz_next;
    ++report.iterations;
  }
  finish(rz, b_sq, target, report);
  return report;
}

// Conjugate gradients on the free rows from v_out, preconditioned with w.factor.
SolveReport factored_cg(const model::ClothSystem& s, const model::DampingMatrix& d, double h, double tolerance,
                        int max_iterations, SolveWorkspace& w, Vec3s& v_out) {
  const int n = s.vertex_count;
  SolveReport report;
  const auto times_a = [&](int i, const Vec3s& x) -> Vec3 { return s.mass[i] * x[i] + h * d.row_times(i, x); };
  tbb::parallel_for(0, n, [&](int i) { w.r[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(w.b[i] - times_a(i, v_out)); });
  w.factor.apply(s, w.b, w.u);
  const double b_sq = for_each_vertex_sum<1>(
      n, [&](int i) -> std::array<double, 1> { return {s.is_pinned[i] ? 0.0 : w.b[i].dot(w.u[i])}; })[0];
  w.factor.apply(s, w.r, w.z);
  double rz = for_each_vertex_sum<1>(n, [&](int i) -> std::array<double, 1> { return {w.r[i].dot(w.z[i])}; })[0];
  const double target = tolerance * std::sqrt(std::max(b_sq, 0.0));
  w.p = w.z;
  while (std::sqrt(std::max(rz, 0.0)) > target && report.iterations < max_iterations) {
    const double pq = for_each_vertex_sum<1>(n, [&](int i) -> std::array<double, 1> {
      w.c[i] = s.is_pinned[i] ? Vec3::Zero() : times_a(i, w.p);
      return {w.p[i].dot(w.c[i])};
    })[0];
    if (!(pq > 0.0)) break;
    const double alpha = rz / pq;
    tbb::parallel_for(0, n, [&](int i) {
      v_out[i] += alpha * w.p[i];
      w.r[i] -= alpha * w.c[i];
    });
    w.factor.apply(s, w.r, w.z);
    const double rz_next =
        for_each_vertex_sum<1>(n, [&](int i) -> std::array<double, 1> { return {w.r[i].dot(w.z[i])}; })[0];
    const double beta = rz_next / rz;
    rz = rz_next;
    tbb::parallel_for(0, n, [&](int i) { w.p[i] = w.z[i] + beta * w.p[i]; });
    ++report.iterations;
  }
  finish(rz, b_sq, target, report);
  return report;
}

}  // namespace

SolveReport damped_half_step(const model::ClothSystem& s, model::InternalForces& forces, double h, const Vec3s& v_in,
                             const Vec3s& f_explicit, const Vec3& gravity, const Vec3s& pinned_velocity,
                             double tolerance, int max_iterations, SolveWorkspace& w, Vec3s& warm_start, Vec3s& v_out) {
  const int n = s.vertex_count;
  for (Vec3s* v : {&w.b, &w.r, &w.z, &w.p, &w.t, &w.u, &w.y, &w.c, &v_out}) v->resize(n);
  w.inverse.resize(n);
  const bool is_warm = int(warm_start.size()) == n;
  // Start from the explicit update (exact when damping is zero) plus the last solve's damping correction.
  // Pinned rows stay zero in every solver vector, so they drop out of the sweeps below.
  const model::DampingMatrix& d = forces.damping_matrix();
  const auto start = [&] {
    tbb::parallel_for(0, n, [&](int i) {
      w.b[i] = s.mass[i] * v_in[i] + h * (f_explicit[i] + s.mass[i] * gravity);
      v_out[i] =
          s.is_pinned[i] ? pinned_velocity[i] : Vec3(w.b[i] / s.mass[i] + (is_warm ? warm_start[i] : Vec3::Zero()));
    });
  };
  start();
  SolveReport report;
  if (!w.is_factored_mode) {
    report = gauss_seidel_cg(s, d, h, tolerance, max_iterations, w, v_out);
    // Too stiff for Gauss-Seidel: factor, for the rest of the frame, where that costs less than the iterations.
    if (!report.is_converged && w.factor.is_affordable(s, d, h, max_iterations)) {
      w.is_factored_mode = true;
      start();
    }
  }
  if (w.is_factored_mode) {
    const int gauss_seidel_iterations = report.iterations;
    const auto factor = [&] {
      w.factor.factor(s, d, h);
      ++report.factorizations;
    };
    if (!w.factor.is_factored()) factor();
    const bool is_fresh = report.factorizations > 0;
    report.iterations = gauss_seidel_iterations;
    const auto solve = [&] {
      const SolveReport r = factored_cg(s, d, h, tolerance, max_iterations, w, v_out);
      report.iterations += r.iterations;
      report.relative_residual = r.relative_residual;
      report.is_converged = r.is_converged;
      return r.iterations;
    };
    if (w.factor.is_factored()) {
      const int iterations = solve();
      // A factor of older steps that no longer helps: refactor now, or before the next solve.
      if (!report.is_converged && !is_fresh) {
        start();
        factor();
        solve();
      } else if (iterations > kFactorIterations) {
        w.factor.forget();
      }
    }
  }
  warm_start.resize(n);
  tbb::parallel_for(
      0, n, [&](int i) { warm_start[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(v_out[i] - w.b[i] / s.mass[i]); });
  return report;
}

}  // namespace weft::integrate
