#pragma once
// `weft farm collect DIR`: the collect step of a farm folder, after its tasks.
#include <functional>
#include <optional>
#include <string>

#include "weft/farm/study_collect.hpp"
#include "weft/farm/summary.hpp"

namespace weft::farm {

/// What the collect step wrote.
struct CollectOutcome {
  std::string dir;                   ///< the farm folder
  std::string text;                  ///< DIR/summary.txt: the table and its notes
  bool is_complete = true;           ///< every task is done and within its checks
  std::optional<StudyReport> study;  ///< a study's errors, table and plot, also written
  int exit_code = 0;                 ///< 0 complete, 1 a task failed or a study run failed
};

/// Writes DIR/summary.csv and DIR/summary.txt from the tasks' statuses (the collect step itself left out), tells
/// `on_summary` the text (before a study's collect, which may throw), then, for a study, writes the study's
/// outputs (collect_study).
CollectOutcome collect_job(const std::string& dir, const std::function<void(const std::string&)>& on_summary = {});

}  // namespace weft::farm
