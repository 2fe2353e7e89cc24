#include "weft/farm/status_report.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>

#include "weft/farm/job_statuses.hpp"
#include "weft/farm/slurm.hpp"
#include "weft/farm/summary.hpp"

namespace weft::farm {
namespace {

void count(StatusReport& r) {
  r.failed = r.pending = 0;
  for (const TaskStatus& s : r.statuses) {
    r.failed += s.state == State::kFailed;
    r.pending += s.state == State::kQueued || s.state == State::kRunning;
  }
}

}  // namespace

StatusReport status_report(const std::string& dir) {
  StatusReport r;
  r.job = read_job(dir);
  const Job& job = r.job;
  bool is_asked = true;
  r.statuses = job_statuses(job, &is_asked);
  count(r);
  const SlurmRecord record = read_slurm_record(job.dir);
  Table table;
  table.header = {"task", "state", "exit_code", "wall_s", "started", "host", "slurm_job", "log"};
  for (const TaskStatus& s : r.statuses) {
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.2f", s.wall_seconds);
    const auto job_id = record.jobs.find(s.id);
    const std::string slurm = !s.slurm_job.empty() ? s.slurm_job : job_id == record.jobs.end() ? "-" : job_id->second;
    table.rows.push_back({s.id, state_name(s.state), s.exit_code < 0 ? "-" : std::to_string(s.exit_code), wall,
                          s.started.empty() ? "-" : s.started, s.host.empty() ? "-" : s.host, slurm, s.log});
  }
  std::string& text = r.text;
  text = job.dir + " (" + kind_name(job.kind) + ", " + job.scheduler + ")\n" + to_text(table);
  if (!is_asked) text += "note: squeue could not be asked; states are as the tasks recorded them\n";
  for (const TaskStatus& s : r.statuses) {
    if (s.state != State::kFailed) continue;
    text += "\n" + s.id + " failed: " + s.reason + "\n  last lines of " + s.log + ":\n";
    std::istringstream tail(tail_of_file(s.log, 10));
    for (std::string line; std::getline(tail, line);) text += "  | " + line + "\n";
  }
  text += "\n" + std::to_string(r.statuses.size()) +
          " tasks: " + std::to_string(r.statuses.size() - std::size_t(r.failed) - std::size_t(r.pending)) + " done, " +
          std::to_string(r.failed) + " failed, " + std::to_string(r.pending) + " queued or running\n";
  if (r.failed > 0) text += "rerun the failed ones with: weft farm resubmit " + job.dir + " --failed\n";
  return r;
}

StatusReport wait_for_job(const std::string& dir, double timeout) {
  StatusReport r;
  r.job = read_job(dir);
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    r.statuses = job_statuses(r.job);
    count(r);
    if (r.pending == 0) return r;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout) return r;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

}  // namespace weft::farm
