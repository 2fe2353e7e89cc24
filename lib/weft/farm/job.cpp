#include "weft/farm/job.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "weft/cache/ensure_directory.hpp"
#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"

namespace weft::farm {
namespace {

constexpr int kFormat = 1;

nlohmann::json task_json(const Task& t) {
  return {{"id", t.id},         {"steps", t.steps},           {"cwd", t.cwd},
          {"output", t.output}, {"depends_on", t.depends_on}, {"info", t.info}};
}

Task task_from(const nlohmann::json& j, const std::string& path, const std::string& where) {
  try {
    Task t;
    t.id = j.at("id").get<std::string>();
    t.steps = j.at("steps").get<std::vector<std::vector<std::string>>>();
    t.cwd = j.at("cwd").get<std::string>();
    t.output = j.at("output").get<std::string>();
    t.depends_on = j.at("depends_on").get<std::vector<std::string>>();
    t.info = j.value("info", nlohmann::json::object());
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + where + ": not a farm task (" + e.what() + ")");
  }
}

}  // namespace

std::string kind_name(Kind kind) {
  switch (kind) {
    case Kind::kWedge:
      return "wedge";
    case Kind::kStudy:
      return "study";
    case Kind::kSuite:
      return "suite";
    case Kind::kShot:
      return "shot";
  }
  return "?";
}

nlohmann::json to_json(const Job& job) {
  nlohmann::json tasks = nlohmann::json::array();
  for (const Task& t : job.tasks) tasks.push_back(task_json(t));
  return {{"format", kFormat}, {"kind", kind_name(job.kind)}, {"dir", job.dir}, {"weft", job.weft},
          {"work", job.work},  {"scheduler", job.scheduler},  {"tasks", tasks}, {"collect", task_json(job.collect)}};
}

Job job_from_json(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object() || j.value("format", 0) != kFormat)
    throw InputError(path + ": not a weft farm job (format " + std::to_string(kFormat) + ")");
  Job job;
  const std::string kind = j.value("kind", "");
  if (kind == "wedge") {
    job.kind = Kind::kWedge;
  } else if (kind == "study") {
    job.kind = Kind::kStudy;
  } else if (kind == "suite") {
    job.kind = Kind::kSuite;
  } else if (kind == "shot") {
    job.kind = Kind::kShot;
  } else {
    throw InputError(path + ": /kind: expected 'wedge', 'study', 'suite' or 'shot', got '" + kind + "'");
  }
  job.dir = j.value("dir", "");
  job.weft = j.value("weft", "");
  job.work = j.value("work", "");
  job.scheduler = j.value("scheduler", "local");
  if (!j.contains("tasks") || !j["tasks"].is_array()) throw InputError(path + ": /tasks: expected an array");
  for (std::size_t k = 0; k < j["tasks"].size(); ++k)
    job.tasks.push_back(task_from(j["tasks"][k], path, "/tasks/" + std::to_string(k)));
  if (!j.contains("collect")) throw InputError(path + ": /collect: missing");
  job.collect = task_from(j["collect"], path, "/collect");
  return job;
}

std::string job_path(const std::string& dir) { return dir + "/farm.json"; }

void write_job(const Job& job) {
  cache::ensure_directory(job.dir + "/tasks");
  write_file_atomically(job_path(job.dir), to_json(job).dump(2) + "\n");
}

Job read_job(const std::string& dir) {
  const std::string path = job_path(dir);
  std::ifstream f(path);
  if (!f) throw IoError("cannot read '" + path + "': " + std::strerror(errno) + " (is '" + dir + "' a farm folder?)");
  std::stringstream text;
  text << f.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded()) throw InputError(path + ": not valid JSON");
  return job_from_json(j, path);
}

const Task& find_task(const Job& job, const std::string& id) {
  if (id == job.collect.id) return job.collect;
  for (const Task& t : job.tasks)
    if (t.id == id) return t;
  std::string ids;
  for (const Task& t : job.tasks) ids += (ids.empty() ? "" : ", ") + t.id;
  throw InputError(job_path(job.dir) + ": no task '" + id + "' (tasks: " + ids + ", " + job.collect.id + ")");
}

std::string sanitize_id(const std::string& text) {
  std::string id = text;
  for (char& c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  return id;
}

std::vector<std::pair<int, int>> frame_chunks(int first, int last, int chunks) {
  const int n = last - first + 1;
  if (chunks < 1 || chunks > n)
    throw InputError("--chunks: expected 1 to " + std::to_string(n) + " (the shot's frames " + std::to_string(first) +
                     ":" + std::to_string(last) + "), got " + std::to_string(chunks));
  std::vector<std::pair<int, int>> ranges;
  int a = first;
  for (int k = 0; k < chunks; ++k) {
    const int length = n / chunks + (k < n % chunks ? 1 : 0);
    ranges.emplace_back(a, a + length - 1);
    a += length;
  }
  return ranges;
}

}  // namespace weft::farm
