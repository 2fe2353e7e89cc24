#include "weft/failsafe/self_contact.hpp"

#include <algorithm>

#include "weft/collision/pair_collisions.hpp"
#include "weft/failsafe/impact_zones.hpp"
#include "weft/response/collision_impulses.hpp"
#include "weft/response/repulsions.hpp"

namespace weft::failsafe {

SelfContact::SelfContact(const model::ClothSystem& system)
    : system_(system),
      cache_(system.triangles, system.rest, kMarginEdges * system.shortest_edge),
      audit_(system.rest, system.triangles) {
  mass_.resize(system.vertex_count);
  double friction_sum = 0.0;
  for (int i = 0; i < system.vertex_count; ++i) {
    mass_[i] = system.is_pinned[i] ? 0.0 : system.mass[i];
    thickness_ = std::max(thickness_, system.thickness[i]);
    friction_sum += system.friction[i];
  }
  friction_ = system.vertex_count > 0 ? friction_sum / system.vertex_count : 0.0;
  for (const model::TriangleRest& t : system.tri_rest) stiffness_ = std::max(stiffness_, t.k_stretch);
}

void SelfContact::repel(const Vec3s& x, double dt, const Vec3s& held, Vec3s& v) {
  const int n = system_.vertex_count;
  Vec3s x1(n);
  for (int i = 0; i < n; ++i) x1[i] = x[i] + dt * v[i];
  cache_.begin_step(x, x1);  // the step's reference motion, for every cover of the step
  cache_.cover(x, x1, 0.5 * thickness_);
  std::vector<char> changed(n, 0);
  response::apply_repulsions(cache_, x, mass_, held, {thickness_, stiffness_, friction_}, dt, v, changed);
}

bool SelfContact::resolve(const Vec3s& x, double dt, const Vec3s& held, Vec3s& v, Vec3s& pressed, std::string& why,
                          const std::vector<char>* dirty) {
  const int n = system_.vertex_count;
  Vec3s x1(n);
  const auto end_of_step = [&] {
    for (int i = 0; i < n; ++i) x1[i] = x[i] + dt * v[i];
  };
  // One impulse per colliding pair for a few rounds (Sec. 7.3); each round after the first tests only the pairs
  // whose velocities the last one changed.
  std::vector<char> changed = dirty ? *dirty : std::vector<char>(n, 0);
  bool is_first = dirty == nullptr;
  for (int round = 0; round < kImpulseRounds; ++round, is_first = false) {
    end_of_step();
    cache_.cover(x, x1, 0.0);
    const collision::TimedCollisions timed =
        collision::pair_collisions(cache_, x, x1, 0.0, is_first ? nullptr : &changed);
    const collision::StepCollisions& c = timed.pairs;
    if (c.vertex_face.empty() && c.edge_edge.empty()) return true;
    // The next round tests the pairs of every vertex found here, whether or not it got an impulse.
    changed.assign(n, 0);
    const Tris& tris = system_.triangles;
    const std::vector<proximity::Edge>& edges = cache_.bvh().edges();
    for (const auto& [p, f] : c.vertex_face)
      changed[p] = changed[tris[f][0]] = changed[tris[f][1]] = changed[tris[f][2]] = 1;
    for (const auto& [a, b] : c.edge_edge)
      changed[edges[a][0]] = changed[edges[a][1]] = changed[edges[b][0]] = changed[edges[b][1]] = 1;
    response::apply_collision_impulses(cache_.bvh(), timed, x, mass_, held, {0.1 * thickness_, friction_}, dt, v,
                                       changed, pressed);
  }
  // The failsafe: rigid impact zones (Sec. 7.4). A pinned vertex enters a zone with overwhelming mass, so the
  // zone follows its motion; an obstacle holds a zone up by its held vertices' normal impulses.
  std::vector<double> mass = mass_;
  for (double& m : mass)
    if (m <= 0.0) m = kPinnedMass;
  const ZoneReport z = resolve_with_impact_zones(cache_, x, mass, held, dt, 0.0, kZoneRounds, v, &changed);
  if (z.is_resolved) return true;
  why = "cloth-cloth collisions left after " + std::to_string(z.iterations) + " rounds of impact zones (" +
        std::to_string(z.zone_vertices) + " vertices in " + std::to_string(z.zones) + " zones)";
  return false;
}

int SelfContact::intersections(const Vec3s& x) const { return audit_.run(x).intersecting_pairs; }

}  // namespace weft::failsafe
