#pragma once
// The implicit half of the Bridson, Marino, Fedkiw 2003 step: damping forces taken at the end of the half
// step, elastic forces at its start. Solved with conjugate gradients, matrix-free.
#include "weft/model/cloth_system.hpp"
#include "weft/model/forces.hpp"

namespace weft::integrate {

struct SolveReport {
  int iterations = 0;
  double relative_residual = 0.0;
  bool is_converged = false;
};

/// Solves (M + h D(x)) v_out = M v_in + h (f_elastic + M g) for v_out (m/s), where D is the damping
/// operator linearised by the last `forces.elastic(x, ...)` call and h is the half step (s).
/// Pinned vertices take `pinned_velocity` (their rows are held, as constraints of the solve).
SolveReport damped_half_step(const model::ClothSystem& system, model::InternalForces& forces, double h,
                             const Vec3s& v_in, const Vec3s& f_elastic, const Vec3& gravity,
                             const Vec3s& pinned_velocity, double tolerance, int max_iterations, Vec3s& v_out);

}  // namespace weft::integrate
