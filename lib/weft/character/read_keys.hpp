#pragma once
// assimp matrices and keyframes to weft types (internal: includes assimp headers).
#include <assimp/anim.h>
#include <assimp/matrix4x4.h>

#include "weft/character/rig.hpp"

namespace weft::character::detail {

/// An assimp matrix (row-major, a1..a4 the first row) as a Transform; the bottom row, (0 0 0 1) for the node
/// and bone matrices assimp produces, is not read.
Transform to_transform(const aiMatrix4x4& m);

/// The keys of `channel`, checked (finite, times non-decreasing, rotations non-zero) and rotations normalised.
/// A key list the channel leaves empty holds that part of `rest`, the node's default transform.
Track read_track(const aiNodeAnim& channel, const aiMatrix4x4& rest);

}  // namespace weft::character::detail
