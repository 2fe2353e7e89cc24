#pragma once
// The frame loop: steps a world frame by frame and writes the outputs the scene asks for.
#include <atomic>
#include <functional>
#include <string>

#include "weft/cache/hdf5_writer.hpp"
#include "weft/cache/run_log.hpp"
#include "weft/core/error.hpp"
#include "weft/scene/scene.hpp"

namespace weft::sim {

struct RunOptions {
  std::string output_dir;  ///< where cache.h5, obj/, run.json and checkpoint.bin go
  int first_frame = 0;     ///< first frame written (>= scene start)
  int last_frame = 0;      ///< last frame simulated and written (<= scene end)
  /// Continue from the output folder's checkpoint (when there is one) instead of from frame `start`; the cache and
  /// run.json keep their frames up to it, and must end there. Without a checkpoint the run starts afresh.
  bool is_resume = false;
  int checkpoint_every = 1;                 ///< frames between checkpoints (0: none); the last frame always gets one
  const std::atomic<bool>* stop = nullptr;  ///< set (by a signal handler) to stop after the current step
  std::string scene_hash;                   ///< identifies the scene and its assets in checkpoints
  cache::CacheMetadata meta;                ///< what the cache records about the run
  /// Called at the points where a kill is most harmful, for crash tests: "cache-write" (a frame's data written,
  /// not committed), "before-checkpoint" (frame committed, its checkpoint not yet written), "checkpoint-write"
  /// (the new checkpoint written to its temporary file, not yet renamed).
  std::function<void(const std::string& point, int frame)> fault;
  /// Called with a line for the user about the output folder: a stale lock taken over, an earlier run's outputs
  /// removed.
  std::function<void(const std::string& message)> notice;
};

struct RunResult {
  ExitCode exit_code = ExitCode::kOk;  ///< kOk, or kQualityCheckFailed when a written frame failed its check
  int frames_written = 0;
  long long substeps = 0;
  double wall_seconds = 0.0;
  std::string quality_message;   ///< the first failing frame, when exit_code is kQualityCheckFailed
  int resumed_from = -1;         ///< the checkpoint's frame when the run resumed from one
  int last_complete_frame = -1;  ///< the last frame in the outputs (after an interruption: where to resume)
  /// a resumed run found the cache left open by a killed run and copied its kept frames to a new file
  bool is_cache_rebuilt = false;
};

/// Called after each written frame, for progress output.
using FrameObserver = std::function<void(const cache::FrameRecord&)>;

/// Runs the scene, holding the output folder's lock (cache/output_lock.hpp) throughout; a run that does not resume
/// first removes an earlier run's outputs. Throws SimulationError (after recording exit code 1 in run.json), IoError,
/// InputError.
RunResult run_scene(const scene::Scene& scene, const RunOptions& options, const FrameObserver& on_frame);

}  // namespace weft::sim
