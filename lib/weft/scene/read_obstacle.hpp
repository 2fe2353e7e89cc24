#pragma once
// Reader for one entry of "obstacles": a shape (analytic or mesh), its placement and keyframed motion.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "weft/core/document.hpp"
#include "weft/scene/scene.hpp"

namespace weft::scene::detail {

/// Reads the obstacle at `pointer` (e.g. /obstacles/0); the transform's scale is folded into the shape. A mesh
/// sequence reads one file per frame of `frames`; warnings (an open mesh) are appended to `warnings`.
Obstacle read_obstacle(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                       const Frames& frames, std::vector<std::string>& warnings);

}  // namespace weft::scene::detail
