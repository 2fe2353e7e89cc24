// weft command line: parses arguments, calls into lib/, maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "parse_frame_range.hpp"
#include "weft/core/error.hpp"

int main(int argc, char** argv) {
  using weft::ExitCode;
  CLI::App app{"weft: batch cloth simulation for offline shots (Bridson et al. 2002, 2003)"};
  app.require_subcommand(0, 1);
  bool show_version = false;
  app.add_flag("--version", show_version, "print the version and exit");

  weft::app::RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "simulate a scene and write its caches");
  run_cmd->add_option("scene", run.scene, "scene JSON file")->required();
  run_cmd->add_option("-o,--output", run.output_dir, "output directory (overrides output.dir)");
  run_cmd->add_option("--frames", run.frames, "frames A:B to simulate up to and write");
  run_cmd->add_option("--threads", run.threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  run_cmd->add_flag("--quiet", run.is_quiet, "print errors only");
  run_cmd->add_flag("--resume", run.is_resume,
                    "continue from the output folder's checkpoint (from the start when there is none)");
  run_cmd->add_option("--checkpoint-every", run.checkpoint_every, "frames between checkpoints (default 1)")
      ->check(CLI::PositiveNumber);

  weft::app::StudyArgs study;
  CLI::App* study_cmd = app.add_subcommand("study", "error against run time over a ladder of accuracy settings");
  study_cmd->add_option("scene", study.scene, "scene JSON file (not with --collect)");
  study_cmd->add_option("-o,--output", study.output_dir, "study folder (default study/<scene stem>)");
  study_cmd->add_option("--jobs", study.jobs, "runs at a time (default 1)")->check(CLI::PositiveNumber);
  study_cmd->add_option("--levels", study.levels, "rungs before the reference (default 3)")->check(CLI::Range(1, 8));
  std::string study_frames;
  study_cmd->add_option("--frames", study_frames, "frames A:B to measure the errors over (default all)");
  study_cmd->add_flag("--prepare", study.is_prepare,
                      "write the run scenes and DIR/study.json only (for weft farm submit DIR/study.json)");
  study_cmd->add_option("--collect", study.collect_dir,
                        "collect a prepared study's finished runs in DIR: the table, study.csv and study.svg");

  weft::app::WedgeArgs wedge;
  CLI::App* wedge_cmd = app.add_subcommand("wedge", "write one scene per combination of values set in a scene");
  wedge_cmd->add_option("scene", wedge.scene, "scene JSON file")->required();
  wedge_cmd->add_option("--set", wedge.sets, "POINTER=V1,V2,...: a JSON pointer into the scene and its values")
      ->required();
  wedge_cmd->add_option("-o,--output", wedge.output_dir, "wedge folder (default wedge/<scene stem>)");

  weft::app::FarmSubmitArgs regress;
  regress.scheduler = "local";
  regress.jobs = 1;
  CLI::App* regress_cmd =
      app.add_subcommand("regress", "run a regression suite's scenes and diff them against their golden caches");
  regress_cmd->add_option("suite", regress.work, "suite JSON file")->required();
  regress_cmd->add_option("-o,--output", regress.output_dir, "farm folder of the runs (default regress/<suite stem>)");
  regress_cmd->add_option("--jobs", regress.jobs, "scenes at a time (default 1)")->check(CLI::PositiveNumber);

  CLI::App* farm_cmd = app.add_subcommand("farm", "wedges, studies, suites and chunked shots on Slurm or locally");
  farm_cmd->require_subcommand(1);
  weft::app::FarmSubmitArgs submit;
  CLI::App* submit_cmd = farm_cmd->add_subcommand("submit", "write DIR/farm.json and run it on a scheduler");
  submit_cmd->add_option("work", submit.work, "wedge.json, study.json, a suite, or a scene with --chunks")->required();
  submit_cmd->add_option("--scheduler", submit.scheduler, "slurm or local")->required();
  submit_cmd->add_option("-o,--output", submit.output_dir,
                         "farm folder (default: the manifest's folder; regress/<stem> or farm/<stem>)");
  submit_cmd->add_option("--jobs", submit.jobs, "local: tasks at a time (default 1); slurm: array tasks at a time")
      ->check(CLI::PositiveNumber);
  submit_cmd->add_option("--chunks", submit.chunks, "farm a scene as this many frame chunks")
      ->check(CLI::PositiveNumber);
  submit_cmd->add_option("--partition", submit.partition, "sbatch --partition");
  submit_cmd->add_option("--time", submit.time, "sbatch --time");
  submit_cmd->add_option("--mem", submit.mem, "sbatch --mem");
  weft::app::FarmDirArgs farm_dir;
  CLI::App* status_cmd = farm_cmd->add_subcommand("status", "the state of every task of a farm folder");
  status_cmd->add_option("dir", farm_dir.dir, "farm folder")->required();
  CLI::App* resubmit_cmd = farm_cmd->add_subcommand("resubmit", "rerun the failed tasks of a farm folder");
  resubmit_cmd->add_option("dir", farm_dir.dir, "farm folder")->required();
  resubmit_cmd->add_flag("--failed", farm_dir.is_failed, "the failed tasks (and a shot's chunks after them)");
  resubmit_cmd->add_option("--jobs", farm_dir.submit.jobs, "as for submit")->check(CLI::PositiveNumber);
  resubmit_cmd->add_option("--partition", farm_dir.submit.partition, "sbatch --partition");
  resubmit_cmd->add_option("--time", farm_dir.submit.time, "sbatch --time");
  resubmit_cmd->add_option("--mem", farm_dir.submit.mem, "sbatch --mem");
  CLI::App* wait_cmd = farm_cmd->add_subcommand("wait", "wait until every task of a farm folder has ended");
  wait_cmd->add_option("dir", farm_dir.dir, "farm folder")->required();
  wait_cmd->add_option("--timeout", farm_dir.timeout, "seconds (default 600); exit 124 when it runs out")
      ->check(CLI::NonNegativeNumber);
  CLI::App* task_cmd = farm_cmd->add_subcommand("task", "(internal) run one task of a farm folder");
  task_cmd->add_option("dir", farm_dir.dir, "farm folder")->required();
  task_cmd->add_option("id", farm_dir.id, "task id");
  task_cmd->add_option("--index", farm_dir.index, "position in farm.json's tasks (a Slurm array index)")
      ->check(CLI::NonNegativeNumber);
  task_cmd->group("");
  CLI::App* collect_cmd = farm_cmd->add_subcommand("collect", "(internal) write a farm folder's summary");
  collect_cmd->add_option("dir", farm_dir.dir, "farm folder")->required();
  collect_cmd->group("");

  std::string check_scene;
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scene and print its plan");
  check_cmd->add_option("scene", check_scene, "scene JSON file")->required();

  weft::app::CcdArgs ccd;
  CLI::App* ccd_cmd = app.add_subcommand("ccd", "run the continuous collision tests on benchmark queries");
  ccd_cmd->add_option("files", ccd.files, "query CSV files")->required();
  ccd_cmd->add_option("--truth", ccd.truth,
                      "ground truth JSON of a 6-column file (default ../mma_bool/<stem>_mma_bool.json)");
  ccd_cmd->add_option("--kind", ccd.kind, "vf or ee (default: from the path)")->check(CLI::IsMember({"vf", "ee"}));
  ccd_cmd->add_option("--min-distance", ccd.min_distance, "report pairs closer than this, m (default 0)")
      ->check(CLI::NonNegativeNumber);
  ccd_cmd->add_option("--tolerance", ccd.tolerance, "codomain tolerance, m (default 1e-6): smaller, fewer false alarms")
      ->check(CLI::PositiveNumber);

  weft::app::DiffArgs diff;
  CLI::App* diff_cmd = app.add_subcommand("diff", "compare the vertex positions of two caches frame by frame");
  diff_cmd->add_option("a", diff.a, "reference cache (.h5)")->required();
  diff_cmd->add_option("b", diff.b, "cache to compare with it (.h5)")->required();
  diff_cmd->add_option("--tol-abs", diff.tol_abs, "allowed max deviation, m (default 0)");
  diff_cmd->add_option("--tol-rel", diff.tol_rel,
                       "allowed max deviation per metre of A's bounding-box diagonal (default 0)");
  diff_cmd->add_option("--frames", diff.frames, "compare frames A:B only (each in both caches)");

  weft::app::ExportArgs export_args;
  CLI::App* export_cmd = app.add_subcommand("export", "write a cache's frames as an OBJ sequence");
  export_cmd->add_option("cache", export_args.cache, "cache (.h5)")->required();
  export_cmd->add_option("--obj", export_args.dir, "output directory: writes DIR/obj/<cloth>.<frame>.obj")->required();
  export_cmd->add_option("--frames", export_args.frames, "export frames A:B only");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes start at 100; weft documents 2 for usage errors (0 for --help).
    app.exit(e);
    return e.get_exit_code() == 0 ? 0 : int(ExitCode::kBadInput);
  }
  if (show_version) {
    std::cout << "weft " << WEFT_VERSION << "\n";
    return 0;
  }
  for (int i = 0; i < argc; ++i) run.command_line += (i ? " " : "") + std::string(argv[i]);
  if (*run_cmd) return weft::app::run_command(run);
  if (*check_cmd) return weft::app::check_command(check_scene);
  if (*wedge_cmd) return weft::app::wedge_command(wedge);
  if (*regress_cmd) return weft::app::regress_command(regress);
  if (*farm_cmd) {
    if (*submit_cmd) return weft::app::farm_submit_command(submit);
    if (*status_cmd) return weft::app::farm_status_command(farm_dir);
    if (*resubmit_cmd) return weft::app::farm_resubmit_command(farm_dir);
    if (*wait_cmd) return weft::app::farm_wait_command(farm_dir);
    if (*collect_cmd) return weft::app::farm_collect_command(farm_dir);
    if (farm_dir.id.empty() == (farm_dir.index < 0)) {
      std::cerr << "weft: error: farm task: give a task id or --index N\n";
      return int(ExitCode::kBadInput);
    }
    return weft::app::farm_task_command(farm_dir);
  }
  if (*study_cmd) {
    if (study.scene.empty() == study.collect_dir.empty()) {
      std::cerr << "weft: error: study: give a scene, or --collect DIR\n";
      return int(ExitCode::kBadInput);
    }
    if (!study_frames.empty()) {
      try {
        study.frames = weft::app::parse_frame_range(study_frames);
      } catch (const weft::InputError& e) {
        std::cerr << "weft: error: " << e.what() << "\n";
        return int(ExitCode::kBadInput);
      }
    }
    return weft::app::study_command(study);
  }
  if (*ccd_cmd) return weft::app::ccd_command(ccd);
  if (*diff_cmd) return weft::app::diff_command(diff);
  if (*export_cmd) return weft::app::export_command(export_args);
  std::cerr << app.help();
  return int(ExitCode::kBadInput);
}
