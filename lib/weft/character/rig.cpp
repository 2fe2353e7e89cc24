#include "weft/character/rig.hpp"

#include <algorithm>

namespace weft::character {

namespace {

// Value at `ticks` of a key list: interpolated by `mix` between the keys around it, the end keys held outside.
template <class T, class Mix>
T sample(const std::vector<double>& times, const std::vector<T>& values, double ticks, Mix mix) {
  const auto after = std::upper_bound(times.begin(), times.end(), ticks);
  if (after == times.begin()) return values.front();
  if (after == times.end()) return values.back();
  const std::size_t i = after - times.begin();
  // times[i - 1] <= ticks < times[i], so the span is positive even where keys share a time.
  const double f = (ticks - times[i - 1]) / (times[i] - times[i - 1]);
  return mix(values[i - 1], values[i], f);
}

Vec3 lerp(const Vec3& a, const Vec3& b, double f) { return (1.0 - f) * a + f * b; }

// Eigen's slerp takes the shorter arc (it flips the sign of the second quaternion when the dot product is
// negative), as assimp's aiQuaternion::Interpolate does.
Quat slerp(const Quat& a, const Quat& b, double f) { return a.slerp(f, b); }

}  // namespace

Transform Track::local_at(double ticks) const {
  Transform local = Transform::Identity();
  local.translate(sample(position_times, positions, ticks, lerp));
  local.rotate(sample(rotation_times, rotations, ticks, slerp));
  local.scale(sample(scaling_times, scalings, ticks, lerp));
  return local;
}

std::vector<Transform> Rig::globals_at(double ticks) const {
  std::vector<Transform> globals(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Node& node = nodes[i];
    const Transform local = node.track >= 0 ? tracks[node.track].local_at(ticks) : node.rest;
    globals[i] = node.parent >= 0 ? globals[node.parent] * local : local;
  }
  return globals;
}

std::vector<Transform> Rig::rest_globals() const {
  std::vector<Transform> globals(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Node& node = nodes[i];
    globals[i] = node.parent >= 0 ? globals[node.parent] * node.rest : node.rest;
  }
  return globals;
}

}  // namespace weft::character
