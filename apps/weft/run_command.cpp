#include <tbb/global_control.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "errors.hpp"
#include "parse_frame_range.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/run.hpp"
#include "weft/sim/run_identity.hpp"

namespace weft::app {
namespace {

// "A:B" -> [A, B] within the scene's range, or InputError.
std::pair<int, int> parse_frames(const std::string& text, const scene::Frames& frames) {
  const cache::FrameRange r = parse_frame_range(text);
  if (r.first < frames.start || r.last > frames.end)
    throw InputError("--frames: expected a range within the scene's frames " + std::to_string(frames.start) + ":" +
                     std::to_string(frames.end) + ", got '" + text + "'");
  return {r.first, r.last};
}

// Set by SIGTERM and SIGINT; the run stops after the step it is in, with its outputs complete to the last frame.
std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true); }

std::string format_distance(double d) {
  if (std::isnan(d)) return "none";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", d);
  return buf;
}

}  // namespace

int run_command(const RunArgs& args) {
  return guarded(args.scene, [&] {
    std::unique_ptr<tbb::global_control> threads;
    if (args.threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);
    const scene::Scene scene = scene::load_scene(args.scene);
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    sim::RunOptions options;
    options.output_dir = args.output_dir.empty() ? scene.output.dir : args.output_dir;
    options.first_frame = scene.frames.start;
    options.last_frame = scene.frames.end;
    if (!args.frames.empty())
      std::tie(options.first_frame, options.last_frame) = parse_frames(args.frames, scene.frames);
    options.is_resume = args.is_resume;
    options.checkpoint_every = args.checkpoint_every;
    sim::describe_run(scene, args.command_line, options);
    // Crash tests: WEFT_TEST_KILL=<point>:<frame> makes the process kill itself with SIGKILL there (sim/run.hpp).
    if (const char* kill_at = std::getenv("WEFT_TEST_KILL")) {
      const std::string spec = kill_at;
      const auto colon = spec.rfind(':');
      const std::string point = spec.substr(0, colon);
      const int frame = colon == std::string::npos ? -1 : std::atoi(spec.c_str() + colon + 1);
      options.fault = [point, frame](const std::string& at, int f) {
        if (at == point && f == frame) std::raise(SIGKILL);
      };
    }
    options.notice = [](const std::string& message) { std::fprintf(stderr, "weft: %s\n", message.c_str()); };
    g_stop.store(false);
    options.stop = &g_stop;
    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGINT, on_stop_signal);

    const bool is_terminal = isatty(STDERR_FILENO);
    const int total = options.last_frame - options.first_frame + 1;
    int done = 0;
    auto on_frame = [&](const cache::FrameRecord& r) {
      ++done;
      if (args.is_quiet) return;
      if (is_terminal) {
        std::fprintf(stderr, "\rframe %d (%d/%d)  %d substeps  %.0f ms  min distance %s m  strain %.3f   ", r.frame,
                     done, total, r.substeps, r.wall_seconds * 1e3, format_distance(r.min_obstacle_distance).c_str(),
                     r.max_strain);
        if (done == total) std::fputc('\n', stderr);
      } else {
        std::printf(
            "frame=%d time=%.6g substeps=%d wall_seconds=%.4f min_obstacle_distance=%s penetrating_vertices=%d "
            "max_strain=%.5f\n",
            r.frame, r.time, r.substeps, r.wall_seconds, format_distance(r.min_obstacle_distance).c_str(),
            r.penetrating_vertices, r.max_strain);
        std::fflush(stdout);
      }
    };
    const sim::RunResult result = sim::run_scene(scene, options, on_frame);
    if (result.exit_code == ExitCode::kInterrupted) {
      std::fprintf(stderr,
                   "\nweft: interrupted; frames up to %d are complete. Resume with: weft run %s -o %s%s --resume\n",
                   result.last_complete_frame, args.scene.c_str(), options.output_dir.c_str(),
                   args.frames.empty() ? "" : (" --frames " + args.frames).c_str());
      return int(result.exit_code);
    }
    if (!args.is_quiet && result.resumed_from >= 0)
      std::printf("resumed after frame %d from %s/checkpoint.bin\n", result.resumed_from, options.output_dir.c_str());
    if (result.is_cache_rebuilt)
      std::fprintf(stderr,
                   "weft: note: %s/cache.h5 was left open by a killed run; its frames up to %d were checked and "
                   "copied to a new file, any later rows dropped\n",
                   options.output_dir.c_str(), result.resumed_from);
    if (!args.is_quiet)
      std::printf("done: %d frames, %lld substeps, %.2f s, outputs in %s\n", result.frames_written, result.substeps,
                  result.wall_seconds, options.output_dir.c_str());
    if (result.exit_code == ExitCode::kQualityCheckFailed)
      std::fprintf(stderr, "weft: quality check failed: %s\n", result.quality_message.c_str());
    return int(result.exit_code);
  });
}

}  // namespace weft::app
