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

/// Vectors a solve needs, kept between solves so a step allocates nothing.
struct SolveWorkspace {
  Vec3s b, r, z, p, t, u, y, c;
  std::vector<Mat3> inverse;  ///< (m I + h D_ii)^-1 per vertex, the preconditioner's diagonal
};

/// Solves (M + h D(x)) v_out = M v_in + h (f_explicit + M g) for v_out (m/s), where D is the damping
/// operator linearised by the last `forces.elastic(x, ...)` call and h is the half step (s).
/// Pinned vertices take `pinned_velocity` (their rows are held, as constraints of the solve).
/// `warm_start` is the damping correction v_out - (explicit update) of the previous solve (empty: none);
/// consecutive half steps share D, so it is a good first guess. On return it holds this solve's correction.
/// Preconditioned with symmetric multi-colour block Gauss-Seidel on M + h D. Converged when the residual, in
/// the norm of the preconditioner, is at most `tolerance` times the right-hand side.
SolveReport damped_half_step(const model::ClothSystem& system, model::InternalForces& forces, double h,
                             const Vec3s& v_in, const Vec3s& f_explicit, const Vec3& gravity,
                             const Vec3s& pinned_velocity, double tolerance, int max_iterations, SolveWorkspace& work,
                             Vec3s& warm_start, Vec3s& v_out);

}  // namespace weft::integrate
