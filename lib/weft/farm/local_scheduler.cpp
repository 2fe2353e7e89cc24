#include "weft/farm/local_scheduler.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <set>

#include "weft/core/error.hpp"
#include "weft/farm/process.hpp"

namespace weft::farm {
namespace {

// The status the task recorded, or a failed one when its process died before writing it.
TaskStatus final_status(const Job& job, const std::string& id, int exit_code) {
  std::optional<TaskStatus> s = read_status(job.dir, id);
  if (s && (s->state == State::kDone || s->state == State::kFailed)) return *s;
  TaskStatus failed = s ? *s : TaskStatus{};
  failed.id = id;
  failed.state = State::kFailed;
  failed.exit_code = exit_code;
  failed.ended = utc_now();
  failed.log = log_path(job.dir, id);
  failed.reason = "the task process ended with " + std::to_string(exit_code) + " before recording its end";
  write_status(job.dir, failed);
  return failed;
}

}  // namespace

bool run_local(const Job& job, const std::vector<std::string>& ids, const LocalOptions& options) {
  std::vector<const Task*> pending;
  for (const Task& t : job.tasks)
    if (std::find(ids.begin(), ids.end(), t.id) != ids.end()) pending.push_back(&t);
  std::map<std::string, State> outcome;  // of the tasks of this run
  const auto dependency_state = [&](const std::string& id) {
    if (const auto it = outcome.find(id); it != outcome.end()) return it->second;
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) return State::kQueued;  // not finished yet
    const std::optional<TaskStatus> s = read_status(job.dir, id);
    return s ? s->state : State::kFailed;
  };
  // Queued for this process: if it dies before starting a task, `farm status` reports that task as never run.
  const auto queue = [&](const std::string& id) {
    TaskStatus queued;
    queued.id = id;
    queued.log = log_path(job.dir, id);
    queued.host = host_name();
    queued.pid = long(getpid());
    write_status(job.dir, queued);
  };
  for (const Task* t : pending) queue(t->id);
  queue(job.collect.id);
  const auto start = [&](const Task& t) {
    return spawn_logged({job.weft, "farm", "task", job.dir, t.id}, log_path(job.dir, t.id), job.dir);
  };
  bool is_all_done = true;
  std::map<pid_t, const Task*> running;
  const auto finish = [&](const Task& t, int exit_code) {
    const TaskStatus s = final_status(job, t.id, exit_code);
    outcome[t.id] = s.state;
    if (s.state != State::kDone) is_all_done = false;
    if (options.on_end) options.on_end(s);
  };
  while (!pending.empty() || !running.empty()) {
    for (auto it = pending.begin(); it != pending.end() && int(running.size()) < std::max(1, options.jobs);) {
      const Task& t = **it;
      std::string blocked, waiting;
      for (const std::string& d : t.depends_on) {
        const State s = dependency_state(d);
        if (s == State::kFailed) blocked = d;
        if (s == State::kQueued || s == State::kRunning) waiting = d;
      }
      if (!blocked.empty()) {
        TaskStatus s;
        s.id = t.id;
        s.state = State::kFailed;
        s.reason = "not run: the task it depends on, " + blocked + ", failed";
        s.log = log_path(job.dir, t.id);
        s.ended = utc_now();
        write_status(job.dir, s);
        finish(t, -1);
        it = pending.erase(it);
      } else if (waiting.empty()) {
        running[start(t)] = &t;
        it = pending.erase(it);
      } else {
        ++it;
      }
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw IoError(std::string("waiting for farm tasks: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Task& t = *it->second;
    running.erase(it);
    finish(t, exit_code_of(status));
  }
  // The collect step, after everything else, whatever its outcome.
  queue(job.collect.id);
  const pid_t pid = start(job.collect);
  finish(job.collect, wait_exit_code(pid));
  return is_all_done;
}

}  // namespace weft::farm
