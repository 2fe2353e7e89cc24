#include "weft/response/collision_impulses.hpp"

#include <array>
#include <cmath>

#include "weft/collision/ccd.hpp"
#include "weft/core/closest_point.hpp"
#include "weft/response/pair_impulse.hpp"

namespace weft::response {
namespace {

// A colliding pair at its time of impact, its normal oriented by the side the first primitive was on at the start;
// gap0 is the start's signed gap along it.
struct Contact {
  PairFrame frame;
  double gap0 = 0.0;
};

// The pair's contact, or false when it no longer collides or has no usable normal (left to the zones). With
// `known_toi`, the pair is known to collide at the velocities v and the CCD that found it gave that time.
bool contact_at_impact(const Vec3s& x, const Vec3s& v, double dt, const std::array<int, 4>& q, bool is_vertex_face,
                       const double* known_toi, Contact& c) {
  std::array<Vec3, 4> a, b;
  for (int k = 0; k < 4; ++k) {
    a[k] = x[q[k]];
    b[k] = x[q[k]] + dt * v[q[k]];
  }
  const collision::CcdSettings settings = collision::step_ccd_settings();
  double toi = known_toi ? *known_toi : 0.0;
  if (!known_toi && !(is_vertex_face ? collision::vertex_face_ccd(a, b, 0.0, &toi, settings)
                                     : collision::edge_edge_ccd(a, b, 0.0, &toi, settings)))
    return false;
  std::array<Vec3, 4> at;
  for (int k = 0; k < 4; ++k) at[k] = a[k] + toi * (b[k] - a[k]);
  Vec3 n;
  if (is_vertex_face) {
    const TrianglePoint p = closest_point_on_triangle(at[0], at[1], at[2], at[3]);
    c.frame.alpha = {1.0, -p.barycentric[0], -p.barycentric[1], -p.barycentric[2]};
    n = (at[2] - at[1]).cross(at[3] - at[1]);
  } else {
    const SegmentPoints s = closest_points_on_segments(at[0], at[1], at[2], at[3]);
    c.frame.alpha = {1.0 - s.s, s.s, -(1.0 - s.u), -s.u};
    n = (at[1] - at[0]).cross(at[3] - at[2]);
    if (n.norm() <= 1e-12 * (at[1] - at[0]).norm() * (at[3] - at[2]).norm()) {  // parallel: the gap's direction
      n = Vec3::Zero();
      for (int k = 0; k < 4; ++k) n += c.frame.alpha[k] * a[k];
    }
  }
  if (!(n.norm() > 0.0)) return false;
  n.normalize();
  Vec3 gap = Vec3::Zero(), rel = Vec3::Zero();
  for (int k = 0; k < 4; ++k) {
    gap += c.frame.alpha[k] * a[k];
    rel += c.frame.alpha[k] * v[q[k]];
  }
  // The first primitive was on the side the start's gap says; at zero gap, the side it came from.
  const double side = gap.dot(n) != 0.0 ? gap.dot(n) : -rel.dot(n);
  c.frame.normal = side >= 0.0 ? n : Vec3(-n);
  c.gap0 = gap.dot(c.frame.normal);
  c.frame.vertex = q;
  return true;
}

}  // namespace

int apply_collision_impulses(const proximity::MeshBvh& bvh, const collision::TimedCollisions& found, const Vec3s& x,
                             const std::vector<double>& mass, const Vec3s& held, const ImpulseSettings& settings,
                             double dt, Vec3s& v, std::vector<char>& changed, Vec3s& pressed) {
  const Tris& triangles = bvh.triangles();
  const std::vector<proximity::Edge>& edges = bvh.edges();
  struct Pair {
    std::array<int, 4> q;
    bool is_vertex_face;
    double toi;
  };
  std::vector<Pair> pairs;
  for (size_t k = 0; k < found.pairs.vertex_face.size(); ++k) {
    const auto& [p, f] = found.pairs.vertex_face[k];
    pairs.push_back({{p, triangles[f][0], triangles[f][1], triangles[f][2]}, true, found.vertex_face_toi[k]});
  }
  for (size_t k = 0; k < found.pairs.edge_edge.size(); ++k) {
    const auto& [i, j] = found.pairs.edge_edge[k];
    pairs.push_back({{edges[i][0], edges[i][1], edges[j][0], edges[j][1]}, false, found.edge_edge_toi[k]});
  }
  // The impulses go one pair after the other (Gauss-Seidel), each seeing the velocities the earlier ones left. A
  // pair no earlier impulse moved still collides at the time its detection found; the others are tested again.
  std::vector<char> moved(v.size(), 0);
  int applied = 0;
  for (const Pair& p : pairs) {
    const std::array<int, 4>& q = p.q;
    const bool is_moved = moved[q[0]] || moved[q[1]] || moved[q[2]] || moved[q[3]];
    Contact c;
    if (!contact_at_impact(x, v, dt, q, p.is_vertex_face, is_moved ? nullptr : &p.toi, c)) continue;
    const PairMotion m = pair_motion(c.frame, mass, held, v);
    // The normal velocity that ends the step at the separation, to first order in the motion.
    const double wanted = (settings.separation - c.gap0) / dt;
    if (m.weight <= 0.0 || m.rel_n >= wanted) continue;
    const double push = wanted - m.rel_n;
    apply_pair_change(c.frame, m, push, push, settings.friction, v, changed);
    for (int k = 0; k < 4; ++k) {
      moved[q[k]] = 1;
      if (m.inv_mass[k] > 0.0 && c.frame.alpha[k] != 0.0 && pressed[q[k]] == Vec3::Zero())
        pressed[q[k]] = c.frame.alpha[k] > 0.0 ? c.frame.normal : Vec3(-c.frame.normal);
    }
    ++applied;
  }
  return applied;
}

}  // namespace weft::response
