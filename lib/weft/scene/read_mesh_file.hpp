#pragma once
// Mesh files named in a scene (cloths and obstacles): resolved against the scene's folder, imported, and
// errors located at the JSON value.
#include <string>

#include "weft/scene/json_reader.hpp"
#include "weft/scene/triangle_mesh.hpp"

namespace weft::scene::detail {

/// Reads `file` of the object `mesh`; `source` gets the path as written. IoError when the file cannot be read,
/// InputError for bad content, both at the value's line:column.
TriangleMesh read_mesh_file(ObjectReader& mesh, std::string& source);

}  // namespace weft::scene::detail
