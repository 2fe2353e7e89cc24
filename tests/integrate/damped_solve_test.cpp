// The implicit damping solve: its answer satisfies (M + h D) v = b on free rows, pinned rows are held.
#include "weft/integrate/damped_solve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/grid_cloth.hpp"

namespace weft::integrate {
namespace {

// A 6 x 5 vertex cotton-like patch, 0.5 m x 0.4 m; the test stretches and crumples it so D is far from block
// diagonal.
scene::Cloth patch() {
  return test::grid_cloth("patch", 0.5, 0.4, 6, 5, {"", 0.15, 261.0, 105.0, 1.2e-5, 0.05, 0.3, 3e-4});
}

TEST(DampedHalfStep, SolvesTheImplicitSystemAndHoldsPins) {
  model::ClothSystem s = model::build_cloth_system({patch()});
  s.is_pinned.assign(s.vertex_count, 0);
  s.is_pinned[0] = 1;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3s x = s.rest, v_in(s.vertex_count), f_explicit(s.vertex_count), pinned(s.vertex_count, Vec3::Zero()), f;
  for (int i = 0; i < s.vertex_count; ++i) {
    x[i] = 1.1 * x[i] + 0.02 * Vec3(u(rng), u(rng), u(rng));
    v_in[i] = Vec3(u(rng), u(rng), u(rng));
    f_explicit[i] = 1e-3 * Vec3(u(rng), u(rng), u(rng));
  }
  pinned[0] = Vec3(0.1, 0.2, 0.3);
  model::InternalForces forces(s);
  forces.elastic(x, f);
  const double h = 1e-3;
  const Vec3 g(0.0, -9.81, 0.0);
  SolveWorkspace work;
  Vec3s warm, v_out, dv;
  const SolveReport report = damped_half_step(s, forces, h, v_in, f_explicit, g, pinned, 1e-10, 200, work, warm, v_out);
  ASSERT_TRUE(report.is_converged);
  EXPECT_GT(report.iterations, 0);                // the damping couples vertices: a real solve, not the explicit update
  EXPECT_EQ((v_out[0] - pinned[0]).norm(), 0.0);  // held exactly, not solved for
  forces.damping_matrix().multiply(v_out, dv);
  for (int i = 1; i < s.vertex_count; ++i) {
    const Vec3 b = s.mass[i] * v_in[i] + h * (f_explicit[i] + s.mass[i] * g);
    const Vec3 residual = b - (s.mass[i] * v_out[i] + h * dv[i]);
    // Tolerance 1e-10 relative in the preconditioner norm: 1e-8 of |b| per row leaves room for conditioning.
    EXPECT_LT(residual.norm(), 1e-8 * b.norm() + 1e-15) << "vertex " << i;
  }
}

}  // namespace
}  // namespace weft::integrate
