#include "weft/obstacle/build.hpp"

#include <memory>
#include <utility>

#include "weft/core/error.hpp"
#include "weft/obstacle/analytic.hpp"
#include "weft/obstacle/mesh_sdf.hpp"
#include "weft/obstacle/rigid_motion.hpp"
#include "weft/obstacle/sdf_obstacle.hpp"

namespace weft::obstacle {
namespace {

// The distance field of a mesh obstacle, in its local coordinates; the default voxel is 1/256 of the mesh's
// bounding-box diagonal (7 mm for a 1.8 m figure). Input errors name the obstacle.
MeshSdf mesh_sdf_of(const scene::Obstacle& o) {
  Eigen::AlignedBox3d box;
  for (const Vec3& v : o.shape.vertices) box.extend(v);
  const double voxel = o.shape.voxel_size > 0.0 ? o.shape.voxel_size : box.diagonal().norm() / 256.0;
  try {
    return MeshSdf(o.shape.vertices, o.shape.triangles, voxel, o.shape.half_width);
  } catch (const InputError& e) {
    throw InputError(o.pointer + "/shape/mesh: mesh '" + o.shape.file + "': " + e.what());
  }
}

}  // namespace

Obstacles make_obstacles(const scene::Scene& scene) {
  Obstacles out;
  out.reserve(scene.obstacles.size());
  for (const scene::Obstacle& o : scene.obstacles) {
    // scene.hpp: the motion moves the body "about the placement's translation".
    RigidMotion motion(o.motion, o.placement, o.placement.translation);
    if (o.shape.kind == scene::Shape::Kind::kMesh) {
      auto sdf = std::make_shared<const MeshSdf>(mesh_sdf_of(o));
      out.push_back(std::make_unique<SdfObstacle>(o.name, std::move(sdf), std::move(motion)));
    } else {
      out.push_back(std::make_unique<AnalyticObstacle>(o.name, o.shape, std::move(motion)));
    }
  }
  return out;
}

}  // namespace weft::obstacle
