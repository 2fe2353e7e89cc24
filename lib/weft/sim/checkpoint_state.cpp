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
  for (const response::StickyZones::ZoneState& z : world.sticky_zones().state()) {
    cache::ZoneCheckpoint out;
    out.is_bound = z.is_bound;
    for (const obstacle::Binding& b : z.bindings) {
      out.triangle.push_back(b.triangle);
      out.barycentric.push_back(b.barycentric);
      out.local.push_back(b.local);
    }
    out.is_broken = z.is_broken;
    c.zones.push_back(std::move(out));
  }
  return c;
}

void restore_checkpoint(const cache::Checkpoint& c, World& world, Stepper& stepper) {
  std::vector<response::StickyZones::ZoneState> zones;
  for (const cache::ZoneCheckpoint& z : c.zones) {
    response::StickyZones::ZoneState s;
    s.is_bound = z.is_bound;
    for (size_t i = 0; i < z.triangle.size(); ++i) s.bindings.push_back({z.triangle[i], z.barycentric[i], z.local[i]});
    s.is_broken = z.is_broken;
    zones.push_back(std::move(s));
  }
  world.restore({c.x, c.v, c.time}, c.warm_start, zones);
  stepper.set_dt(c.dt);
}

}  // namespace weft::sim
