// scripts/slurm-local.sh (issue 8): the one-machine Slurm cluster starts, says so when started again, runs a 4-task
// array two at a time with the options the farm passes (--mem, --time, --partition), reports a failed job's exit
// code and a dependency, cancels one running array task with SIGTERM, and stop leaves none of its processes.
// Needs root and Debian's slurmctld, slurmd, slurm-client and munge (scripts/setup.sh installs them).
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "cli_util.hpp"
#include "slurm_util.hpp"

namespace {

using weft::app::test::run_shell;
using weft::app::test::temp_dir;

const std::string kScript = std::string(WEFT_SOURCE_DIR) + "/scripts/slurm-local.sh";

// Every bash snippet below ends within its own bounded waits; this is the backstop. The waits are long (minutes)
// because a loaded 2-core machine can take many seconds to launch a job; they end as soon as the job does.
weft::app::test::Result bash(const std::string& dir, const std::string& snippet) {
  const std::string env = "export SLURM_CONF='" + dir + "/slurm.conf' T='" + dir + "/jobs'; mkdir -p \"$T\"; ";
  const std::string quoted = [&] {
    std::string q;
    for (char c : env + snippet) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q;
  }();
  return run_shell("timeout --kill-after=5 600 bash -euo pipefail -c '" + quoted + "'");
}

// bash: waits (at most S seconds, 0.1 s steps) until `squeue -h -j ID` lists nothing, i.e. the job left the queue.
const std::string kWaitGone =
    "wait_gone() { for ((i = 0; i < $2 * 10; i++)); do [ -n \"$(squeue -h -j $1)\" ] || return 0; sleep 0.1; done; "
    "echo \"job $1 still queued after $2 s\"; squeue -t all; return 1; }; ";

// Processes whose command line or environment names the cluster's folder: none may be left after stop
// (zombies aside, which only PID 1 can reap).
std::string leftovers(const std::string& dir) {
  // The checking shell names the folder too: it and its subshells (parent $$) are skipped.
  return run_shell(
             "for p in /proc/[0-9]*; do [ ${p#/proc/} != $$ ] || continue; "
             "[ \"$(awk '/^PPid:/ {print $2}' $p/status 2>/dev/null)\" != $$ ] || continue; "
             "[ \"$(cut -d' ' -f3 $p/stat 2>/dev/null)\" != Z ] || continue; "
             "{ tr '\\0' '\\n' < $p/cmdline; tr '\\0' '\\n' < $p/environ; } 2>/dev/null | grep -qF '" +
             dir + "' && echo \"${p#/proc/} $(tr '\\0' ' ' < $p/cmdline 2>/dev/null)\"; done; true")
      .output;
}

// Stops the cluster however the test ends, after printing its logs when the test failed.
struct StopAtEnd {
  std::string dir;
  ~StopAtEnd() {
    weft::app::test::print_cluster_logs_on_failure(dir);
    run_shell(kScript + " stop " + dir);
  }
};

TEST(SlurmLocal, ArrayCancelAndStop) {
  if (geteuid() != 0) GTEST_SKIP() << "slurm-local.sh runs the daemons as root";
  const std::string dir = temp_dir();
  const StopAtEnd stop_at_end{dir};

  auto start = run_shell(kScript + " start " + dir);
  ASSERT_EQ(start.exit_code, 0) << start.output;
  EXPECT_NE(start.output.find("export SLURM_CONF=" + dir + "/slurm.conf"), std::string::npos) << start.output;
  auto again = run_shell(kScript + " start " + dir);
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("already running"), std::string::npos) << again.output;

  // Four 6 s tasks on 2 CPUs: two run at once, seen by squeue (6 s leaves a loaded machine's squeue time to see
  // them), and all four finish.
  auto array = bash(dir, kWaitGone + R"sh(
    id=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --mem=100M --time=5 --partition=local \
                --output="$T/a-%a.out" --wrap 'echo task $SLURM_ARRAY_TASK_ID; sleep 6')
    most=0
    for ((i = 0; i < 1800; i++)); do
      n=$(squeue -h -j "$id" -t RUNNING | wc -l); [ "$n" -le "$most" ] || most=$n
      [ -n "$(squeue -h -j "$id")" ] || break
      sleep 0.1
    done
    wait_gone "$id" 120
    echo "most running at once: $most"
    cat "$T"/a-*.out
    squeue -h -j "$id" -t all -o '%i %T'
  )sh");
  ASSERT_EQ(array.exit_code, 0) << array.output;
  EXPECT_NE(array.output.find("most running at once: 2"), std::string::npos) << array.output;
  for (const char* task : {"task 0", "task 1", "task 2", "task 3"})
    EXPECT_NE(array.output.find(task), std::string::npos) << array.output;
  EXPECT_EQ(array.output.find("FAILED"), std::string::npos) << array.output;

  // A failed job's state and exit code stay in scontrol for MinJobAge; afterok on it can never run, afterany does.
  auto failed = bash(dir, kWaitGone + R"sh(
    f=$(sbatch --parsable --output=/dev/null --wrap 'exit 3')
    ok=$(sbatch --parsable --output=/dev/null --dependency=afterok:$f --kill-on-invalid-dep=yes --wrap true)
    any=$(sbatch --parsable --output="$T/any.out" --dependency=afterany:$f --wrap 'echo collected')
    wait_gone "$f" 180; wait_gone "$ok" 180; wait_gone "$any" 180
    scontrol show job "$f" | grep -o 'JobState=[A-Z]*\|ExitCode=[0-9:]*' | tr '\n' ' '; echo
    scontrol show job "$ok" | grep -o 'JobState=[A-Z]* Reason=[A-Za-z]*'
    cat "$T/any.out"
  )sh");
  ASSERT_EQ(failed.exit_code, 0) << failed.output;
  EXPECT_NE(failed.output.find("JobState=FAILED ExitCode=3:0"), std::string::npos) << failed.output;
  EXPECT_NE(failed.output.find("JobState=CANCELLED Reason=DependencyNeverSatisfied"), std::string::npos)
      << failed.output;
  EXPECT_NE(failed.output.find("collected"), std::string::npos) << failed.output;

  // scancel of one running array task: SIGTERM reaches the job's script, the task ends CANCELLED, its sibling runs on.
  auto cancel = bash(dir, kWaitGone + R"sh(
    cat > "$T/task.sh" <<'EOF'
#!/bin/bash
trap 'echo "TERM in task $SLURM_ARRAY_TASK_ID" > "$T/term-$SLURM_ARRAY_TASK_ID"; exit 143' TERM
touch "$T/started-$SLURM_ARRAY_TASK_ID"
sleep 60 & wait $!
EOF
    id=$(sbatch --parsable --array=0-1 --output=/dev/null --export=ALL,T="$T" "$T/task.sh")
    # RUNNING in squeue comes before the script runs (a cancel then ends the task with 0:0): wait for the script.
    for ((i = 0; i < 1800; i++)); do
      [ -e "$T/started-0" ] && [ -e "$T/started-1" ] && break; sleep 0.1
    done
    scancel "${id}_1"
    wait_gone "${id}_1" 120
    scontrol show job "${id}_1" | grep -o 'JobState=[A-Z]*\|ExitCode=[0-9:]*' | tr '\n' ' '; echo
    squeue -h -j "${id}_0" -o 'sibling %T'
    cat "$T/term-1"
  )sh");
  ASSERT_EQ(cancel.exit_code, 0) << cancel.output;
  EXPECT_NE(cancel.output.find("JobState=CANCELLED ExitCode=143:0"), std::string::npos) << cancel.output;
  EXPECT_NE(cancel.output.find("sibling RUNNING"), std::string::npos) << cancel.output;
  EXPECT_NE(cancel.output.find("TERM in task 1"), std::string::npos) << cancel.output;

  // stop cancels what still runs (the sibling), stops the daemons, and is safe to run twice.
  auto stop = run_shell(kScript + " stop " + dir);
  ASSERT_EQ(stop.exit_code, 0) << stop.output;
  EXPECT_EQ(leftovers(dir), "");
  auto stop_again = run_shell(kScript + " stop " + dir);
  EXPECT_EQ(stop_again.exit_code, 0) << stop_again.output;
  auto status = run_shell(kScript + " status " + dir);
  EXPECT_NE(status.exit_code, 0) << status.output;
}

}  // namespace
