#pragma once
// Readers for the "transform" and "motion" keys shared by cloths, pins and obstacles.
#include <nlohmann/json.hpp>
#include <string>

#include "weft/core/document.hpp"
#include "weft/core/transform.hpp"
#include "weft/scene/scene.hpp"

namespace weft::scene::detail {

/// A scene "transform": world = rotation * (scale * local) + translation.
struct Placement {
  Quat rotation = Quat::Identity();
  Vec3 translation = Vec3::Zero();  ///< m
  double scale = 1.0;               ///< > 0
  /// World position of local point `x` (m).
  Vec3 apply(const Vec3& x) const { return rotation * (scale * x) + translation; }
};

/// Reads {"translate", "rotate", "scale"}; `value` null (key absent) gives the identity.
Placement read_transform(const Document& doc, const nlohmann::json* value, const std::string& pointer);
/// Reads a non-empty array of {"time", "translate", "rotate"} keys, sorted by time; repeated times are errors.
Motion read_motion(const Document& doc, const nlohmann::json& value, const std::string& pointer);

}  // namespace weft::scene::detail
