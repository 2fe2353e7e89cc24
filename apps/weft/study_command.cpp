// weft study: the scene on a ladder of accuracy settings, each run a child `weft run`, compared with the finest
// (lib/weft/farm/study_run.hpp).
#include <cstdio>
#include <filesystem>
#include <thread>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/study_collect.hpp"
#include "weft/farm/study_prepare.hpp"
#include "weft/farm/study_run.hpp"

namespace weft::app {
namespace {

// The table of a collected study, and its exit code.
int print_study(const farm::StudyReport& report) {
  std::printf("%s", farm::study_table(report).c_str());
  return report.is_complete ? 0 : int(ExitCode::kSimulationFailed);
}

}  // namespace

int study_command(const StudyArgs& args) {
  return guarded(args.scene, [&] {
    if (!args.collect_dir.empty()) return print_study(farm::collect_study(args.collect_dir));
    farm::StudyRequest request;
    request.scene = args.scene;
    request.dir =
        args.output_dir.empty() ? "study/" + std::filesystem::path(args.scene).stem().string() : args.output_dir;
    request.levels = args.levels;
    request.frames = args.frames;
    const std::string& dir = request.dir;
    if (args.is_prepare) {
      const std::vector<farm::StudyRun> ladder = farm::prepare_study(request);
      std::printf(
          "wrote %s/study.json and %zu run scenes in %s/runs; run them with weft farm submit %s/study.json, "
          "then weft study --collect %s (farm submit collects too)\n",
          dir.c_str(), ladder.size(), dir.c_str(), dir.c_str(), dir.c_str());
      return 0;
    }
    farm::StudyRunOptions options;
    // The path as the runs' command lines have always recorded it.
    options.weft = "/proc/self/exe";
    options.jobs = std::max(1, args.jobs);
    options.cores = std::max(1u, std::thread::hardware_concurrency());
    options.on_start = [&](const std::vector<farm::StudyRun>& ladder, int threads) {
      std::printf("study of %s: %zu runs (dt %.4g s down to %.4g s), %d at a time, %d threads each, in %s\n",
                  args.scene.c_str(), ladder.size(), ladder.front().dt_max, ladder.back().dt_max, options.jobs, threads,
                  dir.c_str());
      std::fflush(stdout);
    };
    options.on_end = [](const farm::StudyResult& r) {
      std::printf("  %-18s exit %d  %.2f s  %lld substeps\n", r.run.name.c_str(), r.exit_code, r.wall_seconds,
                  r.substeps);
      std::fflush(stdout);
    };
    return print_study(farm::run_study(request, options));
  });
}

}  // namespace weft::app
