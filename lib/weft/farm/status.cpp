#include "weft/farm/status.hpp"

#include <ctime>
#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "weft/cache/ensure_directory.hpp"
#include "weft/core/atomic_file.hpp"

namespace weft::farm {

std::string state_name(State state) {
  switch (state) {
    case State::kQueued:
      return "queued";
    case State::kRunning:
      return "running";
    case State::kDone:
      return "done";
    case State::kFailed:
      return "failed";
  }
  return "?";
}

std::string status_path(const std::string& dir, const std::string& id) { return dir + "/tasks/" + id + "/status.json"; }

std::string log_path(const std::string& dir, const std::string& id) { return dir + "/tasks/" + id + "/log.txt"; }

void write_status(const std::string& dir, const TaskStatus& s) {
  cache::ensure_directory(dir + "/tasks/" + s.id);
  const nlohmann::json j = {{"id", s.id},
                            {"state", state_name(s.state)},
                            {"exit_code", s.exit_code},
                            {"reason", s.reason},
                            {"started", s.started},
                            {"ended", s.ended},
                            {"wall_seconds", s.wall_seconds},
                            {"host", s.host},
                            {"pid", s.pid},
                            {"slurm_job", s.slurm_job},
                            {"log", s.log}};
  write_file_atomically(status_path(dir, s.id), j.dump(2) + "\n");
}

std::optional<TaskStatus> read_status(const std::string& dir, const std::string& id) {
  std::ifstream f(status_path(dir, id));
  if (!f) return std::nullopt;
  std::stringstream text;
  text << f.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (!j.is_object()) return std::nullopt;
  TaskStatus s;
  s.id = j.value("id", id);
  const std::string state = j.value("state", "");
  s.state = state == "running"  ? State::kRunning
            : state == "done"   ? State::kDone
            : state == "failed" ? State::kFailed
                                : State::kQueued;
  s.exit_code = j.value("exit_code", -1);
  s.reason = j.value("reason", "");
  s.started = j.value("started", "");
  s.ended = j.value("ended", "");
  s.wall_seconds = j.value("wall_seconds", 0.0);
  s.host = j.value("host", "");
  s.pid = j.value("pid", 0L);
  s.slurm_job = j.value("slurm_job", "");
  s.log = j.value("log", log_path(dir, id));
  return s;
}

TaskStatus reported_status(const TaskStatus& recorded, const std::string& job_id, const Liveness& live) {
  TaskStatus s = recorded;
  if (s.state != State::kQueued && s.state != State::kRunning) return s;
  const std::string job = s.slurm_job.empty() ? job_id : s.slurm_job;
  if (!job.empty() && live.slurm_jobs) {
    // An array task is listed as "123_4", or as "123" alone once it runs under its own id; either counts.
    const std::string array_job = job.substr(0, job.find('_'));
    if (live.slurm_jobs->count(job) == 0 && live.slurm_jobs->count(array_job) == 0) {
      s.reason = s.state == State::kRunning
                     ? "killed: Slurm job " + job +
                           " ended while the task was running (scancel, preemption or a "
                           "node failure)"
                     : "never ran: Slurm job " + job + " is gone (cancelled, or a dependency failed)";
      s.state = State::kFailed;
    }
    return s;
  }
  // Locally a running task names its own process, a queued one the scheduler that is to start it.
  if (job.empty() && s.pid > 0 && s.host == live.host && live.is_pid_alive && !live.is_pid_alive(s.pid)) {
    s.reason = s.state == State::kRunning
                   ? "killed: its process " + std::to_string(s.pid) + " on " + s.host + " is gone"
                   : "never ran: the local scheduler (process " + std::to_string(s.pid) + " on " + s.host + ") is gone";
    s.state = State::kFailed;
  }
  return s;
}

std::string tail_of_file(const std::string& path, int lines) {
  std::ifstream f(path);
  std::deque<std::string> last;
  for (std::string line; std::getline(f, line);) {
    last.push_back(line);
    if (int(last.size()) > lines) last.pop_front();
  }
  std::string text;
  for (const std::string& l : last) text += l + "\n";
  return text;
}

}  // namespace weft::farm
