#include "weft/farm/study_run.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "weft/farm/process.hpp"

namespace weft::farm {

StudyReport run_study(const StudyRequest& request, const StudyRunOptions& options) {
  const std::vector<StudyRun> ladder = prepare_study(request);
  const int jobs = std::max(1, options.jobs), threads = std::max(1, options.cores / jobs);
  if (options.on_start) options.on_start(ladder, threads);
  const std::string& dir = request.dir;
  // The reference first: it takes longest, and the others fill the remaining slots.
  std::vector<std::size_t> order(ladder.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = (k + ladder.size() - 1) % ladder.size();
  std::vector<StudyResult> results(ladder.size());
  std::vector<int> exit_codes(ladder.size(), 1);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  while (next < order.size() || !running.empty()) {
    while (next < order.size() && int(running.size()) < jobs) {
      const std::size_t k = order[next++];
      const std::string base = dir + "/runs/" + ladder[k].name;
      results[k].run = ladder[k];
      // A log of each run alone: the one of an earlier study in this folder goes.
      std::error_code ec;
      std::filesystem::remove(base + ".log", ec);
      const std::vector<std::string> argv = {options.weft, "run",       base + ".json",         "-o",
                                             base,         "--threads", std::to_string(threads)};
      running[spawn_logged(argv, base + ".log", "")] = k;
    }
    const auto [pid, exit_code] = wait_any_child();
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    StudyResult& r = results[it->second];
    r.exit_code = exit_code;
    exit_codes[it->second] = r.exit_code;
    read_run_log(dir + "/runs/" + r.run.name + "/run.json", r);
    if (options.on_end) options.on_end(r);
    running.erase(it);
  }
  return collect_study(dir, &exit_codes);
}

}  // namespace weft::farm
