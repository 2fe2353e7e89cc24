#include "weft/farm/study_prepare.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "weft/cache/ensure_directory.hpp"
#include "weft/core/atomic_file.hpp"
#include "weft/scene/asset_paths.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/world.hpp"

namespace weft::farm {
namespace {

namespace fs = std::filesystem;

// The scene text with the rung's settings, its outputs in the cache only, and asset paths made absolute so the
// variant file works from the study folder.
std::string variant_text(const scene::Scene& scene, const StudyRun& run) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(scene.text);
  j["solver"]["integrator"] = run.integrator;
  j["solver"]["dt_max"] = run.dt_max;
  j["solver"]["cg_tolerance"] = run.cg_tolerance;
  if (j["solver"].contains("dt_min") && j["solver"]["dt_min"].get<double>() > run.dt_max)
    j["solver"]["dt_min"] = run.dt_max;
  j["output"] = {{"hdf5", true}, {"obj", false}};
  if (run.nudge != 0.0)
    for (auto& c : j["cloths"]) {
      if (!c.contains("transform")) c["transform"] = nlohmann::ordered_json::object();
      if (!c["transform"].contains("translate")) c["transform"]["translate"] = {0.0, 0.0, 0.0};
      c["transform"]["translate"][0] = c["transform"]["translate"][0].get<double>() + run.nudge;
    }
  scene::make_asset_paths_absolute(j, fs::path(scene.path).parent_path().string());
  return j.dump(2) + "\n";
}

// The ladder of the scene: backward Euler's rungs, the nudged twin of the coarsest default rung, the default
// integrator's rungs and the reference last.
std::vector<StudyRun> ladder_of(const scene::Scene& scene, int levels) {
  // Each integrator's ladder starts at the step it takes now; the reference is the finest Bridson 2003 run.
  const auto step_of = [&](scene::Integrator integrator) {
    scene::Scene s = scene;
    s.solver.integrator = integrator;
    const sim::World world(s);
    return std::min(s.solver.dt_max, world.stable_dt());
  };
  std::vector<StudyRun> ladder = study_ladder(step_of(scene::Integrator::kBackwardEuler), scene.solver.cg_tolerance,
                                              levels, "backward_euler", false);
  const std::vector<StudyRun> bridson =
      study_ladder(step_of(scene::Integrator::kBridson2003), scene.solver.cg_tolerance, levels);
  StudyRun nudged = bridson.front();
  nudged.name += "_nudged_1nm";
  nudged.nudge = kStudyNudge;
  ladder.push_back(nudged);
  ladder.insert(ladder.end(), bridson.begin(), bridson.end());
  return ladder;
}

// DIR/study.json: what the collect step needs, and each run's scene and folder (relative to DIR) for a farm.
std::string manifest_text(const StudyRequest& request, const std::vector<StudyRun>& ladder) {
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const StudyRun& r : ladder)
    runs.push_back({{"name", r.name},
                    {"integrator", r.integrator},
                    {"dt_max", r.dt_max},
                    {"cg_tolerance", r.cg_tolerance},
                    {"is_reference", r.is_reference},
                    {"nudge", r.nudge},
                    {"scene", "runs/" + r.name + ".json"},
                    {"output", "runs/" + r.name}});
  nlohmann::ordered_json j = {{"kind", "study"},
                              {"format", 1},
                              {"scene", fs::absolute(request.scene).lexically_normal().string()},
                              {"levels", request.levels},
                              {"frames", nullptr},
                              {"runs", runs}};
  if (request.frames) j["frames"] = {request.frames->first, request.frames->last};
  return j.dump(2) + "\n";
}

}  // namespace

std::vector<StudyRun> prepare_study(const StudyRequest& request) {
  const scene::Scene scene = scene::load_scene(request.scene);
  std::vector<StudyRun> ladder = ladder_of(scene, request.levels);
  cache::ensure_directory(request.dir);
  cache::ensure_directory(request.dir + "/runs");
  for (const StudyRun& r : ladder)
    write_file_atomically(request.dir + "/runs/" + r.name + ".json", variant_text(scene, r));
  write_file_atomically(request.dir + "/study.json", manifest_text(request, ladder));
  return ladder;
}

}  // namespace weft::farm
