#pragma once
// `weft study`: error against run time. A ladder of accuracy settings, each run compared with a reference run at a
// finer setting; the errors, the Pareto front and the CSV (the plot: study_plot.hpp).
#include <limits>
#include <string>
#include <vector>

#include "weft/cache/cache_diff.hpp"

namespace weft::farm {

/// One run of the ladder.
struct StudyRun {
  std::string name;                        ///< e.g. "dt_4" or "be_dt_4"; file and folder name
  std::string integrator = "bridson2003";  ///< solver.integrator
  double dt_max = 0.0;                     ///< s
  double cg_tolerance = 0.0;
  bool is_reference = false;
  /// m: the cloths start this far off along x. The nudged twin of the coarsest rung measures how much the scene
  /// itself amplifies a tiny change (its chaos floor): errors below that are not the settings' doing.
  double nudge = 0.0;
};

/// The nudge of the sensitivity run, m: far below any setting's effect, far above round-off.
inline constexpr double kStudyNudge = 1e-9;
/// A frame is predictable while the nudge has grown less than this many times. Ten thousand (10 um for 1 nm)
/// stays clear of the solver tolerance's own effect (the nudge changes CG iteration counts: up to 4 um measured on
/// sphere_drape's free fall) and is met at the first fold of a drape, where the growth is many decades in a frame.
inline constexpr double kPredictableGrowth = 1e4;

/// Rungs j = 0..levels-1 with dt_max = dt / 2^j and cg_tolerance = tolerance / 2^j for `integrator` (names
/// prefixed "be_" for backward Euler); with `has_reference`, then the reference two halvings past the last rung.
/// `dt` (s) is the step the scene takes now with that integrator (min of dt_max and its stability limit), so
/// that every rung changes the step.
std::vector<StudyRun> study_ladder(double dt, double cg_tolerance, int levels,
                                   const std::string& integrator = "bridson2003", bool has_reference = true);

/// What one run gave.
struct StudyResult {
  StudyRun run;
  int exit_code = 0;
  double wall_seconds = 0.0;
  long long substeps = 0;
  double max_deviation = 0.0;  ///< m, over all frames and vertices, against the reference
  double rms_deviation = 0.0;  ///< m, over all frames and vertices
  double max_relative = 0.0;   ///< max over frames of the frame's max deviation / the reference's box diagonal
  double rms_relative = 0.0;   ///< rms_deviation / the mean box diagonal
  double max_deviation_predictable = 0.0;  ///< m, max over the frames up to the predictable horizon
  double max_relative_predictable = 0.0;   ///< likewise, relative to each frame's box diagonal
  int max_penetrating = 0;                 ///< largest penetrating_vertices of a frame
  int max_self_intersections = -1;         ///< largest self_intersections of a frame; -1 without self-collision
  bool is_pareto = false;                  ///< no other run is both faster and more accurate
};

/// The last frame up to which the nudged twin stays within kPredictableGrowth times its nudge of its base run
/// (`twin` compares the two), or the last compared frame when it always does: past it, the scene amplifies any
/// change by decades, and errors there are the scene's, not the settings'. The first frame minus one when even that
/// one is past.
int predictable_horizon(const cache::CacheDiff& twin, double nudge = kStudyNudge);

/// Folds a frame-by-frame comparison with the reference into `r`: deviations and relative ones over all frames,
/// and over the frames up to `horizon` (a frame number).
void add_errors(const cache::CacheDiff& d, StudyResult& r, int horizon = std::numeric_limits<int>::max());
/// Marks the runs no other (non-reference, finished) run beats in both wall time and max deviation.
void mark_pareto(std::vector<StudyResult>& results);
/// study.csv: a header and one row per run.
/// `horizon` is the predictable horizon's frame, written in every row.
std::string study_csv(const std::vector<StudyResult>& results, int horizon = std::numeric_limits<int>::max());
}  // namespace weft::farm
