#pragma once
// `weft study SCENE`: prepare the study folder, run its ladder here as child `weft run`s, and collect.
#include <functional>
#include <string>
#include <vector>

#include "weft/farm/study_collect.hpp"
#include "weft/farm/study_prepare.hpp"

namespace weft::farm {

/// How the runs of a study run here.
struct StudyRunOptions {
  std::string weft;  ///< the weft binary each run starts
  int jobs = 1;      ///< runs at a time
  int cores = 1;     ///< cores shared by the runs: each gets max(1, cores / jobs) threads
  /// Called once the folder is written, before any run starts, with the ladder and the threads per run.
  std::function<void(const std::vector<StudyRun>& ladder, int threads)> on_start;
  /// Called as each run ends, with its exit code, wall time and substeps.
  std::function<void(const StudyResult& result)> on_end;
};

/// Prepares the study of `request`, runs each run (the reference first: it takes longest) into DIR/runs/<name>
/// with its log DIR/runs/<name>.log, and collects them (collect_study).
StudyReport run_study(const StudyRequest& request, const StudyRunOptions& options);

}  // namespace weft::farm
