#include "weft/collide/impact_zones.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numeric>

#include "weft/core/check.hpp"

namespace weft::collide {
namespace {

int find(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the smaller index is the root: deterministic
}

}  // namespace

void make_rigid(const std::vector<int>& zone, const Vec3s& x, const std::vector<double>& mass, Vec3s& v) {
  double m = 0.0;
  Vec3 x_cm = Vec3::Zero(), v_cm = Vec3::Zero();
  for (int i : zone) {
    WEFT_CHECK(mass[i] > 0.0);
    m += mass[i];
    x_cm += mass[i] * x[i];
    v_cm += mass[i] * v[i];
  }
  x_cm /= m;  // 3.13
  v_cm /= m;
  Vec3 L = Vec3::Zero();
  Mat3 I = Mat3::Zero();
  for (int i : zone) {
    const Vec3 r = x[i] - x_cm;
    L += mass[i] * r.cross(v[i] - v_cm);                                      // 3.15
    I += mass[i] * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());  // 3.16
  }
  // 3.14, omega = I^-1 L, by the symmetric eigendecomposition so that a singular I (collinear zone) gets the
  // pseudo-inverse: the axis along the line carries no angular momentum of these points.
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  const double largest = eig.eigenvalues().maxCoeff();
  Vec3 inv = Vec3::Zero();
  for (int k = 0; k < 3; ++k)
    if (eig.eigenvalues()[k] > 1e-12 * largest) inv[k] = 1.0 / eig.eigenvalues()[k];
  const Vec3 omega = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * L;
  for (int i : zone) v[i] = v_cm + omega.cross(x[i] - x_cm);  // 3.17
}

ZoneReport resolve_with_impact_zones(const Vec3s& x, const Tris& triangles, const std::vector<Edge>& edges,
                                     const std::vector<double>& mass, double dt, double min_distance,
                                     int max_iterations, Vec3s& v) {
  const int n = static_cast<int>(x.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> in_zone(n, 0);
  ZoneReport report;
  for (; report.iterations < max_iterations; ++report.iterations) {
    Vec3s x1(n);
    for (int i = 0; i < n; ++i) x1[i] = x[i] + dt * v[i];
    const StepCollisions c = step_collisions(x, x1, triangles, edges, min_distance);
    if (c.vertex_face.empty() && c.edge_edge.empty()) {
      report.is_resolved = true;
      break;
    }
    const auto join = [&](std::initializer_list<int> vertices) {
      const int first = *vertices.begin();
      for (int u : vertices) {
        unite(parent, first, u);
        in_zone[u] = 1;
      }
    };
    for (const auto& [p, f] : c.vertex_face) join({p, triangles[f][0], triangles[f][1], triangles[f][2]});
    for (const auto& [a, b] : c.edge_edge) join({edges[a][0], edges[a][1], edges[b][0], edges[b][1]});
    // Zones in order of their smallest vertex, each made rigid from the velocities as they are.
    std::vector<std::vector<int>> zones(n);
    for (int i = 0; i < n; ++i)
      if (in_zone[i]) zones[find(parent, i)].push_back(i);
    for (const std::vector<int>& zone : zones)
      if (!zone.empty()) make_rigid(zone, x, mass, v);
  }
  for (int i = 0; i < n; ++i) report.zone_vertices += in_zone[i];
  for (int i = 0; i < n; ++i) report.zones += in_zone[i] && find(parent, i) == i;
  return report;
}

}  // namespace weft::collide
