#pragma once
// The simulated world: cloth system, obstacles, pins, solver settings and the state, with one step of
// Bridson, Marino, Fedkiw 2003. dt control and caching live outside (stepper.hpp, run.hpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "weft/failsafe/self_contact.hpp"
#include "weft/integrate/damped_solve.hpp"
#include "weft/model/cloth_system.hpp"
#include "weft/model/forces.hpp"
#include "weft/obstacle/obstacle.hpp"
#include "weft/obstacle/rigid_motion.hpp"
#include "weft/response/obstacle_contact.hpp"
#include "weft/response/sticky_zones.hpp"
#include "weft/scene/scene.hpp"

namespace weft::sim {

struct State {
  Vec3s x;         ///< #V x 3, m
  Vec3s v;         ///< #V x 3, m/s
  double t = 0.0;  ///< s since frame start
};

/// What one step did, or why it was rejected (the state is then the start-of-step state again).
struct StepReport {
  bool is_accepted = false;
  std::string failed_stage;  ///< "integrate", "strain limit", "obstacle contact" or "nan"
  std::string detail;
  int cg_iterations = 0;
  double max_strain = 0.0;
  bool is_strain_exceeded = false;  ///< strain over the limit (accepted only by step(t1, false))
  int unresolved_contacts = 0;      ///< vertices left inside an obstacle (accepted only by step(t1, false))
};

/// A pin group: vertices held at the rigid motion of their rest positions, or riding on an obstacle.
struct PinTrack {
  std::vector<int> vertices;  ///< global vertex indices
  obstacle::RigidMotion motion;
  int obstacle = -1;                        ///< >= 0: carried by this obstacle instead of `motion`
  std::vector<obstacle::Binding> bindings;  ///< per vertex, to that obstacle at time 0
};

class World {
 public:
  /// Builds the world from a resolved scene. Throws InputError for what the scene cannot run.
  explicit World(const scene::Scene& scene);

  /// Advances the state from t to t1 (s) in one step; on failure restores the state and says why. With
  /// `is_strict` false, strain over the limit and vertices left inside an obstacle are reported instead of
  /// rejecting the step: the stepper's way out when no dt helps, e.g. cloth pinched between an arm and the body.
  StepReport step(double t1, bool is_strict = true);

  const State& state() const { return state_; }
  /// The damping solve's first guess for the next step (part of the state a checkpoint keeps), m/s.
  const Vec3s& warm_start() const { return warm_start_; }
  /// Puts the world in a checkpointed state: positions, velocities and time, the solve's first guess, the sticky
  /// zones, the cloth-cloth pair list (empty without self-collision). InputError when the sizes do not fit this
  /// world.
  void restore(const State& state, const Vec3s& warm_start, const std::vector<Attachments>& zones,
               const PairList& pairs);
  /// The cloth-cloth pair list a checkpoint keeps (empty without self-collision).
  PairList pair_list() const { return self_contact_ ? self_contact_->pair_list() : PairList(); }
  const model::ClothSystem& system() const { return system_; }
  /// Cloth-cloth contact, when the scene asks for it.
  const std::optional<failsafe::SelfContact>& self_contact() const { return self_contact_; }
  const obstacle::Obstacles& obstacles() const { return obstacles_; }
  /// The scene's sticky zones (none when it has none).
  const response::StickyZones& sticky_zones() const { return sticky_; }
  const scene::Solver& solver() const { return solver_; }
  /// Largest stable dt of the explicit elastic step, s (cfl included).
  double stable_dt() const { return stable_dt_; }
  /// Bound on the distance a vertex may travel in one step, m; obstacle surfaces near the cloth too.
  double max_step_displacement() const { return max_step_displacement_; }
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
  void pin_velocities(double t0, double t1, Vec3s& v_half, Vec3s& v_end) const;
  response::ContactReport respond(double t1, double dt, const std::vector<char>& only, Vec3s& v);
  Vec3s explicit_forces(const Vec3s& v);  // elastic at state_.x plus bending damping at v
  // The stages of step(), in order.
  integrate::SolveReport half_step(double dt, const Vec3s& v_in, const Vec3s& pinned, Vec3s& v_out);
  integrate::SolveReport implicit_step(double dt, const Vec3s& v_in, const Vec3s& pinned, Vec3s& v_out);
  /// What obstacle contact and strain limiting left: the vertices still inside, and whether every edge ends within
  /// the strain limit (known only when the last sweep corrected nothing).
  struct Responded {
    int unresolved = 0;
    bool is_strain_within = false;
  };
  Responded respond_and_limit(double t1, double dt, Vec3s& v, bool is_strict);
  void advance(double t1, double dt, Vec3s& v);
  /// Cloth-cloth contact on the mid-step velocities; the failure's reason, empty when resolved.
  /// `is_strain_within`: every edge was within the strain limit at v (Responded).
  std::string respond_to_self(double t1, double dt, bool is_strain_within, Vec3s& v);
  StepReport judge(const integrate::SolveReport& first, const integrate::SolveReport& second, int unresolved,
                   bool is_strict, const std::string& self_contact_failure) const;

  model::ClothSystem system_;
  model::InternalForces forces_;
  obstacle::Obstacles obstacles_;
  std::vector<response::ContactSettings> contact_;
  std::vector<std::string> obstacle_pointers_;  ///< JSON pointers, for errors in prepare()
  response::ContactMemory contact_memory_;      // per step, kept to avoid reallocation
  std::vector<PinTrack> pins_;
  response::StickyZones sticky_;
  std::optional<failsafe::SelfContact> self_contact_;  ///< only with solver.self_collision
  scene::Solver solver_;
  Vec3 gravity_;
  State state_;
  integrate::SolveWorkspace solve_work_;
  Vec3s warm_start_;  ///< damping correction of the last solve, the next solve's first guess
  Vec3s f_elastic_;   ///< elastic forces at state_.x (the damping operator is linearised there too)
  double stable_dt_ = 0.0;
  double max_step_displacement_ = 0.0;
  double widest_band_ = 0.0;  ///< m, the largest contact tau of any obstacle and cloth
};

}  // namespace weft::sim
