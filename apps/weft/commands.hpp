#pragma once
// The subcommands of the weft CLI. Each returns the process exit code (README.md, "Exit codes").
#include <optional>
#include <string>
#include <vector>

#include "weft/cache/frame_range.hpp"

namespace weft::app {

struct RunArgs {
  std::string scene;
  std::string output_dir;  ///< empty: the scene's output.dir
  std::string frames;      ///< "A:B" or empty
  int threads = 0;         ///< 0: all cores
  bool is_quiet = false;
  bool is_resume = false;    ///< continue from the output folder's checkpoint
  int checkpoint_every = 1;  ///< frames between checkpoints
  std::string command_line;  ///< as typed, for the cache's metadata
};

struct CcdArgs {
  std::vector<std::string> files;  ///< query CSVs
  std::string truth;               ///< truth JSON of the single 6-column file; empty: the dataset's layout
  std::string kind;                ///< "vf", "ee", or empty: from each path
  double min_distance = 0.0;       ///< m
  double tolerance = 1e-6;         ///< codomain tolerance of the inclusion test, m (collision::CcdSettings)
};

/// `weft diff A B`: arguments (README.md, "Commands")
struct DiffArgs {
  std::string a;         ///< reference cache
  std::string b;         ///< cache compared with it
  double tol_abs = 0.0;  ///< m
  double tol_rel = 0.0;  ///< per metre of A's bounding-box diagonal
  std::string frames;    ///< "A:B" or empty
};

/// `weft export CACHE --obj DIR`: arguments
struct ExportArgs {
  std::string cache;
  std::string dir;     ///< files go to <dir>/obj/, as a run's output.obj
  std::string frames;  ///< "A:B" or empty
};

struct StudyArgs {
  std::string scene;
  std::string output_dir;                   ///< empty: study/<scene stem>
  int jobs = 1;                             ///< runs at a time
  int levels = 3;                           ///< rungs of the ladder before the reference
  std::optional<cache::FrameRange> frames;  ///< frames the errors are measured over; empty: all
  bool is_prepare = false;                  ///< write the run scenes and study.json only
  std::string collect_dir;                  ///< non-empty: only collect the finished runs of this study folder
};

/// `weft wedge SCENE --set POINTER=V1,V2 ... -o DIR`
struct WedgeArgs {
  std::string scene;
  std::vector<std::string> sets;  ///< "POINTER=V1,V2,..."
  std::string output_dir;         ///< empty: wedge/<scene stem>
};

/// `weft farm submit WORK` (and `weft regress`, a local farm of a suite)
struct FarmSubmitArgs {
  std::string work;                  ///< wedge.json, study.json, a suite, or a scene with chunks
  std::string scheduler;             ///< "slurm" or "local"
  std::string output_dir;            ///< the farm folder; empty: the manifest's folder, or farm/<stem>
  int jobs = 0;                      ///< local: processes at a time (default 1); slurm: array throttle (0: none)
  int chunks = 0;                    ///< a scene in this many frame chunks
  std::string partition, time, mem;  ///< passed to sbatch
};

/// `weft farm status|resubmit|wait|task|collect DIR`
struct FarmDirArgs {
  std::string dir;
  bool is_failed = false;  ///< resubmit: the failed tasks (the only mode)
  double timeout = 600;    ///< wait: seconds
  std::string id;          ///< task: the task id
  int index = -1;          ///< task: the position in farm.json's tasks (a Slurm array index)
  FarmSubmitArgs submit;   ///< resubmit: scheduler options
};

int run_command(const RunArgs& args);
/// 0 written, 2 bad pointer, value or variant, 3 unreadable scene or unwritable folder
int wedge_command(const WedgeArgs& args);
/// 0 every scene within tolerance, 1 a run failed or a diff is over, 2 bad suite or scene, 3 missing golden cache
int regress_command(const FarmSubmitArgs& args);
/// submit: 0 submitted (slurm) or all done (local), 1 a task failed (local), 2 bad WORK, 3 sbatch or I/O error
int farm_submit_command(const FarmSubmitArgs& args);
/// 0 all done, 1 a task failed, 6 some still queued or running
int farm_status_command(const FarmDirArgs& args);
int farm_resubmit_command(const FarmDirArgs& args);
/// 0 all done, 1 a task failed, 124 timeout
int farm_wait_command(const FarmDirArgs& args);
int farm_task_command(const FarmDirArgs& args);
int farm_collect_command(const FarmDirArgs& args);
int study_command(const StudyArgs& args);
int check_command(const std::string& scene);
int ccd_command(const CcdArgs& args);
/// 0 within tolerance, 1 over, 2 incompatible caches or bad usage, 3 unreadable cache
int diff_command(const DiffArgs& args);
/// 0 written, 2 a frame not in the cache or bad usage, 3 unreadable cache or unwritable folder
int export_command(const ExportArgs& args);

}  // namespace weft::app
