// The cantilever bending test (ASTM D1388, Peirce): a strip of measured fabric pushed over a platform edge until its
// overhang is twice the bending length c = (B / (rho g))^(1/3) droops so that the line from the edge to its tip is
// 41.5 deg below horizontal (the exact heavy elastica). The droop depends on B / (rho g) alone, so it checks that a
// material's bending rigidity B (N*m) means what it says, at any resolution, mesh orientation and integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "weft/scene/load.hpp"
#include "weft/scene/presets.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The exact droop (deg) of a heavy elastica clamped flat at s = 0 with overhang l = `overhang` * c: in units of c,
// phi'' = -(l - s) cos phi, phi(0) = 0, phi'(l) = 0 (no moment at the free end), solved by shooting on phi'(0) with
// RK4 on 4000 steps (the angle converges to 1e-6 deg).
double elastica_droop(double overhang) {
  const double l = overhang;
  const int n = 4000;
  const double h = l / n;
  const auto shoot = [&](double slope, double& x, double& y) {
    double phi = 0.0, dphi = slope;
    x = y = 0.0;
    const auto f = [&](double s, double p, double dp, double& a, double& b) { a = dp, b = -(l - s) * std::cos(p); };
    for (int i = 0; i < n; ++i) {
      const double s = i * h;
      double a1, b1, a2, b2, a3, b3, a4, b4;
      f(s, phi, dphi, a1, b1);
      f(s + h / 2, phi + h / 2 * a1, dphi + h / 2 * b1, a2, b2);
      f(s + h / 2, phi + h / 2 * a2, dphi + h / 2 * b2, a3, b3);
      f(s + h, phi + h * a3, dphi + h * b3, a4, b4);
      const double mid = phi + h / 2 * a2;  // Simpson on the tangent (cos phi, sin phi)
      x += h / 6 * (std::cos(phi) + 4 * std::cos(mid) + std::cos(phi + h * a3));
      y += h / 6 * (std::sin(phi) + 4 * std::sin(mid) + std::sin(phi + h * a3));
      phi += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      dphi += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4);
    }
    return dphi;
  };
  double lo = 0.0, hi = 10.0, x = 0.0, y = 0.0;
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    (shoot(mid, x, y) > 0.0 ? hi : lo) = mid;
  }
  shoot(0.5 * (lo + hi), x, y);
  return std::atan2(y, x) * 180.0 / kPi;
}

// c = (B / (rho g))^(1/3) of a preset, m.
double bending_length(const std::string& preset) {
  const scene::Material m = *scene::find_preset(preset);
  return std::cbrt(m.bending_stiffness / (m.density * 9.81));
}

// A number for the scene's JSON, all 17 digits (std::to_string keeps 6 decimals: the clamp line would miss x = 0).
std::string json_number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

struct Strip {
  Strip(std::string name, int count = 8, bool across = false)
      : preset(std::move(name)), elements(count), is_across(across) {}
  std::string preset;
  int elements = 8;        // along the overhang of 2c
  bool is_across = false;  // the grid turned 90 deg: warp across the strip
  std::string mesh;        // an OBJ strip of assets/meshes instead of a grid
  std::string integrator = "backward_euler";
};

// The strip on a platform (x <= 0, pinned: the platform holds it flat) with 2c beyond the edge, 25 mm wide, for 1.5 s.
// The Kelvin-Voigt time 0.05 s (50 times the default) settles it in a fraction of that; damping changes no equilibrium.
scene::Scene cantilever(const Strip& s) {
  const double over = 2.0 * bending_length(s.preset), h = over / s.elements, width = 0.025;
  const int platform = std::max(2, int(std::lround(0.02 / h))), across = int(std::lround(width / h)) + 1;
  const double length = (s.elements + platform) * h;
  std::string mesh, transform;
  if (!s.mesh.empty()) {
    mesh = R"({"file": ")" + std::string(WEFT_SOURCE_DIR) + "/assets/meshes/" + s.mesh + R"("})";
    transform = R"({"translate": [0, 0.5, 0]})";
  } else {
    const std::string size =
        s.is_across ? "[0.025, " + json_number(length) + "]" : "[" + json_number(length) + ", 0.025]";
    const std::string res = s.is_across
                                ? "[" + std::to_string(across) + ", " + std::to_string(s.elements + platform + 1) + "]"
                                : "[" + std::to_string(s.elements + platform + 1) + ", " + std::to_string(across) + "]";
    mesh = R"({"grid": {"size": )" + size + R"(, "resolution": )" + res + "}}";
    transform = R"({"rotate": [0, )" + std::string(s.is_across ? "90" : "0") + R"(, 0], "translate": [)" +
                json_number(0.5 * length - platform * h) + ", 0.5, 0]}";
  }
  return scene::load_scene_text(R"({"frames": {"end": 37, "fps": 24}, "solver": {"integrator": ")" + s.integrator +
                                    R"("}, "cloths": [{"name": "strip", "mesh": )" + mesh + R"(, "transform": )" +
                                    transform + R"(, "material": {"preset": ")" + s.preset + R"(", "damping": 0.05},
                "pins": [{"box": {"min": [-1, -1, -1], "max": [)" +
                                    json_number(0.25 * h) + R"(, 1, 1]}}]}]})",
                                "cantilever.json", ".");
}

// The droop (deg) at the end of the run: the line from the platform edge (x = 0, y = 0.5) to the mean of the vertices
// at the strip's free end.
double droop(const Strip& s) {
  const scene::Scene scene = cantilever(s);
  World world(scene);
  Stepper stepper(world);
  for (int f = 2; f <= scene.frames.end; ++f) stepper.advance_to(scene.frames.time_of(f), f);
  const Vec3s& rest = world.system().rest;
  double end = -1.0;
  for (const Vec3& p : rest) end = std::max(end, p.x());
  Vec3 tip = Vec3::Zero();
  int count = 0;
  for (size_t i = 0; i < rest.size(); ++i)
    if (rest[i].x() > end - 1e-6) tip += world.state().x[i], ++count;
  tip /= count;
  return std::atan2(0.5 - tip.y(), tip.x()) * 180.0 / kPi;
}

// The tolerance of issue 27: 1.5 deg. The 1D discrete elastica alone is 0.5 deg soft at 8 elements.
constexpr double kTolerance = 1.5;

TEST(Cantilever, TheExactElasticaDroops41Point5DegreesAtTwiceTheBendingLength) {
  EXPECT_NEAR(elastica_droop(2.0), 41.49, 0.01);  // Peirce 1930; ASTM D1388's 41.5 deg
}

TEST(Cantilever, FabricADroopsLikeTheElasticaAlongAndAcrossTheWarpWithBothIntegrators) {
  const double exact = elastica_droop(2.0);
  for (const char* integrator : {"backward_euler", "bridson2003"})
    for (bool across : {false, true}) {
      Strip s{"cotton_broadcloth", 17, across};
      s.integrator = integrator;
      EXPECT_NEAR(droop(s), exact, kTolerance) << integrator << (across ? " across" : " along");
    }
}

TEST(Cantilever, FabricADroopsLikeTheElasticaOnUnstructuredAndBiasStrips) {
  for (const char* mesh : {"strip_unstructured_2p5mm.obj", "strip_bias_2p5mm.obj", "strip_bias_5mm.obj"}) {
    Strip s{"cotton_broadcloth"};
    s.mesh = mesh;
    EXPECT_NEAR(droop(s), elastica_droop(2.0), kTolerance) << mesh;
  }
}

TEST(Cantilever, EveryMatsudairaPresetDroopsLikeTheElasticaAtTwoResolutions) {
  const double exact = elastica_droop(2.0);
  // Matsudaira et al. 2015's fabrics A, B, C and F (../shared/materials).
  for (const char* preset : {"cotton_broadcloth", "wool_tropical", "polyester_tropical", "polyester_faille"})
    for (int elements : {8, 16}) EXPECT_NEAR(droop({preset, elements}), exact, kTolerance) << preset << " " << elements;
}

}  // namespace
}  // namespace weft::sim
