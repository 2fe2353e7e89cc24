#pragma once
// <dir>/run.json: per-frame statistics and run totals, rewritten atomically after every frame.
//
//   {"frames": [{"frame": 1, "time": 0.0, "wall_seconds": 0.8, "substeps": 10, "min_obstacle_distance": 0.002,
//                "penetrating_vertices": 0, "max_strain": 0.03, ...extra...}, ...],
//    "totals": {"wall_seconds": 0.8, "substeps": 10, "exit_code": 0}}
//
// Until finish(), `totals` holds the running sums of the frames and "exit_code": null. A double that is not finite
// (min_obstacle_distance is NaN when the scene has no obstacle) is written as null.
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace weft::cache {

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

/// Totals of a finished run.
struct RunTotals {
  double wall_seconds = 0.0;  ///< wall-clock time of the whole run, s
  long long substeps = 0;     ///< time steps taken in the whole run
  int exit_code = 0;          ///< the process's exit code
};

/// Keeps the run's records and rewrites `path` (via `path + ".tmp"` and a rename) on every change.
class RunLog {
 public:
  /// A log that writes to `path`; nothing is written until the first add_frame or finish.
  explicit RunLog(std::string path);
  /// The log of a resumed run: the frames of the existing `path` up to `last_frame`. IoError naming the path when it
  /// cannot be read or parsed.
  static RunLog resume(std::string path, int last_frame);
  /// Appends a frame's record, then rewrites the file; IoError naming the path on failure.
  void add_frame(const FrameRecord& r);
  /// Records the run's totals, then rewrites the file; IoError naming the path on failure.
  void finish(const RunTotals& totals);
  /// the frames added so far
  const std::vector<FrameRecord>& frames() const;
  /// the file's content as it is written now
  nlohmann::ordered_json to_json() const;

 private:
  void write() const;

  std::string path_;
  std::vector<FrameRecord> frames_;
  double wall_seconds_sum_ = 0.0;
  long long substeps_sum_ = 0;
  bool is_finished_ = false;
  RunTotals totals_;
};

}  // namespace weft::cache
