#include "weft/character/read_keys.hpp"

#include <cmath>
#include <string>

#include "weft/core/error.hpp"

namespace weft::character::detail {

namespace {

Vec3 to_vec3(const aiVector3D& v) { return Vec3(v.x, v.y, v.z); }

// Times and values of one key list; `convert` returns false for a value that is not usable.
template <class Key, class Value, class Convert>
void read_list(const Key* keys, unsigned count, const std::string& what, std::vector<double>& times,
               std::vector<Value>& values, Convert convert) {
  for (unsigned k = 0; k < count; ++k) {
    const double t = keys[k].mTime;
    const std::string key = what + " key " + std::to_string(k);
    if (!std::isfinite(t)) throw InputError(key + " has a non-finite time");
    if (k > 0 && t < times.back()) {
      throw InputError(key + " at tick " + std::to_string(t) + " comes before the previous key, at tick " +
                       std::to_string(times.back()));
    }
    Value value;
    if (!convert(keys[k].mValue, value)) throw InputError(key + " is not finite, or is a zero rotation");
    times.push_back(t);
    values.push_back(value);
  }
}

bool vec3_of(const aiVector3D& v, Vec3& out) {
  out = to_vec3(v);
  return out.allFinite();
}

bool rotation_of(const aiQuaternion& q, Quat& out) {
  out = Quat(q.w, q.x, q.y, q.z);
  if (!out.coeffs().allFinite() || !(out.norm() > 0)) return false;
  out.normalize();  // files store unit quaternions only up to round-off
  return true;
}

}  // namespace

Transform to_transform(const aiMatrix4x4& m) {
  Transform t;
  t.matrix() << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4;
  return t;
}

Track read_track(const aiNodeAnim& channel, const aiMatrix4x4& rest) {
  const std::string node = "node '" + std::string(channel.mNodeName.C_Str()) + "'";
  Track track;
  read_list(channel.mPositionKeys, channel.mNumPositionKeys, node + " position", track.position_times, track.positions,
            vec3_of);
  read_list(channel.mRotationKeys, channel.mNumRotationKeys, node + " rotation", track.rotation_times, track.rotations,
            rotation_of);
  read_list(channel.mScalingKeys, channel.mNumScalingKeys, node + " scaling", track.scaling_times, track.scalings,
            vec3_of);
  // assimp promises at least one key of each kind when a channel has any; should a file break that, hold the
  // node's default for the missing part rather than guess.
  aiVector3D scaling, position;
  aiQuaternion rotation;
  rest.Decompose(scaling, rotation, position);
  if (track.positions.empty()) {
    track.position_times.push_back(0.0);
    track.positions.push_back(to_vec3(position));
  }
  if (track.rotations.empty()) {
    track.rotation_times.push_back(0.0);
    track.rotations.push_back(Quat(rotation.w, rotation.x, rotation.y, rotation.z).normalized());
  }
  if (track.scalings.empty()) {
    track.scaling_times.push_back(0.0);
    track.scalings.push_back(to_vec3(scaling));
  }
  return track;
}

}  // namespace weft::character::detail
