#include "weft/sim/self_contact.hpp"

#include <algorithm>

#include "weft/collide/impact_zones.hpp"
#include "weft/collide/intersection_audit.hpp"
#include "weft/collide/repulsions.hpp"

namespace weft::sim {

SelfContact::SelfContact(const model::ClothSystem& system)
    : system_(system), edges_(collide::unique_edges(system.triangles)) {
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

bool SelfContact::respond(const Vec3s& x, double dt, const Vec3s& held, Vec3s& v, std::string& why) const {
  std::vector<double> mass = mass_;
  for (size_t i = 0; i < held.size(); ++i)
    if (held[i] != Vec3::Zero()) mass[i] = 0.0;
  collide::apply_repulsions(x, system_.triangles, edges_, mass, {thickness_, stiffness_, friction_}, dt, v);
  // A pinned or held vertex enters a zone as a vertex of overwhelming mass, so the zone follows its motion.
  for (double& m : mass)
    if (m <= 0.0) m = 1e30;
  const collide::ZoneReport z =
      collide::resolve_with_impact_zones(x, system_.triangles, edges_, mass, dt, 0.0, kZoneRounds, v);
  if (z.is_resolved) return true;
  why = "cloth-cloth collisions left after " + std::to_string(z.iterations) + " rounds of impact zones (" +
        std::to_string(z.zone_vertices) + " vertices in " + std::to_string(z.zones) + " zones)";
  return false;
}

int SelfContact::intersections(const Vec3s& x) const {
  return collide::audit_self_intersections(x, system_.triangles).intersecting_pairs;
}

}  // namespace weft::sim
