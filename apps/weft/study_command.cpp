// weft study: the scene on a ladder of accuracy settings, each run a child `weft run`, compared with the finest.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/cache/ensure_directory.hpp"
#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/status.hpp"
#include "weft/scene/asset_paths.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/study.hpp"
#include "weft/sim/world.hpp"

extern char** environ;

namespace weft::app {
namespace {

namespace fs = std::filesystem;

// The scene text with the rung's settings, its outputs in the cache only, and asset paths made absolute so the
// variant file works from the study folder.
std::string variant_text(const scene::Scene& scene, const sim::StudyRun& run) {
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

// Starts `weft run` on a variant; the child's output goes to its log.
pid_t spawn_run(const std::string& scene, const std::string& out, int threads, const std::string& log) {
  std::vector<std::string> args = {"/proc/self/exe", "run", scene, "-o", out, "--threads", std::to_string(threads)};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw IoError("cannot start a study run: " + std::string(std::strerror(error)));
  return pid;
}

// Wall time, substeps and the worst penetration and self-intersection count of a finished run, from its run.json.
void read_log(const std::string& path, sim::StudyResult& r) {
  std::ifstream f(path);
  if (!f) return;
  const nlohmann::json log = nlohmann::json::parse(f, nullptr, false);
  if (log.is_discarded()) return;
  r.wall_seconds = log["totals"].value("wall_seconds", 0.0);
  r.substeps = log["totals"].value("substeps", 0LL);
  for (const auto& frame : log["frames"]) {
    r.max_penetrating = std::max(r.max_penetrating, frame.value("penetrating_vertices", 0));
    if (frame.contains("self_intersections"))
      r.max_self_intersections = std::max(r.max_self_intersections, frame["self_intersections"].get<int>());
  }
}

// The ladder of the scene: backward Euler's rungs, the nudged twin of the coarsest default rung, the default
// integrator's rungs and the reference last.
std::vector<sim::StudyRun> ladder_of(const scene::Scene& scene, int levels) {
  // Each integrator's ladder starts at the step it takes now; the reference is the finest Bridson 2003 run.
  const auto step_of = [&](scene::Integrator integrator) {
    scene::Scene s = scene;
    s.solver.integrator = integrator;
    const sim::World world(s);
    return std::min(s.solver.dt_max, world.stable_dt());
  };
  std::vector<sim::StudyRun> ladder = sim::study_ladder(step_of(scene::Integrator::kBackwardEuler),
                                                        scene.solver.cg_tolerance, levels, "backward_euler", false);
  const std::vector<sim::StudyRun> bridson =
      sim::study_ladder(step_of(scene::Integrator::kBridson2003), scene.solver.cg_tolerance, levels);
  sim::StudyRun nudged = bridson.front();
  nudged.name += "_nudged_1nm";
  nudged.nudge = sim::kStudyNudge;
  ladder.push_back(nudged);
  ladder.insert(ladder.end(), bridson.begin(), bridson.end());
  return ladder;
}

// DIR/study.json: what the collect step needs, and each run's scene and folder (relative to DIR) for a farm.
std::string manifest_text(const std::string& scene, const StudyArgs& args, const std::vector<sim::StudyRun>& ladder) {
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const sim::StudyRun& r : ladder)
    runs.push_back({{"name", r.name},
                    {"integrator", r.integrator},
                    {"dt_max", r.dt_max},
                    {"cg_tolerance", r.cg_tolerance},
                    {"is_reference", r.is_reference},
                    {"nudge", r.nudge},
                    {"scene", "runs/" + r.name + ".json"},
                    {"output", "runs/" + r.name}});
  nlohmann::ordered_json j = {
      {"kind", "study"},       {"format", 1},       {"scene", fs::absolute(scene).lexically_normal().string()},
      {"levels", args.levels}, {"frames", nullptr}, {"runs", runs}};
  if (args.frames) j["frames"] = {args.frames->first, args.frames->last};
  return j.dump(2) + "\n";
}

// The study folder: its variant scenes and study.json. Returns the ladder.
std::vector<sim::StudyRun> prepare(const StudyArgs& args, const std::string& dir) {
  const scene::Scene scene = scene::load_scene(args.scene);
  std::vector<sim::StudyRun> ladder = ladder_of(scene, args.levels);
  cache::ensure_directory(dir);
  cache::ensure_directory(dir + "/runs");
  for (const sim::StudyRun& r : ladder)
    write_file_atomically(dir + "/runs/" + r.name + ".json", variant_text(scene, r));
  write_file_atomically(dir + "/study.json", manifest_text(args.scene, args, ladder));
  return ladder;
}

// The runs of DIR/study.json with their exit codes: `exit_codes` when given (runs of this process), else each run's
// farm status (DIR/tasks/<name>/status.json) or, without one, its run.json.
std::vector<sim::StudyResult> read_results(const std::string& dir, const nlohmann::json& manifest,
                                           const std::vector<int>* exit_codes) {
  std::vector<sim::StudyResult> results;
  for (const auto& run : manifest.at("runs")) {
    sim::StudyResult r;
    r.run.name = run.at("name").get<std::string>();
    r.run.integrator = run.at("integrator").get<std::string>();
    r.run.dt_max = run.at("dt_max").get<double>();
    r.run.cg_tolerance = run.at("cg_tolerance").get<double>();
    r.run.is_reference = run.at("is_reference").get<bool>();
    r.run.nudge = run.at("nudge").get<double>();
    const std::string base = dir + "/runs/" + r.run.name;
    read_log(base + "/run.json", r);
    if (exit_codes != nullptr) {
      r.exit_code = (*exit_codes)[results.size()];
    } else if (const auto status = farm::read_status(dir, r.run.name)) {
      r.exit_code = status->state == farm::State::kDone ? 0 : std::max(1, status->exit_code);
    } else {
      std::ifstream f(base + "/run.json");
      const nlohmann::json log = nlohmann::json::parse(f, nullptr, false);
      r.exit_code = log.is_object() && log.contains("totals") ? log["totals"].value("exit_code", 1) : 1;
    }
    results.push_back(r);
  }
  return results;
}

}  // namespace

int collect_study(const std::string& dir, const std::vector<int>* exit_codes) {
  std::ifstream f(dir + "/study.json");
  if (!f)
    throw IoError("cannot read '" + dir + "/study.json': " + std::strerror(errno) + " (run weft study --prepare)");
  const nlohmann::json manifest = nlohmann::json::parse(f, nullptr, false);
  if (!manifest.is_object() || manifest.value("kind", "") != "study")
    throw InputError(dir + "/study.json: not a study manifest");
  std::optional<cache::FrameRange> frames;
  if (manifest.contains("frames") && manifest["frames"].is_array())
    frames = cache::FrameRange{manifest["frames"][0].get<int>(), manifest["frames"][1].get<int>()};
  const std::string scene_name = fs::path(manifest.value("scene", "")).filename().string();
  std::vector<sim::StudyResult> results = read_results(dir, manifest, exit_codes);
  const sim::StudyResult& reference = results.back();
  if (reference.exit_code != 0 && reference.exit_code != 4)
    throw SimulationError("the reference run failed (exit " + std::to_string(reference.exit_code) + "); see " + dir +
                              "/runs/" + reference.run.name + ".log",
                          0, 0.0, "study");
  const std::string reference_cache = dir + "/runs/" + reference.run.name + "/cache.h5";
  cache::DiffOptions window;
  window.frames = frames;
  // The chaos floor and the predictable horizon: how far, and from which frame on, a 1 nm nudge of the start
  // carries the coarsest run.
  double floor = 0.0;
  int horizon = std::numeric_limits<int>::max();
  for (const sim::StudyResult& r : results) {
    if (r.run.nudge == 0.0 || r.exit_code != 0) continue;
    const auto twin = std::find_if(results.begin(), results.end(),
                                   [&](const sim::StudyResult& t) { return r.run.name == t.run.name + "_nudged_1nm"; });
    if (twin == results.end() || twin->exit_code != 0) continue;
    const cache::CacheDiff d = cache::diff_caches(dir + "/runs/" + twin->run.name + "/cache.h5",
                                                  dir + "/runs/" + r.run.name + "/cache.h5", window);
    sim::StudyResult f;
    sim::add_errors(d, f);
    floor = f.max_relative;
    horizon = sim::predictable_horizon(d);
    if (!d.frames.empty() && horizon >= d.frames.back().frame) horizon = std::numeric_limits<int>::max();
  }
  bool is_complete = true;
  for (sim::StudyResult& r : results) {
    if (r.run.is_reference) continue;
    if (r.exit_code != 0 && r.exit_code != 4) {
      is_complete = false;
      r.max_deviation = r.max_relative = r.rms_deviation = r.rms_relative = INFINITY;
      r.max_deviation_predictable = r.max_relative_predictable = INFINITY;
      continue;
    }
    sim::add_errors(cache::diff_caches(reference_cache, dir + "/runs/" + r.run.name + "/cache.h5", window), r, horizon);
  }
  sim::mark_pareto(results);
  write_file_atomically(dir + "/study.csv", sim::study_csv(results, horizon));
  write_file_atomically(dir + "/study.svg", sim::study_svg(results, "weft study: " + scene_name, floor, horizon));
  std::printf("\n%-20s %10s %9s %8s %10s %12s %12s %10s %10s %6s %6s %6s\n", "run", "dt_max_s", "cg_tol", "wall_s",
              "substeps", "max_dev_m", "rms_dev_m", "max_rel_%", "pred_rel_%", "pen", "self", "front");
  for (const sim::StudyResult& r : results)
    std::printf("%-20s %10.4g %9.2g %8.2f %10lld %12.3e %12.3e %10.4f %10.4f %6d %6d %6s\n", r.run.name.c_str(),
                r.run.dt_max, r.run.cg_tolerance, r.wall_seconds, r.substeps, r.max_deviation, r.rms_deviation,
                100.0 * r.max_relative, 100.0 * r.max_relative_predictable, r.max_penetrating, r.max_self_intersections,
                r.run.is_reference   ? "ref"
                : r.run.nudge != 0.0 ? "nudge"
                : r.is_pareto        ? "yes"
                                     : "");
  std::printf(
      "\nchaos floor: a %g m nudge of the start moves the coarsest run by %.2g%% of the diagonal (max)%s\n",
      sim::kStudyNudge, 100.0 * floor,
      floor > 0.005 ? ": the scene amplifies small changes, so errors near this are not the settings' doing" : "");
  if (horizon != std::numeric_limits<int>::max())
    std::printf(
        "predictable horizon: frame %d (the nudge has grown %gx by the next); pred_rel_%% is the error up to "
        "it\n",
        horizon, sim::kPredictableGrowth);
  else
    std::printf("predictable horizon: the whole shot (the nudge grows less than %gx); pred_rel_%% = max_rel_%%\n",
                sim::kPredictableGrowth);
  std::printf("wrote %s/study.csv and %s/study.svg\n", dir.c_str(), dir.c_str());
  return is_complete ? 0 : int(ExitCode::kSimulationFailed);
}

int study_command(const StudyArgs& args) {
  return guarded(args.scene, [&] {
    if (!args.collect_dir.empty()) return collect_study(args.collect_dir, nullptr);
    const std::string dir = args.output_dir.empty() ? "study/" + fs::path(args.scene).stem().string() : args.output_dir;
    const std::vector<sim::StudyRun> ladder = prepare(args, dir);
    if (args.is_prepare) {
      std::printf(
          "wrote %s/study.json and %zu run scenes in %s/runs; run them with weft farm submit %s/study.json, "
          "then weft study --collect %s (farm submit collects too)\n",
          dir.c_str(), ladder.size(), dir.c_str(), dir.c_str(), dir.c_str());
      return 0;
    }
    const int cores = std::max(1u, std::thread::hardware_concurrency());
    const int jobs = std::max(1, args.jobs), threads = std::max(1, cores / jobs);
    std::printf("study of %s: %zu runs (dt %.4g s down to %.4g s), %d at a time, %d threads each, in %s\n",
                args.scene.c_str(), ladder.size(), ladder.front().dt_max, ladder.back().dt_max, jobs, threads,
                dir.c_str());
    std::fflush(stdout);
    // The reference first: it takes longest, and the others fill the remaining slots.
    std::vector<size_t> order(ladder.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = (k + ladder.size() - 1) % ladder.size();
    std::vector<sim::StudyResult> results(ladder.size());
    std::vector<int> exit_codes(ladder.size(), 1);
    std::map<pid_t, size_t> running;
    size_t next = 0;
    while (next < order.size() || !running.empty()) {
      while (next < order.size() && int(running.size()) < jobs) {
        const size_t k = order[next++];
        const std::string base = dir + "/runs/" + ladder[k].name;
        results[k].run = ladder[k];
        running[spawn_run(base + ".json", base, threads, base + ".log")] = k;
      }
      int status = 0;
      const pid_t pid = waitpid(-1, &status, 0);
      if (pid < 0) throw IoError("waiting for a study run: " + std::string(std::strerror(errno)));
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      sim::StudyResult& r = results[it->second];
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      exit_codes[it->second] = r.exit_code;
      const std::string base = dir + "/runs/" + r.run.name;
      read_log(base + "/run.json", r);
      std::printf("  %-18s exit %d  %.2f s  %lld substeps\n", r.run.name.c_str(), r.exit_code, r.wall_seconds,
                  r.substeps);
      std::fflush(stdout);
      running.erase(it);
    }
    return collect_study(dir, &exit_codes);
  });
}

}  // namespace weft::app
