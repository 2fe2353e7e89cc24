// `weft farm submit|status|resubmit|wait|task|collect` and `weft regress`: many runs described once in DIR/farm.json
// and run by Slurm or by the local scheduler (lib/weft/farm/); this file prints what they report.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/collect.hpp"
#include "weft/farm/run_task.hpp"
#include "weft/farm/status_report.hpp"
#include "weft/farm/study_collect.hpp"
#include "weft/farm/submit.hpp"

namespace weft::app {
namespace {

farm::SubmitRequest request_of(const FarmSubmitArgs& args) {
  farm::SubmitRequest r;
  r.work = args.work;
  r.scheduler = args.scheduler;
  r.output_dir = args.output_dir;
  r.jobs = args.jobs;
  r.chunks = args.chunks;
  r.slurm.partition = args.partition;
  r.slurm.time = args.time;
  r.slurm.mem = args.mem;
  r.weft = std::filesystem::canonical("/proc/self/exe").string();
  return r;
}

farm::SubmitEvents printing_events() {
  farm::SubmitEvents events;
  events.on_chosen = [](const std::vector<std::string>& ids) {
    std::string list;
    for (const std::string& id : ids) list += " " + id;
    std::printf("resubmitting %zu tasks:%s\n", ids.size(), list.c_str());
  };
  events.on_local_start = [](const farm::Job& job, std::size_t tasks, int jobs) {
    std::printf("running %zu tasks of %s here, %d at a time\n", tasks, job.dir.c_str(), jobs);
    std::fflush(stdout);
  };
  events.on_task_end = [](const farm::TaskStatus& s) {
    std::printf("  %-32s %-6s exit %3d  %7.2f s  %s\n", s.id.c_str(), farm::state_name(s.state).c_str(), s.exit_code,
                s.wall_seconds, s.state == farm::State::kDone ? "" : s.reason.c_str());
    std::fflush(stdout);
  };
  return events;
}

// What a submit or resubmit did, and its exit code.
int print_outcome(const farm::SubmitOutcome& outcome) {
  if (outcome.is_local) {
    if (outcome.summary) std::printf("\n%s", outcome.summary->c_str());
    return outcome.is_done ? 0 : int(ExitCode::kSimulationFailed);
  }
  for (const auto& s : outcome.record.submissions) {
    std::string command;
    for (const auto& a : s["argv"]) command += (command.empty() ? "" : " ") + a.get<std::string>();
    std::printf("  job %s: %s\n", s["job_id"].get<std::string>().c_str(), command.c_str());
  }
  std::printf(
      "submitted %zu tasks and the collect step to Slurm; follow with weft farm status %s (or weft farm wait)\n",
      outcome.ids.size(), outcome.job.dir.c_str());
  return 0;
}

int submit(const FarmSubmitArgs& args, bool is_suite_only) {
  farm::SubmitRequest request = request_of(args);
  request.is_suite_only = is_suite_only;
  return print_outcome(farm::submit_work(request, printing_events()));
}

// The task of `weft farm task`, a child step, and a stop signal forwarded to it.
std::atomic<pid_t> g_child{0};
std::atomic<int> g_signal{0};

extern "C" void forward_signal(int sig) {
  g_signal.store(sig);
  const pid_t child = g_child.load();
  if (child > 0) kill(child, sig);
}

}  // namespace

int farm_submit_command(const FarmSubmitArgs& args) {
  return guarded(args.work, [&] { return submit(args, false); });
}

int regress_command(const FarmSubmitArgs& args) {
  return guarded(args.work, [&] { return submit(args, true); });
}

int farm_status_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    const farm::StatusReport r = farm::status_report(args.dir);
    std::printf("%s", r.text.c_str());
    return r.failed > 0 ? int(ExitCode::kSimulationFailed) : r.pending > 0 ? int(ExitCode::kInProgress) : 0;
  });
}

int farm_resubmit_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    if (!args.is_failed) throw InputError("resubmit: give --failed (the only mode: rerun the tasks that failed)");
    const farm::SubmitOutcome outcome = farm::resubmit_failed(args.dir, request_of(args.submit), printing_events());
    if (outcome.ids.empty()) {
      std::printf("nothing to resubmit: no task of %s failed\n", outcome.job.dir.c_str());
      return 0;
    }
    return print_outcome(outcome);
  });
}

int farm_wait_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    const farm::StatusReport r = farm::wait_for_job(args.dir, args.timeout);
    if (r.pending == 0) {
      std::printf("%zu tasks ended: %zu done, %d failed\n", r.statuses.size(), r.statuses.size() - r.failed, r.failed);
      return r.failed > 0 ? int(ExitCode::kSimulationFailed) : 0;
    }
    std::string list;
    for (const farm::TaskStatus& s : r.statuses)
      if (s.state == farm::State::kQueued || s.state == farm::State::kRunning)
        list += " " + s.id + " (" + farm::state_name(s.state) + ")";
    std::fprintf(stderr, "weft: error: farm wait: %d tasks still not ended after %g s:%s\n", r.pending, args.timeout,
                 list.c_str());
    return int(ExitCode::kTimedOut);
  });
}

int farm_task_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    farm::TaskRunOptions options;
    if (const char* array = std::getenv("SLURM_ARRAY_JOB_ID")) {
      const char* index = std::getenv("SLURM_ARRAY_TASK_ID");
      options.slurm_job = std::string(array) + "_" + (index ? index : "0");
    } else if (const char* id = std::getenv("SLURM_JOB_ID")) {
      options.slurm_job = id;
    }
    struct sigaction action = {};
    action.sa_handler = forward_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGTERM, &action, nullptr);
    sigaction(SIGINT, &action, nullptr);
    options.signal = &g_signal;
    options.on_child = [](pid_t pid) { g_child.store(pid); };
    return farm::run_job_task(args.dir, args.index, args.id, options);
  });
}

int farm_collect_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    const farm::CollectOutcome outcome =
        farm::collect_job(args.dir, [](const std::string& text) { std::printf("%s", text.c_str()); });
    if (outcome.study) std::printf("%s", farm::study_table(*outcome.study).c_str());
    std::printf("wrote %s/summary.csv and %s/summary.txt\n", outcome.dir.c_str(), outcome.dir.c_str());
    return outcome.exit_code;
  });
}

}  // namespace weft::app
