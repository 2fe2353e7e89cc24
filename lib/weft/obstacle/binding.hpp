#pragma once
// Points bound to a body or to the world: obstacles bind and move them, pins and sticky zones ride on them.
#include "weft/core/types.hpp"

namespace weft::obstacle {

/// Where a point rides on a body (pins on obstacles, sticky zones). A rigid body carries the point's own local
/// coordinates; a deforming mesh carries the closest point of the nearest triangle (barycentric coordinates) and
/// the offset from it in that triangle's frame, so the point follows the surface as it moves and deforms.
struct Binding {
  int triangle = -1;                ///< deforming mesh: the triangle; -1: rigid body (or the world)
  Vec3 barycentric = Vec3::Zero();  ///< on `triangle`
  Vec3 local = Vec3::Zero();        ///< rigid: body coordinates (m); mesh: offset along (edge, in-plane, normal), m
};

}  // namespace weft::obstacle
