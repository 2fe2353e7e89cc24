#include "weft/model/bending_cells.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "weft/model/bending.hpp"
#include "weft/model/cloth_system.hpp"

namespace weft::model {

std::vector<double> mixed_areas(const Vec3s& x, const Tris& triangles, int vertex_count) {
  std::vector<double> area(vertex_count, 0.0);
  for (const Tri& t : triangles) {
    const Vec3 e[3] = {x[t[2]] - x[t[1]], x[t[0]] - x[t[2]], x[t[1]] - x[t[0]]};  // e[k] is opposite corner k
    const double a = 0.5 * e[1].cross(e[2]).norm();
    if (!(a > 0.0)) continue;
    // cot of the angle at corner k: -e[k+1].e[k+2] / |e[k+1] x e[k+2]| = -(e.e) / (2a).
    double cot[3];
    int obtuse = -1;
    for (int k = 0; k < 3; ++k) {
      const double d = -e[(k + 1) % 3].dot(e[(k + 2) % 3]);
      cot[k] = d / (2.0 * a);
      if (d < 0.0) obtuse = k;
    }
    for (int k = 0; k < 3; ++k) {
      if (obtuse >= 0) {
        area[t[k]] += k == obtuse ? 0.5 * a : 0.25 * a;
      } else {  // the corner's two edges, each with the cot of the angle facing it
        const int j = (k + 1) % 3, l = (k + 2) % 3;
        area[t[k]] += (e[l].squaredNorm() * cot[l] + e[j].squaredNorm() * cot[j]) / 8.0;
      }
    }
  }
  return area;
}

namespace {

// Per hinge of the cell centred at x_i (rest), its coefficients in the three channels: M's |E|/2 (`fitted_area` 0),
// or fitted_area times the fitted tr H, and the rows of the least-squares fit H = argmin sum_e |E_e| (theta_e - r_e .
// h)^2 that give dev S = ((H11 - H22) / 2, H12), where r_e . h is theta_e's response to the height field
// z = x^T H x / 2 in the tangent plane (h = (H11, H22, H12)).
// `residual`, when given, receives per own hinge k the row theta_k - r_k . h over the hinges (a fold the fit does not
// explain).
std::vector<Channels> cell_coefficients(const Vec3s& rest, int i, const Vec3& normal, const std::vector<Hinge>& hinges,
                                        const std::vector<int>& at, const std::vector<char>& is_own,
                                        const std::vector<char>& is_held, double fitted_area, double borrowed_weight,
                                        bool* is_full_rank, std::vector<std::vector<double>>* residual = nullptr) {
  // |E|, and for hinges borrowed from the neighbours of an interior vertex `borrowed_weight` times it: they then only
  // decide what the own hinges cannot see.
  const auto weight = [&](size_t k) { return 2.0 * hinges[at[k]].half_length * (is_own[k] ? 1.0 : borrowed_weight); };
  Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  std::vector<Eigen::Vector3d> response(at.size());
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < at.size(); ++k) {
    const Hinge& h = hinges[at[k]];
    const HingeModes m = hinge_modes(rest[h.v[0]], rest[h.v[1]], rest[h.v[2]], rest[h.v[3]]);
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (int j = 0; j < 4; ++j) {
      // At a clamp the held side stays in the clamp's plane, the centre's tangent plane: it does not follow the
      // curvature.
      if (is_held[i] && is_held[h.v[j]]) continue;
      const Vec3 d = rest[h.v[j]] - rest[i];
      const double p1 = d.dot(t1), p2 = d.dot(t2), un = m.u[j].dot(normal);
      r += 0.5 * un * Eigen::Vector3d(p1 * p1, p2 * p2, 2.0 * p1 * p2);  // dtheta = sum u_j . n z_j
    }
    response[k] = r;
    normal_matrix += weight(k) * r * r.transpose();
  }
  // Pseudo-inverse: a cell whose hinges cannot see some curvature (a corner) leaves that part out.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(normal_matrix);
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::Vector3d inverse = Eigen::Vector3d::Zero();
  int rank = 0;
  for (int j = 0; j < 3; ++j)
    if (eig.eigenvalues()[j] > 1e-9 * largest) inverse[j] = 1.0 / eig.eigenvalues()[j], ++rank;
  // Ill-conditioned (below 1e-4) counts as blind: its fit would amplify the angles' noise.
  *is_full_rank = rank == 3 && eig.eigenvalues().minCoeff() > 1e-4 * largest;
  const Eigen::Matrix3d pinv = eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
  // The fit's prediction of the own hinges' Steiner sum, sum_own |E|/2 r_e . h, is s . h.
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < at.size(); ++k)
    if (is_own[k]) s += hinges[at[k]].half_length * response[k];
  std::vector<Channels> coef(at.size());
  std::vector<Eigen::Vector3d> fit_row(at.size());
  for (size_t k = 0; k < at.size(); ++k) {
    const double half = hinges[at[k]].half_length;
    const Eigen::Vector3d p = pinv * (weight(k) * response[k]);
    fit_row[k] = p;
    // Boundary cells: M = A tr H + sum_own |E|/2 (theta - r . h), the fitted trace plus the own hinges' residuals, so
    // that a vertex's own fold shows in its cell as sharply as in the Steiner sum of an interior cell.
    const double own = is_own[k] ? half : 0.0;
    const double trace = fitted_area > 0.0 ? fitted_area * (p[0] + p[1]) + own - s.dot(p) : own;
    coef[k] = {trace, 0.5 * (p[0] - p[1]), p[2]};
  }
  if (residual) {
    residual->clear();
    for (size_t k = 0; k < at.size(); ++k) {
      if (!is_own[k]) continue;
      std::vector<double> row(at.size());
      for (size_t j = 0; j < at.size(); ++j) row[j] = (j == k ? 1.0 : 0.0) - response[k].dot(fit_row[j]);
      residual->push_back(std::move(row));
    }
  }
  return coef;
}

}  // namespace

BendingCells build_bending_cells(const Vec3s& rest, const Tris& triangles, const std::vector<Hinge>& hinges,
                                 const std::vector<char>& is_boundary, const std::vector<char>& is_pinned,
                                 const std::vector<double>& rigidity, const std::vector<double>& damping_time) {
  const int n = int(rest.size());
  // Held cloth does not bend: a cell at the edge of a pinned patch (a clamp) has the area and hinges of the free side
  // only, where its curvature is; counting the held side too would halve the clamp's stiffness.
  const auto is_held = [&](const auto& vertices) {
    return std::all_of(vertices.begin(), vertices.end(), [&](int v) { return is_pinned[v] != 0; });
  };
  Tris free_triangles;
  std::vector<char> in_held_triangle(n, 0);
  for (const Tri& t : triangles) {
    if (!is_held(t)) {
      free_triangles.push_back(t);
      continue;
    }
    for (int v : t) in_held_triangle[v] = 1;
  }
  const std::vector<double> area = mixed_areas(rest, free_triangles, n);
  // Hinges at each vertex (it is an end of their edge), in hinge order, and those of its ring (their edge faces it: it
  // is a wing tip); neighbours from the triangles.
  std::vector<std::vector<int>> at(n), ring(n), neighbours(n);
  for (int h = 0; h < int(hinges.size()); ++h) {
    if (is_held(hinges[h].v)) continue;
    at[hinges[h].v[2]].push_back(h);
    at[hinges[h].v[3]].push_back(h);
    ring[hinges[h].v[0]].push_back(h);
    ring[hinges[h].v[1]].push_back(h);
  }
  Vec3s normal(n, Vec3::Zero());  // area-weighted, at rest
  for (const Tri& t : triangles) {
    const Vec3 an = (rest[t[1]] - rest[t[0]]).cross(rest[t[2]] - rest[t[0]]);
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]), neighbours[t[k]].push_back(t[(k + 2) % 3]);
      normal[t[k]] += an;
    }
  }
  for (auto& q : neighbours) {
    std::sort(q.begin(), q.end());
    q.erase(std::unique(q.begin(), q.end()), q.end());
  }
  BendingCells cells;
  cells.hinge_start.push_back(0);
  cells.stencil_start.push_back(0);
  std::vector<std::vector<int>> entries_of(hinges.size());
  for (int i = 0; i < n; ++i) {
    // A boundary vertex lacks the hinges of its boundary edges: its curvature comes from the fit alone, over its own
    // hinges and its neighbours' (a wider stencil that sees every direction), as does the trace. An interior vertex
    // whose own hinges cannot see every part of S (a valence-4 vertex of a grid sees no twist) widens its fit to its
    // ring edges first, then, if that is not enough, alike. The ring adds one vertex per edge to the stencil where the
    // neighbours' hinges add the second ring, and a solve's rows grow with the stencil's square: on a 128 x 128 grid
    // a frame took 3.4 times as long with the neighbours.
    // A clamp vertex is an edge of the free cloth: its own hinges have a held wing that does not follow the bend, so
    // their Steiner sum reads less than A tr H (half, on a grid's clamp line); its trace comes from the fit, which
    // models the held wing, with its own hinges first (the neighbours' only where they are blind: the ring's choice
    // moved a 5 mm bias strip's droop by 0.9 deg). Reading the Steiner sum, that strip drooped 43.23 deg, 1.74 past
    // the elastica; with the fit, 42.78 deg, and the grid and unstructured strips also came closer (issue 27).
    const auto widened = [&](bool is_ring_only) {
      std::vector<int> fit = at[i];
      const auto add = [&](int h) {
        const Hinge& q = hinges[h];
        // A free vertex's fit assumes smooth curvature: a clamp's hinge, whose held wing does not follow it, is left
        // to the clamp's own cells.
        if (!is_pinned[i] && (is_held(std::array<int, 3>{q.v[0], q.v[2], q.v[3]}) ||
                              is_held(std::array<int, 3>{q.v[1], q.v[2], q.v[3]})))
          return;
        fit.push_back(h);
      };
      if (is_ring_only)
        for (int h : ring[i]) add(h);
      else
        for (int j : neighbours[i])
          for (int h : at[j]) add(h);
      std::sort(fit.begin(), fit.end());
      fit.erase(std::unique(fit.begin(), fit.end()), fit.end());
      return fit;
    };
    if (!(area[i] > 0.0)) continue;
    const bool is_edge = is_boundary[i] || (is_pinned[i] && in_held_triangle[i]);
    std::vector<int> fit = is_edge ? widened(false) : at[i];
    if (fit.empty()) continue;
    const double fitted_area = is_edge ? area[i] : 0.0;
    const Vec3 n_i = normal[i].normalized();
    std::vector<std::vector<double>> residual;
    const auto coefficients = [&](const std::vector<int>& list, bool* is_full_rank) {
      std::vector<char> is_own(list.size());
      for (size_t e = 0; e < list.size(); ++e) is_own[e] = std::binary_search(at[i].begin(), at[i].end(), list[e]);
      return cell_coefficients(rest, i, n_i, hinges, list, is_own, in_held_triangle, fitted_area,
                               is_boundary[i] ? 1.0 : 1e-3, is_full_rank, is_edge ? &residual : nullptr);
    };
    bool is_full_rank = false;
    std::vector<Channels> coef = coefficients(fit, &is_full_rank);
    for (const bool is_ring_only : {true, false}) {
      if (is_full_rank || is_edge) break;
      fit = widened(is_ring_only);
      coef = coefficients(fit, &is_full_rank);
    }
    std::vector<int> stencil;
    for (int h : fit) stencil.insert(stencil.end(), hinges[h].v.begin(), hinges[h].v.end());
    std::sort(stencil.begin(), stencil.end());
    stencil.erase(std::unique(stencil.begin(), stencil.end()), stencil.end());
    const auto add_cell = [&](const Channels& stiffness, const auto& coef_of) {
      const int c = int(cells.cell.size());
      Channels damping;
      for (int j = 0; j < kChannels; ++j) damping[j] = damping_time[i] * stiffness[j];
      cells.cell.push_back({i, stiffness, damping});
      for (size_t e = 0; e < fit.size(); ++e) {
        const int h = fit[e];
        std::array<int, 4> slot;
        for (int k = 0; k < 4; ++k)
          slot[k] = int(std::lower_bound(stencil.begin(), stencil.end(), hinges[h].v[k]) - stencil.begin());
        entries_of[h].push_back(int(cells.hinge.size()));
        cells.hinge.push_back(h);
        cells.entry_cell.push_back(c);
        cells.corner_slot.push_back(slot);
        cells.coef.push_back(coef_of(e));
      }
      cells.hinge_start.push_back(int(cells.hinge.size()));
      cells.stencil.insert(cells.stencil.end(), stencil.begin(), stencil.end());
      cells.stencil_start.push_back(int(cells.stencil.size()));
    };
    const double b = rigidity[i];
    add_cell({b / (2.0 * area[i]), 2.0 * b * area[i], 2.0 * b * area[i]}, [&](size_t e) { return coef[e]; });
    // A boundary cell's fit spans two rings, so it misses a fold that zig-zags from hinge to hinge along the edge (a
    // bias-cut strip of 5 mm drooped 1.4 deg further). Each own hinge's residual r = theta - r_e . h, the angle the
    // fit does not explain, carries half of Grinspun et al.'s (2003) hinge energy B/2 r^2 |E| / h_e, h_e = (A1 + A2)
    // / (3 |E|), the other half being the other end's. A constant curvature leaves no residual: a smooth bend pays
    // nothing more.
    size_t own = 0;
    for (size_t e = 0; e < fit.size() && !residual.empty(); ++e) {
      const Hinge& h = hinges[fit[e]];
      if (!std::binary_search(at[i].begin(), at[i].end(), fit[e])) continue;
      const auto wing = [&](int tip) {
        return 0.5 * (rest[h.v[2]] - rest[tip]).cross(rest[h.v[3]] - rest[tip]).norm();
      };
      const double length = 2.0 * h.half_length, k = 0.5 * b * 3.0 * length * length / (wing(h.v[0]) + wing(h.v[1]));
      const std::vector<double>& row = residual[own++];
      add_cell({k, 0.0, 0.0}, [&](size_t j) { return Channels{row[j], 0.0, 0.0}; });
    }
  }
  cells.entry_start.push_back(0);
  for (const auto& e : entries_of) {
    cells.entries.insert(cells.entries.end(), e.begin(), e.end());
    cells.entry_start.push_back(int(cells.entries.size()));
  }
  return cells;
}

}  // namespace weft::model
