#include "weft/obstacle/build.hpp"

#include <memory>
#include <utility>

#include "weft/obstacle/analytic.hpp"
#include "weft/obstacle/rigid_motion.hpp"

namespace weft::obstacle {

Obstacles make_obstacles(const scene::Scene& scene) {
  Obstacles out;
  out.reserve(scene.obstacles.size());
  for (const scene::Obstacle& o : scene.obstacles) {
    // scene.hpp: the motion moves the body "about the placement's translation".
    RigidMotion motion(o.motion, o.placement, o.placement.translation);
    out.push_back(std::make_unique<AnalyticObstacle>(o.name, o.shape, std::move(motion)));
  }
  return out;
}

}  // namespace weft::obstacle
