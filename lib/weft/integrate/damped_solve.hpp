#pragma once
// The implicit half of the Bridson, Marino, Fedkiw 2003 step: damping forces taken at the end of the half
// step, elastic forces at its start. Solved with conjugate gradients, matrix-free.
#include "weft/integrate/factored_preconditioner.hpp"
#include "weft/model/cloth_system.hpp"
#include "weft/model/forces.hpp"

namespace weft::integrate {

struct SolveReport {
  int iterations = 0;
  double relative_residual = 0.0;
  bool is_converged = false;
  int factorizations = 0;  ///< Cholesky factors computed for this solve (factored_preconditioner.hpp)
};

/// Vectors a solve needs, kept between solves so a step allocates nothing, and the solver's choice for the frame.
struct SolveWorkspace {
  Vec3s b, r, z, p, t, u, y, c;
  std::vector<Mat3> inverse;  ///< (m I + h D_ii)^-1 per vertex, the preconditioner's diagonal
  FactoredPreconditioner factor;
  bool is_factored_mode = false;  ///< this frame's solves use `factor`
  /// Back to Gauss-Seidel and no factor, as every frame starts: a resumed run then solves its frames exactly as the
  /// uninterrupted one did.
  void start_frame() {
    is_factored_mode = false;
    factor.forget();
  }
};

/// Solves (M + h D(x)) v_out = M v_in + h (f_explicit + M g) for v_out (m/s), where D is the damping
/// operator linearised by the last `forces.elastic(x, ...)` call and h is the half step (s).
/// Pinned vertices take `pinned_velocity` (their rows are held, as constraints of the solve).
/// `warm_start` is the damping correction v_out - (explicit update) of the previous solve (empty: none);
/// consecutive half steps share D, so it is a good first guess. On return it holds this solve's correction.
/// Preconditioned with symmetric multi-colour block Gauss-Seidel on M + h D; a solve that does not converge within
/// `max_iterations` (stiff bending on a fine mesh) is solved again with a sparse Cholesky factor, which then serves
/// the rest of the frame and is refactored when it leaves CG more than kFactorIterations. A factor costs as much as
/// some hundreds of Gauss-Seidel iterations (80 ms against 0.2 ms on a 1.6k-vertex disc), so it only pays where those
/// fail. Converged when the residual, in the norm of the preconditioner, is at most `tolerance` times the right-hand
/// side.
inline constexpr int kFactorIterations = 20;
SolveReport damped_half_step(const model::ClothSystem& system, model::InternalForces& forces, double h,
                             const Vec3s& v_in, const Vec3s& f_explicit, const Vec3& gravity,
                             const Vec3s& pinned_velocity, double tolerance, int max_iterations, SolveWorkspace& work,
                             Vec3s& warm_start, Vec3s& v_out);

}  // namespace weft::integrate
