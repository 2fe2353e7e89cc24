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

std::string SelfContact::respond(const Vec3s& x, double t1, double dt, bool is_strain_within,
                                 response::ContactRounds& contact, Vec3s& v) {
  const int n = system_.vertex_count;
  const Vec3s start = v;
  repel(x, dt, contact.normal(), v);
  // Collision impulses move a few vertices against their neighbours, and may push one near an obstacle into it,
  // so collision resolution alternates with strain limiting and then obstacle contact, as obstacle contact alone
  // alternates with strain limiting (ContactRounds::respond_and_limit). Strain limiting leaves alone the direction a
  // vertex was pushed along, by an obstacle or by the other layer. A round ends with non-penetration, as
  // respond_and_limit's do; collisions get the last word, and a strain they leave over the limit rejects the step.
  Vec3s pressed = contact.normal();
  if (pressed.empty()) pressed.assign(n, Vec3::Zero());
  std::string why;
  std::vector<char> dirty, touched;  // what the last round's strain limiting and obstacle contact moved
  const auto collide = [&](const std::vector<char>* only) {
    if (resolve(x, dt, contact.normal(), v, pressed, why, only)) return true;
    if (why.empty()) why = "cloth-cloth collisions left";
    return false;
  };
  Vec3s later, limited;  // the velocities at a later round's start, and after its strain limiting
  // Velocities at which every edge was within the strain limit, if known: strain limiting then needs to look only
  // at the edges of vertices whose velocity changed since.
  const Vec3s* within = is_strain_within ? &start : nullptr;
  std::vector<char> moved;
  for (int round = 0; round < kRounds; ++round) {
    if (round > 0) later = v;
    const Vec3s& before = round == 0 ? start : later;
    if (!collide(round == 0 ? nullptr : &dirty)) return why;
    if (v == before) return {};  // no cloth-cloth contact, or none that the last round made
    if (round + 1 == kRounds) break;
    touched.assign(n, 0);
    if (within) {
      moved.assign(n, 0);
      for (int i = 0; i < n; ++i) moved[i] = v[i] != (*within)[i];
    }
    const response::StrainReport strain = contact.limit_strain(x, dt, pressed, touched, v, within ? &moved : nullptr);
    limited = v;
    within = strain.is_within ? &limited : nullptr;
    dirty.assign(n, 0);
    for (int i = 0; i < n; ++i) dirty[i] = touched[i] || v[i] != before[i];
    contact.respond(x, t1, dt, dirty, v);
    bool any = false;
    for (int i = 0; i < n; ++i) {
      if (v[i] != limited[i] && pressed[i] == Vec3::Zero() && !contact.normal().empty())
        pressed[i] = contact.normal()[i];
      any = (dirty[i] = touched[i] || v[i] != limited[i]) || any;
    }
    if (!any) return {};
  }
  // The cap: the last collisions may have pushed a vertex into an obstacle. Obstacle contact once more for the
  // vertices they moved, then the cloth-cloth pairs of those it moved, which are now held (pushed out of the
  // obstacle only).
  if (!contact.has_obstacles()) return {};
  moved.assign(n, 0);
  for (int i = 0; i < n; ++i) moved[i] = v[i] != start[i];
  const Vec3s before = v;
  contact.respond(x, t1, dt, moved, v);
  bool any = false;
  for (int i = 0; i < n; ++i) any = (moved[i] = v[i] != before[i]) || any;
  if (any && !collide(&moved)) return why;
  return {};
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
