#pragma once
// <dir>/run.json: per-frame statistics and run totals; <dir>/run.frames.jsonl: the same frame entries as they come,
// one JSON line each.
//
//   {"frames": [{"frame": 1, "time": 0.0, "wall_seconds": 0.8, "substeps": 10, "min_obstacle_distance": 0.002,
//                "penetrating_vertices": 0, "max_strain": 0.03, ...extra...}, ...],
//    "totals": {"wall_seconds": 0.8, "substeps": 10, "exit_code": 0}}
//
// Until finish(), `totals` holds the running sums of the frames and "exit_code": null. A double that is not finite
// (min_obstacle_distance is NaN when the scene has no obstacle) is written as null.
//
// Each frame appends one line to run.frames.jsonl (O(1) per frame). run.json is rewritten whole, atomically, at
// finish() and during the run only once the frames have grown by a sixteenth since its last write (every frame for
// the first 32): O(1) per frame amortized, for shots of any length, and at most 1/16 of the frames behind the lines.
// A killed run leaves a whole run.json of an earlier frame and a lines file whose last line may be torn: readers skip
// a torn last line, and a resumed run rebuilds both files from the lines.
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace weft::cache {

inline constexpr const char* kRunLogFileName = "run.json";
inline constexpr const char* kFrameLogFileName = "run.frames.jsonl";

/// Statistics of one output frame.
struct FrameRecord {
  int frame = 0;              ///< frame number
  double time = 0.0;          ///< simulated time, s
  double wall_seconds = 0.0;  ///< wall-clock time spent simulating this frame, s
  int substeps = 0;           ///< time steps taken within this frame
  /// smallest signed vertex-obstacle distance, m; NaN when the scene has no obstacle (written as null)
  double min_obstacle_distance = std::numeric_limits<double>::quiet_NaN();
  int penetrating_vertices = 0;  ///< vertices inside an obstacle at the end of the frame
  double max_strain = 0.0;       ///< largest relative edge stretch or compression
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();  ///< more fields, merged into the frame entry
};

/// A frame's entry as run.json writes it: the standard fields, then `extra`'s; non-finite doubles as null.
nlohmann::ordered_json frame_json(const FrameRecord& r);

/// The lines file beside a run log: `run_json_path` with its ".json" replaced by ".frames.jsonl".
std::string frame_log_path(const std::string& run_json_path);

/// The frames logged at `run_json_path`: its lines file's (a torn last line skipped) or, when there is none (a folder
/// written by an older weft), run.json's. IoError naming the file when neither exists or one is damaged.
std::vector<FrameRecord> read_logged_frames(const std::string& run_json_path);

/// Totals of a finished run.
struct RunTotals {
  double wall_seconds = 0.0;  ///< wall-clock time of the whole run, s
  long long substeps = 0;     ///< time steps taken in the whole run
  int exit_code = 0;          ///< the process's exit code
};

/// Keeps the run's records, appends each frame to the lines file and rewrites `path` (via `path + ".tmp"` and a
/// rename) when due.
class RunLog {
 public:
  /// A log that writes to `path`, with an empty lines file; run.json is written at the first add_frame or finish.
  explicit RunLog(std::string path);
  /// The log of a resumed run: the logged frames (read_logged_frames) up to `last_frame`; both files are rewritten
  /// with them. IoError naming the file when it cannot be read, parsed or written.
  static RunLog resume(std::string path, int last_frame);
  /// Appends a frame's record to the lines file, and rewrites run.json when due; IoError naming the path on failure.
  void add_frame(const FrameRecord& r);
  /// Records the run's totals, then rewrites run.json; IoError naming the path on failure.
  void finish(const RunTotals& totals);
  /// the frames added so far
  const std::vector<FrameRecord>& frames() const;
  /// run.json's content as it is written now
  nlohmann::ordered_json to_json() const;

 private:
  RunLog(std::string path, std::vector<FrameRecord> kept);
  void open_lines(const char* mode);
  void append_line(const FrameRecord& r);
  void write();

  std::string path_;
  std::string lines_path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> lines_{nullptr, &std::fclose};
  std::vector<FrameRecord> frames_;
  std::size_t written_frames_ = 0;  // frames in run.json as last written
  bool is_written_ = false;
  double wall_seconds_sum_ = 0.0;
  long long substeps_sum_ = 0;
  bool is_finished_ = false;
  RunTotals totals_;
};

}  // namespace weft::cache
