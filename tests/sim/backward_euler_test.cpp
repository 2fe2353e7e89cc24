// The backward Euler integrator (solver.integrator "backward_euler"): stable far past the explicit membrane limit
// on stiff cloth, and at rest in the same shape as the default scheme.
#include <gtest/gtest.h>

#include "weft/integrate/strain_limit.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

// A 0.5 m sheet of the given stretch stiffness (N/m) hanging from two corners, for `frames` frames at 24 fps.
scene::Scene hanging(const std::string& integrator, double stiffness, int frames, double dt_max) {
  return scene::load_scene_text(R"({"frames": {"end": )" + std::to_string(frames) + R"(, "fps": 24},
    "solver": {"integrator": ")" + integrator +
                                    R"(", "dt_max": )" + std::to_string(dt_max) + R"(},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.5, 0.5], "resolution": [12, 12]}},
                "transform": {"translate": [0, 1, 0], "rotate": [90, 0, 0]},
                "material": {"preset": "cotton", "stretch_stiffness": )" +
                                    std::to_string(stiffness) + R"(, "shear_stiffness": )" +
                                    std::to_string(stiffness / 10) + R"(},
                "pins": [{"vertices": [0]}, {"vertices": [11]}]}]})",
                                "hanging.json", ".");
}

TEST(BackwardEuler, StiffClothIsStableAtStepsFarPastTheExplicitLimit) {
  const scene::Scene be = hanging("backward_euler", 1e5, 24, 1.0 / 24);
  const scene::Scene bridson = hanging("bridson2003", 1e5, 24, 1.0 / 24);
  World world(be);
  const World reference(bridson);
  // The membrane no longer bounds the step; bending and the tension's geometric part do.
  EXPECT_GT(world.stable_dt(), 10.0 * reference.stable_dt());
  Stepper stepper(world);
  for (int f = 2; f <= be.frames.end; ++f) {
    stepper.advance_to(be.frames.time_of(f), f);
    for (const Vec3& v : world.state().v) ASSERT_TRUE(v.allFinite()) << "frame " << f;
  }
  double speed = 0.0;
  for (const Vec3& v : world.state().v) speed = std::max(speed, v.norm());
  // No explosion: no point is faster than a free fall over the sheet's whole length, sqrt(2 g 0.5 m) = 3.13 m/s.
  EXPECT_LT(speed, 3.13);
  EXPECT_LE(integrate::max_edge_strain(world.system(), world.state().x), be.solver.strain_limit * 1.01);
}

TEST(BackwardEuler, ComesToRestInTheShapeTheDefaultSchemeGives) {
  // 3 s at 24 fps: both damp out; the static shape solves the same equilibrium.
  const scene::Scene be = hanging("backward_euler", 1000, 72, 1.0 / 240),
                     bd = hanging("bridson2003", 1000, 72, 1.0 / 240);
  World a(be), b(bd);
  Stepper sa(a), sb(b);
  for (int f = 2; f <= be.frames.end; ++f)
    sa.advance_to(be.frames.time_of(f), f), sb.advance_to(bd.frames.time_of(f), f);
  double apart = 0.0;
  for (size_t i = 0; i < a.state().x.size(); ++i) apart = std::max(apart, (a.state().x[i] - b.state().x[i]).norm());
  // 3 mm on a 0.5 m sheet: what is left of the swing after 3 s, and the strain limit's and solver's tolerances.
  EXPECT_LT(apart, 3e-3);
}

}  // namespace
}  // namespace weft::sim
