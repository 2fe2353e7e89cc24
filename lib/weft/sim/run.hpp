#pragma once
// The frame loop: steps a world frame by frame and writes the outputs the scene asks for.
#include <functional>
#include <string>

#include "weft/cache/run_log.hpp"
#include "weft/core/error.hpp"
#include "weft/scene/scene.hpp"

namespace weft::sim {

struct RunOptions {
  std::string output_dir;  ///< where cache.h5, obj/ and run.json go
  int first_frame = 0;     ///< first frame written (>= scene start); the simulation always starts at `start`
  int last_frame = 0;      ///< last frame simulated and written (<= scene end)
};

struct RunResult {
  ExitCode exit_code = ExitCode::kOk;  ///< kOk, or kQualityCheckFailed when a written frame failed its check
  int frames_written = 0;
  long long substeps = 0;
  double wall_seconds = 0.0;
  std::string quality_message;  ///< the first failing frame, when exit_code is kQualityCheckFailed
};

/// Called after each written frame, for progress output.
using FrameObserver = std::function<void(const cache::FrameRecord&)>;

/// Runs the scene. Throws SimulationError (after recording exit code 1 in run.json), IoError, InputError.
RunResult run_scene(const scene::Scene& scene, const RunOptions& options, const FrameObserver& on_frame);

}  // namespace weft::sim
