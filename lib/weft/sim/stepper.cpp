#include "weft/sim/stepper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "weft/core/error.hpp"

namespace weft::sim {

const char* step_limit_name(StepLimit limit) {
  switch (limit) {
    case StepLimit::kDtMax:
      return "dt_max";
    case StepLimit::kStability:
      return "stability";
    case StepLimit::kDisplacement:
      return "displacement";
    case StepLimit::kObstacleSpeed:
      return "obstacle_speed";
    case StepLimit::kAir:
      return "air";
    case StepLimit::kHalved:
      return "halved";
    case StepLimit::kFrameEnd:
      return "frame_end";
  }
  return "";  // not reached: -Wswitch makes every value listed above
}

Stepper::Stepper(World& world) : world_(world), dt_(std::min(world.solver().dt_max, world.stable_dt())) {}

Stepper::Cap Stepper::dt_cap() const {
  const double dt_max = world_.solver().dt_max;
  const double by_travel = world_.travel_dt_bound();
  // Obstacles obey the same bound near the cloth, so a fast body cannot pass through it within a step.
  const double t = world_.state().t;
  const double obstacle_speed = world_.obstacle_speed(t, t + dt_max);
  const double by_obstacle = obstacle_speed > 0.0 ? world_.max_step_displacement() / obstacle_speed : dt_max;
  // The air's drag is explicit: no solve may take more than its rate allows (World::air_dt_bound).
  // The first of equal bounds names the limit: dt_max, then the stable dt, the vertices, obstacles and the air.
  Cap cap{dt_max, StepLimit::kDtMax};
  for (const Cap& c : {Cap{world_.stable_dt(), StepLimit::kStability}, Cap{by_travel, StepLimit::kDisplacement},
                       Cap{by_obstacle, StepLimit::kObstacleSpeed}, Cap{world_.air_dt_bound(), StepLimit::kAir}})
    if (c.dt < cap.dt) cap = c;
  return cap;
}

AdvanceReport Stepper::advance_to(double t_end, int frame, const std::atomic<bool>* stop) {
  AdvanceReport report;
  report.dt_smallest = std::numeric_limits<double>::infinity();
  world_.start_frame();
  const double dt_min = world_.solver().dt_min;
  // Strain or contact failures that halving dt does not cure (a pinch): once such a failure comes back at kRetries
  // halvings below the dt it first stopped in this frame, the step goes back to that dt and is taken non-strictly,
  // and so are the rest of the frame's steps. The halvings need not be in a row: a step accepted at the halved dt
  // grows dt back into the failure, and counting only rejections in a row let that cycle halve dt to dt_min (cloth
  // pulled apart by pins).
  double dt_before_held = 0.0;  // s, the dt of the frame's first strain or contact failure; 0: none yet
  bool is_strict = true;
  while (world_.state().t < t_end) {
    if (stop && stop->load()) {
      report.is_interrupted = true;
      return report;
    }
    const double t = world_.state().t;
    world_.prepare(t, t_end);  // fields for this frame interval, before dt reads the obstacles' speed
    const Cap cap = dt_cap();
    if (!(cap.dt >= dt_min)) {  // also NaN: a state so fast that no allowed step can follow it
      std::ostringstream m;
      m << "the displacement bound needs dt " << cap.dt << " s, below solver.dt_min " << dt_min
        << " s (a vertex or obstacle moves too fast, or the air's drag is too strong for the fabric's weight)";
      throw SimulationError(m.str(), frame, t, "time step");
    }
    const double dt = std::min(dt_, cap.dt);
    // Land exactly on the frame; fold a sliver of under 1% of dt into this step.
    const double t1 = (t_end - t <= dt * 1.01) ? t_end : t + dt;
    const StepLimit limit = t_end - t < dt * 0.99 ? StepLimit::kFrameEnd
                            : dt_ < cap.dt        ? StepLimit::kHalved
                                                  : cap.limit;
    const StepReport step = world_.step(t1, is_strict);
    report.cg_iterations += step.cg_iterations;
    report.factorizations += step.factorizations;
    if (!step.is_accepted) {
      ++report.rejections;
      const bool is_held =
          step.failed_stage == FailedStage::kStrainLimit || step.failed_stage == FailedStage::kObstacleContact;
      if (is_held && !(dt_before_held > 0.0)) dt_before_held = t1 - t;
      dt_ = 0.5 * (t1 - t);
      // The kRetries-th failure: at dt_before_held / 2^(kRetries - 1), or below (1e-9 absorbs the round-off of t1 - t).
      if (is_held && t1 - t <= dt_before_held * (1.0 + 1e-9) / double(1 << (kRetries - 1))) {
        is_strict = false;
        dt_ = dt_before_held;
        continue;
      }
      if (dt_ < dt_min) {
        std::ostringstream m;
        m << "step rejected at dt " << (t1 - t) << " s and halving would go below solver.dt_min " << dt_min
          << " s: " << step.detail;
        throw SimulationError(m.str(), frame, t, stage_name(step.failed_stage));
      }
      continue;
    }
    ++report.substeps;
    ++report.limited_by[int(limit)];
    report.strain_exceeded_steps += step.is_strain_exceeded;
    report.unresolved_steps += step.unresolved_contacts > 0;
    report.dt_smallest = std::min(report.dt_smallest, t1 - t);
    dt_ = std::min(2.0 * dt_, world_.solver().dt_max);  // grow back after success
  }
  return report;
}

}  // namespace weft::sim
