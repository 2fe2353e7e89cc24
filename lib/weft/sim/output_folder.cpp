#include "weft/sim/output_folder.hpp"

#include <filesystem>
#include <limits>
#include <system_error>

#include "weft/cache/checkpoint.hpp"
#include "weft/cache/hdf5_layout.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/obj_writer.hpp"
#include "weft/cache/run_log.hpp"
#include "weft/core/error.hpp"

namespace weft::sim {
namespace {

namespace fs = std::filesystem;

// Removes `path` if it is there; whether it was.
bool remove_if_there(const std::string& path) {
  std::error_code ec;
  const bool is_removed = fs::remove(path, ec);
  if (ec) throw IoError("cannot remove '" + path + "' of an earlier run: " + ec.message());
  return is_removed;
}

// The last of `frames` (ascending) up to `frame`, or none.
int last_up_to(const std::vector<int>& frames, int frame) {
  int last = -1;
  bool is_found = false;
  for (int f : frames)
    if (f <= frame) last = f, is_found = true;
  return is_found ? last : std::numeric_limits<int>::min();
}

// IoError unless the frames `what` holds up to the checkpoint's `frame` end there. None is right only for a
// checkpoint before the first frame written (a --frames run killed before it, or chunks: the frames before this
// chunk may be another folder's).
void check_ends_at(const std::string& what, const std::vector<int>& frames, int frame, int first_frame,
                   const std::string& checkpoint) {
  const int last = last_up_to(frames, frame);
  if (last == frame || (last == std::numeric_limits<int>::min() && frame < first_frame)) return;
  throw IoError("checkpoint '" + checkpoint + "' is at frame " + std::to_string(frame) + " but " + what +
                (last == std::numeric_limits<int>::min() ? " holds no frame up to it"
                                                         : " ends at frame " + std::to_string(last)) +
                ": they are of different runs (a rerun without --resume killed early, by a weft that kept the old "
                "checkpoint), and resuming would finish a truncated shot; run without --resume to start afresh");
}

}  // namespace

std::string clear_earlier_outputs(const scene::Scene& scene, const RunOptions& options,
                                  const std::vector<std::string>& cloths) {
  const std::string& dir = options.output_dir;
  std::vector<std::string> removed;
  const std::string checkpoint = dir + "/" + cache::kCheckpointFileName;
  if (remove_if_there(checkpoint)) removed.push_back(cache::kCheckpointFileName);
  remove_if_there(checkpoint + ".tmp");
  for (const std::string name : {cache::kCacheFileName, cache::kRunLogFileName, cache::kFrameLogFileName})
    if (remove_if_there(dir + "/" + name)) removed.push_back(name);
  remove_if_there(dir + "/" + cache::kRunLogFileName + ".tmp");
  int obj_frames = 0;
  if (scene.output.obj && fs::is_directory(dir + "/obj"))
    for (const std::string& cloth : cloths)
      for (long long f = options.first_frame; f <= options.last_frame; ++f)
        obj_frames += remove_if_there(cache::obj_frame_path(dir, cloth, int(f)));
  if (obj_frames > 0) removed.push_back(std::to_string(obj_frames) + " OBJ frame" + (obj_frames > 1 ? "s" : ""));
  if (removed.empty()) return "";
  std::string list;
  for (size_t k = 0; k < removed.size(); ++k)
    list += (k == 0 ? "" : k + 1 == removed.size() ? " and " : ", ") + removed[k];
  return "starting afresh in '" + dir + "' (no --resume): removed the earlier run's " + list;
}

void check_outputs_end_at(const scene::Scene& scene, const RunOptions& options, int frame) {
  const std::string& dir = options.output_dir;
  const std::string checkpoint = dir + "/" + cache::kCheckpointFileName;
  if (scene.output.hdf5) {
    const std::string path = dir + "/" + cache::kCacheFileName;
    check_ends_at("cache '" + path + "'", cache::Hdf5Reader(path).frames(), frame, options.first_frame, checkpoint);
  }
  const std::string log = dir + "/" + cache::kRunLogFileName;
  std::vector<int> logged;
  for (const cache::FrameRecord& r : cache::read_logged_frames(log)) logged.push_back(r.frame);
  check_ends_at("run log '" + log + "'", logged, frame, options.first_frame, checkpoint);
}

}  // namespace weft::sim
