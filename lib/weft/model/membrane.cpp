#include "weft/model/membrane.hpp"

namespace weft::model {
namespace {

Mat32 edge_matrix(const Vec3& x0, const Vec3& x1, const Vec3& x2) {
  Mat32 d;
  d.col(0) = x1 - x0;
  d.col(1) = x2 - x0;
  return d;
}

// Second Piola-Kirchhoff stress (N/m) for a symmetric strain-like tensor g.
Mat2 stress(const TriangleRest& t, const Mat2& g) {
  Mat2 s;
  s(0, 0) = t.k_stretch * g(0, 0);
  s(1, 1) = t.k_stretch * g(1, 1);
  s(0, 1) = s(1, 0) = 2.0 * t.k_shear * g(0, 1);
  return s;
}

// Corner forces from the first Piola-Kirchhoff stress P = F S: H = -A P Dm^-T, f1, f2 its columns.
void scatter(const TriangleRest& t, const Mat32& p, Vec3* f) {
  const Mat32 h = -t.area * p * t.dm_inv.transpose();
  f[1] = h.col(0);
  f[2] = h.col(1);
  f[0] = -(f[1] + f[2]);
}

}  // namespace

Mat32 deformation_gradient(const TriangleRest& t, const Vec3& x0, const Vec3& x1, const Vec3& x2) {
  return edge_matrix(x0, x1, x2) * t.dm_inv;
}

double membrane_energy(const TriangleRest& t, const Vec3& x0, const Vec3& x1, const Vec3& x2) {
  const Mat32 f = deformation_gradient(t, x0, x1, x2);
  const Mat2 g = 0.5 * (f.transpose() * f - Mat2::Identity());
  return t.area * (0.5 * t.k_stretch * (g(0, 0) * g(0, 0) + g(1, 1) * g(1, 1)) + 2.0 * t.k_shear * g(0, 1) * g(0, 1));
}

Mat32 membrane_forces(const TriangleRest& t, const Vec3& x0, const Vec3& x1, const Vec3& x2, Vec3* f) {
  const Mat32 def = deformation_gradient(t, x0, x1, x2);
  const Mat2 g = 0.5 * (def.transpose() * def - Mat2::Identity());
  scatter(t, def * stress(t, g), f);
  return def;
}

void membrane_damping_forces(const TriangleRest& t, const Mat32& F, const Vec3& v0, const Vec3& v1, const Vec3& v2,
                             Vec3* f) {
  const Mat32 f_dot = edge_matrix(v0, v1, v2) * t.dm_inv;
  const Mat2 g_dot = 0.5 * (f_dot.transpose() * F + F.transpose() * f_dot);
  scatter(t, F * (t.damping * stress(t, g_dot)), f);
}

}  // namespace weft::model
