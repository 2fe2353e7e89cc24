#include "weft/failsafe/impact_zones.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numeric>

#include "weft/collision/pair_collisions.hpp"
#include "weft/core/check.hpp"

namespace weft::failsafe {
namespace {

// Projected Gauss-Seidel sweeps: most zones settle within 10; the rest end within 0.2% of their speed, which the
// obstacle pass after cloth-cloth contact takes up.
constexpr int kHoldPasses = 100;

int find(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the smaller index is the root: deterministic
}

// Obstacle contact on the rigid zone: a held vertex i (outward normal n_i) keeps at least the normal velocity
// c_i = v_i . n_i that obstacle contact gave it. Normal impulses lambda_i >= 0 at those points, by projected
// Gauss-Seidel on the zone's six degrees of freedom, as a rigid-body contact solver does; they change the zone's
// momentum only along the normals, so a zone resting on the ground keeps its horizontal momentum. (Following the
// held vertices at overwhelming mass instead gave the zone their motion from nowhere: a pile slid on the ground.)
void hold_up(const std::vector<int>& zone, const Vec3s& x, const std::vector<double>& mass, const Vec3& x_cm, double m,
             const Mat3& I_inv, const Vec3s& held, const Vec3s& v, Vec3& v_cm, Vec3& omega) {
  struct Contact {
    Vec3 r, n;
    double target, inv_k, lambda;
  };
  std::vector<Contact> contacts;
  for (int i : zone)
    if (mass[i] >= kPinnedMass) return;  // a pin's motion is not the obstacle's to change
  for (int i : zone) {
    if (held[i] == Vec3::Zero()) continue;
    const Vec3 r = x[i] - x_cm, n = held[i].normalized();
    const Vec3 rn = r.cross(n);
    contacts.push_back({r, n, v[i].dot(n), 1.0 / (1.0 / m + rn.dot(I_inv * rn)), 0.0});
  }
  if (contacts.empty()) return;
  double speed = 0.0;  // m/s, the scale of the tolerance
  for (int i : zone) speed = std::max(speed, v[i].norm());
  const double tolerance = 1e-9 * speed;
  for (int pass = 0; pass < kHoldPasses; ++pass) {
    double worst = 0.0;
    for (Contact& c : contacts) {
      const double shortfall = c.target - (v_cm + omega.cross(c.r)).dot(c.n);
      const double lambda = std::max(0.0, c.lambda + shortfall * c.inv_k);
      const double d = lambda - c.lambda;
      c.lambda = lambda;
      v_cm += (d / m) * c.n;
      omega += I_inv * (d * c.r.cross(c.n));
      worst = std::max(worst, shortfall);
    }
    if (worst <= tolerance) break;
  }
}

}  // namespace

void make_rigid(const std::vector<int>& zone, const Vec3s& x, const std::vector<double>& mass, Vec3s& v,
                const Vec3s& held) {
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
  const Mat3 I_inv = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  Vec3 omega = I_inv * L;
  if (!held.empty()) hold_up(zone, x, mass, x_cm, m, I_inv, held, v, v_cm, omega);
  for (int i : zone) v[i] = v_cm + omega.cross(x[i] - x_cm);  // 3.17
}

ZoneReport resolve_with_impact_zones(proximity::PairCache& cache, const Vec3s& x, const std::vector<double>& mass,
                                     const Vec3s& held, double dt, double min_distance, int max_iterations, Vec3s& v,
                                     const std::vector<char>* changed) {
  const int n = static_cast<int>(x.size());
  const Tris& triangles = cache.bvh().triangles();
  const std::vector<proximity::Edge>& edges = cache.bvh().edges();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> in_zone(n, 0), dirty(n, 0);
  std::vector<int> zone_of(n, -1);  // the zone's root, -1 outside zones; read by the parallel narrow phase
  // A pair inside one zone moves by one affine map of positive determinant (v_cm + omega x r over dt), which keeps
  // it apart if it was apart at the start: it needs no test, and a conservative CCD would flag it for ever when
  // its primitives are closer than the CCD's tolerance.
  const auto same_zone = [&](const std::array<int, 4>& q) {
    return zone_of[q[0]] >= 0 && zone_of[q[1]] == zone_of[q[0]] && zone_of[q[2]] == zone_of[q[0]] &&
           zone_of[q[3]] == zone_of[q[0]];
  };
  ZoneReport report;
  Vec3s x1(n);
  for (; report.iterations < max_iterations; ++report.iterations) {
    for (int i = 0; i < n; ++i) x1[i] = x[i] + dt * v[i];
    for (int i = 0; i < n; ++i) zone_of[i] = in_zone[i] ? find(parent, i) : -1;
    // The first round tests every pair (or those with a `changed` vertex); later ones only pairs with a vertex
    // whose velocity the last round changed.
    cache.cover(x, x1, 0.5 * min_distance);
    const collision::StepCollisions c =
        collision::pair_collisions(cache, x, x1, min_distance, report.iterations == 0 ? changed : &dirty, same_zone)
            .pairs;
    if (c.vertex_face.empty() && c.edge_edge.empty()) {
      report.is_resolved = true;
      break;
    }
    std::vector<int> touched;
    const auto join = [&](std::initializer_list<int> vertices) {
      const int first = *vertices.begin();
      for (int u : vertices) {
        unite(parent, first, u);
        in_zone[u] = 1;
        touched.push_back(u);
      }
    };
    for (const auto& [p, f] : c.vertex_face) join({p, triangles[f][0], triangles[f][1], triangles[f][2]});
    for (const auto& [a, b] : c.edge_edge) join({edges[a][0], edges[a][1], edges[b][0], edges[b][1]});
    // The zones this round merged into, in order of their smallest vertex, each made rigid from the velocities as
    // they are; the others are rigid already.
    std::vector<char> is_touched_root(n, 0);
    for (int u : touched) is_touched_root[find(parent, u)] = 1;
    std::vector<std::vector<int>> zones(n);
    for (int i = 0; i < n; ++i) {
      dirty[i] = in_zone[i] && is_touched_root[find(parent, i)];
      if (dirty[i]) zones[find(parent, i)].push_back(i);
    }
    for (const std::vector<int>& zone : zones)
      if (!zone.empty()) make_rigid(zone, x, mass, v, held);
  }
  for (int i = 0; i < n; ++i) report.zone_vertices += in_zone[i];
  for (int i = 0; i < n; ++i) report.zones += in_zone[i] && find(parent, i) == i;
  return report;
}

}  // namespace weft::failsafe
