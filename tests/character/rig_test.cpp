#include "weft/character/rig.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace weft::character {
namespace {

using test::is_near;

// Every expected value is a closed form evaluated in double, so only round-off separates the two.
constexpr double kAbs = 1e-12;  // m
constexpr double kRel = 1e-12;

const double kPi = std::acos(-1.0);

Quat about_z(double degrees) { return Quat(Eigen::AngleAxisd(degrees * kPi / 180.0, Vec3::UnitZ())); }

// A track with one key of each kind at tick 0 except the listed ones.
Track still(const Vec3& position, const Quat& rotation, const Vec3& scaling) {
  Track track;
  track.position_times = {0.0};
  track.positions = {position};
  track.rotation_times = {0.0};
  track.rotations = {rotation};
  track.scaling_times = {0.0};
  track.scalings = {scaling};
  return track;
}

TEST(CharacterTrack, AppliesScaleThenRotationThenTranslation) {
  const Track track = still(Vec3(1, 0, 0), about_z(90), Vec3(2, 1, 1));
  // (1,0,0) scaled to (2,0,0), turned to (0,2,0), moved to (1,2,0).
  EXPECT_TRUE(is_near(track.local_at(0.0) * Vec3(1, 0, 0), Vec3(1, 2, 0), kAbs, kRel));
}

TEST(CharacterTrack, LerpsPositionsAndHoldsTheEnds) {
  Track track = still(Vec3::Zero(), Quat::Identity(), Vec3::Ones());
  track.position_times = {10.0, 20.0};
  track.positions = {Vec3(0, 0, 0), Vec3(2, 4, 6)};
  EXPECT_TRUE(is_near(track.local_at(15.0).translation(), Vec3(1, 2, 3), kAbs, kRel));
  EXPECT_TRUE(is_near(track.local_at(12.5).translation(), Vec3(0.5, 1, 1.5), kAbs, kRel));
  EXPECT_TRUE(is_near(track.local_at(0.0).translation(), Vec3(0, 0, 0), kAbs, kRel));
  EXPECT_TRUE(is_near(track.local_at(30.0).translation(), Vec3(2, 4, 6), kAbs, kRel));
}

TEST(CharacterTrack, SlerpsAlongTheShorterArc) {
  Track track = still(Vec3::Zero(), Quat::Identity(), Vec3::Ones());
  track.rotation_times = {0.0, 1.0};
  // -q is the same 90 degree turn as q; the shorter arc from the identity is still +45 degrees at the middle.
  track.rotations = {Quat::Identity(), Quat(-about_z(90).coeffs())};
  const double c = std::sqrt(0.5);
  EXPECT_TRUE(is_near(track.local_at(0.5) * Vec3(1, 0, 0), Vec3(c, c, 0), kAbs, kRel));
  // A third of the way: 30 degrees, as slerp moves at constant angular speed.
  EXPECT_TRUE(is_near(track.local_at(1.0 / 3.0) * Vec3(1, 0, 0), Vec3(std::sqrt(0.75), 0.5, 0), kAbs, kRel));
}

TEST(CharacterTrack, KeysSharingATimeStep) {
  Track track = still(Vec3::Zero(), Quat::Identity(), Vec3::Ones());
  track.scaling_times = {0.0, 1.0, 1.0, 2.0};
  track.scalings = {Vec3::Ones(), Vec3::Ones(), Vec3::Constant(3), Vec3::Constant(3)};
  EXPECT_TRUE(is_near(track.local_at(0.999) * Vec3(1, 0, 0), Vec3(1, 0, 0), kAbs, kRel));
  EXPECT_TRUE(is_near(track.local_at(1.0) * Vec3(1, 0, 0), Vec3(3, 0, 0), kAbs, kRel));
}

TEST(CharacterRig, GlobalIsParentTimesLocalAndUntrackedNodesRest) {
  Rig rig;
  rig.tracks.push_back(still(Vec3(0, 0, 1), Quat::Identity(), Vec3::Ones()));
  rig.nodes.resize(2);
  rig.nodes[0].rest = Transform(about_z(90));
  rig.nodes[0].track = -1;
  rig.nodes[1].parent = 0;
  rig.nodes[1].rest.translation() = Vec3(5, 5, 5);  // replaced by the track
  rig.nodes[1].track = 0;
  const std::vector<Transform> globals = rig.globals_at(0.0);
  EXPECT_TRUE(is_near(globals[1] * Vec3(1, 0, 0), Vec3(0, 1, 1), kAbs, kRel));
  const std::vector<Transform> rest = rig.rest_globals();
  EXPECT_TRUE(is_near(rest[1] * Vec3(1, 0, 0), Vec3(-5, 6, 5), kAbs, kRel));
}

}  // namespace
}  // namespace weft::character
