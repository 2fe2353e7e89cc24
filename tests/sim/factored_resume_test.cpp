// A run whose solves go through the sparse Cholesky factor (integrate/factored_preconditioner.hpp) resumes bit for bit
// and has the same bits on one thread: the factor and the choice of it start afresh with every frame, so a world
// restored at a frame boundary solves the next frames exactly as the uninterrupted one.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "weft/scene/load.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

// A 1.25 mm cantilever strip of fabric A (backward Euler, Kelvin-Voigt time 0.05 s): 250 Gauss-Seidel CG iterations a
// solve before the factor.
scene::Scene fine_strip() {
  return scene::load_scene_text(R"({"frames": {"end": 6, "fps": 24}, "solver": {"integrator": "backward_euler"},
    "cloths": [{"name": "strip", "mesh": {"grid": {"size": [0.0625, 0.025], "resolution": [51, 21]}},
                "transform": {"translate": [0.02125, 0.5, 0]},
                "material": {"preset": "cotton_broadcloth", "damping": 0.05},
                "pins": [{"box": {"min": [-1, -1, -1], "max": [0.0003, 1, 1]}}]}]})",
                                "strip.json", ".");
}

TEST(FactoredResume, ARestoredWorldAndOneThreadEqualTheUninterruptedRun) {
  const scene::Scene s = fine_strip();
  World whole(s);
  Stepper whole_stepper(whole);
  int factorizations = 0;
  for (int f = 2; f <= 6; ++f) factorizations += whole_stepper.advance_to(s.frames.time_of(f), f).factorizations;
  EXPECT_GT(factorizations, 0);  // the factor is in use, or this test checks nothing new

  World first(s);
  Stepper first_stepper(first);
  for (int f = 2; f <= 3; ++f) first_stepper.advance_to(s.frames.time_of(f), f);
  World resumed(s);
  resumed.restore(first.state(), first.warm_start(), first.stage_state());
  Stepper resumed_stepper(resumed);
  for (int f = 4; f <= 6; ++f) resumed_stepper.advance_to(s.frames.time_of(f), f);
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  World single(s);
  Stepper single_stepper(single);
  for (int f = 2; f <= 6; ++f) single_stepper.advance_to(s.frames.time_of(f), f);
  for (const World* w : {&resumed, &single}) {
    ASSERT_EQ(w->state().x.size(), whole.state().x.size());
    for (size_t i = 0; i < whole.state().x.size(); ++i) {
      EXPECT_EQ(w->state().x[i], whole.state().x[i]) << "vertex " << i;  // bitwise
      EXPECT_EQ(w->state().v[i], whole.state().v[i]) << "vertex " << i;
    }
  }
}

}  // namespace
}  // namespace weft::sim
