#pragma once
// A glTF 2.0 test character written at run time: a bar along x, 2 m long, skinned to two joints.
//
// Joint "root" sits at the origin, joint "tip" at x = 1 m as its child. The bar is two primitives (two assimp
// meshes), x in [0, 1] and [1, 2], with vertices at x = 0, 0.5, 1, 1.5, 2 and y = -0.1, 0.1; each primitive has
// its own copy of the vertices at x = 1. Vertices at x < 1 follow the root, x > 1 the tip, x = 1 half each.
// Animation "Bend" turns the tip by 0 -> 90 degrees about z over 0..1 s; "Rise" moves the root by 0 -> 1 m
// along z over 0..2 s. Optionally an unskinned triangle, "plate", is placed twice: by node "plate_a", a child of
// the root, and by node "plate_b", a top-level node at y = 5 m.
#include <string>

#include "weft/core/types.hpp"

namespace weft::character::test {

/// Additions to the bar, and ways to spoil it for error tests.
struct BarOptions {
  bool plates = false;           ///< add the plate and its two placements
  bool unweighted_end = false;   ///< give the x = 2 column zero weights
  bool half_weights = false;     ///< halve the weights of the x = 1.5 column, so that they sum to 0.5
  bool extra_triangles = false;  ///< add a triangle repeating a vertex and a reversed copy of another
  bool nan_vertex = false;       ///< make the first vertex's x NaN
  bool animated = true;          ///< write the two animations
};

/// The .gltf text, buffers embedded as a base64 data URI.
std::string bar_gltf(const BarOptions& options = {});

/// The plate's vertices, in its nodes' frames, m.
Vec3s plate();

/// Position of the bar vertex at bind (x, y, 0) when the tip is turned by `degrees` about z.
Vec3 bent_bar(double x, double y, double degrees);

}  // namespace weft::character::test
