#pragma once
// Reader for an obstacle's "mesh" shape: a static file, a file with skinned animation, or a mesh sequence.
#include <string>
#include <vector>

#include "weft/core/json_reader.hpp"
#include "weft/scene/scene.hpp"

namespace weft::scene::detail {

/// Reads `mesh` (the object at .../shape/mesh) into `shape`, before the transform's scale. A sequence has one file
/// per frame of `frames`. Appends located warnings (an open mesh) to `warnings`.
void read_mesh_shape(ObjectReader& mesh, const Frames& frames, Shape& shape, std::vector<std::string>& warnings);

}  // namespace weft::scene::detail
