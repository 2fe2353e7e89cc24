// `weft farm submit|status|resubmit|wait|task|collect` and `weft regress`: many runs described once in DIR/farm.json
// (lib/weft/farm/) and run by Slurm or by the local scheduler.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/build_job.hpp"
#include "weft/farm/local_scheduler.hpp"
#include "weft/farm/process.hpp"
#include "weft/farm/run_task.hpp"
#include "weft/farm/slurm.hpp"
#include "weft/farm/status.hpp"
#include "weft/farm/study_collect.hpp"
#include "weft/farm/summary.hpp"
#include "weft/scene/load.hpp"
#include "weft/scene/read_text_file.hpp"

namespace weft::app {
namespace {

namespace fs = std::filesystem;

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

// The job of WORK: a chunked shot, a wedge or study manifest, or a regression suite. Everything is checked
// before anything is written.
farm::Job build_job(const FarmSubmitArgs& args) {
  farm::JobPlace place;
  place.weft = fs::canonical("/proc/self/exe").string();
  place.work = absolute(args.work);
  const std::string stem = fs::path(args.work).stem().string();
  const auto dir_or = [&](const std::string& fallback) {
    return absolute(args.output_dir.empty() ? fallback : args.output_dir);
  };
  if (args.chunks > 0) {
    const scene::Scene scene = scene::load_scene(args.work);
    place.dir = dir_or("farm/" + stem);
    return farm::shot_job(place.work, scene.frames.start, scene.frames.end, args.chunks, place);
  }
  const std::string text = scene::read_text_file(args.work, "farm work");
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  const std::string kind = j.is_object() ? j.value("kind", "") : "";
  if (kind == "wedge") {
    place.dir = dir_or(fs::path(place.work).parent_path().string());
    return farm::wedge_job(farm::read_wedge_manifest(args.work, j), place);
  }
  if (kind == "study") {
    place.dir = dir_or(fs::path(place.work).parent_path().string());
    return farm::study_job(j, place);
  }
  if (j.is_object() && j.contains("scenes")) {
    const farm::Suite suite = farm::read_suite(args.work);
    farm::check_golden_caches(suite);
    for (const farm::SuiteEntry& e : suite.entries) (void)scene::load_scene(e.scene);
    place.dir = dir_or("regress/" + stem);
    return farm::suite_job(suite, place);
  }
  if (j.is_object() && j.contains("cloths"))
    throw InputError(args.work + ": a scene; give --chunks K to farm it as a shot in K frame chunks");
  throw InputError(args.work +
                   ": expected a wedge manifest (weft wedge), a study manifest (weft study --prepare), a regression "
                   "suite (an object with \"scenes\") or a scene with --chunks K");
}

void check_scheduler(const std::string& scheduler) {
  if (scheduler != "slurm" && scheduler != "local")
    throw InputError("--scheduler: expected 'slurm' or 'local', got '" + scheduler + "'");
}

// The Slurm jobs still listed, or nullopt when squeue cannot be asked.
std::optional<std::set<std::string>> slurm_jobs() {
  try {
    const farm::Captured r = farm::run_captured({"squeue", "--noheader", "--array", "--format=%i"});
    if (r.exit_code != 0) return std::nullopt;
    return farm::parse_squeue_ids(r.output);
  } catch (const IoError&) {
    return std::nullopt;
  }
}

// Every task's status as reported (a killed one as failed), the collect step last.
std::vector<farm::TaskStatus> reported_statuses(const farm::Job& job, bool* is_slurm_asked = nullptr) {
  const farm::SlurmRecord record = farm::read_slurm_record(job.dir);
  farm::Liveness live;
  live.host = farm::host_name();
  live.is_pid_alive = farm::is_pid_alive;
  if (!record.jobs.empty()) live.slurm_jobs = slurm_jobs();
  if (is_slurm_asked) *is_slurm_asked = record.jobs.empty() || live.slurm_jobs.has_value();
  std::vector<farm::TaskStatus> all;
  std::vector<const farm::Task*> tasks;
  for (const farm::Task& t : job.tasks) tasks.push_back(&t);
  tasks.push_back(&job.collect);
  for (const farm::Task* t : tasks) {
    farm::TaskStatus recorded;
    recorded.id = t->id;
    recorded.log = farm::log_path(job.dir, t->id);
    if (const auto s = farm::read_status(job.dir, t->id)) recorded = *s;
    const auto job_id = record.jobs.find(t->id);
    all.push_back(farm::reported_status(recorded, job_id == record.jobs.end() ? "" : job_id->second, live));
  }
  return all;
}

void write_queued(const farm::Job& job, const std::vector<std::string>& ids) {
  for (const std::string& id : ids) {
    farm::TaskStatus s;
    s.id = id;
    s.log = farm::log_path(job.dir, id);
    farm::write_status(job.dir, s);
  }
}

std::string sbatch(const std::vector<std::string>& argv) {
  const farm::Captured r = farm::run_captured(argv);
  std::string message = r.output;
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  if (r.exit_code != 0) throw IoError("sbatch failed (exit " + std::to_string(r.exit_code) + "): " + message);
  return farm::parse_sbatch_job_id(message);
}

// Submits `ids` (and collect) to Slurm; when an sbatch fails, cancels what was submitted and rethrows.
void submit_slurm(const farm::Job& job, const std::vector<std::string>& ids, const FarmSubmitArgs& args) {
  farm::write_batch_scripts(job);
  farm::SlurmOptions options;
  options.jobs = args.jobs;
  options.partition = args.partition;
  options.time = args.time;
  options.mem = args.mem;
  std::vector<std::string> submitted;
  farm::SlurmRecord record;
  try {
    record = farm::submit_to_slurm(job, ids, options, sbatch, [&](const std::string& id) { submitted.push_back(id); });
  } catch (const IoError&) {
    if (!submitted.empty()) {
      std::vector<std::string> cancel = {"scancel"};
      cancel.insert(cancel.end(), submitted.begin(), submitted.end());
      try {
        (void)farm::run_captured(cancel);
      } catch (const IoError&) {
      }
    }
    throw;
  }
  farm::add_slurm_record(job.dir, record);
  for (const auto& s : record.submissions) {
    std::string command;
    for (const auto& a : s["argv"]) command += (command.empty() ? "" : " ") + a.get<std::string>();
    std::printf("  job %s: %s\n", s["job_id"].get<std::string>().c_str(), command.c_str());
  }
  std::printf(
      "submitted %zu tasks and the collect step to Slurm; follow with weft farm status %s (or weft farm wait)\n",
      ids.size(), job.dir.c_str());
}

// Runs `ids` and collect here, printing each end; true when all are done.
bool run_here(const farm::Job& job, const std::vector<std::string>& ids, int jobs) {
  farm::LocalOptions options;
  options.jobs = std::max(1, jobs);
  options.on_end = [](const farm::TaskStatus& s) {
    std::printf("  %-32s %-6s exit %3d  %7.2f s  %s\n", s.id.c_str(), farm::state_name(s.state).c_str(), s.exit_code,
                s.wall_seconds, s.state == farm::State::kDone ? "" : s.reason.c_str());
    std::fflush(stdout);
  };
  std::printf("running %zu tasks of %s here, %d at a time\n", ids.size(), job.dir.c_str(), options.jobs);
  std::fflush(stdout);
  const bool is_done = farm::run_local(job, ids, options);
  std::ifstream summary(job.dir + "/summary.txt");
  if (summary) std::printf("\n%s", std::string(std::istreambuf_iterator<char>(summary), {}).c_str());
  return is_done;
}

int submit(const FarmSubmitArgs& args, bool is_suite_only) {
  check_scheduler(args.scheduler);
  farm::Job job = build_job(args);
  if (is_suite_only && job.kind != farm::Kind::kSuite)
    throw InputError(args.work + ": expected a regression suite (an object with \"scenes\")");
  job.scheduler = args.scheduler;
  std::vector<std::string> ids;
  for (const farm::Task& t : job.tasks) ids.push_back(t.id);
  std::error_code ec;
  const bool had_dir = fs::exists(job.dir, ec), had_tasks = fs::exists(job.dir + "/tasks", ec),
             had_slurm = fs::exists(job.dir + "/slurm", ec);
  farm::write_job(job);
  if (args.scheduler == "local") return run_here(job, ids, args.jobs) ? 0 : int(ExitCode::kSimulationFailed);
  std::vector<std::string> all = ids;
  all.push_back(job.collect.id);
  write_queued(job, all);
  try {
    submit_slurm(job, ids, args);
  } catch (const IoError&) {
    // Nothing was submitted for good: leave no job description, status or batch script that claims otherwise, and
    // no folder this submit made.
    if (!had_dir) {
      fs::remove_all(job.dir, ec);
      throw;
    }
    fs::remove(farm::job_path(job.dir), ec);
    for (const std::string& id : all) {
      fs::remove(farm::status_path(job.dir, id), ec);
      fs::remove(fs::path(farm::status_path(job.dir, id)).parent_path(), ec);  // only when empty
    }
    if (!had_tasks) fs::remove(job.dir + "/tasks", ec);
    if (!had_slurm) fs::remove_all(job.dir + "/slurm", ec);
    throw;
  }
  return 0;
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
    const farm::Job job = farm::read_job(args.dir);
    bool is_asked = true;
    const std::vector<farm::TaskStatus> statuses = reported_statuses(job, &is_asked);
    const farm::SlurmRecord record = farm::read_slurm_record(job.dir);
    farm::Table table;
    table.header = {"task", "state", "exit_code", "wall_s", "started", "host", "slurm_job", "log"};
    int failed = 0, pending = 0;
    for (const farm::TaskStatus& s : statuses) {
      char wall[32];
      std::snprintf(wall, sizeof wall, "%.2f", s.wall_seconds);
      const auto job_id = record.jobs.find(s.id);
      const std::string slurm = !s.slurm_job.empty() ? s.slurm_job : job_id == record.jobs.end() ? "-" : job_id->second;
      table.rows.push_back({s.id, farm::state_name(s.state), s.exit_code < 0 ? "-" : std::to_string(s.exit_code), wall,
                            s.started.empty() ? "-" : s.started, s.host.empty() ? "-" : s.host, slurm, s.log});
      failed += s.state == farm::State::kFailed;
      pending += s.state == farm::State::kQueued || s.state == farm::State::kRunning;
    }
    std::printf("%s (%s, %s)\n%s", job.dir.c_str(), farm::kind_name(job.kind).c_str(), job.scheduler.c_str(),
                farm::to_text(table).c_str());
    if (!is_asked) std::printf("note: squeue could not be asked; states are as the tasks recorded them\n");
    for (const farm::TaskStatus& s : statuses) {
      if (s.state != farm::State::kFailed) continue;
      std::printf("\n%s failed: %s\n  last lines of %s:\n", s.id.c_str(), s.reason.c_str(), s.log.c_str());
      std::istringstream tail(farm::tail_of_file(s.log, 10));
      for (std::string line; std::getline(tail, line);) std::printf("  | %s\n", line.c_str());
    }
    std::printf("\n%zu tasks: %zu done, %d failed, %d queued or running\n", statuses.size(),
                statuses.size() - failed - pending, failed, pending);
    if (failed > 0) std::printf("rerun the failed ones with: weft farm resubmit %s --failed\n", job.dir.c_str());
    return failed > 0 ? int(ExitCode::kSimulationFailed) : pending > 0 ? int(ExitCode::kInProgress) : 0;
  });
}

int farm_resubmit_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    if (!args.is_failed) throw InputError("resubmit: give --failed (the only mode: rerun the tasks that failed)");
    const farm::Job job = farm::read_job(args.dir);
    const std::vector<farm::TaskStatus> statuses = reported_statuses(job);
    std::vector<std::string> ids;
    bool is_after_failure = false;
    for (std::size_t k = 0; k < job.tasks.size(); ++k) {
      const farm::State s = statuses[k].state;
      // A shot's later chunks never ran after a failed one; they go again with it.
      if (s == farm::State::kFailed || (is_after_failure && s != farm::State::kDone)) ids.push_back(job.tasks[k].id);
      if (s == farm::State::kFailed && job.kind == farm::Kind::kShot) is_after_failure = true;
    }
    if (ids.empty()) {
      std::printf("nothing to resubmit: no task of %s failed\n", job.dir.c_str());
      return 0;
    }
    std::string list;
    for (const std::string& id : ids) list += " " + id;
    std::printf("resubmitting %zu tasks:%s\n", ids.size(), list.c_str());
    if (job.scheduler == "local") return run_here(job, ids, args.submit.jobs) ? 0 : int(ExitCode::kSimulationFailed);
    // Jobs of those tasks still waiting (behind a failed dependency) would run them twice.
    const farm::SlurmRecord record = farm::read_slurm_record(job.dir);
    std::vector<std::string> cancel = {"scancel"};
    for (const std::string& id : ids)
      if (const auto it = record.jobs.find(id); it != record.jobs.end()) cancel.push_back(it->second);
    if (cancel.size() > 1) (void)farm::run_captured(cancel);
    std::vector<std::string> all = ids;
    all.push_back(job.collect.id);
    write_queued(job, all);
    submit_slurm(job, ids, args.submit);
    return 0;
  });
}

int farm_wait_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    const farm::Job job = farm::read_job(args.dir);
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      const std::vector<farm::TaskStatus> statuses = reported_statuses(job);
      int failed = 0, pending = 0;
      for (const farm::TaskStatus& s : statuses) {
        failed += s.state == farm::State::kFailed;
        pending += s.state == farm::State::kQueued || s.state == farm::State::kRunning;
      }
      if (pending == 0) {
        std::printf("%zu tasks ended: %zu done, %d failed\n", statuses.size(), statuses.size() - failed, failed);
        return failed > 0 ? int(ExitCode::kSimulationFailed) : 0;
      }
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > args.timeout) {
        std::string list;
        for (const farm::TaskStatus& s : statuses)
          if (s.state == farm::State::kQueued || s.state == farm::State::kRunning)
            list += " " + s.id + " (" + farm::state_name(s.state) + ")";
        std::fprintf(stderr, "weft: error: farm wait: %d tasks still not ended after %g s:%s\n", pending, args.timeout,
                     list.c_str());
        return int(ExitCode::kTimedOut);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  });
}

int farm_task_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    const farm::Job job = farm::read_job(args.dir);
    if (args.index >= 0 && std::size_t(args.index) >= job.tasks.size())
      throw InputError("farm task: --index " + std::to_string(args.index) + ": the job has " +
                       std::to_string(job.tasks.size()) + " tasks");
    const farm::Task& task = args.index >= 0 ? job.tasks[std::size_t(args.index)] : farm::find_task(job, args.id);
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
    return farm::run_task(job, task, options);
  });
}

int farm_collect_command(const FarmDirArgs& args) {
  return guarded("", [&] {
    const farm::Job job = farm::read_job(args.dir);
    std::vector<farm::TaskStatus> statuses = reported_statuses(job);
    statuses.pop_back();  // the collect step itself, running now
    const farm::Summary summary = farm::summarize(job, statuses);
    write_file_atomically(job.dir + "/summary.csv", farm::to_csv(summary.table));
    std::string text = farm::to_text(summary.table);
    for (const std::string& note : summary.notes) text += note + "\n";
    write_file_atomically(job.dir + "/summary.txt", text);
    std::printf("%s", text.c_str());
    int code = summary.is_complete ? 0 : int(ExitCode::kSimulationFailed);
    if (job.kind == farm::Kind::kStudy) {
      const farm::StudyReport study = farm::collect_study(job.collect.info.value("study", job.dir));
      std::printf("%s", farm::study_table(study).c_str());
      if (!study.is_complete && code == 0) code = int(ExitCode::kSimulationFailed);
    }
    std::printf("wrote %s/summary.csv and %s/summary.txt\n", job.dir.c_str(), job.dir.c_str());
    return code;
  });
}

}  // namespace weft::app
