// Contact scenes from the obstacle-contact acceptance list: two layers pressed onto a plane with and without
// interface forecasting, a patch sliding to a stop on a mesh floor, and a fast sphere driven into a sheet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "../obstacle/sphere_meshes.hpp"
#include "../support/files_and_tolerances.hpp"
#include "weft/response/obstacle_contact.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kG = 9.81;  // m/s^2, the scenes' gravity (the default)

scene::Scene scene_from(const std::string& json) { return scene::load_scene_text(json, "test.json", "."); }

// Shortest decimal text that reads back as the same double, for splicing numbers into scene JSON.
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A fresh temporary folder for the current test.
fs::path temp_dir() { return test_support::fresh_temp_dir("weft_contact_tests"); }

void write_obj(const fs::path& file, const Vec3s& vertices, const Tris& triangles) {
  std::ofstream out(file);
  out.precision(17);
  for (const Vec3& v : vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const Tri& t : triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

// A measured value, kept in the test's XML record and printed for the log.
void note(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, num(value));
  std::printf("  [measured] %s = %.9g\n", key.c_str(), value);
}

// Mean of one coordinate over the vertices of cloth `c`.
double cloth_mean(const World& w, int c, int axis, bool velocity = false) {
  const model::ClothRange& r = w.system().cloths[c];
  const Vec3s& a = velocity ? w.state().v : w.state().x;
  double sum = 0.0;
  for (int i = r.first_vertex; i < r.first_vertex + r.vertex_count; ++i) sum += a[i][axis];
  return sum / r.vertex_count;
}

// ---------------------------------------------------------------------------------------------------------------
// 1. Two layers pressed onto a plane.
//
// weft has no self-collision yet, so two stacked sheets meet only through the obstacle: whatever separation
// survives is what the contact stage keeps. Both sheets fall flat onto the plane y = 0 with a fixed step, so
// leapfrog free fall is exact (x_n = x_0 - g t_n^2 / 2) and the impact step is known in closed form: the bottom
// sheet is predicted kImpactDepth inside the plane and the top one kLayerGap above that, both inside the band.

constexpr double kFoldDt = 1e-3;         // s, fixed step (checked against the stable step)
constexpr int kImpactStep = 600;         // the step whose prediction first enters the band
constexpr int kSettleSteps = 300;        // steps after the impact
constexpr double kFoldThickness = 5e-4;  // m, the contact offset
constexpr double kFoldTau = 5e-3;        // m, the forecasting band, 10 thicknesses: room for two layers
constexpr double kLayerGap = 2e-3;       // m, top sheet above the bottom one
constexpr double kImpactDepth = -5e-4;   // m, the bottom sheet's predicted phi in the impact step

struct FoldRun {
  std::vector<double> bottom, top;      // mean height (m) of each layer after step n (index n - 1)
  std::vector<double> v_bottom, v_top;  // mean vertical velocity (m/s) of each layer after step n
  double worst_order = std::numeric_limits<double>::infinity();  // min over steps and vertices of top - bottom, m
  int worst_order_step = 0;
};

FoldRun press_two_layers(bool is_forecasting) {
  const double t_impact = kImpactStep * kFoldDt;
  const double y_bottom = kImpactDepth + 0.5 * kG * t_impact * t_impact;
  const std::string material = R"({"density": 0.15, "stretch_stiffness": 261, "shear_stiffness": 100,
      "bending_stiffness": 1e-5, "damping": 1e-3, "friction": 0.3, "thickness": )" +
                               num(kFoldThickness) + "}";
  const std::string sheet = R"("mesh": {"grid": {"size": [0.2, 0.2], "resolution": [5, 5]}}, "material": )" + material;
  // A solve tolerance of 1e-12 keeps the rigidly falling sheets at round-off (as in FreeFall), in a vacuum: the
  // impact step is known in closed form only for free fall. Obstacle contact alone: self-collision would keep the
  // layers a thickness apart in both methods.
  const scene::Scene s =
      scene_from(R"({
    "frames": {"end": 2}, "air": false, "solver": {"cg_tolerance": 1e-12, "self_collision": false},
    "cloths": [{"name": "bottom", )" +
                 sheet + R"(, "transform": {"translate": [0, )" + num(y_bottom) + R"(, 0]}},
               {"name": "top", )" +
                 sheet + R"(, "transform": {"translate": [0, )" + num(y_bottom + kLayerGap) +
                 R"(, 0]}}],
    "obstacles": [{"name": "floor", "shape": {"plane": {}}, "tau": )" +
                 num(kFoldTau) + R"(, "forecasting": )" + (is_forecasting ? "true" : "false") + "}]}");
  World world(s);
  EXPECT_GE(world.stable_dt(), kFoldDt);
  FoldRun run;
  const model::ClothRange& b = world.system().cloths[0];
  const model::ClothRange& t = world.system().cloths[1];
  for (int n = 1; n <= kImpactStep + kSettleSteps; ++n) {
    const StepReport r = world.step(n * kFoldDt);
    EXPECT_TRUE(r.is_accepted) << "step " << n << ": " << stage_name(r.failed_stage) << ": " << r.detail;
    if (!r.is_accepted) break;
    run.bottom.push_back(cloth_mean(world, 0, 1));
    run.top.push_back(cloth_mean(world, 1, 1));
    run.v_bottom.push_back(cloth_mean(world, 0, 1, true));
    run.v_top.push_back(cloth_mean(world, 1, 1, true));
    for (int i = 0; i < b.vertex_count; ++i) {
      const double d = world.state().x[t.first_vertex + i].y() - world.state().x[b.first_vertex + i].y();
      if (d < run.worst_order) {
        run.worst_order = d;
        run.worst_order_step = n;
      }
    }
  }
  return run;
}

// Round-off: heights of ~1.8 m advanced over 600 steps, ~1e-16 m relative per addition, so ~1e-13 m (measured:
// 6e-16 m at the impact, 1e-12 m after settling). 1e-9 m abs, as in FreeFall; no rel part, the heights are mm.
constexpr double kFoldRoundOff = 1e-9;

TEST(FoldPreservation, ForecastingKeepsTheLayersApartAndProjectionFlattensThem) {
  const FoldRun forecast = press_two_layers(true), project = press_two_layers(false);
  ASSERT_EQ(forecast.bottom.size(), size_t(kImpactStep + kSettleSteps));
  ASSERT_EQ(project.bottom.size(), size_t(kImpactStep + kSettleSteps));
  const int impact = kImpactStep - 1;  // index of the impact step's end state
  // The setup: one step earlier both layers were above the band, so the impact step is the first contact.
  EXPECT_GT(forecast.bottom[impact - 1], kFoldTau);
  EXPECT_GT(project.bottom[impact - 1], kFoldTau);
  // Forecasting: both layers are predicted inside the band, so both stop approaching (inelastic) where they are;
  // no push is needed, each is above its mapped target. The 2 mm between them survives, to round-off.
  EXPECT_NEAR(forecast.top[impact] - forecast.bottom[impact], kLayerGap, kFoldRoundOff);
  EXPECT_GT(forecast.bottom[impact],
            response::forecast_distance(kImpactDepth, kFoldThickness, kFoldTau) - kFoldRoundOff);
  note("forecasting.impact.bottom", forecast.bottom[impact]);
  note("forecasting.impact.top", forecast.top[impact]);
  // Projection: the bottom layer goes to exactly the thickness; the top one, predicted 1.5 mm out (beyond the
  // thickness), is left alone in this step and put on the same thickness in the next: the layers coincide.
  EXPECT_NEAR(project.bottom[impact], kFoldThickness, kFoldRoundOff);
  EXPECT_NEAR(project.top[impact], kImpactDepth + kLayerGap, kFoldRoundOff);
  for (int k = 1; k < kSettleSteps; ++k) {
    EXPECT_NEAR(project.bottom[impact + k], kFoldThickness, kFoldRoundOff) << "impact + " << k;
    EXPECT_NEAR(project.top[impact + k], kFoldThickness, kFoldRoundOff) << "impact + " << k;
  }
  note("projection.impact.gap", project.top[impact] - project.bottom[impact]);
  note("projection.impact+1.gap", project.top[impact + 1] - project.bottom[impact + 1]);
  // After the impact the forecast layers keep the gap for steps while they settle; they never swap by more than
  // g dt^2 (10 um): without self-collision each layer comes to rest on its own at the band's edge, where the first
  // prediction that dips below tau stops it, so two resting layers differ by up to one step's sink.
  EXPECT_GT(forecast.top[impact + 5] - forecast.bottom[impact + 5], 0.5 * kLayerGap);
  EXPECT_GE(forecast.worst_order, -kG * kFoldDt * kFoldDt);
  for (int k : {1, 2, 5, 10, 20, 50, kSettleSteps - 1})
    note("forecasting.impact+" + std::to_string(k) + ".gap", forecast.top[impact + k] - forecast.bottom[impact + k]);
  note("forecasting.worst_order", forecast.worst_order);
  // At rest: both layers at the band's edge (forecasting), both on the thickness (projection).
  EXPECT_NEAR(forecast.bottom.back(), kFoldTau, kG * kFoldDt * kFoldDt);
  EXPECT_NEAR(forecast.top.back(), kFoldTau, kG * kFoldDt * kFoldDt);
  note("forecasting.rest.bottom", forecast.bottom.back());
}

// ---------------------------------------------------------------------------------------------------------------
// 2. A patch sliding to a stop on a mesh floor.
//
// weft has no key for an initial cloth velocity and World has no setter, so the test uses Galilean invariance:
// the floor (a closed slab read from an OBJ) moves at -v0 along x while the patch starts at rest on it. Friction
// acts on the velocity relative to the floor's surface, so relative to the floor the patch starts at +v0 and
// slides v0^2 / (2 mu g) before it sticks. The floor holds still for the first 0.1 s, so the patch starts
// sliding from its resting state in the band.

TEST(SlideToStop, OnAMovingMeshFloorTheRelativeSlideIsV0SquaredOver2MuG) {
  const fs::path dir = temp_dir();
  // 0.6 m x 0.1 m x 0.6 m slab, top face at y = 0. In the floor's frame the patch travels 0.13 m from the centre,
  // so this is floor enough; a 2 m x 2 m slab takes 5 s to build at the default voxel (2.4 mm, 4 tau).
  const double h = 0.3;
  const Vec3s v = {{-h, -0.1, -h}, {h, -0.1, -h}, {h, -0.1, h}, {-h, -0.1, h},
                   {-h, 0, -h},    {h, 0, -h},    {h, 0, h},    {-h, 0, h}};
  const Tris f = {{0, 1, 2}, {0, 2, 3}, {4, 6, 5}, {4, 7, 6}, {0, 4, 5}, {0, 5, 1},
                  {1, 5, 6}, {1, 6, 2}, {2, 6, 7}, {2, 7, 3}, {3, 7, 4}, {3, 4, 0}};
  write_obj(dir / "slab.obj", v, f);
  const double v0 = 1.0, mu = 0.4, settle = 0.1, slide_time = 0.5;
  const double expected = v0 * v0 / (2.0 * mu * kG);  // 0.1274 m, reached after v0 / (mu g) = 0.255 s
  // A 0.1 m patch, 5 x 5 vertices, 0.45 mm up: inside the band (thickness 0.3 mm, tau 0.6 mm).
  const scene::Scene s = scene_from(R"({
    "frames": {"end": 2},
    "cloths": [{"name": "patch", "mesh": {"grid": {"size": [0.1, 0.1], "resolution": [5, 5]}},
                "transform": {"translate": [0, 4.5e-4, 0]},
                "material": {"preset": "cotton", "thickness": 3e-4}}],
    "obstacles": [{"name": "floor", "shape": {"mesh": {"file": ")" +
                                    (dir / "slab.obj").string() + R"("}}, "friction": )" + num(mu) + R"(,
                   "motion": [{"time": )" +
                                    num(settle) + R"(},
                              {"time": )" +
                                    num(settle + 1.0) + R"(, "translate": [)" + num(-v0) + R"(, 0, 0]}]}]})");
  World world(s);
  Stepper stepper(world);
  stepper.advance_to(settle, 1);
  const double x0 = cloth_mean(world, 0, 0), y_rest = cloth_mean(world, 0, 1);
  stepper.advance_to(settle + slide_time, 2);
  const double slide = cloth_mean(world, 0, 0) - x0 + v0 * slide_time;  // relative to the floor
  const double relative_speed = cloth_mean(world, 0, 0, true) + v0;
  note("rest_height", y_rest);
  note("slide", slide);
  note("expected", expected);
  note("relative_speed_end", relative_speed);
  // The issue's 10%. While the patch slides, each step removes exactly mu g dt of the relative speed, before the
  // move: the slide is a right Riemann sum, short by about v0 dt / 2 = 1 mm at the stable step of 1.9 ms
  // (measured: -1.2 mm, -0.9%). The field is exact on the flat top face (trilinear interpolation of a linear
  // function).
  EXPECT_NEAR(slide, expected, 0.10 * expected);
  // Stuck by 0.5 s, well after the stop at 0.255 s: static friction holds (measured 1e-6 m/s).
  EXPECT_LT(std::abs(relative_speed), 1e-3);
}

// ---------------------------------------------------------------------------------------------------------------
// 3. A fast sphere driven into a sheet.
//
// A sphere (radius 8 cm) at 10 m/s hits the middle of a 0.4 m cotton sheet (9 x 9 vertices) pinned at two
// adjacent corners, so the sheet can give way by swinging about its pinned edge. After every accepted step no
// vertex may be inside the body at the step's end time, by the exact distance to the body at that time.

// Steps the world one accepted step at a time with the policy of Stepper::advance_to (dt = min(try, cap),
// halved on rejection, doubled after success, the cap of Stepper::dt_cap): Stepper has no single-step entry
// point, and the check must see every accepted step.
class SingleStepper {
 public:
  explicit SingleStepper(World& w) : world_(w), dt_(std::min(w.solver().dt_max, w.stable_dt())) {}
  double cap() const {
    double speed = 0.0;
    for (const Vec3& u : world_.state().v) speed = std::max(speed, u.norm());
    const double dt_max = world_.solver().dt_max, d = world_.max_step_displacement(), t = world_.state().t;
    const double obstacle = world_.obstacle_speed(t, t + dt_max);
    return std::min(
        {dt_max, world_.stable_dt(), speed > 0.0 ? d / speed : dt_max, obstacle > 0.0 ? d / obstacle : dt_max});
  }
  // One accepted step; false when a step fails at dt_min.
  bool step() {
    for (;;) {
      const double t = world_.state().t, dt = std::min(dt_, cap());
      const StepReport r = world_.step(t + dt);
      if (r.is_accepted) {
        dt_ = std::min(2.0 * dt_, world_.solver().dt_max);
        return true;
      }
      ++rejections_;
      last_failure_ = std::string(stage_name(r.failed_stage)) + ": " + r.detail;
      dt_ = 0.5 * dt;
      if (dt_ < world_.solver().dt_min) return false;
    }
  }
  int rejections() const { return rejections_; }
  const std::string& last_failure() const { return last_failure_; }

 private:
  World& world_;
  double dt_;
  int rejections_ = 0;
  std::string last_failure_;
};

constexpr double kBallRadius = 0.08;   // m
constexpr double kBallSpeed = 10.0;    // m/s
constexpr double kBallStart = 0.2;     // m, centre height at t = 0 (the sheet is at y = 0)
constexpr double kBallStop = 0.05;     // s, when the sphere stops (0.5 m lower)
constexpr double kBallRunTime = 0.08;  // s
// m, solver.max_step_displacement: at 10 m/s it allows 1 ms, below the stable step (2.1 ms), so the obstacle
// speed cap of the stepper is what sets dt until the sheet itself moves that fast.
constexpr double kBallStepBound = 0.01;

Vec3 ball_centre(double t) { return Vec3(0, kBallStart - kBallSpeed * std::clamp(t, 0.0, kBallStop), 0); }

// The scene, with the sphere as `shape` (JSON).
std::string ball_scene(const std::string& shape) {
  return R"({
    "frames": {"end": 2}, "solver": {"max_step_displacement": )" +
         num(kBallStepBound) + R"(},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.4, 0.4], "resolution": [9, 9]}},
                "material": {"preset": "cotton"}, "pins": [{"vertices": [0, 8]}]}],
    "obstacles": [{"name": "ball", "shape": )" +
         shape + R"(, "transform": {"translate": [0, )" + num(kBallStart) + R"(, 0]},
                   "motion": [{"time": 0}, {"time": )" +
         num(kBallStop) + R"(, "translate": [0, )" + num(-kBallSpeed * kBallStop) + R"(, 0]}]}]})";
}

struct BallRun {
  int steps = 0, rejections = 0;
  double min_phi = std::numeric_limits<double>::infinity();  // m, over steps and vertices
  double min_phi_time = 0.0;
  double max_ball_step = 0.0;  // m, the sphere's largest move in one accepted step
  double lowest_vertex = 0.0;  // m, how far the sheet was pushed down
  bool is_failed = false;
  std::string failure;
};

// Runs the ball scene; `phi(x, t)` is the exact signed distance to the simulated body.
template <class Phi>
BallRun run_ball(const scene::Scene& s, Phi&& phi) {
  World world(s);
  SingleStepper stepper(world);
  BallRun run;
  while (world.state().t < kBallRunTime) {
    const double t0 = world.state().t;
    if (!stepper.step()) {
      run.is_failed = true;
      run.failure = stepper.last_failure();
      break;
    }
    const double t1 = world.state().t;
    ++run.steps;
    run.max_ball_step = std::max(run.max_ball_step, (ball_centre(t1) - ball_centre(t0)).norm());
    for (const Vec3& x : world.state().x) {
      const double d = phi(x, t1);
      if (d < run.min_phi) {
        run.min_phi = d;
        run.min_phi_time = t1;
      }
      run.lowest_vertex = std::min(run.lowest_vertex, x.y());
    }
  }
  run.rejections = stepper.rejections();
  note("steps", run.steps);
  note("rejections", run.rejections);
  note("min_phi", run.min_phi);
  note("min_phi_time", run.min_phi_time);
  note("max_ball_step", run.max_ball_step);
  note("max_step_displacement", world.max_step_displacement());
  note("lowest_vertex", run.lowest_vertex);
  return run;
}

// What both sphere tests check: the sphere did reach the sheet and push it, it moved at most the step
// displacement bound per step (the stepper's obstacle speed cap), and no vertex ended a step inside it. phi >= 0
// is the acceptance bound itself; contact aims at the thickness (0.318 mm), so a miss would show as phi < 0.
void expect_ball_run(const BallRun& run) {
  EXPECT_LT(run.min_phi, 2.0 * 3.18e-4);                         // reached the band: the test exercised contact
  EXPECT_LT(run.lowest_vertex, -0.1);                            // and the sheet gave way (measured: -0.42 m)
  EXPECT_LE(run.max_ball_step, kBallStepBound * (1.0 + 1e-12));  // the bound, plus round-off
  EXPECT_GE(run.min_phi, 0.0);
}

TEST(FastSphere, AnalyticSphereLeavesNoVertexInsideAtAnyStepEnd) {
  const scene::Scene s = scene_from(ball_scene(R"({"sphere": {"radius": )" + num(kBallRadius) + "}}"));
  const BallRun run = run_ball(s, [](const Vec3& x, double t) { return (x - ball_centre(t)).norm() - kBallRadius; });
  ASSERT_FALSE(run.is_failed) << run.failure;
  expect_ball_run(run);
}

TEST(FastSphere, MeshSphereLeavesNoVertexInsideAtAnyStepEnd) {
  const fs::path dir = temp_dir();
  const obstacle::test::Mesh ico = obstacle::test::icosphere(kBallRadius, 3);
  write_obj(dir / "ball.obj", ico.vertices, ico.triangles);
  // The icosphere is convex: its signed distance inside is the largest signed distance to a face plane, and a
  // point is outside exactly when some face plane has it on its outer side.
  std::vector<Vec3> normals;
  std::vector<double> offsets;
  for (const Tri& t : ico.triangles) {
    Vec3 n = (ico.vertices[t[1]] - ico.vertices[t[0]]).cross(ico.vertices[t[2]] - ico.vertices[t[0]]).normalized();
    if (n.dot(ico.vertices[t[0]]) < 0.0) n = -n;
    normals.push_back(n);
    offsets.push_back(n.dot(ico.vertices[t[0]]));
  }
  const scene::Scene s = scene_from(ball_scene(R"({"mesh": {"file": ")" + (dir / "ball.obj").string() + R"("}})"));
  const BallRun run = run_ball(s, [&](const Vec3& x, double t) {
    const Vec3 local = x - ball_centre(t);
    double d = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < normals.size(); ++k) d = std::max(d, normals[k].dot(local) - offsets[k]);
    return d;  // exact inside; a lower bound of the distance outside (enough for the sign)
  });
  ASSERT_FALSE(run.is_failed) << run.failure;
  expect_ball_run(run);
}

}  // namespace
}  // namespace weft::sim
