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
  double tolerance = 1e-6;         ///< codomain tolerance of the inclusion test, m (collide::CcdSettings)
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
};

int run_command(const RunArgs& args);
int study_command(const StudyArgs& args);
int check_command(const std::string& scene);
int ccd_command(const CcdArgs& args);
/// 0 within tolerance, 1 over, 2 incompatible caches or bad usage, 3 unreadable cache
int diff_command(const DiffArgs& args);
/// 0 written, 2 a frame not in the cache or bad usage, 3 unreadable cache or unwritable folder
int export_command(const ExportArgs& args);

}  // namespace weft::app
