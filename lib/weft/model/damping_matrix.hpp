#pragma once
// The membrane damping matrix D, assembled in 3x3 blocks (block compressed rows) so that the conjugate
// gradient iterations of the implicit damping solve multiply a sparse matrix instead of revisiting every
// triangle. Rows are summed in a fixed order: results do not depend on the number of threads.
#include <array>
#include <vector>

#include "weft/model/cloth_system.hpp"

namespace weft::model {

class DampingMatrix {
 public:
  /// The sparsity of the system: a block for every vertex and every edge, both ways.
  explicit DampingMatrix(const ClothSystem& system);

  /// Assembles D (N s/m) from the triangles' deformation gradients F (#T, at the linearisation positions).
  void assemble(const std::vector<Mat32>& deformation);
  /// out = D v, the negative of the damping forces for velocities v (m/s).
  void multiply(const Vec3s& v, Vec3s& out) const;
  /// Row i of D v, for solvers that fuse the product into their own loops.
  Vec3 row_times(int i, const Vec3s& v) const {
    Vec3 sum = Vec3::Zero();
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) sum.noalias() += blocks_[k] * v[column_[k]];
    return sum;
  }
  /// The diagonal block of vertex i.
  const Mat3& diagonal(int i) const { return blocks_[diagonal_[i]]; }

 private:
  struct Contribution {
    int triangle;
    int a, b;  // corners: block (vertex a, vertex b)
  };
  const ClothSystem& system_;
  std::vector<int> row_start_;            // #V + 1
  std::vector<int> column_;               // per block
  std::vector<int> diagonal_;             // per vertex, its self block
  std::vector<int> contribution_start_;   // per block + 1
  std::vector<Contribution> contributions_;
  std::vector<Mat3> blocks_;
  std::vector<std::array<Mat3, 3>> outer_;  // per triangle: F1 F1^T, F2 F2^T, F1 F2^T (F_p: columns of F)
};

}  // namespace weft::model
