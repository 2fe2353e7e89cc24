#include "weft/integrate/damped_solve.hpp"

#include <algorithm>
#include <cmath>
#include <tbb/parallel_for.h>

namespace weft::integrate {
namespace {

// Fixed blocks, summed in block order: the same result whatever the number of threads.
constexpr int kBlock = 1024;

template <class F>
void for_each_vertex(int n, F&& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, n, kBlock), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) body(i);
  });
}

double dot(const Vec3s& a, const Vec3s& b) {
  const int n = int(a.size()), blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(blocks, 0.0);
  tbb::parallel_for(0, blocks, [&](int k) {
    double sum = 0.0;
    for (int i = k * kBlock; i < std::min(n, (k + 1) * kBlock); ++i) sum += a[i].dot(b[i]);
    partial[k] = sum;
  });
  double sum = 0.0;
  for (double p : partial) sum += p;
  return sum;
}

}  // namespace

SolveReport damped_half_step(const model::ClothSystem& s, model::InternalForces& forces, double h,
                             const Vec3s& v_in, const Vec3s& f_elastic, const Vec3& gravity,
                             const Vec3s& pinned_velocity, double tolerance, int max_iterations, Vec3s& v_out) {
  const int n = s.vertex_count;
  SolveReport report;
  Vec3s b(n), r(n), z(n), p(n), q(n), damp;
  // Start from the explicit update: exact when damping is zero.
  v_out.resize(n);
  for (int i = 0; i < n; ++i) {
    b[i] = s.mass[i] * v_in[i] + h * (f_elastic[i] + s.mass[i] * gravity);
    v_out[i] = s.is_pinned[i] ? pinned_velocity[i] : Vec3(b[i] / s.mass[i]);
  }
  auto apply = [&](const Vec3s& x, Vec3s& out) {  // out = (M + h D) x on free rows, 0 on pinned rows
    forces.damping(x, damp);
    for_each_vertex(n, [&](int i) { out[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(s.mass[i] * x[i] - h * damp[i]); });
  };
  apply(v_out, q);
  double b_norm = 0.0;
  for (int i = 0; i < n; ++i) {
    r[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(b[i] - q[i]);
    if (!s.is_pinned[i]) b_norm += b[i].squaredNorm() / s.mass[i];
  }
  b_norm = std::sqrt(b_norm);
  auto precondition = [&](const Vec3s& in, Vec3s& out) {  // Jacobi on the mass, the dominant diagonal
    for_each_vertex(n, [&](int i) { out[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(in[i] / s.mass[i]); });
  };
  precondition(r, z);
  p = z;
  double rz = dot(r, z);
  const double target = tolerance * b_norm;
  report.relative_residual = b_norm > 0.0 ? std::sqrt(std::max(rz, 0.0)) / b_norm : 0.0;
  while (std::sqrt(std::max(rz, 0.0)) > target && report.iterations < max_iterations) {
    apply(p, q);
    const double pq = dot(p, q);
    if (!(pq > 0.0)) break;  // a non-positive curvature: D lost definiteness (degenerate elements)
    const double alpha = rz / pq;
    for_each_vertex(n, [&](int i) {
      v_out[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    });
    precondition(r, z);
    const double rz_next = dot(r, z);
    const double beta = rz_next / rz;
    rz = rz_next;
    for_each_vertex(n, [&](int i) { p[i] = z[i] + beta * p[i]; });
    ++report.iterations;
  }
  report.relative_residual = b_norm > 0.0 ? std::sqrt(std::max(rz, 0.0)) / b_norm : 0.0;
  report.is_converged = std::sqrt(std::max(rz, 0.0)) <= target || b_norm == 0.0;
  return report;
}

}  // namespace weft::integrate
