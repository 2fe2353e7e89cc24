#include "weft/scene/memory_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "weft/core/error.hpp"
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

MemoryLimit memory_limit() {
  if (const char* text = std::getenv("WEFT_MAX_MEMORY")) {
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    double unit = 1.0;
    const std::string suffix = end == nullptr ? "" : end;
    if (suffix == "K") unit = 1024.0;
    if (suffix == "M") unit = 1024.0 * 1024.0;
    if (suffix == "G") unit = 1024.0 * 1024.0 * 1024.0;
    if (suffix == "T") unit = 1024.0 * 1024.0 * 1024.0 * 1024.0;
    const bool is_unit = suffix.empty() || unit > 1.0;
    if (end == text || !is_unit || !std::isfinite(value) || !(value > 0.0)) {
      throw InputError(std::string("WEFT_MAX_MEMORY: expected a number of bytes > 0, optionally with a K, M, G or T "
                                   "suffix (e.g. 8G), got '") +
                       text + "'");
    }
    return {value * unit, "WEFT_MAX_MEMORY"};
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGE_SIZE);
  // Unknown (-1): no limit can be checked against; the run proceeds as it always did.
  if (pages <= 0 || page_size <= 0) return {std::numeric_limits<double>::infinity(), "unknown physical memory"};
  return {double(pages) * double(page_size), "the machine's physical memory"};
}

std::string format_bytes(double bytes) {
  static const char* const kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit + 1 < 7) {
    bytes /= 1024.0;
    ++unit;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, kUnits[unit]);
  return buffer;
}

}  // namespace weft::scene
