#include <tbb/global_control.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/run.hpp"

namespace weft::app {
namespace {

// "A:B" -> [A, B] within the scene's range, or InputError.
std::pair<int, int> parse_frames(const std::string& text, const scene::Frames& frames) {
  const auto colon = text.find(':');
  int a = 0, b = 0;
  size_t used_a = 0, used_b = 0;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    a = std::stoi(text.substr(0, colon), &used_a);
    b = std::stoi(text.substr(colon + 1), &used_b);
  } catch (const std::exception&) {
    used_a = 0;
  }
  if (used_a == 0 || used_a != colon || used_b != text.size() - colon - 1)
    throw InputError("--frames: expected A:B with whole numbers, got '" + text + "'");
  if (a < frames.start || b > frames.end || a > b)
    throw InputError("--frames: expected a range within the scene's frames " + std::to_string(frames.start) + ":" +
                     std::to_string(frames.end) + ", got '" + text + "'");
  return {a, b};
}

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
    if (!args.is_quiet)
      std::printf("done: %d frames, %lld substeps, %.2f s, outputs in %s\n", result.frames_written, result.substeps,
                  result.wall_seconds, options.output_dir.c_str());
    if (result.exit_code == ExitCode::kQualityCheckFailed)
      std::fprintf(stderr, "weft: quality check failed: %s\n", result.quality_message.c_str());
    return int(result.exit_code);
  });
}

}  // namespace weft::app
