#pragma once
// Reader for one entry of "cloths": mesh (grid or file), transform, material and pins, resolved to world space.
#include <nlohmann/json.hpp>
#include <string>

#include "weft/core/document.hpp"
#include "weft/scene/scene.hpp"

namespace weft::scene::detail {

/// Most vertices a "grid" may have (2^24): beyond this a typo in "resolution" is likelier than intent.
inline constexpr long long kMaxGridVertices = 1LL << 24;

/// A cloth lies within this distance of the origin on each axis (m): 1000 km keeps positions, lengths and areas far
/// from overflow, and their round-off (1e-10 m) far below any cloth's thickness.
inline constexpr double kMaxCoordinate = 1e6;

/// Reads the cloth at `pointer` (e.g. /cloths/0); mesh files resolve against doc.base_dir().
Cloth read_cloth(const Document& doc, const nlohmann::json& value, const std::string& pointer);
/// Reads a "material" object: a preset, explicit keys overriding it, defaults for damping and friction.
Material read_material(const Document& doc, const nlohmann::json& value, const std::string& pointer);

}  // namespace weft::scene::detail
