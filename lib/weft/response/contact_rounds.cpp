#include "weft/response/contact_rounds.hpp"

#include <algorithm>

#include "weft/scene/check_contact_bands.hpp"

namespace weft::response {

ContactRounds::ContactRounds(const scene::Scene& scene, const model::ClothSystem& system,
                             const obstacle::Obstacles& obstacles)
    : system_(system),
      obstacles_(obstacles),
      strain_limit_(scene.solver.strain_limit),
      strain_iterations_(scene.solver.strain_iterations) {
  scene::check_contact_bands(scene);
  for (const scene::Obstacle& o : scene.obstacles) {
    ContactSettings c;
    if (o.friction) c.friction = *o.friction;
    c.is_forecasting = o.is_forecasting;
    if (o.tau) c.tau = *o.tau;
    settings_.push_back(c);
  }
  for (const ContactSettings& c : settings_)
    for (const scene::Cloth& cloth : scene.cloths)
      widest_band_ = std::max(widest_band_, c.tau > 0.0 ? c.tau : 2.0 * cloth.material.thickness);
}

ContactReport ContactRounds::respond(const Vec3s& x, double t1, double dt, const std::vector<char>& only, Vec3s& v) {
  if (obstacles_.empty()) return {};
  return respond_to_obstacles(system_, obstacles_, settings_, x, t1, dt, only, memory_, v);
}

StrainReport ContactRounds::limit_strain(const Vec3s& x, double dt, const Vec3s& contact_normal,
                                         std::vector<char>& touched, Vec3s& v, const std::vector<char>* moved) {
  return response::limit_strain(system_, x, dt, strain_limit_, strain_iterations_, contact_normal, touched, v,
                                memory_.push, moved);
}

Responded ContactRounds::respond_and_limit(const Vec3s& x, double t1, double dt, bool is_strict, Vec3s& v) {
  const int n = system_.vertex_count;
  memory_.reset(n, obstacles_.size());
  std::vector<char> everyone, touched;  // after the first round only what strain limiting moved
  Responded out;
  for (int round = 0; round < kRounds; ++round) {
    respond(x, t1, dt, round == 0 ? everyone : touched, v);
    touched.assign(n, 0);
    const StrainReport strain = limit_strain(x, dt, memory_.normal, touched, v);
    if (strain.corrected_edges == 0) {
      out.is_strain_within = true;
      break;
    }
    if (round + 1 == kRounds) respond(x, t1, dt, touched, v);  // the last word is non-penetration
  }
  if (obstacles_.empty()) return out;
  if (!is_strict) {
    out.is_strain_within = false;
    // No dt resolved this step (a pinch): the strain limit gets the last word, unblocked by contact, so the cloth
    // cannot be stretched without bound between two moving parts; what is left inside is counted, and the next
    // steps push it out.
    touched.assign(n, 0);
    limit_strain(x, dt, {}, touched, v);
    mark_inside(system_, obstacles_, x, t1, dt, v, memory_);
  }
  out.unresolved = unresolved_contacts(memory_);
  return out;
}

}  // namespace weft::response
