// Air in whole steps: a falling sheet reaches its terminal velocity, still air only takes energy, wind pushes a
// pinned sheet downwind, light fabric in a gale stays stable, and a gusty run has the same bits at any thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <string>

#include "weft/model/forces.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

scene::Scene scene_from(const std::string& json) { return scene::load_scene_text(json, "air.json", "."); }

Vec3 mean(const Vec3s& a) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : a) c += p;
  return c / double(a.size());
}

void run_frames(const scene::Scene& s, World& world) {
  Stepper stepper(world);
  for (int f = s.frames.start + 1; f <= s.frames.end; ++f) stepper.advance_to(s.frames.time_of(f), f);
}

// A horizontal 0.5 m sheet of `density` kg/m^2 falling freely for `frames` frames at 24 fps.
scene::Scene falling_sheet(const std::string& integrator, const std::string& air, int frames) {
  return scene_from(R"({"frames": {"end": )" + std::to_string(frames) + R"(, "fps": 24}, "air": )" + air + R"(,
    "solver": {"cg_tolerance": 1e-7, "integrator": ")" +
                    integrator + R"("},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.5, 0.5], "resolution": [8, 8]}},
                "transform": {"translate": [0, 3, 0]}, "material": {"preset": "cotton"}}]})");
}

TEST(Air, FallingFlatSheetReachesTheTerminalVelocity) {
  // Face-on, each triangle's drag rho C_d A v^2 / 2 balances its weight mu A g at v_t = sqrt(2 mu g / (rho C_d)),
  // 1.567 m/s for cotton (0.1503 kg/m^2) with C_d 1. Lift and skin friction are off: they vanish on a sheet falling
  // exactly flat, but with lift a face-on fall is unstable to gliding (as a dropped sheet of paper is), and the
  // in-plane round-off of the membrane grows at rho C_l v_t / (2 mu) = 3 /s into 3e-4 m/s of sideways speed by 1.5 s.
  // v(t) = v_t tanh(g t / v_t): after 1.5 s (9.4 time constants) 2e-8 short. The step's equilibrium is exact
  // (model test), so what is left is the damping solve's tolerance, 1e-7 of the right-hand side here (at the default
  // 1e-5 the sideways speed reached 1.4e-4 v_t): 1e-4 rel.
  for (const std::string integrator : {"bridson2003", "backward_euler"}) {
    const scene::Scene s = falling_sheet(integrator, R"({"density": 1.2, "drag": 1.0, "lift": 0, "friction": 0})", 37);
    World world(s);
    run_frames(s, world);
    const double mu = s.cloths[0].material.density;
    const double v_t = std::sqrt(2.0 * mu * 9.81 / (1.2 * 1.0));
    for (const Vec3& v : world.state().v) {
      EXPECT_NEAR(v.y(), -v_t, 1e-4 * v_t) << integrator;
      EXPECT_NEAR(std::hypot(v.x(), v.z()), 0.0, 1e-4 * v_t) << integrator;
    }
    // And the same sheet without air is in free fall: -g t.
    const scene::Scene vacuum = falling_sheet(integrator, "false", 37);
    World free_fall(vacuum);
    run_frames(vacuum, free_fall);
    EXPECT_NEAR(mean(free_fall.state().v).y(), -9.81 * 1.5, 1e-6 * 9.81 * 1.5) << integrator;
  }
}

TEST(Air, StillAirTakesEnergyFromASheetInFlight) {
  // No gravity; the sheet flies obliquely (drag, lift and skin friction all act) at 2.3 m/s. Its kinetic plus
  // elastic energy must fall every frame and, by the drag, to well below the start: without air a rigid
  // translation keeps all of it.
  const scene::Scene s = scene_from(R"({"frames": {"end": 25, "fps": 24}, "gravity": [0, 0, 0],
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.5, 0.5], "resolution": [8, 8]}},
                "transform": {"rotate": [20, 0, 10]}, "material": {"preset": "cotton"}}]})");
  World world(s);
  State flying = world.state();
  for (Vec3& v : flying.v) v = Vec3(2.0, -1.0, 0.5);
  world.restore(flying, {}, world.stage_state());
  model::InternalForces elastic(world.system());
  auto energy = [&] {
    double e = elastic.energy(world.state().x);
    for (int i = 0; i < world.system().vertex_count; ++i)
      e += 0.5 * world.system().mass[i] * world.state().v[i].squaredNorm();
    return e;
  };
  const double e0 = energy();
  double last = e0;
  Stepper stepper(world);
  for (int f = 2; f <= s.frames.end; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    const double e = energy();
    // Round-off on sums of ~1e-3 J terms: 1e-12 of the start.
    EXPECT_LE(e, last + 1e-12 * e0) << "frame " << f;
    last = e;
  }
  // The normal drag alone: the normal speed u_n falls as 1 / (1 / u_n0 + rho C_d t / (2 mu)), from 1.2 m/s to about
  // 0.3 m/s in 1 s; the energy must have lost at least a tenth (it loses about a quarter).
  EXPECT_LT(last, 0.9 * e0);
}

// A 0.5 m sheet hanging from its top edge in the XY plane (normal along z), in the given air, for `frames` frames.
scene::Scene hanging_sheet(const std::string& air, int frames, const std::string& material,
                           const std::string& integrator = "bridson2003") {
  return scene_from(R"({"frames": {"end": )" + std::to_string(frames) + R"(, "fps": 24}, "air": )" + air + R"(,
    "solver": {"cg_tolerance": 1e-7, "integrator": ")" +
                    integrator + R"("},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.5, 0.5], "resolution": [10, 10]}},
                "transform": {"translate": [0, 1, 0], "rotate": [90, 0, 0]}, "material": )" +
                    material + R"(,
                "pins": [{"vertices": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}]}]})");
}

TEST(Air, WindPushesAPinnedSheetDownwind) {
  const std::string cotton = R"({"preset": "cotton"})";
  double pushed[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? 1.0 : -1.0;
    // 4 m/s along the sheet's normal, ramped in over 0.25 s; 1 s.
    const std::string air = R"({"wind": {"keys": [{"time": 0, "velocity": [0, 0, 0]},
                                                    {"time": 0.25, "velocity": [0, 0, )" +
                            std::to_string(4.0 * sign) + R"(]}]}})";
    const scene::Scene s = hanging_sheet(air, 25, cotton);
    World world(s);
    run_frames(s, world);
    pushed[k] = mean(world.state().x).z() - mean(world.system().rest).z();
  }
  // Downwind both ways, by a clear amount (about 0.13 m at the mean vertex: the sheet swings out toward
  // the tan^-1(drag / weight) it settles at).
  EXPECT_GT(pushed[0], 0.05);
  EXPECT_LT(pushed[1], -0.05);
  EXPECT_NEAR(pushed[0], -pushed[1], 1e-6);  // mirror images, to round-off over the run
  // In still air it hangs where it is.
  const scene::Scene still = hanging_sheet("{}", 25, cotton);
  World world(still);
  run_frames(still, world);
  EXPECT_NEAR(mean(world.state().x).z() - mean(world.system().rest).z(), 0.0, 1e-9);
}

// A free 0.5 m sheet of 0.03 kg/m^2 (a light chiffon), no gravity, at rest in a 30 m/s wind along its normal.
scene::Scene sheet_in_a_gale(const std::string& integrator) {
  return scene_from(R"({"frames": {"end": 13, "fps": 24}, "gravity": [0, 0, 0],
    "air": {"wind": [0, 30, 0]}, "solver": {"integrator": ")" +
                    integrator + R"("},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.5, 0.5], "resolution": [8, 8]}},
                "material": {"density": 0.03, "stretch_stiffness": 30, "shear_stiffness": 10,
                             "bending_stiffness": 1e-7, "damping": 0.01, "thickness": 2e-4}}]})");
}

TEST(Air, LightFabricInASuddenGaleNeverOvershootsTheWind) {
  // Face-on, the sheet is a rigid plate: u = w - v obeys u' = -c u^2 with c = rho C_d / (2 mu) = 20 /m, so
  // u(t) = u0 / (1 + c u0 t) and v approaches the wind from below, never past it. Drag per mass starts at
  // c u0^2 = 18000 m/s^2: at the default 1/240 s step, taken explicitly, it would add 37.5 m/s (the default
  // scheme's half step) or 75 m/s (backward Euler) in the first step, past the wind. The rate bound per mass,
  // 2 k (C_d + C_l) |u| / m = rho (C_d + C_l) u0 / mu = 1800 /s face-on (lift's part bounds its Jacobian, which is
  // not zero there), and air_dt_bound() holds every solve to h d / m <= cfl = 0.9.
  const double u0 = 30.0, c = 1.2 * 1.0 / (2.0 * 0.03);
  for (const std::string integrator : {"bridson2003", "backward_euler"}) {
    const scene::Scene s = sheet_in_a_gale(integrator);
    {
      // One step at the bound leaves the sheet short of the wind; five times the bound, unbounded explicit drag
      // overshoots it. The bound is what keeps the step on the right side.
      World at_bound(s), past_bound(s);
      ASSERT_NEAR(at_bound.air_dt_bound(), 0.9 / ((integrator == "backward_euler" ? 1.0 : 0.5) * 1800.0),
                  1e-9 * at_bound.air_dt_bound());
      ASSERT_TRUE(at_bound.step(at_bound.air_dt_bound()).is_accepted);
      ASSERT_TRUE(past_bound.step(5.0 * past_bound.air_dt_bound()).is_accepted);
      EXPECT_LT(mean(at_bound.state().v).y(), u0) << integrator;
      EXPECT_GT(mean(past_bound.state().v).y(), u0) << integrator;
    }
    World world(s);
    Stepper stepper(world);
    int rejections = 0;
    for (int f = 2; f <= s.frames.end; ++f) {
      rejections += stepper.advance_to(s.frames.time_of(f), f).rejections;
      const double t = world.state().t, u = u0 / (1.0 + c * u0 * t);
      for (const Vec3& v : world.state().v) {
        ASSERT_TRUE(v.allFinite()) << integrator << " frame " << f;
        ASSERT_LT(v.y(), u0) << integrator << " frame " << f;  // never past the wind
        // Face-on it stays face-on: at dt_max steps the gust leaves a bounded membrane ripple of 1e-5 to 5e-5 strain,
        // with in-plane speeds measured at 1.7e-3 m/s in this run and 3.8e-3 m/s after 5 s (6e-5 and 1.3e-4 of the
        // wind). 1e-2 m/s.
        ASSERT_NEAR(std::hypot(v.x(), v.z()), 0.0, 1e-2) << integrator << " frame " << f;
      }
      // First order in the step, and the steps are largest (h c u = 0.3) while u is large: measured, the relative
      // speed is 11% (default scheme) and 18% (backward Euler) above the closed form after the first frame, under 2%
      // from 0.25 s on. 25%.
      EXPECT_NEAR(u0 - mean(world.state().v).y(), u, 0.25 * u) << integrator << " frame " << f;
    }
    EXPECT_EQ(rejections, 0) << integrator;
  }
}

TEST(Air, GustyRunHasTheSameBitsAtOneAndTwoThreads) {
  // 32 x 32 vertices: every parallel loop splits into several 512-element blocks.
  const scene::Scene s = scene_from(R"({"frames": {"end": 7, "fps": 24},
    "air": {"wind": {"keys": [{"time": 0, "velocity": [1, 0, 2]}, {"time": 0.2, "velocity": [3, 0, -1]}]},
            "gusts": {"amplitude": [1, 0.5, 1], "time_scale": 0.1, "seed": 4}},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [32, 32]}},
                "transform": {"translate": [0, 1, 0], "rotate": [60, 0, 0]}, "material": {"preset": "cotton"},
                "pins": [{"vertices": [0, 31]}]}]})");
  Vec3s x[2];
  for (int threads = 1; threads <= 2; ++threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    World world(s);
    run_frames(s, world);
    x[threads - 1] = world.state().x;
  }
  for (size_t i = 0; i < x[0].size(); ++i) ASSERT_TRUE(x[0][i] == x[1][i]) << "vertex " << i;
}

}  // namespace
}  // namespace weft::sim
