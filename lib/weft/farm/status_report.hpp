#pragma once
// `weft farm status DIR` and `weft farm wait DIR`: where a farm folder's tasks are.
#include <string>
#include <vector>

#include "weft/farm/job.hpp"
#include "weft/farm/status.hpp"

namespace weft::farm {

/// The tasks of a farm folder, counted.
struct StatusReport {
  Job job;
  std::vector<TaskStatus> statuses;  ///< as job_statuses(), the collect step last
  int failed = 0;                    ///< tasks failed (or killed)
  int pending = 0;                   ///< tasks queued or running
  std::string text;                  ///< status: the table, each failure's log tail and the counts
};

/// The status of every task of DIR, with the text `weft farm status` prints.
StatusReport status_report(const std::string& dir);

/// Polls DIR every half second until no task is queued or running, or `timeout` seconds have passed; `pending`
/// of the result is 0 unless the time ran out. `text` is empty.
StatusReport wait_for_job(const std::string& dir, double timeout);

}  // namespace weft::farm
