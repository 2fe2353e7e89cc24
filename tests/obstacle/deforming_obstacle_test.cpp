// DeformingObstacle: fields rebuilt at samples, interpolated in time, surface velocity from the mesh, culling.
#include "weft/obstacle/deforming_obstacle.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "near.hpp"
#include "sphere_meshes.hpp"

namespace weft::obstacle {
namespace {

using test::is_near;
using test::Tol;

constexpr double kRadius = 0.3;    // m
constexpr double kVoxel = 0.005;   // m
constexpr double kH = 1.0 / 24.0;  // s between samples

// Two icospheres: one at the origin translating at `velocity`, one 3 m away at rest.
struct TwoSpheres {
  test::Mesh mesh;
  int first_count = 0;
  Vec3 velocity{0.24, 0.0, 0.0};  // m/s: 1 cm per sample
  TwoSpheres() {
    const test::Mesh a = test::icosphere(kRadius, 4);
    mesh = a;
    first_count = static_cast<int>(a.vertices.size());
    for (const Vec3& v : a.vertices) mesh.vertices.push_back(v + Vec3(3.0, 0.0, 0.0));
    for (const Tri& t : a.triangles)
      mesh.triangles.push_back({t[0] + first_count, t[1] + first_count, t[2] + first_count});
  }
  DeformingObstacle obstacle() const {
    return DeformingObstacle(
        "two", mesh.triangles,
        [this](double t, Vec3s& out) {
          out = mesh.vertices;
          for (int i = 0; i < first_count; ++i) out[i] += t * velocity;
        },
        FieldSettings{kVoxel, 3.0, kH});
  }
};

Box3 box_around(const Vec3& c, double h) { return Box3(c - Vec3::Constant(h), c + Vec3::Constant(h)); }

TEST(DeformingObstacle, InterpolatesTheMovingSphereBetweenSamples) {
  const TwoSpheres s;
  DeformingObstacle o = s.obstacle();
  const Box3 reach = box_around(Vec3::Zero(), 0.4);
  o.prepare(0.0, kH, reach);
  // Blending phi of two spheres 1 cm apart is off the moved sphere's distance by <= d^2 / (8 R) = 42 um at
  // mid-interval; with the field's own half voxel (2.5 mm) that is the bound.
  for (double a : {0.0, 0.25, 0.5, 1.0}) {
    const double t = a * kH;
    const Vec3 centre = t * s.velocity;
    for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0.6, 0.0, 0.8)}) {
      const Vec3 x = centre + (kRadius + 0.004) * dir;
      const Sample hit = o.sample(x, t);
      EXPECT_TRUE(is_near(hit.phi, 0.004, Tol{0.5 * kVoxel, 0.0})) << "a " << a;
      EXPECT_GT(hit.normal.dot(dir), 0.99) << "a " << a;
    }
  }
}

TEST(DeformingObstacle, SurfaceVelocityIsTheMeshVelocity) {
  const TwoSpheres s;
  DeformingObstacle o = s.obstacle();
  o.prepare(0.0, kH, box_around(Vec3::Zero(), 0.4));
  // Every vertex of the first sphere moves at `velocity`: any barycentric blend is that, to round-off.
  const Sample hit = o.sample(Vec3(0.0, kRadius + 0.003, 0.0), 0.5 * kH);
  EXPECT_TRUE(is_near(hit.velocity, s.velocity, Tol{1e-12, 1e-9}));
  EXPECT_TRUE(is_near(o.max_speed(box_around(Vec3::Zero(), 0.4), 0.0, kH), s.velocity.norm(), Tol{0.0, 1e-9}));
}

TEST(DeformingObstacle, SpinningSphereGivesTangentialVelocity) {
  const test::Mesh m = test::icosphere(kRadius, 4);
  const double omega = 2.0;  // rad/s about +y
  DeformingObstacle o(
      "spin", m.triangles,
      [&](double t, Vec3s& out) {
        const Eigen::AngleAxisd turn(omega * t, Vec3::UnitY());
        out.clear();
        for (const Vec3& v : m.vertices) out.push_back(turn * v);
      },
      FieldSettings{kVoxel, 3.0, kH});
  o.prepare(0.0, kH, box_around(Vec3::Zero(), 0.4));
  // The interpolated surface moves each vertex along its chord, (x_1 - x_0) / h, which is omega x r plus an inward
  // part omega^2 h r / 2 (4% here). The barycentric blend at the surface point matches the chord velocity of that
  // point up to the triangle's curvature (edges ~2.3 cm on a 0.3 m sphere): 1% of |omega r| is the bound.
  const Vec3 x(kRadius + 0.003, 0.0, 0.0);
  const Sample hit = o.sample(x, 0.0);
  const Vec3 p(kRadius, 0.0, 0.0);
  const Vec3 expected = (Eigen::AngleAxisd(omega * kH, Vec3::UnitY()) * p - p) / kH;
  EXPECT_TRUE(is_near(hit.velocity, expected, Tol{0.0, 0.01})) << hit.velocity.transpose();
}

TEST(DeformingObstacle, CullsPartsTheClothCannotReach) {
  const TwoSpheres s;
  DeformingObstacle o = s.obstacle();
  EXPECT_EQ(o.part_count(), 2);
  EXPECT_EQ(o.open_parts(), 0);
  o.prepare(0.0, kH, box_around(Vec3::Zero(), 0.4));
  EXPECT_EQ(o.built_parts(), 1);  // the sphere 3 m away has no field
  FieldStats stats = o.take_field_stats();
  EXPECT_EQ(stats.builds, 2);  // samples 0 and 1
  EXPECT_GT(stats.voxels, 0);
  // The far sphere reads as beyond the band.
  EXPECT_DOUBLE_EQ(o.sample(Vec3(3.0, kRadius, 0.0), 0.0).phi, 3.0 * kVoxel);
  // Next interval: sample 1 is reused, only sample 2 is built.
  o.prepare(kH, 2 * kH, box_around(Vec3::Zero(), 0.4));
  EXPECT_EQ(o.take_field_stats().builds, 1);
  // The cloth reaches the far sphere: both samples are rebuilt with it.
  o.prepare(kH, 2 * kH, box_around(Vec3(3.0, 0.0, 0.0), 0.4));
  EXPECT_EQ(o.built_parts(), 1);
  EXPECT_EQ(o.take_field_stats().builds, 2);
  EXPECT_TRUE(is_near(o.sample(Vec3(3.0, kRadius + 0.004, 0.0), kH).phi, 0.004, Tol{0.5 * kVoxel, 0.0}));
}

TEST(DeformingObstacle, OpenPartsGetAnUnsignedField) {
  const test::Mesh cap = test::lat_long_sphere(kRadius, 16, 32, true);
  DeformingObstacle o(
      "cap", cap.triangles, [&](double, Vec3s& out) { out = cap.vertices; }, FieldSettings{kVoxel, 3.0, kH});
  EXPECT_EQ(o.open_parts(), 1);
  o.prepare(0.0, kH, box_around(Vec3::Zero(), 0.4));
  // Just under the cap, inside what would be the sphere: unsigned, so positive (tolerance: half a voxel).
  EXPECT_TRUE(is_near(o.sample(Vec3(0.0, kRadius - 0.004, 0.0), 0.0).phi, 0.004, Tol{0.5 * kVoxel, 0.0}));
}

}  // namespace
}  // namespace weft::obstacle
