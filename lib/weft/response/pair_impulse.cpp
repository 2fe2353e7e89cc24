#include "weft/response/pair_impulse.hpp"

#include <algorithm>

namespace weft::response {

PairMotion pair_motion(const PairFrame& pair, const std::vector<double>& mass, const Vec3s& held, const Vec3s& v) {
  PairMotion m{Vec3::Zero(), 0.0, 0.0, {}};
  for (int k = 0; k < 4; ++k) {
    const int i = pair.vertex[k];
    m.inv_mass[k] = mass[i] > 0.0 ? 1.0 / mass[i] : 0.0;
    // One-sided for a vertex held by an obstacle: it may be pushed out (the upper of two layers resting on the
    // ground) but not in.
    if (!held.empty() && (pair.alpha[k] * pair.normal).dot(held[i]) < 0.0) m.inv_mass[k] = 0.0;
    m.rel += pair.alpha[k] * v[i];
    m.weight += pair.alpha[k] * pair.alpha[k] * m.inv_mass[k];
  }
  m.rel_n = m.rel.dot(pair.normal);
  return m;
}

void apply_pair_change(const PairFrame& pair, const PairMotion& motion, double normal_change, double friction_base,
                       double mu, Vec3s& v, std::vector<char>& changed) {
  const Vec3 rel_t = motion.rel - motion.rel_n * pair.normal;
  const double t_norm = rel_t.norm();
  const double keep = t_norm > 0.0 ? std::max(1.0 - mu * friction_base / t_norm, 0.0) : 1.0;  // 3.12
  const Vec3 change = normal_change * pair.normal - (1.0 - keep) * rel_t;  // of the relative velocity
  for (int k = 0; k < 4; ++k) {
    v[pair.vertex[k]] += (pair.alpha[k] * motion.inv_mass[k] / motion.weight) * change;
    if (motion.inv_mass[k] > 0.0 && pair.alpha[k] != 0.0 && change != Vec3::Zero()) changed[pair.vertex[k]] = 1;
  }
}

}  // namespace weft::response
