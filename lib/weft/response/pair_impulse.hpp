#pragma once
// The impulse on a pair of cloth primitives, shared by the repulsions and the collision impulses (Bridson, Fedkiw,
// Anderson 2002, Sec. 7): spread over the four vertices by barycentric weights, equal and opposite, with Coulomb
// friction (seed equation 3.12).
#include <array>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::response {

/// Four vertices (vertex + triangle, or edge + edge) with weights alpha summing to 0, and the unit normal from the
/// second primitive to the first.
struct PairFrame {
  std::array<int, 4> vertex;
  std::array<double, 4> alpha;
  Vec3 normal;
};

/// The pair's relative velocity (m/s) and inverse effective mass, sum alpha^2 / m (1/kg). A pinned vertex (mass
/// <= 0) is immovable; so is a vertex with a nonzero `held` normal (#V or empty) for an impulse that would push it
/// into its obstacle.
struct PairMotion {
  Vec3 rel;
  double rel_n;
  double weight;
  std::array<double, 4> inv_mass;
};
PairMotion pair_motion(const PairFrame& pair, const std::vector<double>& mass, const Vec3s& held, const Vec3s& v);

/// Changes v so that the relative velocity gains `normal_change` (m/s, >= 0) along the normal and loses, by
/// Coulomb friction of coefficient mu, up to mu x `friction_base` (m/s) of its tangential part. Vertices moved
/// are marked in `changed`. Needs motion.weight > 0.
void apply_pair_change(const PairFrame& pair, const PairMotion& motion, double normal_change, double friction_base,
                       double mu, Vec3s& v, std::vector<char>& changed);

}  // namespace weft::response
