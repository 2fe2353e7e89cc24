#pragma once
// Reader for "sticky_zones": cloth points held to the world or to an obstacle by breakable springs.
#include <string>
#include <vector>

#include "weft/core/json_reader.hpp"
#include "weft/scene/scene.hpp"

namespace weft::scene::detail {

/// Reads the "sticky_zones" array of `root`, if any, against the scene's cloths, obstacles and frames.
/// Located warnings (pinned vertices left to their pins) go to `warnings`.
std::vector<StickyZone> read_sticky_zones(ObjectReader& root, const Scene& scene, std::vector<std::string>& warnings);

}  // namespace weft::scene::detail
