#pragma once
// The cloth-cloth collisions of a step among the candidate pairs of the pair cache (proximity/pair_cache.hpp): the
// cache's select with the conservative CCD of step_collisions.hpp as its test.
#include <vector>

#include "weft/collision/step_collisions.hpp"
#include "weft/core/types.hpp"
#include "weft/proximity/pair_cache.hpp"

namespace weft::collision {

/// The pairs of `cache` that come within `min_distance` (m) during the step of its last cover() (x0 -> x1, m),
/// conservative (step_collisions.hpp), each list sorted, with the time of impact the CCD found for each; `dirty`
/// and `skip` as for PairCache::select().
TimedCollisions pair_collisions(proximity::PairCache& cache, const Vec3s& x0, const Vec3s& x1, double min_distance,
                                const std::vector<char>* dirty = nullptr, const proximity::SkipPair& skip = {});

}  // namespace weft::collision
