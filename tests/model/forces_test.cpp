// Internal forces: gradients against central differences, momentum conservation, damping symmetry.
#include "weft/model/forces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/grid_cloth.hpp"
#include "weft/core/error.hpp"
#include "weft/model/bending.hpp"
#include "weft/model/cloth_system.hpp"
#include "weft/model/membrane.hpp"

namespace weft::model {
namespace {

// A 4 x 3 vertex patch, 0.3 m x 0.2 m, in the XZ plane, alternating diagonals: enough for hinges of both kinds.
scene::Cloth small_patch() {
  return test::grid_cloth("patch", 0.3, 0.2, 4, 3,
                          {"", 0.15, 261.0, 105.0, 1.2e-5, 1e-3, 0.3, 3e-4});  // cotton-like, SI
}

Vec3s perturbed(const Vec3s& x, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  Vec3s y = x;
  for (Vec3& p : y) p += Vec3(u(rng), u(rng), u(rng));
  return y;
}

// Forces at x against the central difference of the energy, step h (m), within abs + rel * |numeric| (N).
void expect_negative_energy_gradient(const ClothSystem& s, const Vec3s& x, double h, double abs, double rel) {
  InternalForces forces(s);
  Vec3s f;
  forces.elastic(x, f);
  for (int v = 0; v < s.vertex_count; ++v) {
    for (int d = 0; d < 3; ++d) {
      Vec3s p = x, q = x;
      p[v][d] += h;
      q[v][d] -= h;
      const double numeric = -(forces.energy(p) - forces.energy(q)) / (2 * h);
      EXPECT_NEAR(f[v][d], numeric, abs + rel * std::abs(numeric)) << "vertex " << v << " axis " << d;
    }
  }
}

TEST(Bending, ModesAreTheGradientOfTheAngle) {
  const Vec3 x[4] = {{0.3, 0.1, 0.9}, {0.5, -0.2, -0.8}, {0.0, 0.0, 0.0}, {1.0, 0.1, 0.05}};
  const HingeModes m = hinge_modes(x[0], x[1], x[2], x[3]);
  ASSERT_FALSE(m.is_degenerate);
  // Central differences with h = 1e-6 m: truncation O(h^2 theta''') ~ 1e-12, round-off ~ eps / h ~ 2e-10.
  const double h = 1e-6;
  for (int k = 0; k < 4; ++k) {
    for (int d = 0; d < 3; ++d) {
      Vec3 p[4] = {x[0], x[1], x[2], x[3]}, q[4] = {x[0], x[1], x[2], x[3]};
      p[k][d] += h;
      q[k][d] -= h;
      const double numeric = (hinge_angle(p[0], p[1], p[2], p[3]) - hinge_angle(q[0], q[1], q[2], q[3])) / (2 * h);
      EXPECT_NEAR(m.u[k][d], numeric, 1e-8 + 1e-7 * std::abs(numeric)) << "vertex " << k << " axis " << d;
    }
  }
}

TEST(Bending, FlatHingeHasZeroAngleAndSignFollowsTheFold) {
  const Vec3 x3(0, 0, 0), x4(1, 0, 0);
  EXPECT_NEAR(hinge_angle({0.5, 0, 1}, {0.5, 0, -1}, x3, x4), 0.0, 1e-15);
  EXPECT_NEAR(hinge_modes({0.5, 0, 1}, {0.5, 0, -1}, x3, x4).sin_half, 0.0, 1e-15);
  // Lifting wing x1 along its normal increases theta by definition of u1 = d theta / d x1.
  const HingeModes flat = hinge_modes({0.5, 0, 1}, {0.5, 0, -1}, x3, x4);
  const Vec3 lifted_x1 = Vec3(0.5, 0, 1) + 0.01 * flat.u[0].normalized();
  const double lifted = hinge_angle(lifted_x1, {0.5, 0, -1}, x3, x4);
  EXPECT_GT(lifted, 0.0);
  // sin(theta/2) from the normals agrees with the angle to round-off.
  EXPECT_NEAR(hinge_modes(lifted_x1, {0.5, 0, -1}, x3, x4).sin_half, std::sin(0.5 * lifted), 1e-15);
}

TEST(Membrane, ForcesAreTheNegativeEnergyGradient) {
  const ClothSystem s = build_cloth_system({small_patch()});
  const Vec3s x = perturbed(s.rest, 0.02, 7);
  // Energy differences with h = 1e-7 m. The energy is ~1e-1 J, so round-off in E is ~1e-17 J and
  // in the difference quotient ~1e-10 N; truncation O(h^2) ~ 1e-12 N. Forces are ~1 N.
  expect_negative_energy_gradient(s, x, 1e-7, 1e-6, 1e-6);
}

TEST(InternalForces, ConserveLinearAndAngularMomentum) {
  const ClothSystem s = build_cloth_system({small_patch()});
  const Vec3s x = perturbed(s.rest, 0.03, 11);
  const Vec3s v = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 12);
  InternalForces forces(s);
  Vec3s f, fd, fb;
  forces.elastic(x, f);
  forces.damping(v, fd);
  forces.bending_damping(v, fb);
  for (const Vec3s* g : {&f, &fd, &fb}) {
    Vec3 sum = Vec3::Zero(), torque = Vec3::Zero();
    double scale = 0.0;
    for (int i = 0; i < s.vertex_count; ++i) {
      sum += (*g)[i];
      torque += x[i].cross((*g)[i]);
      scale += (*g)[i].norm();
    }
    ASSERT_GT(scale, 0.0);
    // Internal forces cancel exactly in exact arithmetic: round-off relative to the force scale.
    EXPECT_LT(sum.norm(), 1e-12 * scale);
    EXPECT_LT(torque.norm(), 1e-12 * scale);
  }
}

TEST(InternalForces, DampingIsLinearSymmetricAndDissipative) {
  const ClothSystem s = build_cloth_system({small_patch()});
  const Vec3s x = perturbed(s.rest, 0.03, 21);
  InternalForces forces(s);
  Vec3s f, fa, fb, fab;
  forces.elastic(x, f);
  const Vec3s a = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 22);
  const Vec3s b = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 23);
  Vec3s ab(s.vertex_count);
  for (int i = 0; i < s.vertex_count; ++i) ab[i] = 2.0 * a[i] - 3.0 * b[i];
  forces.damping(a, fa);
  forces.damping(b, fb);
  forces.damping(ab, fab);
  double a_fb = 0, b_fa = 0, a_fa = 0, scale = 0;
  for (int i = 0; i < s.vertex_count; ++i) {
    // Linear: f(2a - 3b) = 2 f(a) - 3 f(b), to round-off of the force scale.
    EXPECT_LT((fab[i] - (2.0 * fa[i] - 3.0 * fb[i])).norm(), 1e-12 * (fa[i].norm() + fb[i].norm() + 1.0));
    a_fb += a[i].dot(fb[i]);
    b_fa += b[i].dot(fa[i]);
    a_fa += a[i].dot(fa[i]);
    scale += std::abs(a[i].dot(fb[i]));
  }
  EXPECT_NEAR(a_fb, b_fa, 1e-12 * scale);  // symmetric damping matrix
  EXPECT_LT(a_fa, 0.0);                    // dissipative: power v . f_d < 0
}

TEST(InternalForces, DampingDiagonalMatchesTheOperator) {
  const ClothSystem s = build_cloth_system({small_patch()});
  const Vec3s x = perturbed(s.rest, 0.03, 41);
  InternalForces forces(s);
  Vec3s f, unit(s.vertex_count, Vec3::Zero()), fd;
  forces.elastic(x, f);
  const DampingMatrix& matrix = forces.damping_matrix();
  for (int v = 0; v < s.vertex_count; ++v) {
    for (int d = 0; d < 3; ++d) {
      unit[v] = Vec3::Unit(d);
      forces.damping(unit, fd);
      unit[v].setZero();
      // Column d of D_vv is minus the force at v for a unit velocity of v along d: equal to round-off.
      const Vec3 column = -fd[v];
      EXPECT_LT((matrix.diagonal(v).col(d) - column).norm(), 1e-12 * (column.norm() + 1e-9)) << "vertex " << v;
    }
  }
}

TEST(DampingMatrix, ColoursShareNoEdgeAndSplitRowsSumToTheProduct) {
  const ClothSystem s = build_cloth_system({small_patch()});
  InternalForces forces(s);
  Vec3s f, dv;
  forces.elastic(perturbed(s.rest, 0.03, 43), f);
  const DampingMatrix& d = forces.damping_matrix();
  std::vector<int> color(s.vertex_count, -1);
  for (size_t c = 0; c < d.colors().size(); ++c)
    for (int v : d.colors()[c]) color[v] = int(c);
  for (const Edge& e : s.edges) {
    ASSERT_GE(color[e.a], 0);
    EXPECT_NE(color[e.a], color[e.b]) << "edge " << e.a << "-" << e.b;
  }
  const Vec3s v = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 44);
  d.multiply(v, dv);
  for (int i = 0; i < s.vertex_count; ++i) {
    // The same terms summed in another order: equal to round-off.
    const Vec3 split = d.diagonal(i) * v[i] + d.lower_times(i, v) + d.upper_times(i, v);
    EXPECT_LT((split - dv[i]).norm(), 1e-12 * dv[i].norm() + 1e-15) << "vertex " << i;
  }
}

TEST(InternalForces, AssembledDampingMatchesTheElementFormula) {
  // membrane_damping_forces is the definition (the Rayleigh dissipation's gradient per triangle); the
  // assembled matrix must give the same forces, to round-off of the ~10-term sums.
  const ClothSystem s = build_cloth_system({small_patch()});
  const Vec3s x = perturbed(s.rest, 0.03, 51);
  const Vec3s v = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 52);
  InternalForces forces(s);
  Vec3s f, assembled;
  forces.elastic(x, f);
  forces.damping(v, assembled);
  Vec3s element;
  forces.bending_damping(v, element);  // the hinges' part, checked against the matrix below
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const Tri& tri = s.triangles[t];
    const Mat32 def = deformation_gradient(s.tri_rest[t], x[tri[0]], x[tri[1]], x[tri[2]]);
    Vec3 corner[3];
    membrane_damping_forces(s.tri_rest[t], def, v[tri[0]], v[tri[1]], v[tri[2]], corner);
    for (int k = 0; k < 3; ++k) element[tri[k]] += corner[k];
  }
  for (int i = 0; i < s.vertex_count; ++i)
    EXPECT_LT((assembled[i] - element[i]).norm(), 1e-12 * (element[i].norm() + 1e-6)) << "vertex " << i;
}

TEST(BendingForces, AreTheNegativeEnergyGradient) {
  scene::Cloth c = small_patch();
  c.material.stretch_stiffness = 1e-9;  // isolate bending
  c.material.shear_stiffness = 1e-9;
  const ClothSystem s = build_cloth_system({c});
  const Vec3s x = perturbed(s.rest, 0.02, 31);
  // Bending energy ~1e-5 J: round-off of the quotient ~1e-21 / 1e-7 = 1e-14 N; forces ~1e-4 N.
  expect_negative_energy_gradient(s, x, 1e-7, 1e-9, 1e-6);
}

// The patch with membrane stiffness and all damping zeroed: only the hinges' stiffness is left in the matrix.
ClothSystem bending_only() {
  ClothSystem s = build_cloth_system({small_patch()});
  for (TriangleRest& t : s.tri_rest) t.k_stretch = t.k_shear = t.damping = 0.0;
  for (BendingCell& c : s.bending.cell) c.damping = {};
  return s;
}

TEST(DampingMatrix, HingeTermsAreTheBendingStiffnessAtRest) {
  // At rest (flat) the left-out curvature term c (sin(theta/2) - sin(theta0/2)) du/dx is zero, so one second of
  // stiffness time gives the exact Jacobian: K v = -(f(x + e v) - f(x - e v)) / 2e, truncation O(e^2) ~ 1e-14 of
  // the ~1e-3 N/m entries, round-off eps |f| / e ~ 1e-20 / 1e-7. The wing tips, joined by no edge, are coupled.
  const ClothSystem s = bending_only();
  InternalForces forces(s, true), probe(s);
  Vec3s f, kv, fp, fm;
  forces.elastic(s.rest, f);
  forces.set_stiffness_time(1.0);
  const DampingMatrix& d = forces.damping_matrix();
  const Vec3s v = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 61);
  d.multiply(v, kv);
  const double e = 1e-7;
  Vec3s xp = s.rest, xm = s.rest;
  for (int i = 0; i < s.vertex_count; ++i) xp[i] += e * v[i], xm[i] -= e * v[i];
  probe.elastic(xp, fp);
  probe.elastic(xm, fm);
  double scale = 0.0;
  for (const Vec3& k : kv) scale = std::max(scale, k.norm());
  ASSERT_GT(scale, 0.0);
  for (int i = 0; i < s.vertex_count; ++i) {
    const Vec3 numeric = -(fp[i] - fm[i]) / (2 * e);
    EXPECT_LT((kv[i] - numeric).norm(), 1e-6 * scale) << "vertex " << i;
  }
  // The wing tips are neighbours: a colour's vertices may be relaxed together only if no hinge joins two of them.
  std::vector<int> color(s.vertex_count, -1);
  for (size_t c = 0; c < d.colors().size(); ++c)
    for (int i : d.colors()[c]) color[i] = int(c);
  for (const Hinge& h : s.hinges) EXPECT_NE(color[h.v[0]], color[h.v[1]]) << "hinge " << h.v[0] << "-" << h.v[1];
  // Without implicit bending the same call holds no bending stiffness (and this system has no damping).
  InternalForces plain(s);
  plain.elastic(s.rest, f);
  plain.set_stiffness_time(1.0);
  plain.damping_matrix().multiply(v, kv);
  for (const Vec3& k : kv) EXPECT_EQ(k.norm(), 0.0);
}

TEST(DampingMatrix, HingeTermsHoldTheBendingDampingAndStaySymmetric) {
  // Bending damping (seed equation 3.20) at a bent state: -D v equals bending_damping(v) to round-off, and
  // D is symmetric (a.Db = b.Da) and positive semi-definite.
  ClothSystem s = build_cloth_system({small_patch()});
  for (TriangleRest& t : s.tri_rest) t.k_stretch = t.k_shear = t.damping = 0.0;
  InternalForces forces(s, true);
  Vec3s f, dv, fb;
  forces.elastic(perturbed(s.rest, 0.03, 62), f);
  forces.set_stiffness_time(1e-12);  // the stiffness part vanishes next to the damping
  const DampingMatrix& d = forces.damping_matrix();
  const Vec3s a = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 63);
  const Vec3s b = perturbed(Vec3s(s.vertex_count, Vec3::Zero()), 1.0, 64);
  d.multiply(a, dv);
  forces.bending_damping(a, fb);
  double scale = 0.0, ada = 0.0;
  for (int i = 0; i < s.vertex_count; ++i) scale = std::max(scale, fb[i].norm()), ada += a[i].dot(dv[i]);
  // Round-off of sums of ~100 terms of size ~scale.
  for (int i = 0; i < s.vertex_count; ++i) EXPECT_LT((dv[i] + fb[i]).norm(), 1e-8 * scale) << "vertex " << i;
  EXPECT_GE(ada, 0.0);
  Vec3s db;
  d.multiply(b, db);
  double adb = 0.0, bda = 0.0;
  for (int i = 0; i < s.vertex_count; ++i) adb += a[i].dot(db[i]), bda += b[i].dot(dv[i]);
  EXPECT_NEAR(adb, bda, 1e-12 * (std::abs(adb) + 1e-12));
}

TEST(ClothSystem, LumpedMassIsDensityTimesArea) {
  const ClothSystem s = build_cloth_system({small_patch()});
  double total = 0;
  for (double m : s.mass) total += m;
  EXPECT_NEAR(total, 0.15 * 0.3 * 0.2, 1e-15);       // round-off of a sum of 12 terms
  EXPECT_EQ(s.edges.size(), 3u * 3 + 4u * 2 + 6u);   // horizontal + vertical + diagonals
  EXPECT_EQ(s.hinges.size(), s.edges.size() - 10u);  // interior edges: all but the 10 on the boundary
}

TEST(ClothSystem, RejectsInconsistentWinding) {
  scene::Cloth c = small_patch();
  std::swap(c.triangles[0][1], c.triangles[0][2]);
  EXPECT_THROW(build_cloth_system({c}), InputError);
}

}  // namespace
}  // namespace weft::model
