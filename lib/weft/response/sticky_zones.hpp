#pragma once
// Sticky zones (Bridson, Marino, Fedkiw 2003, Sec. 7): cloth points pulled to targets on the world or on an
// obstacle by zero-length springs that break, for the rest of the shot, when pulled farther than a distance.
//
// Each point's share of a zone's stiffness K (N/m) and damping C (N s/m) is its share of the zone's mass, so the
// pull per unit mass, K / M_zone, does not depend on the mesh resolution. The spring is integrated implicitly per
// point (backward Euler over the step: x1 = x0 + dt v1, m (v1 - v0) = dt [k (p1 - x1) + c (u - v1)], with p1 the
// target at the step's end and u its velocity), so any stiffness is stable at any dt; contact and strain limiting
// act after it and have the last word.
#include <vector>

#include "weft/core/byte_stream.hpp"
#include "weft/model/cloth_system.hpp"
#include "weft/obstacle/obstacle.hpp"
#include "weft/scene/scene.hpp"

namespace weft::response {

/// A sticky zone's state from step to step: whether it is bound, its points' bindings, which points let go.
struct Attachments {
  bool is_bound = false;
  std::vector<obstacle::Binding> bindings;  ///< per point once bound, else empty
  std::vector<char> is_broken;              ///< per point
};

/// Writes the zones' state for a checkpoint: uint64 zone count, then per zone uint8 is_bound, uint64 point count,
/// per point uint8 broken, uint64 binding count (0 or the point count), per binding int32 triangle, 3 float64
/// barycentric, 3 float64 local.
void write_attachments(const std::vector<Attachments>& zones, ByteWriter& out);
/// Reads what write_attachments wrote.
std::vector<Attachments> read_attachments(ByteReader& in);

class StickyZones {
 public:
  /// The zones of `scene` over the vertices of `system` (built from the same scene).
  StickyZones(const scene::Scene& scene, const model::ClothSystem& system);

  bool empty() const { return zones_.empty(); }

  /// Pulls the velocities v (m/s) of the step from t0 to t1 (s), positions x at t0 (m), toward the targets; binds a
  /// zone's points when it first becomes active. Obstacles must be prepared for [t0, t1].
  void pull(const obstacle::Obstacles& obstacles, const Vec3s& x, double t0, double t1, Vec3s& v);

  /// After an accepted step ending at t1 at positions x: points of active zones farther than their break distance
  /// from their targets let go. Returns how many let go.
  int let_go(const obstacle::Obstacles& obstacles, const Vec3s& x, double t0, double t1);

  int broken() const;        ///< points that have let go so far
  int held(double t) const;  ///< points of zones acting at time t (s) that are bound and not broken

  /// Where each point of zone z is pulled to at time t (m); the zone must be bound.
  Vec3s targets(const obstacle::Obstacles& obstacles, int z, double t) const;
  /// The zone's global vertex indices.
  const std::vector<int>& vertices(int z) const { return zones_[z].vertices; }
  /// Per point of zone z: 1 once it has let go.
  const std::vector<char>& broken_points(int z) const { return zones_[z].is_broken; }
  /// The zones' state, for checkpoints, and its restoration; InputError when it does not fit the zones.
  std::vector<Attachments> state() const;
  void restore(const std::vector<Attachments>& zones);
  /// The pull's weight at time t (s): 0 outside the window, ramping linearly over the fades, 1 between.
  double weight(int z, double t) const;

 private:
  struct Zone {
    std::vector<int> vertices;                      ///< global
    std::vector<double> k, c;                       ///< per point: N/m, N s/m
    int obstacle = -1;                              ///< -1: the world
    double t_begin = 0.0, t_end = 0.0, fade = 0.0;  ///< s
    double break_distance = 0.0;                    ///< m; 0: never
    bool is_bound = false;
    std::vector<obstacle::Binding> bindings;  ///< per point, once bound (world: the point itself)
    std::vector<char> is_broken;
  };
  bool is_active(const Zone& zone, double t0, double t1) const;  ///< the step [t0, t1] lies in the window
  bool is_in_window(const Zone& zone, double t) const;
  Vec3s targets_of(const obstacle::Obstacles& obstacles, const Zone& zone, double t) const;

  std::vector<Zone> zones_;
  std::vector<double> mass_;  ///< kg per vertex
};

}  // namespace weft::response
