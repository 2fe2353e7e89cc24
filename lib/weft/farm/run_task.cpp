#include "weft/farm/run_task.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "weft/cache/ensure_directory.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/process.hpp"
#include "weft/farm/status.hpp"

namespace weft::farm {
namespace {

void append(const std::string& path, const std::string& text) {
  if (std::FILE* f = std::fopen(path.c_str(), "a")) {
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
}

std::string command_text(const std::vector<std::string>& argv) {
  std::string text;
  for (const std::string& a : argv) text += (text.empty() ? "" : " ") + shell_quote(a);
  return text;
}

}  // namespace

int run_task(const Job& job, const Task& task, const TaskRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  cache::ensure_directory(job.dir + "/tasks/" + task.id);
  TaskStatus s;
  s.id = task.id;
  s.state = State::kRunning;
  s.started = utc_now();
  s.host = host_name();
  s.pid = long(getpid());
  s.slurm_job = options.slurm_job;
  s.log = log_path(job.dir, task.id);
  write_status(job.dir, s);
  append(s.log, "=== weft farm task " + task.id + " on " + s.host + " at " + s.started +
                    (s.slurm_job.empty() ? "" : ", Slurm job " + s.slurm_job) + "\n");
  const auto stopped = [&] { return options.signal != nullptr && options.signal->load() != 0; };
  int code = 0;
  for (std::size_t k = 0; k < task.steps.size() && code == 0; ++k) {
    if (stopped()) {
      code = 128 + options.signal->load();
      break;
    }
    append(s.log, "--- step " + std::to_string(k + 1) + "/" + std::to_string(task.steps.size()) + ": " +
                      command_text(task.steps[k]) + "\n");
    try {
      const pid_t pid = spawn_logged(task.steps[k], s.log, task.cwd);
      if (options.on_child) options.on_child(pid);
      code = wait_exit_code(pid);
      if (options.on_child) options.on_child(0);
    } catch (const std::exception& e) {
      append(s.log, std::string("weft farm task: ") + e.what() + "\n");
      s.reason = e.what();
      code = 3;
    }
    if (code != 0 && s.reason.empty()) {
      s.reason = "step " + std::to_string(k + 1) + " (" + task.steps[k][1] + ") exited with " + std::to_string(code);
      if (code > 128) s.reason += " (signal " + std::to_string(code - 128) + ")";
    }
  }
  if (stopped()) {
    s.reason = "stopped by signal " + std::to_string(options.signal->load()) + " (" +
               strsignal(options.signal->load()) + "); " + s.reason + "; a rerun resumes from the checkpoint";
    if (code == 0) code = 128 + options.signal->load();
  }
  s.state = code == 0 ? State::kDone : State::kFailed;
  s.exit_code = code;
  s.ended = utc_now();
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  append(s.log, "=== " + state_name(s.state) + ", exit " + std::to_string(code) + " after " +
                    std::to_string(s.wall_seconds) + " s" + (s.reason.empty() ? "" : ": " + s.reason) + "\n");
  write_status(job.dir, s);
  return code;
}

int run_job_task(const std::string& dir, int index, const std::string& id, const TaskRunOptions& options) {
  const Job job = read_job(dir);
  if (index >= 0 && std::size_t(index) >= job.tasks.size())
    throw InputError("farm task: --index " + std::to_string(index) + ": the job has " +
                     std::to_string(job.tasks.size()) + " tasks");
  const Task& task = index >= 0 ? job.tasks[std::size_t(index)] : find_task(job, id);
  return run_task(job, task, options);
}

}  // namespace weft::farm
