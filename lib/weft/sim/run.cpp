#include "weft/sim/run.hpp"

#include <chrono>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "weft/cache/checkpoint.hpp"
#include "weft/cache/ensure_directory.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/hdf5_writer.hpp"
#include "weft/cache/obj_writer.hpp"
#include "weft/cache/output_lock.hpp"
#include "weft/sim/checkpoint_state.hpp"
#include "weft/sim/frame_quality.hpp"
#include "weft/sim/output_folder.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<cache::ClothTopology> topologies_of(const model::ClothSystem& s) {
  std::vector<cache::ClothTopology> out;
  for (const model::ClothRange& c : s.cloths) {
    cache::ClothTopology topo{c.name, c.vertex_count, {}};
    for (int t = 0; t < c.triangle_count; ++t) {
      Tri tri = s.triangles[c.first_triangle + t];
      for (int& v : tri) v -= c.first_vertex;
      topo.triangles.push_back(tri);
    }
    out.push_back(std::move(topo));
  }
  return out;
}

// The frame's statistics as cache columns: every number of its run.json entry (a scene writes the same ones every
// frame), in the entry's order; null (no obstacle, non-finite) as NaN.
std::vector<std::pair<std::string, double>> stat_columns(const cache::FrameRecord& r) {
  std::vector<std::pair<std::string, double>> out;
  const nlohmann::ordered_json entry = cache::frame_json(r);
  for (const auto& [key, value] : entry.items())
    if (key != "frame" && key != "time" && (value.is_number() || value.is_null()))
      out.emplace_back(key, value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>());
  return out;
}

// Writes one frame of every cloth to the outputs the scene asks for.
class FrameWriter {
 public:
  // A new cache, or with `keep` >= 0 the existing one, cut back to its first `keep` frames.
  FrameWriter(const scene::Scene& scene, const World& world, const std::string& dir, const cache::CacheMetadata& meta,
              int keep, const std::function<void(const std::string&, int)>& fault)
      : scene_(scene), dir_(dir), topologies_(topologies_of(world.system())) {
    cache::ensure_directory(dir);
    if (scene.output.obj) cache::ensure_directory(dir + "/obj");
    if (!scene.output.hdf5) return;
    const std::string path = dir + "/" + cache::kCacheFileName;
    if (keep >= 0) {
      hdf5_.emplace(cache::Hdf5Writer::reopen(path, topologies_, keep));
    } else {
      hdf5_.emplace(path, topologies_, scene.frames.fps, meta);
    }
    if (fault) hdf5_->set_before_commit([fault](int frame) { fault("cache-write", frame); });
  }

  void write(const cache::FrameRecord& r, const World& world) {
    const model::ClothSystem& s = world.system();
    std::vector<Vec3s> per_cloth;
    for (const model::ClothRange& c : s.cloths)
      per_cloth.emplace_back(world.state().x.begin() + c.first_vertex,
                             world.state().x.begin() + c.first_vertex + c.vertex_count);
    if (hdf5_) {
      std::vector<const Vec3s*> views;
      for (const Vec3s& p : per_cloth) views.push_back(&p);
      hdf5_->write_stats(stat_columns(r));
      hdf5_->write_frame(r.frame, r.time, views);
    }
    if (scene_.output.obj)
      for (size_t c = 0; c < per_cloth.size(); ++c)
        cache::write_obj(cache::obj_frame_path(dir_, topologies_[c].name, r.frame), per_cloth[c],
                         topologies_[c].triangles);
  }

  void close() {
    if (hdf5_) hdf5_->close();
  }

  /// whether the resumed cache had to be copied (a killed run left it open)
  bool is_cache_rebuilt() const { return hdf5_ && hdf5_->is_rebuilt(); }

 private:
  const scene::Scene& scene_;
  std::string dir_;
  std::vector<cache::ClothTopology> topologies_;
  std::optional<cache::Hdf5Writer> hdf5_;
};

cache::FrameRecord record_of(int frame, double time, double wall, int substeps, const FrameQuality& q) {
  cache::FrameRecord r;
  r.frame = frame;
  r.time = time;
  r.wall_seconds = wall;
  r.substeps = substeps;
  r.min_obstacle_distance = q.min_obstacle_distance;
  r.penetrating_vertices = q.penetrating_vertices;
  r.max_strain = q.max_strain;
  return r;
}

// Distance-field work of the frame, only for scenes with mesh obstacles.
void add_field_stats(World& world, cache::FrameRecord& r) {
  const obstacle::FieldStats total = world.take_field_stats();
  if (!total.has_field) return;
  r.extra["sdf_builds"] = total.builds;
  r.extra["sdf_build_seconds"] = total.build_seconds;
  r.extra["sdf_voxels"] = total.voxels;
}

// The checkpoint to resume from, checked against this scene and run; none when there is none to resume.
std::optional<cache::Checkpoint> checkpoint_to_resume(const RunOptions& options, const std::string& path) {
  if (!options.is_resume || !std::filesystem::exists(path)) return std::nullopt;
  cache::Checkpoint c = cache::read_checkpoint(path);
  if (c.scene_hash != options.scene_hash)
    throw InputError("checkpoint '" + path + "' was written for another version of the scene or its assets (hash " +
                     c.scene_hash + ", now " + options.scene_hash + "); run without --resume to start afresh");
  if (c.weft_version != WEFT_VERSION)
    throw InputError("checkpoint '" + path + "' was written by weft " + c.weft_version + ", this is weft " +
                     WEFT_VERSION + "; a resumed run equals an uninterrupted one only with the same build");
  if (c.frame + 1 < options.first_frame)
    throw InputError("--frames starts at frame " + std::to_string(options.first_frame) + " but checkpoint '" + path +
                     "' is at frame " + std::to_string(c.frame) + ": run the frames up to " +
                     std::to_string(options.first_frame - 1) + " first");
  return c;
}

// How many frames of the existing cache a run resumed after `frame` keeps: those up to it.
int cache_frames_up_to(const std::string& path, int frame) {
  const cache::Hdf5Reader reader(path);
  int keep = 0;
  for (int f : reader.frames()) keep += f <= frame;
  return keep;
}

}  // namespace

RunResult run_scene(const scene::Scene& scene, const RunOptions& options, const FrameObserver& on_frame) {
  const Clock::time_point start = Clock::now();
  RunResult result;
  // Before any output is read or touched, and held until the run returns or throws.
  const cache::OutputLock lock(options.output_dir);
  if (options.notice && !lock.notice().empty()) options.notice(lock.notice());
  World world(scene);
  Stepper stepper(world);
  const std::string& dir = options.output_dir;
  const std::string checkpoint_path = dir + "/" + cache::kCheckpointFileName;
  const std::optional<cache::Checkpoint> resumed = checkpoint_to_resume(options, checkpoint_path);
  int from = scene.frames.start;  // the state is at this frame's end
  if (resumed) {
    check_outputs_end_at(scene, options, resumed->frame);
    restore_checkpoint(*resumed, world, stepper);
    from = resumed->frame;
    result.resumed_from = from;
  } else {
    std::vector<std::string> cloths;
    for (const model::ClothRange& c : world.system().cloths) cloths.push_back(c.name);
    const std::string removed = clear_earlier_outputs(scene, options, cloths);
    if (options.notice && !removed.empty()) options.notice(removed);
  }
  const std::string cache_path = dir + "/" + cache::kCacheFileName;
  const int keep = resumed && scene.output.hdf5 ? cache_frames_up_to(cache_path, from) : -1;
  FrameWriter writer(scene, world, dir, options.meta, keep, options.fault);
  cache::RunLog log = resumed ? cache::RunLog::resume(dir + "/run.json", from) : cache::RunLog(dir + "/run.json");
  result.last_complete_frame = resumed ? from : -1;
  result.is_cache_rebuilt = writer.is_cache_rebuilt();

  auto finish = [&](ExitCode code) {
    result.wall_seconds = seconds_since(start);
    log.finish({result.wall_seconds, result.substeps, int(code)});
  };
  auto emit = [&](int frame, double wall, const AdvanceReport& a) {
    const FrameQuality q = measure_frame(world);
    cache::FrameRecord r = record_of(frame, world.state().t, wall, a.substeps, q);
    r.extra["rejected_steps"] = a.rejections;
    r.extra["cg_iterations"] = a.cg_iterations;
    r.extra["factorizations"] = a.factorizations;
    nlohmann::ordered_json limits = nlohmann::ordered_json::object();
    for (int k = 0; k < kStepLimits; ++k) limits[step_limit_name(StepLimit(k))] = a.limited_by[k];
    r.extra["step_limits"] = limits;
    r.extra["strain_exceeded_steps"] = a.strain_exceeded_steps;
    r.extra["unresolved_contact_steps"] = a.unresolved_steps;
    add_field_stats(world, r);
    if (q.self_intersections >= 0) r.extra["self_intersections"] = q.self_intersections;
    if (!world.sticky_zones().empty()) {
      // Attachments broken so far, and those holding now (in their window, bound and not broken).
      r.extra["broken_attachments"] = world.sticky_zones().broken();
      r.extra["held_attachments"] = world.sticky_zones().held(world.state().t);
    }
    writer.write(r, world);
    log.add_frame(r);
    ++result.frames_written;
    result.last_complete_frame = frame;
    if (!passes_quality(q, scene.solver.strain_limit) && result.exit_code == ExitCode::kOk) {
      result.exit_code = ExitCode::kQualityCheckFailed;
      std::ostringstream m;
      m << "frame " << frame << ": " << q.penetrating_vertices << " penetrating vertices, max strain " << q.max_strain
        << " (limit " << scene.solver.strain_limit << ")";
      if (q.self_intersections > 0) m << ", " << q.self_intersections << " self-intersecting triangle pairs";
      result.quality_message = m.str();
    }
    if (on_frame) on_frame(r);
  };
  // After the frame's outputs, so that a checkpoint never runs ahead of the cache.
  auto checkpoint = [&](int frame) {
    const bool is_due = options.checkpoint_every > 0 && (frame - scene.frames.start) % options.checkpoint_every == 0;
    if (!is_due && frame != options.last_frame) return;
    if (options.fault) options.fault("before-checkpoint", frame);
    const cache::Checkpoint c = take_checkpoint(world, stepper, frame, options.scene_hash);
    if (options.fault) {
      cache::write_checkpoint(checkpoint_path + ".tmp", c);  // as write_checkpoint leaves it before its rename
      options.fault("checkpoint-write", frame);
    }
    cache::write_checkpoint(checkpoint_path, c);
  };

  try {
    if (!resumed && options.first_frame <= scene.frames.start) emit(scene.frames.start, 0.0, AdvanceReport{});
    for (int f = from + 1; f <= options.last_frame; ++f) {
      const Clock::time_point t0 = Clock::now();
      const AdvanceReport a = stepper.advance_to(scene.frames.time_of(f), f, options.stop);
      result.substeps += a.substeps;
      if (a.is_interrupted) {  // the unfinished frame is dropped; the outputs end at the last complete one
        writer.close();
        finish(ExitCode::kInterrupted);
        result.exit_code = ExitCode::kInterrupted;
        return result;
      }
      if (f >= options.first_frame) emit(f, seconds_since(t0), a);
      checkpoint(f);
    }
    writer.close();
  } catch (const SimulationError&) {
    finish(ExitCode::kSimulationFailed);
    throw;
  } catch (const IoError&) {
    try {
      finish(ExitCode::kIoError);
    } catch (const IoError&) {  // the log may be on the disk that failed; the first error is the one to report
    }
    throw;
  }
  finish(result.exit_code);
  return result;
}

}  // namespace weft::sim
