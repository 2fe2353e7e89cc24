#pragma once
// Pins: cloth vertices held at the rigid motion of their rest positions, or riding on an obstacle's surface. The
// integration stage holds them at the velocities given here; they live with the obstacles because their motion is an
// obstacle's (RigidMotion, bound surface points), which the stages before this one do not know.
#include <vector>

#include "weft/model/cloth_system.hpp"
#include "weft/obstacle/obstacle.hpp"
#include "weft/obstacle/rigid_motion.hpp"
#include "weft/scene/scene.hpp"

namespace weft::obstacle {

/// A pin group: vertices held at the rigid motion of their rest positions, or riding on an obstacle.
struct PinTrack {
  std::vector<int> vertices;  ///< global vertex indices
  RigidMotion motion;
  int obstacle = -1;              ///< >= 0: carried by this obstacle instead of `motion`
  std::vector<Binding> bindings;  ///< per vertex, to that obstacle at time 0
};

/// The velocities of one step that land the pinned vertices on their targets.
struct PinVelocities {
  Vec3s half;  ///< #V, m/s: the step's velocity, x0 + dt half lands on the target at t1 (0 for free vertices)
  Vec3s end;   ///< #V, m/s: the target's own velocity at t1 (0 for free vertices)
};

class Pins {
 public:
  /// The pins of `cloths` over the vertices of `system` (built from the same cloths).
  Pins(const std::vector<scene::Cloth>& cloths, const model::ClothSystem& system);

  /// Sets the velocity of each pinned vertex at rest position x (m) to its pin's at time 0, m/s.
  void start(const Vec3s& x, Vec3s& v) const;
  /// Binds the pins on obstacles to the surface points at x (m) at time 0 (obstacles prepared for it).
  void bind(const Obstacles& obstacles, const Vec3s& x);
  /// The velocities of the step from t0 to t1 (s) from positions x (m), rest positions `rest` (m); obstacles
  /// prepared for [t0, t1].
  PinVelocities velocities(const Obstacles& obstacles, const Vec3s& rest, const Vec3s& x, double t0, double t1) const;
  /// Sets the velocity of each pinned vertex to `pinned` (#V, m/s).
  void hold(const Vec3s& pinned, Vec3s& v) const;

 private:
  std::vector<PinTrack> tracks_;
};

}  // namespace weft::obstacle
