#include "weft/sim/world.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "weft/core/error.hpp"
#include "weft/core/mean.hpp"
#include "weft/integrate/damped_solve.hpp"
#include "weft/model/stability.hpp"
#include "weft/obstacle/build.hpp"
#include "weft/proximity/pair_cache.hpp"
#include "weft/response/strain_limit.hpp"
#include "weft/scene/locate.hpp"

namespace weft::sim {
namespace {

bool is_finite(const Vec3s& a) {
  for (const Vec3& p : a)
    if (!p.allFinite()) return false;
  return true;
}

}  // namespace

const char* stage_name(FailedStage stage) {
  switch (stage) {
    case FailedStage::kNone:
      return "";
    case FailedStage::kSelfCollision:
      return "self collision";
    case FailedStage::kObstacleContact:
      return "obstacle contact";
    case FailedStage::kNan:
      return "nan";
    case FailedStage::kIntegrate:
      return "integrate";
    case FailedStage::kStrainLimit:
      return "strain limit";
  }
  return "";  // not reached: -Wswitch makes every value listed above
}

World::World(const scene::Scene& scene)
    : system_(model::build_cloth_system(scene.cloths)),
      forces_(system_, scene.solver.integrator == scene::Integrator::kBackwardEuler),
      air_(system_, scene.air),
      obstacles_(obstacle::make_obstacles(scene)),
      sticky_(scene, system_),
      contact_(scene, system_, obstacles_),
      pins_(scene.cloths, system_),
      solver_(scene.solver),
      gravity_(scene.gravity) {
  for (const scene::Obstacle& o : scene.obstacles) obstacle_pointers_.push_back(o.pointer);
  if (solver_.self_collision) self_contact_.emplace(system_);
  state_.x = system_.rest;
  state_.v.assign(system_.vertex_count, Vec3::Zero());
  pins_.start(state_.x, state_.v);

  // Stability of the explicit elastic part with implicit Kelvin-Voigt damping (model/stability.hpp).
  stability_limits_ = model::stability_limits(system_);
  stable_dt_ = std::min(solver_.dt_max, stable_dt_of(stability_limits_));
  // A frame needing more than kMaxSubstepsPerFrame steps at the stable dt would hold a farm slot for days; below
  // dt_min the stepper fails at the first step instead (exit 1), so only the steps it would take count.
  const double substeps = 1.0 / scene.frames.fps / stable_dt_;
  if (substeps > scene::kMaxSubstepsPerFrame && stable_dt_ >= solver_.dt_min) {
    std::ostringstream m;
    m.precision(3);
    m << "a frame of " << 1.0 / scene.frames.fps << " s at the stable dt " << stable_dt_
      << " s (the stiffest material on the shortest edge) takes about " << substeps << " substeps; at most "
      << std::fixed << std::setprecision(0) << scene::kMaxSubstepsPerFrame
      << " per frame are allowed (coarsen the mesh or soften the material)";
    throw InputError(scene::message_at(scene, "/frames/fps", m.str()));
  }
  max_step_displacement_ =
      solver_.max_step_displacement > 0.0 ? solver_.max_step_displacement : 0.5 * system_.shortest_edge;
  forces_.elastic(state_.x, f_elastic_);
  prepare(0.0, 0.0);
  pins_.bind(obstacles_, state_.x);
}

double World::stable_dt_of(const model::StabilityLimits& limits) const {
  return solver_.integrator == scene::Integrator::kBackwardEuler
             ? model::backward_euler_timestep(limits, solver_.cfl, solver_.strain_limit)
             : model::stable_timestep(limits, solver_.cfl, solver_.strain_limit);
}

StageState World::stage_state() const {
  return {sticky_.state(), self_contact_ ? self_contact_->pair_list() : proximity::PairList()};
}

void World::restore(const State& state, const Vec3s& warm_start, const StageState& stages) {
  const size_t n = system_.vertex_count;
  if (state.x.size() != n || state.v.size() != n || !(warm_start.empty() || warm_start.size() == n))
    throw InputError("the checkpoint holds " + std::to_string(state.x.size()) + " vertices, the scene " +
                     std::to_string(n));
  if (self_contact_)
    self_contact_->restore_pair_list(stages.pairs);
  else if (!stages.pairs.room_centers.empty())
    throw InputError("the checkpoint holds a cloth-cloth pair list, the scene has no self-collision");
  sticky_.restore(stages.zones);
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
      (speed + 0.5 * gravity_.norm() * duration) * duration + 2.0 * max_step_displacement_ + contact_.widest_band();
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

double World::travel_dt_bound() const {
  double rate = 0.0;  // 1/s: the fastest deformation, relative speed of an edge's ends over its rest length
  for (const model::Edge& e : system_.edges)
    rate = std::max(rate, (state_.v[e.a] - state_.v[e.b]).norm() / e.rest_length);
  double dt = rate > 0.0 ? std::min(solver_.dt_max, 0.5 / rate) : solver_.dt_max;
  // Cloth-cloth contact: two parts close in on each other at up to twice the fastest speed relative to the cloth's
  // mean motion, and the pair cache's rooms and the repulsions are sized for steps within max_step_displacement, so
  // that relative travel is held to it too. A rigid fall is still free; a whipped curtain is not (sphere_hit reached
  // 39 m/s and ended frame 9 past the strain limit without this, 22.5 m/s and within it with it).
  if (self_contact_) {
    const Vec3 mean_v = mean(state_.v);
    double fastest = 0.0;
    for (const Vec3& v : state_.v) fastest = std::max(fastest, (v - mean_v).norm());
    if (fastest > 0.0) dt = std::min(dt, max_step_displacement_ / fastest);
  }
  if (obstacles_.empty()) return dt;
  // A vertex may close in on an obstacle freely up to its band, and within it by max_step_displacement a step.
  // Distance fields are clamped outside their band, so phi is a lower bound there: the bound stays safe.
  const double band = contact_.widest_band();
  for (int i = 0; i < system_.vertex_count; ++i) {
    const double speed = state_.v[i].norm();
    if (!(speed * dt > max_step_displacement_)) continue;
    double phi = std::numeric_limits<double>::infinity();
    for (const auto& o : obstacles_) phi = std::min(phi, o->sample(state_.x[i], state_.t).phi);
    dt = std::min(dt, std::max(max_step_displacement_, phi - band) / speed);
  }
  return dt;
}

double World::obstacle_speed(double t0, double t1) const {
  const Box3 box = reach(t1 - t0);
  double speed = 0.0;
  for (const auto& o : obstacles_) speed = std::max(speed, o->max_speed(box, t0, t1));
  return speed;
}

Vec3s World::explicit_forces(const Vec3s& v) {
  Vec3s f = f_elastic_;  // all damping is in the solve's matrix
  // ---- Air: drag, skin friction and lift against the wind (model/aerodynamics.hpp), within air_dt_bound(). ----
  air_.add_forces(state_.x, v, state_.t, f);
  return f;
}

double World::air_dt_bound() const {
  const double t = state_.t;
  const double rate = air_.max_rate_per_mass(state_.x, state_.v, t, t + solver_.dt_max);
  if (!(rate > 0.0)) return std::numeric_limits<double>::infinity();
  const double solve_fraction = solver_.integrator == scene::Integrator::kBackwardEuler ? 1.0 : 0.5;
  return solver_.cfl / (solve_fraction * rate);
}

StepReport World::step(double t1, bool is_strict) {
  const State start = state_;
  const Vec3s warm_start_at_start = warm_start_;
  const double t0 = state_.t;
  const double dt = t1 - t0;
  prepare(t0, t1);
  // Pin: the velocities that land pinned vertices on their targets at t1 (obstacle/pins.hpp).
  const obstacle::PinVelocities pinned = pins_.velocities(obstacles_, system_.rest, state_.x, t0, t1);
  // Predict: elastic forces at x_n explicitly, damping implicitly
  // (Bridson et al. 2003, Sec. 4, step 1); or the whole step by backward Euler.
  Vec3s v_half;
  const integrate::SolveReport first = predict(dt, pinned.half, v_half);
  // Attach: sticky zones pull toward their targets, implicitly per point (response/sticky_zones.hpp).
  if (!sticky_.empty()) sticky_.pull(obstacles_, state_.x, t0, t1, v_half);
  // Respond: obstacle contact with interface forecasting, alternated with strain limiting (step 2).
  const response::Responded responded = contact_.respond_and_limit(state_.x, t1, dt, is_strict, v_half);
  // Fail safe: cloth-cloth contact last, as Bridson et al. 2002 order it: repulsions, then collision impulses and
  // rigid impact zones until no collision is left (Sec. 7.4).
  const std::string self_contact_failure =
      self_contact_ ? self_contact_->respond(state_.x, t1, dt, responded.is_strain_within, contact_, v_half)
                    : std::string();
  // Advance positions; the contact's position correction is not kept as velocity (step 3).
  advance(t1, dt, v_half);
  // Correct: elastic forces at x_{n+1}, damping implicit again (step 4); backward Euler keeps its
  // velocity.
  const integrate::SolveReport second = correct(dt, v_half, pinned.end);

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

integrate::SolveReport World::predict(double dt, const Vec3s& pinned, Vec3s& v_half) {
  if (solver_.integrator == scene::Integrator::kBackwardEuler) return implicit_step(dt, state_.v, pinned, v_half);
  return half_step(dt, state_.v, pinned, v_half);
}

integrate::SolveReport World::correct(double dt, const Vec3s& v_half, const Vec3s& pinned) {
  forces_.elastic(state_.x, f_elastic_);
  if (solver_.integrator == scene::Integrator::kBackwardEuler) {
    state_.v = v_half;  // backward Euler has no second solve
    pins_.hold(pinned, state_.v);
    integrate::SolveReport none;
    none.is_converged = true;
    return none;
  }
  return half_step(dt, v_half, pinned, state_.v);
}

integrate::SolveReport World::implicit_step(double dt, const Vec3s& v_in, const Vec3s& pinned, Vec3s& v_out) {
  // Linearised backward Euler (Baraff and Witkin 1998), one Newton step: M (v1 - v0) = dt (f(x0) - dt K v1 - D v1)
  // with K the Gauss-Newton stiffness of membrane and hinges and D their damping (the membrane's D = tau K), i.e.
  // (M + dt D + dt^2 K) v1 = M v0 + dt f(x0): the damped solve over the whole step, every force implicit but the
  // air's (explicit, within air_dt_bound()).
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

void World::advance(double t1, double dt, Vec3s& v) {
  for (int i = 0; i < system_.vertex_count; ++i) state_.x[i] += dt * v[i];
  const Vec3s& push = contact_.push();
  for (int i = 0; i < system_.vertex_count; ++i) v[i] -= push[i];
  state_.t = t1;
}

StepReport World::judge(const integrate::SolveReport& first, const integrate::SolveReport& second, int unresolved,
                        bool is_strict, const std::string& self_contact_failure) const {
  StepReport report;
  report.cg_iterations = first.iterations + second.iterations;
  report.factorizations = first.factorizations + second.factorizations;
  report.max_strain = response::max_edge_strain(system_, state_.x);
  report.unresolved_contacts = unresolved;
  report.is_strain_exceeded = report.max_strain > solver_.strain_limit * 1.01;
  if (!self_contact_failure.empty()) {
    report.failed_stage = FailedStage::kSelfCollision;
    report.detail = self_contact_failure;
  } else if (unresolved > 0 && is_strict) {
    report.failed_stage = FailedStage::kObstacleContact;
    report.detail = std::to_string(unresolved) + " vertices still inside an obstacle";
  } else if (!(is_finite(state_.x) && is_finite(state_.v))) {
    report.failed_stage = FailedStage::kNan;
    report.detail = "non-finite positions or velocities";
  } else if (!(first.is_converged && second.is_converged)) {
    report.failed_stage = FailedStage::kIntegrate;
    report.detail = "damping solve did not converge (relative residual " +
                    std::to_string(std::max(first.relative_residual, second.relative_residual)) + ")";
  } else if (report.is_strain_exceeded && is_strict) {
    // 1% of the limit absorbs the last contact pass's small moves along the normal.
    report.failed_stage = FailedStage::kStrainLimit;
    report.detail =
        "max strain " + std::to_string(report.max_strain) + " over the limit " + std::to_string(solver_.strain_limit);
  }
  report.is_accepted = report.failed_stage == FailedStage::kNone;
  return report;
}

}  // namespace weft::sim
