#pragma once
// What a run records of itself: the cache's metadata and the hash that ties a checkpoint to the scene's text and
// the bytes of every asset it reads.
#include <string>

#include "weft/scene/scene.hpp"
#include "weft/sim/run.hpp"

namespace weft::sim {

/// Fills options.meta (scene text, resolved scene, build, `command_line`, assets and their hashes) and
/// options.scene_hash. IoError naming an asset that cannot be read.
void describe_run(const scene::Scene& scene, const std::string& command_line, RunOptions& options);

}  // namespace weft::sim
