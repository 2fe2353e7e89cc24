#include "weft/farm/build_job.hpp"

#include <cstdio>
#include <filesystem>

#include "weft/core/error.hpp"

namespace weft::farm {
namespace {

namespace fs = std::filesystem;

Job base_job(Kind kind, const JobPlace& place) {
  Job job;
  job.kind = kind;
  job.dir = place.dir;
  job.weft = place.weft;
  job.work = place.work;
  job.collect.id = kCollectId;
  job.collect.cwd = place.dir;
  job.collect.output = place.dir;
  job.collect.steps = {{place.weft, "farm", "collect", place.dir}};
  return job;
}

Task run_task(const JobPlace& place, const std::string& id, const std::string& scene, const std::string& output) {
  Task t;
  t.id = id;
  t.cwd = place.dir;
  t.output = output;
  t.steps = {{place.weft, "run", scene, "-o", output, "--resume"}};
  return t;
}

}  // namespace

std::string exact_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

Job wedge_job(const WedgeManifest& wedge, const JobPlace& place) {
  Job job = base_job(Kind::kWedge, place);
  for (const WedgeManifest::Variant& v : wedge.variants) {
    Task t = run_task(place, v.name, v.scene, place.dir + "/runs/" + v.name);
    t.info = {{"values", v.values}};
    job.tasks.push_back(t);
  }
  return job;
}

Job study_job(const nlohmann::json& j, const JobPlace& place) {
  Job job = base_job(Kind::kStudy, place);
  const fs::path base = fs::absolute(place.work).parent_path();
  try {
    for (const auto& run : j.at("runs")) {
      const auto path = [&](const std::string& key) {
        const fs::path p = run.at(key).get<std::string>();
        return (p.is_absolute() ? p : base / p).lexically_normal().string();
      };
      job.tasks.push_back(
          run_task(place, sanitize_id(run.at("name").get<std::string>()), path("scene"), path("output")));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(place.work + ": not a study manifest (" + std::string(e.what()) + ")");
  }
  job.collect.info = {{"study", base.string()}};
  return job;
}

Job suite_job(const Suite& suite, const JobPlace& place) {
  Job job = base_job(Kind::kSuite, place);
  for (const SuiteEntry& e : suite.entries) {
    const std::string output = place.dir + "/runs/" + e.name;
    Task t = run_task(place, e.name, e.scene, output);
    std::vector<std::string> diff = {place.weft,  "diff",
                                     e.golden,    output + "/cache.h5",
                                     "--tol-abs", exact_number(e.tol_abs),
                                     "--tol-rel", exact_number(e.tol_rel)};
    if (e.frames) {
      const std::string frames = std::to_string(e.frames->first) + ":" + std::to_string(e.frames->last);
      t.steps[0].insert(t.steps[0].end(), {"--frames", frames});
      diff.insert(diff.end(), {"--frames", frames});
    }
    t.steps.push_back(diff);
    t.info = {{"scene", e.scene}, {"golden", e.golden}, {"tol_abs", e.tol_abs}, {"tol_rel", e.tol_rel}};
    if (e.frames) t.info["frames"] = {e.frames->first, e.frames->last};
    job.tasks.push_back(t);
  }
  return job;
}

Job shot_job(const std::string& scene, int first, int last, int chunks, const JobPlace& place) {
  Job job = base_job(Kind::kShot, place);
  const auto ranges = frame_chunks(first, last, chunks);
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    Task t = run_task(place, "chunk_" + std::to_string(k + 1), scene, place.dir + "/shot");
    const std::string frames = std::to_string(ranges[k].first) + ":" + std::to_string(ranges[k].second);
    t.steps[0].insert(t.steps[0].end(), {"--frames", frames});
    if (k > 0) t.depends_on = {job.tasks.back().id};
    t.info = {{"frames", {ranges[k].first, ranges[k].second}}};
    job.tasks.push_back(t);
  }
  job.collect.info = {{"shot", place.dir + "/shot/cache.h5"}, {"frames", {first, last}}};
  return job;
}

}  // namespace weft::farm
