#pragma once
// Adaptive time stepping (Bridson et al. 2003, Sec. 4): the largest dt the stability estimate, the
// displacement bound and dt_max allow; halved when a step is rejected, grown back after success.
#include "weft/sim/world.hpp"

namespace weft::sim {

struct AdvanceReport {
  int substeps = 0;        ///< accepted steps
  int rejections = 0;      ///< rejected steps (each halved dt)
  double dt_smallest = 0;  ///< s
  int cg_iterations = 0;
};

class Stepper {
 public:
  explicit Stepper(World& world);
  /// Steps the world to exactly t_end (s). Throws SimulationError (frame, time, failing stage) when a step
  /// fails at dt_min.
  AdvanceReport advance_to(double t_end, int frame);
  /// The dt the next step will try, s.
  double dt() const { return dt_; }

 private:
  double dt_cap() const;

  World& world_;
  double dt_;
};

}  // namespace weft::sim
