#include "weft/sim/plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace weft::sim {
namespace {

std::string percent(double fraction) {
  std::ostringstream s;
  s << fraction * 100.0 << "%";
  return s.str();
}

std::string sticky_summary(const scene::Scene& scene) {
  if (scene.sticky_zones.empty()) return "left out: no sticky zones";
  size_t points = 0;
  int on_obstacles = 0;
  for (const scene::StickyZone& z : scene.sticky_zones) {
    points += z.vertices.size();
    on_obstacles += z.target.obstacle_index >= 0;
  }
  return std::to_string(scene.sticky_zones.size()) + " zones (" + std::to_string(on_obstacles) + " on obstacles), " +
         std::to_string(points) + " points on breakable springs";
}

std::string air_summary(const scene::Air& air, int triangles) {
  if (!air.is_on())
    return air.density > 0.0 ? "left out: air drag, lift and friction are all 0" : "left out: no air (density 0)";
  std::ostringstream s;
  s << "drag C_d " << air.drag << ", lift C_l " << air.lift << ", skin friction C_f " << air.friction << " on "
    << triangles << " triangles, air " << air.density << " kg/m^3, ";
  if (air.wind.empty()) {
    s << "still air";
  } else {
    double fastest = 0.0;
    for (const scene::WindKey& k : air.wind) fastest = std::max(fastest, k.velocity.norm());
    s << "wind " << air.wind.size() << (air.wind.size() == 1 ? " key" : " keys") << " up to " << fastest << " m/s";
  }
  if (air.gusts.is_on())
    s << ", gusts up to [" << air.gusts.amplitude.x() << ", " << air.gusts.amplitude.y() << ", "
      << air.gusts.amplitude.z() << "] m/s every " << air.gusts.time_scale << " s (seed " << air.gusts.seed << ")";
  s << "; explicit, within its own dt bound";
  return s.str();
}

// Which bound sets the largest step: solver.dt_max, or the stable dt of the explicit forces, with the membrane's and
// the bending's own bounds beside it (model/stability.hpp), and what may shorten it at run time.
std::string step_limit_text(const scene::Scene& scene, const World& world) {
  const scene::Solver& solver = scene.solver;
  model::StabilityLimits membrane = world.stability_limits(), bending = membrane;
  membrane.bending_frequency = 0.0;
  bending.membrane_frequency = 0.0;
  const double by_membrane = world.stable_dt_of(membrane), by_bending = world.stable_dt_of(bending);
  const auto seconds = [](double dt) {
    std::ostringstream s;
    s.precision(3);
    if (std::isfinite(dt))
      s << dt << " s";
    else
      s << "no bound";
    return s.str();
  };
  std::ostringstream s;
  s.precision(3);
  if (solver.dt_max <= world.stable_dt())
    s << "solver.dt_max";
  else if (by_bending < by_membrane)
    s << "bending";
  else
    s << "membrane stretch and shear";
  s << " (alone: membrane " << seconds(by_membrane) << ", bending " << seconds(by_bending) << ", solver.dt_max "
    << seconds(solver.dt_max) << "); at run time also each step's travel (half an edge of deformation; "
    << world.max_step_displacement() * 1e3
    << " mm near obstacles), obstacles' speed, the air, and halvings after rejected steps "
    << "(contact, strain limiting): run.json step_limits counts them per frame";
  return s.str();
}

}  // namespace

Plan make_plan(const scene::Scene& scene, const World& world, const std::string& dir) {
  Plan p;
  const model::ClothSystem& s = world.system();
  p.vertices = s.vertex_count;
  p.triangles = int(s.triangles.size());
  p.edges = int(s.edges.size());
  p.hinges = int(s.hinges.size());
  p.pinned = int(std::count(s.is_pinned.begin(), s.is_pinned.end(), 1));
  p.frames = scene.frames.end - scene.frames.start;
  p.stable_dt = world.stable_dt();
  p.dt = std::min(scene.solver.dt_max, world.stable_dt());
  p.substeps_per_frame = std::ceil(1.0 / scene.frames.fps / p.dt);
  p.step_limit = step_limit_text(scene, world);
  p.memory_bytes = scene::run_memory_bytes(scene);
  p.memory_limit = weft::memory_limit();

  const bool has_obstacles = !scene.obstacles.empty();
  long mesh_obstacles = 0, deforming = 0;
  for (const scene::Obstacle& o : scene.obstacles) {
    mesh_obstacles += o.shape.kind == scene::Shape::Kind::kMesh;
    deforming += o.shape.is_deforming();
  }
  const std::string fields =
      std::to_string(mesh_obstacles) + " OpenVDB narrow-band distance fields" +
      (deforming == 0 ? ", built once"
                      : " (" + std::to_string(deforming) +
                            " deforming: rebuilt every frame for the parts the cloth can reach, interpolated in time)");
  p.stages = {
      {"modelling", true,
       "membrane stretch/shear on " + std::to_string(p.triangles) + " triangles, bending on " +
           std::to_string(p.hinges) + " hinges, gravity"},
      {"air", scene.air.is_on(), air_summary(scene.air, p.triangles)},
      {"time integration", true, "Bridson 2003: explicit elastic, implicit damping (CG), adaptive dt"},
      {"pins", p.pinned > 0, p.pinned > 0 ? std::to_string(p.pinned) + " pinned vertices" : "left out: no pins"},
      {"sticky zones", !scene.sticky_zones.empty(), sticky_summary(scene)},
      {"strain limiting", true, "edges within " + percent(scene.solver.strain_limit) + " of rest length per step"},
      {"obstacle contact", has_obstacles,
       has_obstacles ? std::to_string(scene.obstacles.size()) + " obstacles, forecasting + Coulomb friction"
                     : "left out: no obstacles"},
      {"mesh obstacle SDF", mesh_obstacles > 0, mesh_obstacles > 0 ? fields : "left out: no mesh obstacles"},
      {"self-collision", scene.solver.self_collision,
       scene.solver.self_collision
           ? "repulsions, conservative CCD, collision impulses, rigid impact zones; exact audit per frame"
           : "left out: solver.self_collision is false"},
      {"hdf5 cache", scene.output.hdf5, scene.output.hdf5 ? "cache.h5" : "left out: output.hdf5 is false"},
      {"obj sequence", scene.output.obj,
       scene.output.obj ? "obj/<cloth>.<frame>.obj" : "left out: output.obj is false"},
  };
  if (scene.output.hdf5) p.outputs.push_back(dir + "/cache.h5");
  if (scene.output.obj) p.outputs.push_back(dir + "/obj/");
  p.outputs.push_back(dir + "/run.json");
  p.outputs.push_back(dir + "/run.frames.jsonl");
  return p;
}

}  // namespace weft::sim
