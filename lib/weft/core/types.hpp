#pragma once
// Eigen aliases used across weft. Every quantity is SI: metres, kilograms, seconds, newtons.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace weft {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using Quat = Eigen::Quaterniond;
/// axis-aligned box, m (world regions: what the cloth can reach in a step)
using Box3 = Eigen::AlignedBox3d;

/// per-vertex 3-vectors (positions in metres, velocities in m/s, forces in N)
using Vec3s = std::vector<Vec3>;
/// triangle vertex indices
using Tri = std::array<int, 3>;
using Tris = std::vector<Tri>;

/// standard gravity, m/s^2 (used by presets' documentation and checks, never as a hidden default)
constexpr double kStandardGravity = 9.80665;

}  // namespace weft
