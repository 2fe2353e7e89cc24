#pragma once
// What a scene will run and what it will cost, for `weft check`.
#include <string>
#include <vector>

#include "weft/core/memory_limit.hpp"
#include "weft/scene/memory_estimate.hpp"
#include "weft/scene/scene.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {

struct PlanStage {
  std::string name;
  bool is_run = false;
  std::string why;  ///< what it does, or why it is left out
};

struct Plan {
  std::vector<PlanStage> stages;
  int vertices = 0, triangles = 0, edges = 0, hinges = 0, pinned = 0;
  int frames = 0;
  double stable_dt = 0.0;            ///< s
  double dt = 0.0;                   ///< s, the largest step the solver will take
  double substeps_per_frame = 0.0;   ///< estimate at that dt (contacts may halve it)
  std::string step_limit;            ///< what sets that dt, and each part's bound
  std::vector<std::string> outputs;  ///< files the run will write
  double memory_bytes = 0.0;         ///< estimate of the run's peak memory (scene/memory_estimate.hpp)
  MemoryLimit memory_limit;          ///< what the loader held it against
};

Plan make_plan(const scene::Scene& scene, const World& world, const std::string& output_dir);

}  // namespace weft::sim
