#pragma once
// Cloth meshes from files (OBJ, PLY, glTF, ... anything assimp reads), welded into one triangle mesh.
#include <string>

#include "weft/scene/triangle_mesh.hpp"

namespace weft::scene {

/// Imports every mesh of the file at `path` (node transforms applied, polygons triangulated) into one mesh, and
/// welds vertices whose positions are exactly equal (an OBJ keeps its "v" lines' order; a repeat takes the place of the
/// first); the file's units are taken as metres. Nothing is dropped:
/// throws IoError if the file cannot be read or imported, and InputError for points or lines, a non-finite
/// coordinate, an unused vertex, no triangles, or a degenerate triangle (a repeated vertex, or area below
/// 1e-12 * bounding-box diagonal^2). Messages give the reason only; the caller adds file and location.
TriangleMesh import_mesh(const std::string& path);

}  // namespace weft::scene
