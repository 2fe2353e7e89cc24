#pragma once
// End-of-frame measurements that decide exit code 4 and go into run.json.
#include "weft/sim/world.hpp"

namespace weft::sim {

struct FrameQuality {
  double min_obstacle_distance = 0.0;  ///< m, signed, over vertices and obstacles; NaN without obstacles
  int penetrating_vertices = 0;        ///< vertices with phi < 0 for some obstacle
  double max_strain = 0.0;             ///< max |L / L0 - 1| over edges
  int self_intersections = -1;         ///< intersecting triangle pairs (exact audit); -1 without self-collision
};

FrameQuality measure_frame(const World& world);

/// The quality check of a frame: no penetration, strain within 1% of the limit (the step's own tolerance), and with
/// self-collision no intersecting triangle pair.
bool passes_quality(const FrameQuality& q, double strain_limit);

}  // namespace weft::sim
