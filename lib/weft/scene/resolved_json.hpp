#pragma once
// The scene as weft read it, every default filled in, as JSON: what a cache records so that another tool can see
// exactly what was simulated. Meshes appear by source and size, not vertex by vertex.
#include <nlohmann/json.hpp>

#include "weft/scene/scene.hpp"

namespace weft::scene {

/// Frames, gravity, solver, cloths (material, pins), obstacles (shape, placement, motion, contact settings),
/// sticky zones and output of `scene`, in SI units and world space.
nlohmann::ordered_json resolved_json(const Scene& scene);

}  // namespace weft::scene
