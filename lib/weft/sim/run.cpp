#include "weft/sim/run.hpp"

#include <chrono>
#include <memory>
#include <optional>
#include <sstream>

#include "weft/cache/ensure_directory.hpp"
#include "weft/cache/hdf5_writer.hpp"
#include "weft/cache/obj_writer.hpp"
#include "weft/sim/frame_quality.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Writes one frame of every cloth to the outputs the scene asks for.
class FrameWriter {
 public:
  FrameWriter(const scene::Scene& scene, const World& world, const std::string& dir) : scene_(scene), dir_(dir) {
    cache::ensure_directory(dir);
    const model::ClothSystem& s = world.system();
    if (scene.output.obj) cache::ensure_directory(dir + "/obj");
    for (const model::ClothRange& c : s.cloths) {
      cache::ClothTopology topo{c.name, c.vertex_count, {}};
      for (int t = 0; t < c.triangle_count; ++t) {
        Tri tri = s.triangles[c.first_triangle + t];
        for (int& v : tri) v -= c.first_vertex;
        topo.triangles.push_back(tri);
      }
      topologies_.push_back(std::move(topo));
    }
    if (scene.output.hdf5) hdf5_.emplace(dir + "/cache.h5", topologies_, scene.frames.fps);
  }

  void write(int frame, double time, const World& world) {
    const model::ClothSystem& s = world.system();
    std::vector<Vec3s> per_cloth;
    for (const model::ClothRange& c : s.cloths)
      per_cloth.emplace_back(world.state().x.begin() + c.first_vertex,
                             world.state().x.begin() + c.first_vertex + c.vertex_count);
    if (hdf5_) {
      std::vector<const Vec3s*> views;
      for (const Vec3s& p : per_cloth) views.push_back(&p);
      hdf5_->write_frame(frame, time, views);
    }
    if (scene_.output.obj)
      for (size_t c = 0; c < per_cloth.size(); ++c)
        cache::write_obj(cache::obj_frame_path(dir_, topologies_[c].name, frame), per_cloth[c],
                         topologies_[c].triangles);
  }

  void close() {
    if (hdf5_) hdf5_->close();
  }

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

}  // namespace

RunResult run_scene(const scene::Scene& scene, const RunOptions& options, const FrameObserver& on_frame) {
  const Clock::time_point start = Clock::now();
  RunResult result;
  World world(scene);
  Stepper stepper(world);
  FrameWriter writer(scene, world, options.output_dir);
  cache::RunLog log(options.output_dir + "/run.json");

  auto finish = [&](ExitCode code) {
    result.wall_seconds = seconds_since(start);
    log.finish({result.wall_seconds, result.substeps, int(code)});
  };
  auto emit = [&](int frame, double wall, const AdvanceReport& a) {
    const FrameQuality q = measure_frame(world);
    cache::FrameRecord r = record_of(frame, world.state().t, wall, a.substeps, q);
    r.extra["rejected_steps"] = a.rejections;
    r.extra["cg_iterations"] = a.cg_iterations;
    r.extra["strain_exceeded_steps"] = a.strain_exceeded_steps;
    r.extra["unresolved_contact_steps"] = a.unresolved_steps;
    add_field_stats(world, r);
    if (q.self_intersections >= 0) r.extra["self_intersections"] = q.self_intersections;
    if (!world.sticky_zones().empty()) {
      // Attachments broken so far, and those holding now (in their window, bound and not broken).
      r.extra["broken_attachments"] = world.sticky_zones().broken();
      r.extra["held_attachments"] = world.sticky_zones().held(world.state().t);
    }
    writer.write(frame, world.state().t, world);
    log.add_frame(r);
    ++result.frames_written;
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

  try {
    if (options.first_frame <= scene.frames.start) emit(scene.frames.start, 0.0, AdvanceReport{});
    for (int f = scene.frames.start + 1; f <= options.last_frame; ++f) {
      const Clock::time_point t0 = Clock::now();
      const AdvanceReport a = stepper.advance_to(scene.frames.time_of(f), f);
      result.substeps += a.substeps;
      if (f >= options.first_frame) emit(f, seconds_since(t0), a);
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
