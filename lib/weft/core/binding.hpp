#pragma once
// Points bound to a body or to the world: plain data shared by obstacles (which bind and move them), sticky zones
// (which pull cloth to them) and checkpoints (which keep them).
#include <vector>

#include "weft/core/types.hpp"

namespace weft {

/// Where a point rides on a body (pins on obstacles, sticky zones). A rigid body carries the point's own local
/// coordinates; a deforming mesh carries the closest point of the nearest triangle (barycentric coordinates) and
/// the offset from it in that triangle's frame, so the point follows the surface as it moves and deforms.
struct Binding {
  int triangle = -1;                ///< deforming mesh: the triangle; -1: rigid body (or the world)
  Vec3 barycentric = Vec3::Zero();  ///< on `triangle`
  Vec3 local = Vec3::Zero();        ///< rigid: body coordinates (m); mesh: offset along (edge, in-plane, normal), m
};

/// A sticky zone's state from step to step: whether it is bound, its points' bindings, which points let go.
struct Attachments {
  bool is_bound = false;
  std::vector<Binding> bindings;  ///< per point once bound, else empty
  std::vector<char> is_broken;    ///< per point
};

}  // namespace weft
