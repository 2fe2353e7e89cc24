#include "weft/sim/checkpoint_state.hpp"

namespace weft::sim {

cache::Checkpoint take_checkpoint(const World& world, const Stepper& stepper, int frame,
                                  const std::string& scene_hash) {
  cache::Checkpoint c;
  c.frame = frame;
  c.time = world.state().t;
  c.dt = stepper.dt();
  c.scene_hash = scene_hash;
  c.weft_version = WEFT_VERSION;
  c.x = world.state().x;
  c.v = world.state().v;
  c.warm_start = world.warm_start();
  c.stages = write_stage_state(world.stage_state());
  return c;
}

void restore_checkpoint(const cache::Checkpoint& c, World& world, Stepper& stepper) {
  world.restore({c.x, c.v, c.time}, c.warm_start, read_stage_state(c.stages, "the checkpoint's stage state"));
  stepper.set_dt(c.dt);
}

}  // namespace weft::sim
