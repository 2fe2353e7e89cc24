#pragma once
// Cloth-cloth contact for one step (Bridson, Fedkiw, Anderson 2002): proximity repulsions, then rigid impact zones
// as the failsafe until no pair collides during the step; and the end-of-frame intersection audit.
#include <string>
#include <vector>

#include "weft/collide/step_collisions.hpp"
#include "weft/model/cloth_system.hpp"

namespace weft::sim {

class SelfContact {
 public:
  /// All cloths of `system` together (cloth-cloth contact counts as self-contact). The repulsion thickness is the
  /// largest cloth thickness, its spring the largest stretch stiffness, its friction the mean of the cloths'.
  explicit SelfContact(const model::ClothSystem& system);

  /// Changes the mid-step velocities v so that x + dt v has no cloth-cloth collision during the step. False, with a
  /// reason, when the impact zones reach their cap (the step is then rejected and dt halved).
  /// Vertices with a nonzero `held` normal (in contact with an obstacle this step, #V or empty) are treated like
  /// pinned ones: immovable for repulsions, of overwhelming mass in a zone, so cloth-cloth contact does not push
  /// them back into the obstacle.
  bool respond(const Vec3s& x, double dt, const Vec3s& held, Vec3s& v, std::string& why) const;

  /// Intersecting triangle pairs at x (the exact audit), for the frame's quality check.
  int intersections(const Vec3s& x) const;

  /// Rounds of detection and merging before a step is given up (Bridson et al. iterate until none is left).
  static constexpr int kZoneRounds = 20;

 private:
  const model::ClothSystem& system_;
  std::vector<collide::Edge> edges_;
  std::vector<double> mass_;  ///< 0 for pinned vertices
  double thickness_ = 0.0, stiffness_ = 0.0, friction_ = 0.0;
};

}  // namespace weft::sim
