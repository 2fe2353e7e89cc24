#include "weft/sim/world.hpp"

#include <cmath>
#include <limits>

#include "weft/core/error.hpp"
#include "weft/integrate/damped_solve.hpp"
#include "weft/model/stability.hpp"
#include "weft/obstacle/build.hpp"
#include "weft/response/strain_limit.hpp"

namespace weft::sim {
namespace {

// Contact and strain limiting alternate at most this often per step; 4 settles a drape over a sphere.
constexpr int kRespondRounds = 4;
// Cloth-cloth collisions, strain limiting and obstacle contact alternate at most this often. A pinch's excess
// strain about halves per round: with 6 rounds and obstacle contact only after them, 29 of the drape's steps were
// rejected; now 1.
constexpr int kSelfRounds = 10;

bool is_finite(const Vec3s& a) {
  for (const Vec3& p : a)
    if (!p.allFinite()) return false;
  return true;
}

}  // namespace

World::World(const scene::Scene& scene)
    : system_(model::build_cloth_system(scene.cloths)),
      forces_(system_, scene.solver.integrator == scene::Integrator::kBackwardEuler),
      obstacles_(obstacle::make_obstacles(scene)),
      sticky_(scene, system_),
      solver_(scene.solver),
      gravity_(scene.gravity) {
  for (const scene::Obstacle& o : scene.obstacles) {
    response::ContactSettings c;
    if (o.friction) c.friction = *o.friction;
    c.is_forecasting = o.is_forecasting;
    if (o.tau) {
      c.tau = *o.tau;
      for (const scene::Cloth& cloth : scene.cloths)
        if (!(c.tau > cloth.material.thickness))
          throw InputError(o.pointer + "/tau: expected a band wider than the thickness of cloth '" + cloth.name +
                           "' (" + std::to_string(cloth.material.thickness) + " m), got " + std::to_string(c.tau));
    }
    contact_.push_back(c);
    obstacle_pointers_.push_back(o.pointer);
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
      track.obstacle = pin.target.obstacle_index;
      pins_.push_back(std::move(track));
    }
  }
  if (solver_.self_collision) self_contact_.emplace(system_);
  state_.x = system_.rest;
  state_.v.assign(system_.vertex_count, Vec3::Zero());
  for (const PinTrack& p : pins_)
    for (int v : p.vertices) state_.v[v] = p.motion.velocity(state_.x[v], 0.0);

  // Stability of the explicit elastic part with implicit Kelvin-Voigt damping (model/stability.hpp).
  const model::StabilityLimits limits = model::stability_limits(system_);
  stable_dt_ = std::min(solver_.dt_max, solver_.integrator == scene::Integrator::kBackwardEuler
                                            ? model::backward_euler_timestep(limits, solver_.cfl, solver_.strain_limit)
                                            : model::stable_timestep(limits, solver_.cfl, solver_.strain_limit));
  max_step_displacement_ =
      solver_.max_step_displacement > 0.0 ? solver_.max_step_displacement : 0.5 * system_.shortest_edge;
  for (size_t k = 0; k < contact_.size(); ++k)
    for (const scene::Cloth& cloth : scene.cloths)
      widest_band_ = std::max(widest_band_, contact_[k].tau > 0.0 ? contact_[k].tau : 2.0 * cloth.material.thickness);
  forces_.elastic(state_.x, f_elastic_);
  prepare(0.0, 0.0);
  // Pins on obstacles ride on the surface points they start at.
  for (PinTrack& p : pins_) {
    if (p.obstacle < 0) continue;
    Vec3s at;
    for (int v : p.vertices) at.push_back(state_.x[v]);
    p.bindings = obstacles_[p.obstacle]->bind(at, 0.0);
  }
}

void World::restore(const State& state, const Vec3s& warm_start, const std::vector<Attachments>& zones,
                    const PairList& pairs) {
  const size_t n = system_.vertex_count;
  if (state.x.size() != n || state.v.size() != n || !(warm_start.empty() || warm_start.size() == n))
    throw InputError("the checkpoint holds " + std::to_string(state.x.size()) + " vertices, the scene " +
                     std::to_string(n));
  if (self_contact_)
    self_contact_->restore_pair_list(pairs);
  else if (!pairs.room_centers.empty())
    throw InputError("the checkpoint holds a cloth-cloth pair list, the scene has no self-collision");
  sticky_.restore(zones);
  state_ = state;
  warm_start_ = warm_start;
  forces_.elastic(state_.x, f_elastic_);  // as the last step left it: a function of the positions
}

void World::prepare(double t0, double t1) {
  if (obstacles_.empty()) return;
  const Box3 box = reach(t1 - t0);
  for (size_t k = 0; k < obstacles_.size(); ++k) {
    try {
      obstacles_[k]->prepare(t0, t1, box);
    } catch (const InputError& e) {  // a deforming mesh that turns bad (a frame of a sequence)
      throw InputError(obstacle_pointers_[k] + "/shape/mesh: " + e.what());
    }
  }
}

obstacle::FieldStats World::take_field_stats() {
  obstacle::FieldStats total;
  for (auto& o : obstacles_) {
    const obstacle::FieldStats s = o->take_field_stats();
    total.has_field = total.has_field || s.has_field;
    total.builds += s.builds;
    total.build_seconds += s.build_seconds;
    total.voxels += s.voxels;
  }
  return total;
}

Box3 World::reach(double duration) const {
  Box3 box;
  double speed = 0.0;
  for (int i = 0; i < system_.vertex_count; ++i) {
    box.extend(state_.x[i]);
    speed = std::max(speed, state_.v[i].norm());
  }
  const double margin =
      (speed + 0.5 * gravity_.norm() * duration) * duration + 2.0 * max_step_displacement_ + widest_band_;
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

double World::obstacle_speed(double t0, double t1) const {
  const Box3 box = reach(t1 - t0);
  double speed = 0.0;
  for (const auto& o : obstacles_) speed = std::max(speed, o->max_speed(box, t0, t1));
  return speed;
}

void World::pin_velocities(double t0, double t1, Vec3s& v_half, Vec3s& v_end) const {
  const double dt = t1 - t0;
  for (const PinTrack& p : pins_) {
    if (p.obstacle >= 0) {
      const Vec3s a = obstacles_[p.obstacle]->bound_points(p.bindings, t0);
      const Vec3s b = obstacles_[p.obstacle]->bound_points(p.bindings, t1);
      for (size_t i = 0; i < p.vertices.size(); ++i) {
        v_half[p.vertices[i]] = (b[i] - state_.x[p.vertices[i]]) / dt;  // lands on the surface point at t1
        v_end[p.vertices[i]] = (b[i] - a[i]) / dt;
      }
      continue;
    }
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
  if (forces_.is_bending_implicit()) return f_elastic_;  // bending damping is in the solve's matrix
  Vec3s f;
  forces_.bending_damping(v, f);
  for (int i = 0; i < system_.vertex_count; ++i) f[i] += f_elastic_[i];
  return f;
}

StepReport World::step(double t1, bool is_strict) {
  const State start = state_;
  const Vec3s warm_start_at_start = warm_start_;
  const double dt = t1 - state_.t;
  const double t0 = state_.t;
  Vec3s pin_half(system_.vertex_count, Vec3::Zero()), pin_end(system_.vertex_count, Vec3::Zero()), v_half;
  prepare(t0, t1);
  pin_velocities(t0, t1, pin_half, pin_end);

  // Predict: elastic forces and bending damping at x_n explicitly, membrane damping implicitly
  // (Bridson et al. 2003, Sec. 4, step 1); or the whole step by backward Euler.
  const bool is_backward_euler = solver_.integrator == scene::Integrator::kBackwardEuler;
  const integrate::SolveReport first =
      is_backward_euler ? implicit_step(dt, state_.v, pin_half, v_half) : half_step(dt, state_.v, pin_half, v_half);
  // Attach: sticky zones pull toward their targets, implicitly per point (response/sticky_zones.hpp).
  if (!sticky_.empty()) sticky_.pull(obstacles_, state_.x, t0, t1, v_half);
  // Respond: obstacle contact with interface forecasting, alternated with strain limiting (step 2).
  const Responded responded = respond_and_limit(t1, dt, v_half, is_strict);
  // Cloth-cloth contact last, as Bridson et al. 2002 order it: repulsions, then collisions until none is left.
  const std::string self_contact_failure =
      self_contact_ ? respond_to_self(t1, dt, responded.is_strain_within, v_half) : std::string();
  // Advance positions; the contact's position correction is not kept as velocity (step 3).
  advance(t1, dt, v_half);
  // Correct: elastic forces at x_{n+1}, membrane damping implicit again (step 4); backward Euler keeps its
  // velocity.
  forces_.elastic(state_.x, f_elastic_);
  integrate::SolveReport second;
  second.is_converged = true;  // backward Euler has no second solve
  if (is_backward_euler) {
    state_.v = v_half;
    for (const PinTrack& p : pins_)
      for (int v : p.vertices) state_.v[v] = pin_end[v];
  } else {
    second = half_step(dt, v_half, pin_end, state_.v);
  }

  StepReport report = judge(first, second, responded.unresolved, is_strict, self_contact_failure);
  if (!report.is_accepted) {
    state_ = start;
    warm_start_ = warm_start_at_start;
    forces_.elastic(state_.x, f_elastic_);
    return report;
  }
  // Sticky points pulled too far let go, once the step stands.
  if (!sticky_.empty()) sticky_.let_go(obstacles_, state_.x, t0, t1);
  return report;
}

integrate::SolveReport World::implicit_step(double dt, const Vec3s& v_in, const Vec3s& pinned, Vec3s& v_out) {
  // Linearised backward Euler (Baraff and Witkin 1998), one Newton step: M (v1 - v0) = dt (f(x0) - dt K v1 - D v1)
  // with K the Gauss-Newton stiffness of membrane and hinges and D their damping (the membrane's D = tau K), i.e.
  // (M + dt D + dt^2 K) v1 = M v0 + dt f(x0): the damped solve over the whole step, every force implicit.
  forces_.set_stiffness_time(dt);
  const Vec3s f_explicit = explicit_forces(v_in);
  const integrate::SolveReport r =
      integrate::damped_half_step(system_, forces_, dt, v_in, f_explicit, gravity_, pinned, solver_.cg_tolerance,
                                  solver_.cg_max_iterations, solve_work_, warm_start_, v_out);
  return r;
}

integrate::SolveReport World::half_step(double dt, const Vec3s& v_in, const Vec3s& pinned, Vec3s& v_out) {
  const Vec3s f_explicit = explicit_forces(v_in);
  return integrate::damped_half_step(system_, forces_, 0.5 * dt, v_in, f_explicit, gravity_, pinned,
                                     solver_.cg_tolerance, solver_.cg_max_iterations, solve_work_, warm_start_, v_out);
}

World::Responded World::respond_and_limit(double t1, double dt, Vec3s& v, bool is_strict) {
  const int n = system_.vertex_count;
  contact_memory_.reset(n, obstacles_.size());
  std::vector<char> everyone, touched;  // after the first round only what strain limiting moved
  Responded out;
  for (int round = 0; round < kRespondRounds; ++round) {
    respond(t1, dt, round == 0 ? everyone : touched, v);
    touched.assign(n, 0);
    const response::StrainReport strain =
        response::limit_strain(system_, state_.x, dt, solver_.strain_limit, solver_.strain_iterations,
                               contact_memory_.normal, touched, v, contact_memory_.push);
    if (strain.corrected_edges == 0) {
      out.is_strain_within = true;
      break;
    }
    if (round + 1 == kRespondRounds) respond(t1, dt, touched, v);  // the last word is non-penetration
  }
  if (obstacles_.empty()) return out;
  if (!is_strict) {
    out.is_strain_within = false;
    // No dt resolved this step (a pinch): the strain limit gets the last word, unblocked by contact, so the cloth
    // cannot be stretched without bound between two moving parts; what is left inside is counted, and the next
    // steps push it out.
    touched.assign(n, 0);
    response::limit_strain(system_, state_.x, dt, solver_.strain_limit, solver_.strain_iterations, {}, touched, v,
                           contact_memory_.push);
    response::mark_inside(system_, obstacles_, state_.x, t1, dt, v, contact_memory_);
  }
  out.unresolved = response::unresolved_contacts(contact_memory_);
  return out;
}

std::string World::respond_to_self(double t1, double dt, bool is_strain_within, Vec3s& v) {
  const int n = system_.vertex_count;
  const Vec3s start = v;
  self_contact_->repel(state_.x, dt, contact_memory_.normal, v);
  // Collision impulses move a few vertices against their neighbours, and may push one near an obstacle into it,
  // so collision resolution alternates with strain limiting and then obstacle contact, as obstacle contact alone
  // alternates with strain limiting. Strain limiting leaves alone the direction a vertex was pushed along, by an
  // obstacle or by the other layer. A round ends with non-penetration, as respond_and_limit's do; collisions get
  // the last word, and a strain they leave over the limit rejects the step.
  Vec3s pressed = contact_memory_.normal;
  if (pressed.empty()) pressed.assign(n, Vec3::Zero());
  std::string why;
  std::vector<char> dirty, touched;  // what the last round's strain limiting and obstacle contact moved
  const auto resolve = [&](const std::vector<char>* only) {
    if (self_contact_->resolve(state_.x, dt, contact_memory_.normal, v, pressed, why, only)) return true;
    if (why.empty()) why = "cloth-cloth collisions left";
    return false;
  };
  Vec3s later, limited;  // the velocities at a later round's start, and after its strain limiting
  // Velocities at which every edge was within the strain limit, if known: strain limiting then needs to look only
  // at the edges of vertices whose velocity changed since.
  const Vec3s* within = is_strain_within ? &start : nullptr;
  std::vector<char> moved;
  for (int round = 0; round < kSelfRounds; ++round) {
    if (round > 0) later = v;
    const Vec3s& before = round == 0 ? start : later;
    if (!resolve(round == 0 ? nullptr : &dirty)) return why;
    if (v == before) return {};  // no cloth-cloth contact, or none that the last round made
    if (round + 1 == kSelfRounds) break;
    touched.assign(n, 0);
    if (within) {
      moved.assign(n, 0);
      for (int i = 0; i < n; ++i) moved[i] = v[i] != (*within)[i];
    }
    const response::StrainReport strain =
        response::limit_strain(system_, state_.x, dt, solver_.strain_limit, solver_.strain_iterations, pressed, touched,
                               v, contact_memory_.push, within ? &moved : nullptr);
    limited = v;
    within = strain.is_within ? &limited : nullptr;
    dirty.assign(n, 0);
    for (int i = 0; i < n; ++i) dirty[i] = touched[i] || v[i] != before[i];
    respond(t1, dt, dirty, v);
    bool any = false;
    for (int i = 0; i < n; ++i) {
      if (v[i] != limited[i] && pressed[i] == Vec3::Zero() && !contact_memory_.normal.empty())
        pressed[i] = contact_memory_.normal[i];
      any = (dirty[i] = touched[i] || v[i] != limited[i]) || any;
    }
    if (!any) return {};
  }
  // The cap: the last collisions may have pushed a vertex into an obstacle. Obstacle contact once more for the
  // vertices they moved, then the cloth-cloth pairs of those it moved, which are now held (pushed out of the
  // obstacle only).
  if (obstacles_.empty()) return {};
  moved.assign(n, 0);
  for (int i = 0; i < n; ++i) moved[i] = v[i] != start[i];
  const Vec3s before = v;
  respond(t1, dt, moved, v);
  bool any = false;
  for (int i = 0; i < n; ++i) any = (moved[i] = v[i] != before[i]) || any;
  if (any && !resolve(&moved)) return why;
  return {};
}

void World::advance(double t1, double dt, Vec3s& v) {
  for (int i = 0; i < system_.vertex_count; ++i) state_.x[i] += dt * v[i];
  for (int i = 0; i < system_.vertex_count; ++i) v[i] -= contact_memory_.push[i];
  state_.t = t1;
}

StepReport World::judge(const integrate::SolveReport& first, const integrate::SolveReport& second, int unresolved,
                        bool is_strict, const std::string& self_contact_failure) const {
  StepReport report;
  report.cg_iterations = first.iterations + second.iterations;
  report.max_strain = response::max_edge_strain(system_, state_.x);
  report.unresolved_contacts = unresolved;
  report.is_strain_exceeded = report.max_strain > solver_.strain_limit * 1.01;
  if (!self_contact_failure.empty()) {
    report.failed_stage = "self collision";
    report.detail = self_contact_failure;
  } else if (unresolved > 0 && is_strict) {
    report.failed_stage = "obstacle contact";
    report.detail = std::to_string(unresolved) + " vertices still inside an obstacle";
  } else if (!(is_finite(state_.x) && is_finite(state_.v))) {
    report.failed_stage = "nan";
    report.detail = "non-finite positions or velocities";
  } else if (!(first.is_converged && second.is_converged)) {
    report.failed_stage = "integrate";
    report.detail = "damping solve did not converge (relative residual " +
                    std::to_string(std::max(first.relative_residual, second.relative_residual)) + ")";
  } else if (report.is_strain_exceeded && is_strict) {
    // 1% of the limit absorbs the last contact pass's small moves along the normal.
    report.failed_stage = "strain limit";
    report.detail =
        "max strain " + std::to_string(report.max_strain) + " over the limit " + std::to_string(solver_.strain_limit);
  }
  report.is_accepted = report.failed_stage.empty();
  return report;
}

}  // namespace weft::sim
