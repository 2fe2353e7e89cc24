// Cloth on deforming mesh obstacles (a mesh sequence): carried up and sideways by the body's surface velocity.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files_and_tolerances.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/frame_quality.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

constexpr int kFrames = 12;
constexpr double kFps = 24.0;

std::string fresh_dir() { return test_support::fresh_temp_dir("weft_sim_tests"); }

// A closed slab 0.8 x 0.1 x 0.8 m, top face at y = 0, offset by `d` (m): one file per frame 1..kFrames.
void write_slab_sequence(const std::string& dir, const Vec3& per_frame) {
  for (int f = 1; f <= kFrames; ++f) {
    const Vec3 d = double(f - 1) * per_frame;
    std::ofstream out(dir + "/slab." + std::to_string(f) + ".obj");
    for (int i = 0; i < 8; ++i) {
      const Vec3 p(i & 1 ? 0.4 : -0.4, i & 2 ? 0.0 : -0.1, i & 4 ? 0.4 : -0.4);
      char line[128];
      std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", p.x() + d.x(), p.y() + d.y(), p.z() + d.z());
      out << line;
    }
    out << "f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n";
  }
}

scene::Scene slab_scene(const std::string& dir, double friction) {
  const std::string text = R"({"frames": {"start": 1, "end": 12, "fps": 24},
    "cloths": [{"name": "patch", "mesh": {"grid": {"size": [0.2, 0.2], "resolution": [6, 6]}},
                "transform": {"translate": [0, 0.002, 0]}, "material": {"preset": "cotton"}}],
    "obstacles": [{"name": "slab", "friction": )" +
                           std::to_string(friction) + R"(,
                   "shape": {"mesh": {"pattern": "slab.%d.obj", "sdf": {"voxel_size": 0.01, "half_width": 3}}}}]})";
  std::ofstream(dir + "/scene.json") << text;
  return scene::load_scene(dir + "/scene.json");
}

Vec3 centroid(const Vec3s& x) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : x) c += p;
  return c / double(x.size());
}

// Runs the scene, checking every frame end for penetration; returns the patch's centroid displacement.
Vec3 run_and_check(const scene::Scene& s) {
  World world(s);
  Stepper stepper(world);
  const Vec3 start = centroid(world.state().x);
  for (int f = 2; f <= kFrames; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    const FrameQuality q = measure_frame(world);
    EXPECT_EQ(q.penetrating_vertices, 0) << "frame " << f;
  }
  return centroid(world.state().x) - start;
}

TEST(DeformingScenes, RisingSlabLiftsTheCloth) {
  // 2 cm per frame up for 11 frames = 22 cm. The patch starts 2 mm above the slab and rests in the contact band
  // (0.32 to 0.64 mm for cotton) at the end: 2 mm of start offset, plus half a 1 cm voxel of field error, is the
  // bound (measured: 1.5 mm short).
  const std::string dir = fresh_dir();
  write_slab_sequence(dir, Vec3(0.0, 0.02, 0.0));
  const Vec3 moved = run_and_check(slab_scene(dir, 0.3));
  EXPECT_NEAR(moved.y(), 0.22, 0.002 + 0.005);
  EXPECT_NEAR(moved.x(), 0.0, 1e-3);
}

TEST(DeformingScenes, StaticFrictionCarriesTheClothSideways) {
  // The slab moves 1 cm per frame (0.24 m/s) along x from rest. Friction mu = 0.5 brings the patch to the slab's
  // speed after slipping v^2 / (2 mu g) = 5.9 mm (Coulomb, seed equation 3.12), then carries it: the patch moves
  // 11 cm minus the slip. 4 mm allows for the onset within the first frame and the field error along the slab's
  // flat top (measured: 0.8 mm short).
  const std::string dir = fresh_dir();
  write_slab_sequence(dir, Vec3(0.01, 0.0, 0.0));
  const Vec3 moved = run_and_check(slab_scene(dir, 0.5));
  const double slip = 0.24 * 0.24 / (2.0 * 0.5 * 9.81);
  EXPECT_NEAR(moved.x(), 0.11 - slip, 0.004);
  EXPECT_NEAR(moved.y(), 0.0, 0.002 + 0.001);  // the 2 mm start offset settles into the band
}

}  // namespace
}  // namespace weft::sim
