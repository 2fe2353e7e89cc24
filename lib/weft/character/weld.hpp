#pragma once
// Welding the source vertices of all meshes into one surface.
#include <vector>

#include "weft/character/skinned_mesh.hpp"

namespace weft::character::detail {

/// A welded surface: vertex v has influences[influence_begin[v] .. influence_begin[v + 1]).
struct Welded {
  std::vector<int> influence_begin{0};
  std::vector<Influence> influences;
  Tris triangles;
  std::vector<int> source_to_welded;  ///< -1 for a source vertex no kept triangle uses
  int dropped_triangles = 0;
};

/// Merges source vertices with exactly equal influence lists (nodes, weights and points), which therefore sit at
/// the same place at every time; drops triangles that repeat a welded vertex or the vertices of an earlier triangle
/// (in either winding), then vertices no kept triangle uses. Welded vertices keep the order of their first source.
Welded weld(const std::vector<std::vector<Influence>>& influences, const Tris& triangles);

}  // namespace weft::character::detail
