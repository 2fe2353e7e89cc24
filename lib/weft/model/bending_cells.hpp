#pragma once
// The curvature cells of the bending model: each vertex's share of the surface and the hinges around it.
//
// Bending energy of a plate without Poisson coupling in bending (Kirchhoff-Love with nu = 0; KES B is measured on a
// strip, per unit width, and fabrics show no anticlastic stiffening), S the shape operator (curvature tensor):
//   W = B/2 * integral |S|^2 dA = B/2 * integral (1/2 (tr S)^2 + |dev S|^2) dA,  |S|^2 = kappa_1^2 + kappa_2^2,
// with B the bending rigidity per unit width (N*m). Per vertex i, with A_i its mixed Voronoi area (Meyer et al.
// 2003, "Discrete Differential-Geometry Operators", Fig. 4):
// - tr S from the discrete Steiner formula of the hinges at the vertex (Grinspun et al. 2003, "Discrete Shells"):
//   M_i = sum over hinges e at i of |E_e| / 2 (theta_e - theta0_e), tr S ~ M_i / A_i;
// - dev S from the curvature tensor H that best explains those angles in least squares (weights |E_e|), each angle's
//   response to a constant H in the vertex's tangent plane computed from the rest state: exact for any constant
//   curvature on any triangulation. The trace alone (a Willmore energy) would let a strip curl across its width into a
//   saddle for free, which made a cantilever droop as if B were 0.8 of its value.
// So W = sum_i A_i B/2 ((M_i / A_i)^2 / 2 + |dev S_i|^2): per cell three channels, each a weighted sum of its hinges'
// angles. A weight per hinge instead (Bridson et al. 2003's |E|^2 / (|N1| + |N2|), seed equation 3.19) stores 0.56 to
// 1.5 times B/2 kappa^2 depending on the direction of the fold against the triangles.
// A boundary vertex misses the hinges of its boundary edges, so the Steiner sum does not hold there: its whole S comes
// from the fit, over its own hinges and its neighbours'. Rolled onto a cylinder, any mesh then stores B/2 kappa^2 per
// unit area to about 1% (tests/model/bending_resolution_test.cpp); each own hinge's residual against that fit gets a
// cell of its own (a fold zig-zagging along the edge, which the fit cannot see). At the edge of a pinned patch (a
// clamp) a cell has the area and hinges of the free side only, where the curvature is.
#include <array>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::model {

struct Hinge;

/// Channels of a cell: c_j = sum over its hinges of coef_j * (theta - theta0): M (m), and dev S's two parts (1/m).
inline constexpr int kChannels = 3;
using Channels = std::array<double, kChannels>;

/// One vertex's cell (or a boundary hinge's residual): W = sum_j stiffness_j / 2 * c_j^2, damping forces -sum_j
/// damping_j (dc_j/dt) grad c_j.
struct BendingCell {
  int vertex = 0;        ///< the centre
  Channels stiffness{};  ///< B / (2 A) (N/m) for M; 2 B A (N m^3) for the deviator's two parts
  Channels damping{};    ///< the Kelvin-Voigt time constant times the stiffness
};

/// All cells of a system, with their hinges and the vertices their curvature depends on.
struct BendingCells {
  std::vector<BendingCell> cell;
  std::vector<int> hinge_start, hinge;          ///< cell c's hinges: hinge[hinge_start[c] .. hinge_start[c + 1])
  std::vector<std::array<int, 4>> corner_slot;  ///< parallel to `hinge`: each corner's index in the cell's stencil
  std::vector<Channels> coef;                   ///< parallel to `hinge`: its coefficient in each channel
  std::vector<int> entry_cell;                  ///< parallel to `hinge`: the cell
  std::vector<int> entry_start, entries;        ///< hinge h's places in `hinge`: entries[entry_start[h] ..]
  std::vector<int> stencil_start, stencil;      ///< cell c's vertices, ascending
};

/// Mixed Voronoi area of each vertex, m^2 (Meyer et al. 2003): Voronoi regions of non-obtuse triangles, and for an
/// obtuse triangle half its area to the obtuse corner and a quarter to each other. Sums to the surface's area.
std::vector<double> mixed_areas(const Vec3s& x, const Tris& triangles, int vertex_count);

/// Builds the cells from the rest state. `is_boundary` marks vertices on an edge with one triangle; triangles and
/// hinges whose vertices are all pinned hold no bending (a clamp's cells take their free side only); `rigidity` (N*m)
/// and `damping_time` (s) are per vertex (its cloth's material).
BendingCells build_bending_cells(const Vec3s& rest, const Tris& triangles, const std::vector<Hinge>& hinges,
                                 const std::vector<char>& is_boundary, const std::vector<char>& is_pinned,
                                 const std::vector<double>& rigidity, const std::vector<double>& damping_time);

}  // namespace weft::model
