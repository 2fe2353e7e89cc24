#pragma once
// Scene obstacles -> Obstacle objects for the contact stages.
#include "weft/obstacle/obstacle.hpp"
#include "weft/scene/scene.hpp"

namespace weft::obstacle {

/// One AnalyticObstacle per `scene.obstacles` entry, in order, turning about its placement's translation.
Obstacles make_obstacles(const scene::Scene& scene);

}  // namespace weft::obstacle
