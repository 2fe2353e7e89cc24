#pragma once
// Per-frame Wavefront OBJ export of one cloth.
#include <string>

#include "weft/core/types.hpp"

namespace weft::cache {

/// Writes `v x y z` lines (%.9g, m) then `f a b c` lines (1-based) to `path` via `path + ".tmp"` and a rename,
/// so a killed run never leaves a half-written OBJ. Throws IoError naming the path.
void write_obj(const std::string& path, const Vec3s& positions, const Tris& triangles);

/// `<dir>/obj/<cloth>.<frame as %04d>.obj`, e.g. out/obj/shirt.0007.obj
std::string obj_frame_path(const std::string& dir, const std::string& cloth, int frame);

}  // namespace weft::cache
