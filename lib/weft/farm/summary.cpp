#include "weft/farm/summary.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "weft/cache/cache_diff.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/core/error.hpp"

namespace weft::farm {
namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string format(const char* spec, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, x);
  return buf;
}

std::string value_cell(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// Frames and substeps of a run folder's run.json ("-" when there is none).
std::pair<std::string, std::string> run_log_cells(const std::string& output) {
  std::ifstream f(output + "/run.json");
  const nlohmann::json log = nlohmann::json::parse(f, nullptr, false);
  if (log.is_discarded() || !log.is_object()) return {"-", "-"};
  const std::size_t frames = log.contains("frames") ? log["frames"].size() : 0;
  long long substeps = 0;
  if (log.contains("totals")) substeps = log["totals"].value("substeps", 0LL);
  return {std::to_string(frames), std::to_string(substeps)};
}

}  // namespace

std::string to_csv(const Table& table) {
  std::string text;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t k = 0; k < cells.size(); ++k) text += (k ? "," : "") + csv_cell(cells[k]);
    text += "\n";
  };
  line(table.header);
  for (const auto& row : table.rows) line(row);
  return text;
}

std::string to_text(const Table& table) {
  std::vector<std::size_t> width(table.header.size(), 0);
  const auto measure = [&](const std::vector<std::string>& cells) {
    for (std::size_t k = 0; k < cells.size() && k < width.size(); ++k) width[k] = std::max(width[k], cells[k].size());
  };
  measure(table.header);
  for (const auto& row : table.rows) measure(row);
  std::string text;
  const auto line = [&](const std::vector<std::string>& cells) {
    std::string l;
    for (std::size_t k = 0; k < cells.size(); ++k)
      l += (k ? "  " : "") + cells[k] + (k + 1 < cells.size() ? std::string(width[k] - cells[k].size(), ' ') : "");
    text += l + "\n";
  };
  line(table.header);
  for (const auto& row : table.rows) line(row);
  return text;
}

Summary summarize(const Job& job, const std::vector<TaskStatus>& statuses) {
  Summary s;
  Table& t = s.table;
  t.header = {"task", "state", "exit_code", "wall_s"};
  std::vector<std::string> pointers;
  if (job.kind == Kind::kWedge && !job.tasks.empty() && job.tasks.front().info.contains("values"))
    for (const auto& item : job.tasks.front().info["values"].items()) pointers.push_back(item.key());
  t.header.insert(t.header.end(), pointers.begin(), pointers.end());
  if (job.kind == Kind::kSuite) t.header.insert(t.header.end(), {"verdict", "max_dev_m", "allowed_m", "frames_over"});
  if (job.kind == Kind::kShot) t.header.push_back("chunk_frames");
  t.header.insert(t.header.end(), {"frames", "substeps", "host", "log"});
  for (std::size_t k = 0; k < job.tasks.size(); ++k) {
    const Task& task = job.tasks[k];
    const TaskStatus& st = statuses[k];
    (st.state == State::kDone ? s.done : st.state == State::kFailed ? s.failed : s.pending) += 1;
    std::vector<std::string> row = {task.id, state_name(st.state),
                                    st.exit_code < 0 ? "-" : std::to_string(st.exit_code),
                                    format("%.2f", st.wall_seconds)};
    for (const std::string& p : pointers)
      row.push_back(task.info["values"].contains(p) ? value_cell(task.info["values"][p]) : "-");
    if (job.kind == Kind::kSuite) {
      std::string verdict = st.state == State::kDone ? "pass" : "FAIL", max = "-", allowed = "-", over = "-";
      try {
        cache::DiffOptions options;
        options.tol_abs = task.info.value("tol_abs", 0.0);
        options.tol_rel = task.info.value("tol_rel", 0.0);
        if (task.info.contains("frames"))
          options.frames = cache::FrameRange{task.info["frames"][0].get<int>(), task.info["frames"][1].get<int>()};
        const cache::CacheDiff d =
            cache::diff_caches(task.info.value("golden", ""), task.output + "/cache.h5", options);
        // The worst frame's deviation and what that frame allowed (the first frame's when none deviates).
        const int k = d.worst >= 0 ? d.worst : 0;
        const double worst = d.worst >= 0 ? d.frames[k].max_deviation : 0.0;
        const double room = d.frames.empty() ? 0.0 : d.frames[k].allowed;
        max = format("%.3e", worst);
        allowed = format("%.3e", room);
        over = std::to_string(d.over_count);
      } catch (const std::exception&) {
        // No comparable cache (the run failed before writing one): the verdict and the log say why.
      }
      row.insert(row.end(), {verdict, max, allowed, over});
    }
    if (job.kind == Kind::kShot)
      row.push_back(std::to_string(task.info["frames"][0].get<int>()) + ":" +
                    std::to_string(task.info["frames"][1].get<int>()));
    const auto [frames, substeps] = run_log_cells(task.output);
    row.insert(row.end(), {frames, substeps, st.host.empty() ? "-" : st.host, st.log});
    t.rows.push_back(row);
  }
  if (job.kind == Kind::kShot) {
    const std::string path = job.collect.info.value("shot", "");
    const int first = job.collect.info["frames"][0].get<int>(), last = job.collect.info["frames"][1].get<int>();
    try {
      const cache::Hdf5Reader reader(path);
      std::vector<int> expected;
      for (int f = first; f <= last; ++f) expected.push_back(f);
      s.is_complete = reader.frames() == expected;
      s.notes.push_back("shot cache " + path + ": frames " + cache::describe_frames(reader.frames()) +
                        (s.is_complete ? ", complete" : ", expected " + cache::describe_frames(expected)));
    } catch (const std::exception& e) {
      s.is_complete = false;
      s.notes.push_back("shot cache " + path + ": " + e.what());
    }
  }
  s.notes.push_back(std::to_string(s.done) + " of " + std::to_string(job.tasks.size()) + " tasks done, " +
                    std::to_string(s.failed) + " failed" +
                    (s.pending > 0 ? ", " + std::to_string(s.pending) + " queued or running" : ""));
  return s;
}

}  // namespace weft::farm
