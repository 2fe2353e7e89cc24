#pragma once
// Reader for one entry of "obstacles": an analytic shape, its placement and keyframed motion.
#include <nlohmann/json.hpp>
#include <string>

#include "weft/scene/document.hpp"
#include "weft/scene/scene.hpp"

namespace weft::scene::detail {

/// Reads the obstacle at `pointer` (e.g. /obstacles/0); the transform's scale is folded into the shape.
Obstacle read_obstacle(const Document& doc, const nlohmann::json& value, const std::string& pointer);

}  // namespace weft::scene::detail
