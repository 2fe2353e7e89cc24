#pragma once
// The simulated world: cloth system, obstacles, pins, solver settings and the state, with one step of
// Bridson, Marino, Fedkiw 2003. dt control and caching live outside (stepper.hpp, run.hpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "weft/failsafe/self_contact.hpp"
#include "weft/integrate/damped_solve.hpp"
#include "weft/model/aerodynamics.hpp"
#include "weft/model/cloth_system.hpp"
#include "weft/model/forces.hpp"
#include "weft/model/stability.hpp"
#include "weft/obstacle/obstacle.hpp"
#include "weft/obstacle/pins.hpp"
#include "weft/response/contact_rounds.hpp"
#include "weft/response/sticky_zones.hpp"
#include "weft/scene/scene.hpp"
#include "weft/sim/stage_state.hpp"

namespace weft::sim {

struct State {
  Vec3s x;         ///< #V x 3, m
  Vec3s v;         ///< #V x 3, m/s
  double t = 0.0;  ///< s since frame start
};

/// The stage that rejected a step.
enum class FailedStage {
  kNone,             ///< the step stands
  kSelfCollision,    ///< cloth-cloth collisions left after the impact zones' rounds
  kObstacleContact,  ///< vertices still inside an obstacle
  kNan,              ///< non-finite positions or velocities
  kIntegrate,        ///< the damping solve did not converge
  kStrainLimit,      ///< strain over the limit
};
/// The stage's name in messages (SimulationError::stage): "self collision", "obstacle contact", "nan", "integrate",
/// "strain limit"; "" for kNone.
const char* stage_name(FailedStage stage);

/// What one step did, or why it was rejected (the state is then the start-of-step state again).
struct StepReport {
  bool is_accepted = false;
  FailedStage failed_stage = FailedStage::kNone;
  std::string detail;
  int cg_iterations = 0;
  int factorizations = 0;  ///< sparse Cholesky factors of the solves (integrate/factored_preconditioner.hpp)
  double max_strain = 0.0;
  bool is_strain_exceeded = false;  ///< strain over the limit (accepted only by step(t1, false))
  int unresolved_contacts = 0;      ///< vertices left inside an obstacle (accepted only by step(t1, false))
};

class World {
 public:
  /// Builds the world from a resolved scene. Throws InputError for what the scene cannot run.
  explicit World(const scene::Scene& scene);
  // Its stages keep references to the cloth system and the obstacles it owns.
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances the state from t to t1 (s) in one step; on failure restores the state and says why. With
  /// `is_strict` false, strain over the limit and vertices left inside an obstacle are reported instead of
  /// rejecting the step: the stepper's way out when no dt helps, e.g. cloth pinched between an arm and the body.
  StepReport step(double t1, bool is_strict = true);

  const State& state() const { return state_; }
  /// The damping solve's first guess for the next step (part of the state a checkpoint keeps), m/s.
  const Vec3s& warm_start() const { return warm_start_; }
  /// The stages' own state a checkpoint keeps: the sticky zones, the cloth-cloth pair list (empty without
  /// self-collision).
  StageState stage_state() const;
  /// Puts the world in a checkpointed state: positions, velocities and time, the solve's first guess, and the
  /// stages' state. InputError when they do not fit this world.
  void restore(const State& state, const Vec3s& warm_start, const StageState& stages);
  /// Called before each frame's steps: the solver's choices restart (integrate::SolveWorkspace::start_frame).
  void start_frame() { solve_work_.start_frame(); }
  const model::ClothSystem& system() const { return system_; }
  /// Cloth-cloth contact, when the scene asks for it.
  const std::optional<failsafe::SelfContact>& self_contact() const { return self_contact_; }
  const obstacle::Obstacles& obstacles() const { return obstacles_; }
  /// The scene's sticky zones (none when it has none).
  const response::StickyZones& sticky_zones() const { return sticky_; }
  const scene::Solver& solver() const { return solver_; }
  /// The air's forces on the cloth (off when the scene says "air": false).
  const model::Aerodynamics& aerodynamics() const { return air_; }
  /// Largest stable dt of the explicit elastic step, s (cfl included).
  double stable_dt() const { return stable_dt_; }
  /// The elastic frequencies and damping time behind stable_dt().
  const model::StabilityLimits& stability_limits() const { return stability_limits_; }
  /// The stable dt (s, cfl included, no dt_max) of this world's integrator for `limits`.
  double stable_dt_of(const model::StabilityLimits& limits) const;
  /// Largest dt (s, cfl included) at which the air's forces, taken explicitly from the current state with the wind
  /// anywhere in [t, t + dt_max], cannot overshoot: every solve's step h (dt / 2 for the default scheme, dt for
  /// backward Euler) has h d_i / m_i <= cfl (model::Aerodynamics::max_rate_per_mass). Infinite without air.
  double air_dt_bound() const;
  /// Bound on the distance a vertex near an obstacle may travel in one step, m; obstacle surfaces near the cloth too.
  double max_step_displacement() const { return max_step_displacement_; }
  /// Largest dt (s, at most dt_max) the current velocities allow: no edge's ends move apart or around each other by
  /// more than half its rest length, and no vertex that can reach an obstacle's contact band within the step travels
  /// more than max_step_displacement() (which the distance fields' bands hold); with self-collision, no vertex moves
  /// more than that relative to the cloth's mean motion. A rigid motion far from obstacles, such as a free fall, is
  /// not bounded, so the bound does not shrink with the edge length. Needs prepare().
  double travel_dt_bound() const;
  /// Where the cloth can be during [t, t + duration] from the current state (m): its bounding box grown by the
  /// distance the fastest vertex covers in that time under gravity, twice the step displacement bound and the
  /// widest contact band. Obstacles prepare their fields for this region.
  Box3 reach(double duration) const;
  /// The obstacles' field builds since the last call, and the voxels they hold, summed.
  obstacle::FieldStats take_field_stats();
  /// Lets every obstacle build what a step within [t0, t1] (s) needs around reach(); step() calls it too.
  void prepare(double t0, double t1);
  /// The largest surface speed of any obstacle inside the reach of [t0, t1], m/s; needs prepare(t0, t1).
  double obstacle_speed(double t0, double t1) const;

 private:
  Vec3s explicit_forces(const Vec3s& v);  // elastic at state_.x plus bending damping and air forces at v
  // The integration stage's solves: the first half step (or the whole backward Euler step), the second half step.
  integrate::SolveReport predict(double dt, const Vec3s& pinned, Vec3s& v_half);
  integrate::SolveReport correct(double dt, const Vec3s& v_half, const Vec3s& pinned);
  integrate::SolveReport half_step(double dt, const Vec3s& v_in, const Vec3s& pinned, Vec3s& v_out);
  integrate::SolveReport implicit_step(double dt, const Vec3s& v_in, const Vec3s& pinned, Vec3s& v_out);
  void advance(double t1, double dt, Vec3s& v);  // and takes the position-only push out of v
  StepReport judge(const integrate::SolveReport& first, const integrate::SolveReport& second, int unresolved,
                   bool is_strict, const std::string& self_contact_failure) const;

  model::ClothSystem system_;
  model::InternalForces forces_;
  model::Aerodynamics air_;  ///< drag and lift against the wind (scene "air")
  obstacle::Obstacles obstacles_;
  std::vector<std::string> obstacle_pointers_;  ///< JSON pointers, for errors in prepare()
  response::StickyZones sticky_;
  response::ContactRounds contact_;  ///< obstacle contact and strain limiting
  obstacle::Pins pins_;
  std::optional<failsafe::SelfContact> self_contact_;  ///< only with solver.self_collision
  scene::Solver solver_;
  Vec3 gravity_;
  State state_;
  integrate::SolveWorkspace solve_work_;
  Vec3s warm_start_;  ///< damping correction of the last solve, the next solve's first guess
  Vec3s f_elastic_;   ///< elastic forces at state_.x (the damping operator is linearised there too)
  double stable_dt_ = 0.0;
  model::StabilityLimits stability_limits_;
  double max_step_displacement_ = 0.0;
};

}  // namespace weft::sim
