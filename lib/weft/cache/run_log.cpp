#include "weft/cache/run_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "weft/core/atomic_file.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {

namespace {

nlohmann::ordered_json number_or_null(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

// A frame's record from its entry (run.json's or a line's); throws nlohmann's errors on a missing or mistyped field.
FrameRecord record_of(const nlohmann::ordered_json& f) {
  const auto number = [](const nlohmann::ordered_json& v) {
    return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
  };
  FrameRecord r;
  r.frame = f.at("frame").get<int>();
  r.time = number(f.at("time"));
  r.wall_seconds = number(f.at("wall_seconds"));
  r.substeps = f.at("substeps").get<int>();
  r.min_obstacle_distance = number(f.at("min_obstacle_distance"));
  r.penetrating_vertices = f.at("penetrating_vertices").get<int>();
  r.max_strain = number(f.at("max_strain"));
  const nlohmann::ordered_json standard = frame_json(FrameRecord{});
  for (const auto& [key, value] : f.items())
    if (!standard.contains(key)) r.extra[key] = value;
  return r;
}

std::string file_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream s;
  s << file.rdbuf();
  return s.str();
}

// The lines file's frames. Every line ends with '\n', written in one go: an unterminated last line that does not
// parse is what a killed or disk-full run leaves, and is skipped; any other bad line is damage.
std::vector<FrameRecord> read_lines(const std::string& path) {
  const std::string text = file_text(path);
  std::vector<FrameRecord> frames;
  std::size_t at = 0;
  for (int line = 1; at < text.size(); ++line) {
    const std::size_t end = text.find('\n', at);
    const bool is_terminated = end != std::string::npos;
    const std::string entry = text.substr(at, is_terminated ? end - at : std::string::npos);
    at = is_terminated ? end + 1 : text.size();
    try {
      frames.push_back(record_of(nlohmann::ordered_json::parse(entry)));
    } catch (const std::exception& e) {
      if (!is_terminated) break;
      throw IoError("run log '" + path + "' is damaged at line " + std::to_string(line) + ": " + e.what());
    }
  }
  return frames;
}

std::vector<FrameRecord> read_run_json(const std::string& path) {
  std::vector<FrameRecord> frames;
  try {
    const nlohmann::ordered_json log = nlohmann::ordered_json::parse(file_text(path));
    for (const auto& f : log.at("frames")) frames.push_back(record_of(f));
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw IoError("run log '" + path + "' is damaged: " + e.what());
  }
  return frames;
}

}  // namespace

nlohmann::ordered_json frame_json(const FrameRecord& r) {
  nlohmann::ordered_json entry = {
      {"frame", r.frame},
      {"time", number_or_null(r.time)},
      {"wall_seconds", number_or_null(r.wall_seconds)},
      {"substeps", r.substeps},
      {"min_obstacle_distance", number_or_null(r.min_obstacle_distance)},
      {"penetrating_vertices", r.penetrating_vertices},
      {"max_strain", number_or_null(r.max_strain)},
  };
  WEFT_CHECK(r.extra.is_object());
  for (const auto& [key, value] : r.extra.items()) {
    WEFT_CHECK(!entry.contains(key));  // extra fields add to the record, never replace a standard one
    entry[key] = value;
  }
  return entry;
}

std::string frame_log_path(const std::string& run_json_path) {
  const std::string suffix = ".json";
  const bool has_suffix = run_json_path.size() >= suffix.size() &&
                          run_json_path.compare(run_json_path.size() - suffix.size(), suffix.size(), suffix) == 0;
  return (has_suffix ? run_json_path.substr(0, run_json_path.size() - suffix.size()) : run_json_path) + ".frames.jsonl";
}

std::vector<FrameRecord> read_logged_frames(const std::string& run_json_path) {
  const std::string lines = frame_log_path(run_json_path);
  if (std::filesystem::exists(lines)) return read_lines(lines);
  return read_run_json(run_json_path);
}

RunLog::RunLog(std::string path) : path_(std::move(path)), lines_path_(frame_log_path(path_)) { open_lines("wbe"); }

RunLog RunLog::resume(std::string path, int last_frame) {
  std::vector<FrameRecord> frames;
  try {
    frames = read_logged_frames(path);
  } catch (const IoError& e) {
    throw IoError(std::string("cannot resume the run log: ") + e.what());
  }
  const auto past =
      std::find_if(frames.begin(), frames.end(), [&](const FrameRecord& r) { return r.frame > last_frame; });
  frames.erase(past, frames.end());
  return RunLog(std::move(path), std::move(frames));
}

RunLog::RunLog(std::string path, std::vector<FrameRecord> kept)
    : path_(std::move(path)), lines_path_(frame_log_path(path_)), frames_(std::move(kept)) {
  // Once per resumed run, O(frames): both files hold exactly the frames kept, a torn line of the killed run dropped.
  std::string text;
  for (const FrameRecord& r : frames_) {
    text += frame_json(r).dump() + "\n";
    wall_seconds_sum_ += r.wall_seconds;
    substeps_sum_ += r.substeps;
  }
  write_file_atomically(lines_path_, text);
  open_lines("abe");
  write();
}

void RunLog::open_lines(const char* mode) {
  lines_.reset(std::fopen(lines_path_.c_str(), mode));
  if (!lines_) throw IoError("cannot write '" + lines_path_ + "': " + std::strerror(errno));
}

void RunLog::append_line(const FrameRecord& r) {
  // One fwrite and one flush: a line reaches the file in one write(2), so a kill leaves whole lines (and, on a full
  // disk, at most a torn last one).
  const std::string line = frame_json(r).dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), lines_.get()) != line.size() || std::fflush(lines_.get()) != 0)
    throw IoError("cannot write '" + lines_path_ + "': " + std::strerror(errno));
}

void RunLog::add_frame(const FrameRecord& r) {
  WEFT_CHECK(!is_finished_);
  append_line(r);
  frames_.push_back(r);
  wall_seconds_sum_ += r.wall_seconds;
  substeps_sum_ += r.substeps;
  // A rewrite costs O(frames); spacing them by a sixteenth of the frames makes it O(1) per frame on average.
  if (!is_written_ || frames_.size() >= written_frames_ + std::max<std::size_t>(1, written_frames_ / 16)) write();
}

void RunLog::finish(const RunTotals& totals) {
  totals_ = totals;
  is_finished_ = true;
  write();
}

const std::vector<FrameRecord>& RunLog::frames() const { return frames_; }

nlohmann::ordered_json RunLog::to_json() const {
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const FrameRecord& r : frames_) frames.push_back(frame_json(r));
  nlohmann::ordered_json totals;
  if (is_finished_) {
    totals = {{"wall_seconds", number_or_null(totals_.wall_seconds)},
              {"substeps", totals_.substeps},
              {"exit_code", totals_.exit_code}};
  } else {
    totals = {{"wall_seconds", number_or_null(wall_seconds_sum_)}, {"substeps", substeps_sum_}, {"exit_code", nullptr}};
  }
  return {{"frames", std::move(frames)}, {"totals", std::move(totals)}};
}

void RunLog::write() {
  write_file_atomically(path_, to_json().dump(2) + "\n");
  written_frames_ = frames_.size();
  is_written_ = true;
}

}  // namespace weft::cache
