#pragma once
// The output folder at a run's start: what an earlier run left there, cleared for a fresh run and checked for a
// resumed one.
#include <string>
#include <vector>

#include "weft/scene/scene.hpp"
#include "weft/sim/run.hpp"

namespace weft::sim {

/// Removes what an earlier run left in the output folder that a fresh run would mix with its own: the checkpoint
/// first (so that no --resume continues from it, whatever happens next), then the cache, run.json, its lines file
/// and the OBJ frames of `cloths` this run writes. Returns a one-line notice of what it removed, empty when there was
/// nothing. IoError naming a file it cannot remove.
std::string clear_earlier_outputs(const scene::Scene& scene, const RunOptions& options,
                                  const std::vector<std::string>& cloths);

/// IoError (exit 3) when the outputs a run resumed from the checkpoint at `frame` keeps do not end at that frame (the
/// cache, when the scene writes one, and the run log): they are another run's, and resuming would finish a truncated
/// shot.
void check_outputs_end_at(const scene::Scene& scene, const RunOptions& options, int frame);

}  // namespace weft::sim
