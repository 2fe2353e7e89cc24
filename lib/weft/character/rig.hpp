#pragma once
// A node hierarchy with keyframed local transforms: the skeleton and rigid parts of a character.
#include <vector>

#include "weft/core/types.hpp"

namespace weft::character {

/// An affine map, x_parent = T * x_local, in metres.
using Transform = Eigen::AffineCompact3d;

/// One node's keyframes, times in ticks and non-decreasing; every list has at least one key.
struct Track {
  std::vector<double> position_times;
  Vec3s positions;
  std::vector<double> rotation_times;
  std::vector<Quat> rotations;  ///< unit quaternions
  std::vector<double> scaling_times;
  Vec3s scalings;

  /// Local transform translate * rotate * scale at `ticks` (the order of aiMatrix4x4(scaling, rotation, position)):
  /// each part interpolated between the two keys around `ticks` (lerp, slerp), held before the first and after
  /// the last key.
  Transform local_at(double ticks) const;
};

/// A node of the hierarchy, stored after its parent.
struct Node {
  int parent = -1;                         ///< index into Rig::nodes, -1 for the root
  Transform rest = Transform::Identity();  ///< default local transform (aiNode::mTransformation)
  int track = -1;                          ///< index into Rig::tracks, -1 when the animation does not move this node
};

/// The hierarchy and the chosen animation's tracks.
struct Rig {
  std::vector<Node> nodes;
  std::vector<Track> tracks;

  /// Global transform of every node at `ticks`: parent global * local, local from the node's track if it has one.
  std::vector<Transform> globals_at(double ticks) const;
  /// Global transform of every node with every local at its default (`Node::rest`).
  std::vector<Transform> rest_globals() const;
};

}  // namespace weft::character
