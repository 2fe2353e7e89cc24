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
  c.zones = world.sticky_zones().state();
  c.pairs = world.pair_list();
  return c;
}

void restore_checkpoint(const cache::Checkpoint& c, World& world, Stepper& stepper) {
  world.restore({c.x, c.v, c.time}, c.warm_start, c.zones, c.pairs);
  stepper.set_dt(c.dt);
}

}  // namespace weft::sim
