#pragma once
// A world and its stepper to and from a checkpoint (cache/checkpoint.hpp).
#include <string>

#include "weft/cache/checkpoint.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {

/// The state at the end of `frame`: everything the next step reads that is not a function of the scene.
cache::Checkpoint take_checkpoint(const World& world, const Stepper& stepper, int frame, const std::string& scene_hash);
/// Puts a checkpoint's state into a world built from the same scene, and its dt into the stepper. InputError when
/// it does not fit (other vertex counts or sticky zones).
void restore_checkpoint(const cache::Checkpoint& c, World& world, Stepper& stepper);

}  // namespace weft::sim
