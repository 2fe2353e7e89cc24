#pragma once
// The collect step's summary of a farm folder: one row per task (its state, exit code, wall time and what the
// kind adds: a wedge's values, a suite scene's diff verdict, a chunk's frames), as CSV and as a table.
#include <string>
#include <vector>

#include "weft/farm/job.hpp"
#include "weft/farm/status.hpp"

namespace weft::farm {

/// Rows of text cells under a header.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// RFC 4180 CSV: a header line, then one line per row; cells with a comma or quote are quoted.
std::string to_csv(const Table& table);
/// Columns padded to their widest cell, two spaces apart.
std::string to_text(const Table& table);

struct Summary {
  Table table;
  std::vector<std::string> notes;  ///< lines under the table (the shot's cache check, counts)
  int done = 0;                    ///< tasks done
  int failed = 0;                  ///< tasks failed
  int pending = 0;                 ///< tasks still queued or running
  bool is_complete = true;         ///< false when the shot's final cache misses frames
};

/// The summary of `job` from its tasks' (reported) statuses, in task order. Reads run.json of each task's output
/// (frames, substeps); for a suite, compares each finished run with its golden cache (cache::diff_caches); for a
/// shot, checks that the final cache holds every frame.
Summary summarize(const Job& job, const std::vector<TaskStatus>& statuses);

}  // namespace weft::farm
