#include "weft/scene/memory_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "weft/scene/scene.hpp"

namespace weft::scene {

double cloth_memory_bytes(double vertices, double triangles, bool self_collision) {
  double bytes = kBytesPerClothVertex * vertices + kBytesPerClothTriangle * triangles;
  if (self_collision) bytes += kSelfCollisionBytesPerVertex * vertices + kSelfCollisionBytesPerTriangle * triangles;
  return bytes;
}

double obstacle_memory_bytes(double vertices, double triangles, double frames, double voxels) {
  // A sequence keeps every frame's positions (24 bytes a vertex).
  return kBytesPerObstacleVertex * vertices + kBytesPerObstacleTriangle * triangles + 24.0 * vertices * frames +
         kBytesPerSdfVoxel * voxels;
}

double sdf_voxels(double area, double voxel_size, double half_width) {
  // A band of 2 * half_width voxels across the surface.
  return area / (voxel_size * voxel_size) * 2.0 * half_width;
}

double mesh_sdf_voxels(const Shape& shape) {
  if (shape.vertices.empty()) return 0.0;
  Vec3 lo = shape.vertices.front(), hi = lo;
  for (const Vec3& x : shape.vertices) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  double area = 0.0;
  for (const Tri& t : shape.triangles) {
    const Vec3& a = shape.vertices[t[0]];
    area += 0.5 * (shape.vertices[t[1]] - a).cross(shape.vertices[t[2]] - a).norm();
  }
  const double voxel = shape.voxel_size > 0.0 ? shape.voxel_size : (hi - lo).norm() / 256.0;
  const double half_width = shape.half_width > 0.0 ? shape.half_width : 3.0;
  return voxel > 0.0 ? sdf_voxels(area, voxel, half_width) : 0.0;
}

double mesh_obstacle_memory_bytes(const Shape& shape) {
  return obstacle_memory_bytes(double(shape.vertices.size()), double(shape.triangles.size()),
                               double(shape.sequence.size()), mesh_sdf_voxels(shape));
}

double run_memory_bytes(const Scene& scene) {
  double bytes = kBaseRunBytes;
  for (const Cloth& c : scene.cloths) {
    bytes += cloth_memory_bytes(double(c.positions.size()), double(c.triangles.size()), scene.solver.self_collision);
  }
  for (const Obstacle& o : scene.obstacles) {
    if (o.shape.kind != Shape::Kind::kMesh) continue;
    bytes += mesh_obstacle_memory_bytes(o.shape);
  }
  return bytes;
}

}  // namespace weft::scene
