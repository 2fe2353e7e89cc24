#pragma once
// A sparse Cholesky factor of A = M + h D (Eigen's SimplicialLLT, AMD ordering), the damped solve's preconditioner
// when block Gauss-Seidel is not enough: stiff bending on fine meshes (a 1.25 mm cantilever strip took 250
// Gauss-Seidel CG iterations a solve). Factored fresh it solves A exactly; kept for the next solves of a frame, whose
// A differs by the motion of one step, it leaves conjugate gradients a few iterations. The sparsity is that of the
// damping matrix, analysed once; pinned rows are the identity (they are held, not solved for). A factor is only taken
// where it costs less than the Gauss-Seidel iterations it replaces: on a 256 x 256 sheet (AMD fill of a 2D mesh) one
// factor took 50 s, against 17 ms a Gauss-Seidel iteration.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <vector>

#include "weft/model/cloth_system.hpp"
#include "weft/model/damping_matrix.hpp"

namespace weft::integrate {

class FactoredPreconditioner {
 public:
  /// Whether a factor costs at most `iterations` Gauss-Seidel CG iterations, counted in floating-point operations:
  /// sum over the factor's columns of their count squared, against 4 per matrix entry an iteration (its sweeps).
  bool is_affordable(const model::ClothSystem& system, const model::DampingMatrix& d, double h, int iterations);
  /// Factors M + h d.
  void factor(const model::ClothSystem& system, const model::DampingMatrix& d, double h);
  /// z = A^-1 r for the factored A (pinned rows of z are zero).
  void apply(const model::ClothSystem& system, const Vec3s& r, Vec3s& z) const;
  bool is_factored() const { return is_factored_; }
  /// Forgets the factor (not the analysed sparsity): the next solve factors afresh.
  void forget() { is_factored_ = false; }

 private:
  // The factorisation, with the column counts of its symbolic analysis in reach.
  struct Llt : Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> {
    double flops() const;
  };
  void assemble(const model::ClothSystem& system, const model::DampingMatrix& d, double h);

  Eigen::SparseMatrix<double> a_;  // lower triangle
  Llt llt_;
  std::vector<Eigen::Triplet<double>> entries_;
  bool is_analysed_ = false, is_factored_ = false;
  mutable Eigen::VectorXd rhs_, solution_;
};

}  // namespace weft::integrate
