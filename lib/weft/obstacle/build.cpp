#include "weft/obstacle/build.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "weft/core/error.hpp"
#include "weft/obstacle/analytic.hpp"
#include "weft/obstacle/deforming_obstacle.hpp"
#include "weft/obstacle/mesh_sdf.hpp"
#include "weft/obstacle/rigid_motion.hpp"
#include "weft/obstacle/sdf_obstacle.hpp"
#include "weft/scene/mesh_topology.hpp"

namespace weft::obstacle {
namespace {

// Where the scene leaves them out: the voxel is 1/256 of the mesh's bounding-box diagonal (7 mm for a 1.8 m
// figure) but at most 4 tau, so the band resolves the forecasting map; the band holds tau plus one step's travel
// (the stepper's displacement bound, which obstacles obey too) plus a voxel, and at least 3 voxels.
FieldSettings field_settings(const scene::Scene& scene, const scene::Obstacle& o) {
  double thickness = 0.0, shortest_edge = std::numeric_limits<double>::infinity();
  for (const scene::Cloth& c : scene.cloths) {
    thickness = std::max(thickness, c.material.thickness);
    for (const Tri& t : c.triangles)
      for (int k = 0; k < 3; ++k)
        shortest_edge = std::min(shortest_edge, (c.positions[t[k]] - c.positions[t[(k + 1) % 3]]).norm());
  }
  const double tau = o.tau ? *o.tau : 2.0 * thickness;
  const double travel =
      scene.solver.max_step_displacement > 0.0 ? scene.solver.max_step_displacement : 0.5 * shortest_edge;
  Box3 box;
  for (const Vec3& v : o.shape.vertices) box.extend(v);
  FieldSettings f;
  f.voxel_size = o.shape.voxel_size > 0.0 ? o.shape.voxel_size : std::min(box.diagonal().norm() / 256.0, 4.0 * tau);
  f.half_width =
      o.shape.half_width > 0.0 ? o.shape.half_width : std::max(3.0, std::ceil((tau + travel) / f.voxel_size) + 1.0);
  f.sample_interval = 1.0 / scene.frames.fps;
  return f;
}

// Local positions of a deforming mesh at time t, placed and moved rigidly.
MeshPositions deforming_positions(const scene::Scene& scene, const scene::Obstacle& o, RigidMotion motion) {
  const scene::Shape& shape = o.shape;
  if (shape.skin) {
    return [skin = shape.skin, scale = shape.scale, loops = shape.cap_loops, motion](double t, Vec3s& out) {
      skin->positions(t, out);
      scene::append_cap_vertices(loops, out);
      const Pose pose = motion.pose(t);
      for (Vec3& v : out) v = pose.apply(scale * v);
    };
  }
  // A sequence holds one mesh per frame; between frames the vertices move linearly.
  auto frames = std::make_shared<const std::vector<Vec3s>>(shape.sequence);  // the obstacle may outlive the scene
  return [sequence = std::move(frames), fps = scene.frames.fps, motion](double t, Vec3s& out) {
    const double u = std::clamp(t * fps, 0.0, double(sequence->size() - 1));
    const size_t i = std::min(size_t(u), sequence->size() - 1), j = std::min(i + 1, sequence->size() - 1);
    const double a = u - double(i);
    const Pose pose = motion.pose(t);
    out.resize((*sequence)[i].size());
    for (size_t v = 0; v < out.size(); ++v) out[v] = pose.apply((1.0 - a) * (*sequence)[i][v] + a * (*sequence)[j][v]);
  };
}

}  // namespace

Obstacles make_obstacles(const scene::Scene& scene) {
  Obstacles out;
  out.reserve(scene.obstacles.size());
  for (const scene::Obstacle& o : scene.obstacles) {
    // scene.hpp: the motion moves the body "about the placement's translation".
    RigidMotion motion(o.motion, o.placement, o.placement.translation);
    if (o.shape.kind != scene::Shape::Kind::kMesh) {
      out.push_back(std::make_unique<AnalyticObstacle>(o.name, o.shape, std::move(motion)));
      continue;
    }
    const FieldSettings f = field_settings(scene, o);
    try {
      if (o.shape.is_deforming()) {
        out.push_back(std::make_unique<DeformingObstacle>(o.name, o.shape.triangles,
                                                          deforming_positions(scene, o, std::move(motion)), f));
      } else {
        auto sdf = std::make_shared<const MeshSdf>(o.shape.vertices, o.shape.triangles, f.voxel_size, f.half_width);
        out.push_back(std::make_unique<SdfObstacle>(o.name, std::move(sdf), std::move(motion)));
      }
    } catch (const InputError& e) {
      throw InputError(o.pointer + "/shape/mesh: mesh '" + o.shape.file + "': " + e.what());
    }
  }
  return out;
}

}  // namespace weft::obstacle
