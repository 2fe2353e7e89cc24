#include "weft/farm/study_collect.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "weft/cache/cache_diff.hpp"
#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/status.hpp"
#include "weft/farm/study_plot.hpp"

namespace weft::farm {
namespace {

namespace fs = std::filesystem;

// printf onto the end of `out`, at any length.
__attribute__((format(printf, 2, 3))) void append(std::string& out, const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  if (n > 0) {
    std::string text(static_cast<std::size_t>(n) + 1, '\0');
    std::vsnprintf(text.data(), text.size(), format, again);
    text.pop_back();
    out += text;
  }
  va_end(again);
}

// The runs of DIR/study.json with their exit codes: `exit_codes` when given (runs of this process), else each run's
// farm status (DIR/tasks/<name>/status.json) or, without one, its run.json.
std::vector<StudyResult> read_results(const std::string& dir, const nlohmann::json& manifest,
                                      const std::vector<int>* exit_codes) {
  std::vector<StudyResult> results;
  for (const auto& run : manifest.at("runs")) {
    StudyResult r;
    r.run.name = run.at("name").get<std::string>();
    r.run.integrator = run.at("integrator").get<std::string>();
    r.run.dt_max = run.at("dt_max").get<double>();
    r.run.cg_tolerance = run.at("cg_tolerance").get<double>();
    r.run.is_reference = run.at("is_reference").get<bool>();
    r.run.nudge = run.at("nudge").get<double>();
    const std::string base = dir + "/runs/" + r.run.name;
    read_run_log(base + "/run.json", r);
    if (exit_codes != nullptr) {
      r.exit_code = (*exit_codes)[results.size()];
    } else if (const auto status = read_status(dir, r.run.name)) {
      r.exit_code = status->state == State::kDone ? 0 : std::max(1, status->exit_code);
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

void read_run_log(const std::string& path, StudyResult& r) {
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

StudyReport collect_study(const std::string& dir, const std::vector<int>* exit_codes) {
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
  StudyReport report;
  report.dir = dir;
  std::vector<StudyResult>& results = report.results;
  results = read_results(dir, manifest, exit_codes);
  const StudyResult& reference = results.back();
  if (reference.exit_code != 0 && reference.exit_code != 4)
    throw SimulationError("the reference run failed (exit " + std::to_string(reference.exit_code) + "); see " + dir +
                              "/runs/" + reference.run.name + ".log",
                          0, 0.0, "study");
  const std::string reference_cache = dir + "/runs/" + reference.run.name + "/cache.h5";
  cache::DiffOptions window;
  window.frames = frames;
  // The chaos floor and the predictable horizon: how far, and from which frame on, a 1 nm nudge of the start
  // carries the coarsest run.
  for (const StudyResult& r : results) {
    if (r.run.nudge == 0.0 || r.exit_code != 0) continue;
    const auto twin = std::find_if(results.begin(), results.end(),
                                   [&](const StudyResult& t) { return r.run.name == t.run.name + "_nudged_1nm"; });
    if (twin == results.end() || twin->exit_code != 0) continue;
    const cache::CacheDiff d = cache::diff_caches(dir + "/runs/" + twin->run.name + "/cache.h5",
                                                  dir + "/runs/" + r.run.name + "/cache.h5", window);
    StudyResult nudged;
    add_errors(d, nudged);
    report.floor = nudged.max_relative;
    report.horizon = predictable_horizon(d);
    if (!d.frames.empty() && report.horizon >= d.frames.back().frame) report.horizon = std::numeric_limits<int>::max();
  }
  for (StudyResult& r : results) {
    if (r.run.is_reference) continue;
    if (r.exit_code != 0 && r.exit_code != 4) {
      report.is_complete = false;
      r.max_deviation = r.max_relative = r.rms_deviation = r.rms_relative = INFINITY;
      r.max_deviation_predictable = r.max_relative_predictable = INFINITY;
      continue;
    }
    add_errors(cache::diff_caches(reference_cache, dir + "/runs/" + r.run.name + "/cache.h5", window), r,
               report.horizon);
  }
  mark_pareto(results);
  write_file_atomically(dir + "/study.csv", study_csv(results, report.horizon));
  write_file_atomically(dir + "/study.svg",
                        study_svg(results, "weft study: " + scene_name, report.floor, report.horizon));
  return report;
}

std::string study_table(const StudyReport& report) {
  std::string s;
  append(s, "\n%-20s %10s %9s %8s %10s %12s %12s %10s %10s %6s %6s %6s\n", "run", "dt_max_s", "cg_tol", "wall_s",
         "substeps", "max_dev_m", "rms_dev_m", "max_rel_%", "pred_rel_%", "pen", "self", "front");
  for (const StudyResult& r : report.results)
    append(s, "%-20s %10.4g %9.2g %8.2f %10lld %12.3e %12.3e %10.4f %10.4f %6d %6d %6s\n", r.run.name.c_str(),
           r.run.dt_max, r.run.cg_tolerance, r.wall_seconds, r.substeps, r.max_deviation, r.rms_deviation,
           100.0 * r.max_relative, 100.0 * r.max_relative_predictable, r.max_penetrating, r.max_self_intersections,
           r.run.is_reference   ? "ref"
           : r.run.nudge != 0.0 ? "nudge"
           : r.is_pareto        ? "yes"
                                : "");
  append(s, "\nchaos floor: a %g m nudge of the start moves the coarsest run by %.2g%% of the diagonal (max)%s\n",
         kStudyNudge, 100.0 * report.floor,
         report.floor > 0.005 ? ": the scene amplifies small changes, so errors near this are not the settings' doing"
                              : "");
  if (report.horizon != std::numeric_limits<int>::max())
    append(s,
           "predictable horizon: frame %d (the nudge has grown %gx by the next); pred_rel_%% is the error up to "
           "it\n",
           report.horizon, kPredictableGrowth);
  else
    append(s, "predictable horizon: the whole shot (the nudge grows less than %gx); pred_rel_%% = max_rel_%%\n",
           kPredictableGrowth);
  append(s, "wrote %s/study.csv and %s/study.svg\n", report.dir.c_str(), report.dir.c_str());
  return s;
}

}  // namespace weft::farm
