#pragma once
// The cloth-cloth pair list as a checkpoint keeps it (collide/pair_cache.hpp): which candidate pairs a step looks
// at depends on the rooms the list was searched with, so a resumed run needs them to take the same steps.
#include <utility>
#include <vector>

#include "weft/core/types.hpp"

namespace weft {

struct PairList {
  Vec3s room_centers;                            ///< #V (or none before the first step), m, relative to the mean motion
  std::vector<double> room_radii;                ///< #V, m
  std::vector<std::pair<int, int>> vertex_face;  ///< (vertex, triangle), sorted
  std::vector<std::pair<int, int>> edge_edge;    ///< (edge, edge), sorted
};

}  // namespace weft
