#include "weft/sim/stepper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "weft/core/error.hpp"

namespace weft::sim {

Stepper::Stepper(World& world) : world_(world), dt_(std::min(world.solver().dt_max, world.stable_dt())) {}

double Stepper::dt_cap() const {
  double speed = 0.0;
  for (const Vec3& v : world_.state().v) speed = std::max(speed, v.norm());
  const double by_displacement = speed > 0.0 ? world_.max_step_displacement() / speed : world_.solver().dt_max;
  return std::min({world_.solver().dt_max, world_.stable_dt(), by_displacement});
}

AdvanceReport Stepper::advance_to(double t_end, int frame) {
  AdvanceReport report;
  report.dt_smallest = std::numeric_limits<double>::infinity();
  const double dt_min = world_.solver().dt_min;
  while (world_.state().t < t_end) {
    const double t = world_.state().t;
    double dt = std::min(dt_, dt_cap());
    // Land exactly on the frame; fold a sliver of under 1% of dt into this step.
    const double t1 = (t_end - t <= dt * 1.01) ? t_end : t + dt;
    const StepReport step = world_.step(t1);
    report.cg_iterations += step.cg_iterations;
    if (!step.is_accepted) {
      ++report.rejections;
      dt_ = 0.5 * (t1 - t);
      if (dt_ < dt_min) {
        std::ostringstream m;
        m << "step rejected at dt " << (t1 - t) << " s and halving would go below solver.dt_min " << dt_min
          << " s: " << step.detail;
        throw SimulationError(m.str(), frame, t, step.failed_stage);
      }
      continue;
    }
    ++report.substeps;
    report.dt_smallest = std::min(report.dt_smallest, t1 - t);
    dt_ = std::min(2.0 * dt_, world_.solver().dt_max);  // grow back after success
  }
  return report;
}

}  // namespace weft::sim
