#include <cstdio>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/core/memory_limit.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/plan.hpp"

namespace weft::app {

int check_command(const std::string& path) {
  return guarded(path, [&] {
    const scene::Scene scene = scene::load_scene(path);
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    const sim::World world(scene);
    const sim::Plan p = sim::make_plan(scene, world, scene.output.dir);
    std::printf("scene: %s\n", path.c_str());
    std::printf("cloths: %zu (%d vertices, %d triangles, %d edges, %d hinges, %d pinned)\n", scene.cloths.size(),
                p.vertices, p.triangles, p.edges, p.hinges, p.pinned);
    std::printf("obstacles: %zu\n", scene.obstacles.size());
    std::printf("frames: %d..%d at %g fps (%d to simulate)\n", scene.frames.start, scene.frames.end, scene.frames.fps,
                p.frames);
    std::printf("stages:\n");
    for (const sim::PlanStage& s : p.stages)
      std::printf("  %-5s %-18s %s\n", s.is_run ? "run" : "skip", s.name.c_str(), s.why.c_str());
    std::printf("stable dt: %.3g s, dt: %.3g s, about %.0f substeps per frame, %.0f in all (contacts may add more)\n",
                p.stable_dt, p.dt, p.substeps_per_frame, p.substeps_per_frame * p.frames);
    std::printf("step limit: %s\n", p.step_limit.c_str());
    std::printf("memory: about %s (limit %s, %s)\n", format_bytes(p.memory_bytes).c_str(),
                format_bytes(p.memory_limit.bytes).c_str(), p.memory_limit.source.c_str());
    std::printf("output dir: %s\n", scene.output.dir.c_str());
    for (const std::string& o : p.outputs) std::printf("output: %s\n", o.c_str());
    return 0;
  });
}

}  // namespace weft::app
