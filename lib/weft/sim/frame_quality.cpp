#include "weft/sim/frame_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "weft/response/strain_limit.hpp"

namespace weft::sim {

FrameQuality measure_frame(const World& world) {
  FrameQuality q;
  const State& s = world.state();
  q.max_strain = response::max_edge_strain(world.system(), s.x);
  if (world.self_contact()) q.self_intersections = world.self_contact()->intersections(s.x);
  if (world.obstacles().empty()) {
    q.min_obstacle_distance = std::numeric_limits<double>::quiet_NaN();
    return q;
  }
  q.min_obstacle_distance = std::numeric_limits<double>::infinity();
  for (const Vec3& x : s.x) {
    bool is_inside = false;
    for (const auto& o : world.obstacles()) {
      const double phi = o->sample(x, s.t).phi;
      q.min_obstacle_distance = std::min(q.min_obstacle_distance, phi);
      is_inside = is_inside || phi < 0.0;
    }
    q.penetrating_vertices += is_inside;
  }
  return q;
}

bool passes_quality(const FrameQuality& q, double strain_limit) {
  return q.penetrating_vertices == 0 && q.max_strain <= strain_limit * 1.01 && q.self_intersections <= 0;
}

}  // namespace weft::sim
