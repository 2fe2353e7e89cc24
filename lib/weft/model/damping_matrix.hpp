#pragma once
// The damping matrix D of membrane and bending (for backward Euler also their stiffness), assembled in 3x3 blocks:
// one per vertex (its diagonal block) and one per link (a, b) holding D_ab, with D_ba = D_ab^T implied; the links
// are the edges and the pairs of vertices a bending cell's curvature depends on. The conjugate gradient iterations of
// the implicit damping solve then stream about 1 MB for a 64 x 64 sheet instead of revisiting every triangle. Rows are
// summed in a fixed order: results do not depend on the number of threads. Vertices are coloured so that no
// two of a colour share a link, and each row lists its neighbours of lower colours first, so Gauss-Seidel
// sweeps can relax a whole colour in parallel.
#include <array>
#include <vector>

#include "weft/model/bending.hpp"
#include "weft/model/cloth_system.hpp"

namespace weft::model {

class DampingMatrix {
 public:
  /// The sparsity of the system: its vertices, its edges, and every pair in a bending cell's stencil
  /// (bending_cells.hpp), which the cell couples though no edge may join them.
  explicit DampingMatrix(const ClothSystem& system);

  /// Assembles D (N s/m) from the triangles' deformation gradients F (#T) and the hinges' modes (#hinges), both at the
  /// linearisation positions. With `stiffness_time` h (s) > 0 each triangle's time constant tau becomes tau + h: the
  /// matrix then also holds h times the membrane's Gauss-Newton stiffness K = sum area F C F^T (D = tau K), as a
  /// backward Euler step needs. Each bending cell adds (d + h' k) grad M grad M^T, its Kelvin-Voigt damping and, with
  /// `has_bending_stiffness` (h' = h, else 0), h times the Gauss-Newton part of its stiffness.
  void assemble(const std::vector<Mat32>& deformation, const std::vector<HingeModes>& modes,
                double stiffness_time = 0.0, bool has_bending_stiffness = false);
  /// out = D v, the negative of the damping forces for velocities v (m/s).
  void multiply(const Vec3s& v, Vec3s& out) const;
  /// Row i of D v, for solvers that fuse the product into their own loops.
  [[gnu::always_inline]] Vec3 row_times(int i, const Vec3s& v) const {
    return diagonal_[i] * v[i] + lower_times(i, v) + upper_times(i, v);
  }
  /// Row i of D v over the neighbours of lower colour only.
  [[gnu::always_inline]] Vec3 lower_times(int i, const Vec3s& v) const {
    return neighbours_times(row_start_[i], row_split_[i], v);
  }
  /// Row i of D v over the neighbours of higher colour only.
  [[gnu::always_inline]] Vec3 upper_times(int i, const Vec3s& v) const {
    return neighbours_times(row_split_[i], row_start_[i + 1], v);
  }
  /// Vertices grouped by colour, in colour order: no two vertices of a group share an edge.
  const std::vector<std::vector<int>>& colors() const { return colors_; }
  /// The diagonal block of vertex i.
  const Mat3& diagonal(int i) const { return diagonal_[i]; }
  /// Calls f(j, D_ij) for each neighbour j of vertex i, in row order.
  template <class F>
  void for_each_link(int i, F&& f) const {
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
      const Neighbour& n = row_[k];
      f(n.vertex, n.is_first ? Mat3(edge_block_[n.edge]) : Mat3(edge_block_[n.edge].transpose()));
    }
  }

 private:
  [[gnu::always_inline]] Vec3 neighbours_times(int begin, int end, const Vec3s& v) const {
    Vec3 sum = Vec3::Zero();
    for (int k = begin; k < end; ++k) {
      const Neighbour& n = row_[k];
      sum.noalias() +=
          n.is_first ? Vec3(edge_block_[n.edge] * v[n.vertex]) : Vec3(edge_block_[n.edge].transpose() * v[n.vertex]);
    }
    return sum;
  }
  struct Neighbour {
    int vertex;  // the other end of the edge
    int edge;
    bool is_first;  // this row's vertex is the edge's `a`: the block is D_ab, else its transpose
  };
  struct Term {
    int element;  // a triangle, or a bending cell
    int a, b;     // its corners (a cell's: stencil slots): the block gets the (a, b) part
  };
  const ClothSystem& system_;
  std::vector<int> row_start_;  // #V + 1
  std::vector<int> row_split_;  // #V, first neighbour of higher colour
  std::vector<std::vector<int>> colors_;
  std::vector<Neighbour> row_;
  // Per vertex, then per link (edges, then wing-tip pairs): the (triangle, corner, corner) terms summed into its
  // block, in triangle order (a wing-tip link has none).
  std::vector<int> diagonal_terms_start_, edge_terms_start_;
  std::vector<Term> diagonal_terms_, edge_terms_;
  // Likewise the bending cells' terms, and their grad M per stencil vertex at the last assembly.
  std::vector<int> diagonal_cell_start_, link_cell_start_;
  std::vector<Term> diagonal_cell_terms_, link_cell_terms_;
  std::vector<Vec3> cell_gradient_;
  std::vector<Mat3> diagonal_, edge_block_;  // edge_block_: one per link
};

}  // namespace weft::model
