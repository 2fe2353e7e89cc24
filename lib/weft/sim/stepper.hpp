#pragma once
#include <array>
// Adaptive time stepping (Bridson et al. 2003, Sec. 4): the largest dt the stability estimate, the
// displacement bound and dt_max allow; halved when a step is rejected, grown back after success.
#include <atomic>

#include "weft/sim/world.hpp"

namespace weft::sim {

/// What set an accepted step's dt: solver.dt_max, the stable dt of the explicit forces (World::stable_dt), the
/// displacement bound of the fastest vertex or of an obstacle near the cloth, the air's bound, a dt still halved after
/// a rejected step (contact, strain limiting, a solve), or the end of the frame.
enum class StepLimit { kDtMax, kStability, kDisplacement, kObstacleSpeed, kAir, kHalved, kFrameEnd };
inline constexpr int kStepLimits = 7;
/// The names run.json gives them, in enum order.
const char* step_limit_name(StepLimit limit);

struct AdvanceReport {
  int substeps = 0;        ///< accepted steps
  int rejections = 0;      ///< rejected steps (each halved dt)
  double dt_smallest = 0;  ///< s
  int cg_iterations = 0;
  int factorizations = 0;                     ///< sparse Cholesky factors of the solves, rejected steps included
  int strain_exceeded_steps = 0;              ///< steps accepted with strain over the limit (see kRetries)
  int unresolved_steps = 0;                   ///< steps accepted with vertices left inside an obstacle
  bool is_interrupted = false;                ///< `stop` was set: the frame is unfinished
  std::array<int, kStepLimits> limited_by{};  ///< accepted steps by what set their dt (StepLimit)
};

class Stepper {
 public:
  explicit Stepper(World& world);
  /// Steps the world to exactly t_end (s). Throws SimulationError (frame, time, failing stage) when a step
  /// fails at dt_min.
  /// With `stop`, returns after the step during which it became set (is_interrupted).
  AdvanceReport advance_to(double t_end, int frame, const std::atomic<bool>* stop = nullptr);
  /// The dt the next step will try, s.
  double dt() const { return dt_; }
  /// Sets the dt the next step tries (a resumed run continues with the checkpoint's), s.
  void set_dt(double dt) { dt_ = dt; }
  /// Halvings below the dt at which strain or contact first failed in the frame (accepted steps in between or not)
  /// before the frame goes on non-strictly (World::step): when contact holds an edge stretched or pinches a vertex
  /// between two parts of a body, no dt helps, and the shot must not fail for it. These steps go into run.json, and the
  /// frame's quality check still sees the strain and the penetration.
  static constexpr int kRetries = 3;

 private:
  struct Cap {
    double dt;
    StepLimit limit;
  };
  Cap dt_cap() const;

  World& world_;
  double dt_;
};

}  // namespace weft::sim
