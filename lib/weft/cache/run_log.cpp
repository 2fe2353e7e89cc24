#include "weft/cache/run_log.hpp"

#include <cmath>
#include <fstream>
#include <limits>

#include "weft/cache/atomic_file.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {

namespace {

nlohmann::ordered_json number_or_null(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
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

RunLog::RunLog(std::string path) : path_(std::move(path)) {}

RunLog RunLog::resume(std::string path, int last_frame) {
  RunLog log(path);
  std::ifstream file(path);
  nlohmann::ordered_json old;
  try {
    if (!file) throw std::runtime_error("no such file");
    old = nlohmann::ordered_json::parse(file);
    for (const auto& f : old.at("frames")) {
      FrameRecord r;
      const auto number = [](const nlohmann::ordered_json& v) {
        return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
      };
      r.frame = f.at("frame").get<int>();
      if (r.frame > last_frame) break;
      r.time = number(f.at("time"));
      r.wall_seconds = number(f.at("wall_seconds"));
      r.substeps = f.at("substeps").get<int>();
      r.min_obstacle_distance = number(f.at("min_obstacle_distance"));
      r.penetrating_vertices = f.at("penetrating_vertices").get<int>();
      r.max_strain = number(f.at("max_strain"));
      for (const auto& [key, value] : f.items())
        if (!frame_json(FrameRecord{}).contains(key)) r.extra[key] = value;
      log.frames_.push_back(r);
      log.wall_seconds_sum_ += r.wall_seconds;
      log.substeps_sum_ += r.substeps;
    }
  } catch (const std::exception& e) {
    throw IoError("cannot resume the run log '" + path + "': " + e.what());
  }
  return log;
}

void RunLog::add_frame(const FrameRecord& r) {
  WEFT_CHECK(!is_finished_);
  frames_.push_back(r);
  wall_seconds_sum_ += r.wall_seconds;
  substeps_sum_ += r.substeps;
  write();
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

void RunLog::write() const { detail::write_file_atomically(path_, to_json().dump(2) + "\n"); }

}  // namespace weft::cache
