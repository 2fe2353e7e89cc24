#include "weft/character/skinned_mesh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "weft/character/import_file.hpp"
#include "weft/character/weld.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::character {

namespace {

// Vertices per task: a vertex costs a few transforms, so smaller tasks would be dominated by scheduling.
constexpr int kVerticesPerTask = 512;

}  // namespace

SkinnedMesh SkinnedMesh::load(const std::string& path, const AnimationChoice& choice) {
  detail::Imported imported = detail::import_file(path, choice);
  if (imported.triangles.empty()) {
    throw InputError(imported.ignored_primitives > 0 ? "the file has no triangles, only points or lines"
                                                     : "the file has no triangles");
  }
  detail::Welded welded = detail::weld(imported.influences, imported.triangles);
  if (welded.triangles.empty()) {
    throw InputError("all " + std::to_string(imported.triangles.size()) +
                     " triangles are degenerate once vertices are welded");
  }
  SkinnedMesh mesh;
  mesh.rig_ = std::move(imported.rig);
  mesh.influence_begin_ = std::move(welded.influence_begin);
  mesh.influences_ = std::move(welded.influences);
  mesh.triangles_ = std::move(welded.triangles);
  mesh.source_to_welded_ = std::move(welded.source_to_welded);
  mesh.instances_ = std::move(imported.instances);
  mesh.animation_name_ = std::move(imported.animation_name);
  mesh.ticks_per_second_ = imported.ticks_per_second;
  mesh.duration_ticks_ = imported.duration_ticks;
  mesh.offset_ = choice.offset;
  mesh.speed_ = choice.speed;
  mesh.bone_count_ = imported.bone_count;
  mesh.dropped_triangles_ = welded.dropped_triangles;
  mesh.ignored_primitives_ = imported.ignored_primitives;
  return mesh;
}

Vec3s SkinnedMesh::bind_positions() const {
  Vec3s out;
  skin(rig_.rest_globals(), out);
  return out;
}

void SkinnedMesh::positions(double scene_time, Vec3s& out) const {
  WEFT_CHECK(std::isfinite(scene_time));
  // Held at both ends, not looped: before its start and after its end the character keeps that pose.
  const double ticks = std::clamp((offset_ + speed_ * scene_time) * ticks_per_second_, 0.0, duration_ticks_);
  skin(rig_.globals_at(ticks), out);
}

void SkinnedMesh::skin(const std::vector<Transform>& globals, Vec3s& out) const {
  // Linear blend skinning, x = sum_b w_b * G_b * O_b * x_bind (the assimp bone convention: aiBone::mOffsetMatrix
  // maps mesh space to bone space), with O_b * x_bind stored per influence. Each vertex is written by one task
  // and summed in a fixed order, so the result does not depend on the number of threads.
  out.resize(vertex_count());
  tbb::parallel_for(tbb::blocked_range<int>(0, vertex_count(), kVerticesPerTask),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int v = range.begin(); v < range.end(); ++v) {
                        Vec3 x = Vec3::Zero();
                        for (int i = influence_begin_[v]; i < influence_begin_[v + 1]; ++i) {
                          const Influence& influence = influences_[i];
                          x += influence.weight * (globals[influence.node] * influence.point);
                        }
                        out[v] = x;
                      }
                    });
}

}  // namespace weft::character
