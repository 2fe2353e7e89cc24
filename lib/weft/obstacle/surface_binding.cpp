#include "weft/obstacle/surface_binding.hpp"

#include <tbb/parallel_for.h>

#include <limits>

#include "weft/core/closest_point.hpp"

namespace weft::obstacle {
namespace {

// Orthonormal frame of a triangle: first edge, in-plane normal to it, face normal (columns). A degenerate triangle
// gets the world axes, so its offset is kept in world terms.
Mat3 triangle_frame(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e = b - a, n = e.cross(c - a);
  if (!(e.norm() > 0.0) || !(n.norm() > 1e-12 * e.squaredNorm())) return Mat3::Identity();
  Mat3 frame;
  frame.col(0) = e.normalized();
  frame.col(2) = n.normalized();
  frame.col(1) = frame.col(2).cross(frame.col(0));
  return frame;
}

}  // namespace

std::vector<Binding> bind_to_mesh(const Tris& triangles, const Vec3s& positions, const Vec3s& x) {
  std::vector<Binding> out(x.size());
  tbb::parallel_for(size_t(0), x.size(), [&](size_t i) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < triangles.size(); ++f) {
      const Tri& t = triangles[f];
      const TrianglePoint c = closest_point_on_triangle(x[i], positions[t[0]], positions[t[1]], positions[t[2]]);
      const double d = (x[i] - c.point).squaredNorm();
      if (d >= best) continue;
      best = d;
      out[i].triangle = static_cast<int>(f);
      out[i].barycentric = c.barycentric;
      out[i].local = triangle_frame(positions[t[0]], positions[t[1]], positions[t[2]]).transpose() * (x[i] - c.point);
    }
  });
  return out;
}

Vec3 mesh_bound_point(const Binding& b, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  return b.barycentric[0] * p0 + b.barycentric[1] * p1 + b.barycentric[2] * p2 + triangle_frame(p0, p1, p2) * b.local;
}

Vec3s mesh_bound_points(const Tris& triangles, const Vec3s& positions, const std::vector<Binding>& bindings) {
  Vec3s out(bindings.size());
  for (size_t i = 0; i < bindings.size(); ++i) {
    const Tri& t = triangles[bindings[i].triangle];
    out[i] = mesh_bound_point(bindings[i], positions[t[0]], positions[t[1]], positions[t[2]]);
  }
  return out;
}

}  // namespace weft::obstacle
