#pragma once
// The collect step of a study: each run against the reference, DIR/study.csv, DIR/study.svg and the table.
#include <limits>
#include <string>
#include <vector>

#include "weft/farm/study.hpp"

namespace weft::farm {

/// What a study's finished runs gave.
struct StudyReport {
  std::string dir;                                ///< the study folder
  std::vector<StudyResult> results;               ///< in the order of study.json, the reference last
  double floor = 0.0;                             ///< the chaos floor: the nudged twin's max relative deviation
  int horizon = std::numeric_limits<int>::max();  ///< the predictable horizon's frame; max: the whole shot
  bool is_complete = true;                        ///< every run finished (exit 0 or 4)
};

/// Wall time, substeps and the worst penetration and self-intersection count of a finished run, from its run.json
/// at `path`; leaves `r` as it is when the file is missing or not JSON.
void read_run_log(const std::string& path, StudyResult& r);

/// Compares the runs of DIR/study.json with its reference and writes DIR/study.csv and DIR/study.svg. `exit_codes`
/// per run of study.json when known (runs of this process), else each run's farm status
/// (DIR/tasks/<name>/status.json) or, without one, its run.json. IoError without study.json, InputError when it
/// is not a study manifest, SimulationError when the reference run failed.
StudyReport collect_study(const std::string& dir, const std::vector<int>* exit_codes = nullptr);

/// The table `weft study` prints: one row per run, then the chaos floor, the predictable horizon and the files.
std::string study_table(const StudyReport& report);

}  // namespace weft::farm
