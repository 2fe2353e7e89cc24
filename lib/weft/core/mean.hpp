#pragma once
// The mean of a list of points or vectors, summed in index order: the same at any thread count.
#include "weft/core/types.hpp"

namespace weft {

/// The mean of x (zero when empty).
inline Vec3 mean(const Vec3s& x) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : x) sum += p;
  return x.empty() ? sum : Vec3(sum / double(x.size()));
}

}  // namespace weft
