#include "weft/sim/world.hpp"

#include <cmath>
#include <limits>

#include "weft/core/error.hpp"
#include "weft/integrate/damped_solve.hpp"
#include "weft/integrate/strain_limit.hpp"
#include "weft/model/stability.hpp"
#include "weft/obstacle/build.hpp"

namespace weft::sim {
namespace {

// Contact and strain limiting alternate at most this often per step; 4 settles a drape over a sphere.
constexpr int kRespondRounds = 4;

bool is_finite(const Vec3s& a) {
  for (const Vec3& p : a)
    if (!p.allFinite()) return false;
  return true;
}

}  // namespace

World::World(const scene::Scene& scene)
    : system_(model::build_cloth_system(scene.cloths)),
      forces_(system_),
      obstacles_(obstacle::make_obstacles(scene)),
      solver_(scene.solver),
      gravity_(scene.gravity) {
  for (const scene::Obstacle& o : scene.obstacles) {
    response::ContactSettings c;
    if (o.friction) c.friction = *o.friction;
    if (o.tau) {
      c.tau = *o.tau;
      for (const scene::Cloth& cloth : scene.cloths)
        if (!(c.tau > cloth.material.thickness))
          throw InputError(o.pointer + "/tau: expected a band wider than the thickness of cloth '" + cloth.name +
                           "' (" + std::to_string(cloth.material.thickness) + " m), got " + std::to_string(c.tau));
    }
    contact_.push_back(c);
  }
  for (size_t ci = 0; ci < scene.cloths.size(); ++ci) {
    const int first = system_.cloths[ci].first_vertex;
    for (const scene::Pin& pin : scene.cloths[ci].pins) {
      PinTrack track;
      Vec3 centroid = Vec3::Zero();
      for (int v : pin.vertices) {
        track.vertices.push_back(first + v);
        centroid += system_.rest[first + v];
      }
      centroid /= double(pin.vertices.size());
      track.motion = obstacle::RigidMotion(pin.motion, Pose{}, centroid);
      pins_.push_back(std::move(track));
    }
  }
  state_.x = system_.rest;
  state_.v.assign(system_.vertex_count, Vec3::Zero());
  for (const PinTrack& p : pins_)
    for (int v : p.vertices) state_.v[v] = p.motion.velocity(state_.x[v], 0.0);

  // Stability of the explicit elastic part with implicit Kelvin-Voigt damping (model/stability.hpp).
  stable_dt_ = std::min(solver_.dt_max,
                        model::stable_timestep(model::stability_limits(system_), solver_.cfl, solver_.strain_limit));
  max_step_displacement_ =
      solver_.max_step_displacement > 0.0 ? solver_.max_step_displacement : 0.5 * system_.shortest_edge;
  forces_.elastic(state_.x, f_elastic_);
}

void World::pin_velocities(double t0, double t1, Vec3s& v_half, Vec3s& v_end) const {
  const double dt = t1 - t0;
  for (const PinTrack& p : pins_) {
    for (int v : p.vertices) {
      const Vec3 target = p.motion.point(system_.rest[v], t1);
      v_half[v] = (target - state_.x[v]) / dt;  // lands exactly on the pin's pose at t1
      v_end[v] = p.motion.velocity(target, t1);
    }
  }
}

response::ContactReport World::respond(double t1, double dt, const std::vector<char>& only, Vec3s& v) {
  if (obstacles_.empty()) return {};
  return response::respond_to_obstacles(system_, obstacles_, contact_, state_.x, t1, dt, only, contact_memory_, v);
}

Vec3s World::explicit_forces(const Vec3s& v) {
  Vec3s f;
  forces_.bending_damping(v, f);
  for (int i = 0; i < system_.vertex_count; ++i) f[i] += f_elastic_[i];
  return f;
}

StepReport World::step(double t1) {
  StepReport report;
  const State start = state_;
  const Vec3s warm_start_at_start = warm_start_;
  const double dt = t1 - state_.t, h = 0.5 * dt;
  const int n = system_.vertex_count;
  Vec3s pin_half(n, Vec3::Zero()), pin_end(n, Vec3::Zero()), v_half, v_end;
  pin_velocities(state_.t, t1, pin_half, pin_end);

  // Predict: elastic forces and bending damping at x_n explicitly, membrane damping implicitly
  // (Bridson et al. 2003, Sec. 4, step 1).
  Vec3s f_explicit = explicit_forces(state_.v);
  const integrate::SolveReport first =
      integrate::damped_half_step(system_, forces_, h, state_.v, f_explicit, gravity_, pin_half, solver_.cg_tolerance,
                                  solver_.cg_max_iterations, solve_work_, warm_start_, v_half);
  // Respond: obstacle contacts with interface forecasting, and strain limiting, alternated until neither
  // changes the other's result; the last word is non-penetration (step 2).
  response::ContactReport contact;
  contact_memory_.reset(n, obstacles_.size());
  std::vector<char> everyone, touched;  // after the first round only what strain limiting moved
  for (int round = 0; round < kRespondRounds; ++round) {
    contact = respond(t1, dt, round == 0 ? everyone : touched, v_half);
    touched.assign(n, 0);
    const integrate::StrainReport strain =
        integrate::limit_strain(system_, state_.x, dt, solver_.strain_limit, solver_.strain_iterations,
                                contact_memory_.normal, touched, v_half);
    if (strain.corrected_edges == 0) break;
    if (round + 1 == kRespondRounds) contact = respond(t1, dt, touched, v_half);
  }
  report.contacts = contact.contacts;
  const int unresolved = obstacles_.empty() ? 0 : response::unresolved_contacts(contact_memory_);
  // Advance positions (step 3).
  for (int i = 0; i < n; ++i) state_.x[i] += dt * v_half[i];
  if (!obstacles_.empty())
    for (int i = 0; i < n; ++i) v_half[i] -= contact_memory_.push[i];  // position correction is not velocity
  state_.t = t1;
  // Correct: elastic forces at x_{n+1}, damping implicit again (step 4).
  forces_.elastic(state_.x, f_elastic_);
  f_explicit = explicit_forces(v_half);
  const integrate::SolveReport second =
      integrate::damped_half_step(system_, forces_, h, v_half, f_explicit, gravity_, pin_end, solver_.cg_tolerance,
                                  solver_.cg_max_iterations, solve_work_, warm_start_, v_end);
  state_.v = std::move(v_end);
  report.cg_iterations = first.iterations + second.iterations;
  report.max_strain = integrate::max_edge_strain(system_, state_.x);

  if (unresolved > 0) {
    report.failed_stage = "obstacle contact";
    report.detail = std::to_string(unresolved) + " vertices still inside an obstacle";
  }
  if (report.failed_stage.empty() && !(is_finite(state_.x) && is_finite(state_.v))) {
    report.failed_stage = "nan";
    report.detail = "non-finite positions or velocities";
  }
  if (report.failed_stage.empty() && !(first.is_converged && second.is_converged)) {
    report.failed_stage = "integrate";
    report.detail = "damping solve did not converge (relative residual " +
                    std::to_string(std::max(first.relative_residual, second.relative_residual)) + ")";
  }
  // 1% of the limit absorbs the last contact pass's small moves along the normal.
  if (report.failed_stage.empty() && report.max_strain > solver_.strain_limit * 1.01) {
    report.failed_stage = "strain limit";
    report.detail =
        "max strain " + std::to_string(report.max_strain) + " over the limit " + std::to_string(solver_.strain_limit);
  }
  if (!report.failed_stage.empty()) {
    state_ = start;
    warm_start_ = warm_start_at_start;
    forces_.elastic(state_.x, f_elastic_);
    return report;
  }
  report.is_accepted = true;
  return report;
}

}  // namespace weft::sim
