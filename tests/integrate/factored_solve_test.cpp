// The damped solve's sparse Cholesky path: a system too stiff for Gauss-Seidel within its iteration limit is
// solved through the factor, to the same residual; the factor serves the next solves of the frame until start_frame.
#include <gtest/gtest.h>

#include <random>

#include "../support/grid_cloth.hpp"
#include "weft/integrate/damped_solve.hpp"

namespace weft::integrate {
namespace {

// A 30 x 6 strip, 75 mm x 12.5 mm (2.5 mm edges), of a very stiff, heavily damped fabric: h D dominates M by
// about 1e5, far past what 50 Gauss-Seidel CG iterations solve.
model::ClothSystem stiff_strip() {
  model::ClothSystem s = model::build_cloth_system(
      {test::grid_cloth("strip", 0.075, 0.0125, 31, 6, {"", 0.12, 261.0, 105.0, 1e-3, 1.0, 0.3, 3e-4})});
  for (int i = 0; i < s.vertex_count; ++i) s.is_pinned[i] = s.rest[i].x() < -0.037;  // one end held
  return s;
}

TEST(FactoredSolve, AStiffSystemIsSolvedThroughTheFactorToTheTolerance) {
  model::ClothSystem s = stiff_strip();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3s x = s.rest, v_in(s.vertex_count), f_explicit(s.vertex_count, Vec3::Zero()), pinned(s.vertex_count), f, dv;
  for (int i = 0; i < s.vertex_count; ++i) {
    x[i] += 1e-4 * Vec3(u(rng), u(rng), u(rng));
    v_in[i] = Vec3(u(rng), u(rng), u(rng));
    pinned[i] = s.is_pinned[i] ? Vec3(0.0, 0.1, 0.0) : Vec3::Zero();
  }
  model::InternalForces forces(s, true);
  forces.set_stiffness_time(0.01);
  forces.elastic(x, f);
  const double h = 0.01;
  const Vec3 g(0.0, -9.81, 0.0);
  SolveWorkspace work;
  work.start_frame();
  Vec3s warm, v_out;
  const SolveReport first = damped_half_step(s, forces, h, v_in, f_explicit, g, pinned, 1e-10, 50, work, warm, v_out);
  ASSERT_TRUE(first.is_converged);
  EXPECT_EQ(first.factorizations, 1);  // Gauss-Seidel gave up after 50 iterations
  EXPECT_TRUE(work.is_factored_mode);
  forces.damping_matrix().multiply(v_out, dv);
  for (int i = 0; i < s.vertex_count; ++i) {
    if (s.is_pinned[i]) {
      EXPECT_EQ((v_out[i] - pinned[i]).norm(), 0.0) << i;  // held exactly
      continue;
    }
    const Vec3 b = s.mass[i] * v_in[i] + h * s.mass[i] * g;
    const Vec3 residual = b - (s.mass[i] * v_out[i] + h * dv[i]);
    // 1e-10 relative in the factor's norm; 1e-6 of |b| per row leaves room for a condition number near 1e5.
    EXPECT_LT(residual.norm(), 1e-6 * b.norm() + 1e-12) << "vertex " << i;
  }
  // The same system again: the kept factor is exact, so CG needs one iteration and no new factor (and one more to
  // take the round-off of the triangular solves below 1e-10 at a condition number near 1e5).
  Vec3s again;
  warm.clear();
  const SolveReport second = damped_half_step(s, forces, h, v_in, f_explicit, g, pinned, 1e-10, 50, work, warm, again);
  EXPECT_EQ(second.factorizations, 0);
  EXPECT_LE(second.iterations, 2);
  // A new frame starts over with Gauss-Seidel, which again gives up and factors.
  work.start_frame();
  warm.clear();
  const SolveReport third = damped_half_step(s, forces, h, v_in, f_explicit, g, pinned, 1e-10, 50, work, warm, again);
  EXPECT_EQ(third.factorizations, 1);
  EXPECT_EQ(third.iterations, first.iterations);
}

TEST(FactoredSolve, AFactorDearerThanTheIterationsItReplacesIsNotTaken) {
  model::ClothSystem s = stiff_strip();
  Vec3s x = s.rest, v_in(s.vertex_count, Vec3(0.0, 1.0, 0.0)), f_explicit(s.vertex_count, Vec3::Zero());
  Vec3s pinned(s.vertex_count, Vec3::Zero()), f, v_out, warm;
  x[40] += Vec3(0.0, 1e-3, 0.0);
  model::InternalForces forces(s, true);
  forces.set_stiffness_time(0.01);
  forces.elastic(x, f);
  SolveWorkspace work;
  work.start_frame();
  // Two Gauss-Seidel iterations do not solve it, and a factor costs more than two: the solve reports that it did not
  // converge (the step is then rejected and dt halved) and takes no factor.
  const SolveReport r =
      damped_half_step(s, forces, 0.01, v_in, f_explicit, Vec3(0.0, -9.81, 0.0), pinned, 1e-10, 2, work, warm, v_out);
  EXPECT_FALSE(r.is_converged);
  EXPECT_EQ(r.factorizations, 0);
  EXPECT_FALSE(work.is_factored_mode);
}

}  // namespace
}  // namespace weft::integrate
