#include "weft/model/stability.hpp"

#include <algorithm>
#include <cmath>

namespace weft::model {

double max_elastic_frequency(const ClothSystem& s, InternalForces& forces) {
  const int n = s.vertex_count;
  if (n == 0) return 0.0;
  std::vector<double> inv_sqrt_mass(n);
  for (int i = 0; i < n; ++i) inv_sqrt_mass[i] = s.is_pinned[i] ? 0.0 : 1.0 / std::sqrt(s.mass[i]);

  // A fixed pseudo-random start, so the estimate (and with it every dt) is the same on every run.
  Vec3s w(n);
  for (int i = 0; i < n; ++i) {
    const double a = std::sin(12.9898 * (i + 1)) * 43758.5453;
    w[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(a - std::floor(a), std::cos(3.7 * i), std::sin(1.3 * i + 0.5));
  }
  const double step = 1e-6 * s.shortest_edge;
  Vec3s plus(n), minus(n), f_plus, f_minus;
  double lambda = 0.0;
  for (int iter = 0; iter < 60; ++iter) {
    double w_norm = 0.0, y_max = 0.0;
    for (int i = 0; i < n; ++i) w_norm += w[i].squaredNorm();
    w_norm = std::sqrt(w_norm);
    if (w_norm == 0.0) return 0.0;
    for (int i = 0; i < n; ++i) {
      w[i] /= w_norm;
      y_max = std::max(y_max, (w[i] * inv_sqrt_mass[i]).cwiseAbs().maxCoeff());
    }
    const double eps = step / y_max;
    for (int i = 0; i < n; ++i) {
      plus[i] = s.rest[i] + eps * inv_sqrt_mass[i] * w[i];
      minus[i] = s.rest[i] - eps * inv_sqrt_mass[i] * w[i];
    }
    forces.elastic(plus, f_plus);
    forces.elastic(minus, f_minus);
    double rayleigh = 0.0;
    for (int i = 0; i < n; ++i) {
      const Vec3 kw = -(f_plus[i] - f_minus[i]) / (2.0 * eps) * inv_sqrt_mass[i];
      rayleigh += kw.dot(w[i]);
      w[i] = kw;
    }
    const bool converged = std::abs(rayleigh - lambda) <= 1e-3 * std::abs(rayleigh);
    lambda = rayleigh;
    if (converged && iter > 5) break;
  }
  forces.elastic(s.rest, f_plus);  // leave the damping operator linearised at rest
  return std::sqrt(std::max(lambda, 0.0));
}

double max_bending_damping_rate(const ClothSystem& s) {
  std::vector<double> row(s.vertex_count, 0.0);
  for (const Hinge& h : s.hinges) {
    const HingeModes m = hinge_modes(s.rest[h.v[0]], s.rest[h.v[1]], s.rest[h.v[2]], s.rest[h.v[3]]);
    double sum = 0.0;
    for (const Vec3& u : m.u) sum += u.norm();
    for (int k = 0; k < 4; ++k) row[h.v[k]] += h.damping * m.u[k].norm() * sum;
  }
  double rate = 0.0;
  for (int i = 0; i < s.vertex_count; ++i)
    if (!s.is_pinned[i]) rate = std::max(rate, row[i] / s.mass[i]);
  return rate;
}

}  // namespace weft::model
