#include "weft/core/closest_point.hpp"

#include <algorithm>

namespace weft {
namespace {

TrianglePoint at(const Vec3& a, const Vec3& b, const Vec3& c, double u, double v, double w) {
  return {u * a + v * b + w * c, Vec3(u, v, w)};
}

}  // namespace

TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return at(a, b, c, 1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return at(a, b, c, 0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return at(a, b, c, 1 - v, v, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return at(a, b, c, 0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return at(a, b, c, 1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(a, b, c, 0, 1 - w, w);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) return at(a, b, c, 1, 0, 0);  // degenerate: every region test above was on the boundary
  const double v = vb / sum, w = vc / sum;
  return at(a, b, c, 1 - v - w, v, w);
}

}  // namespace weft

namespace weft {

SegmentPoints closest_points_on_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  SegmentPoints out;
  if (a <= 0.0 && e <= 0.0) return out;
  if (a <= 0.0) {
    out.u = std::clamp(f / e, 0.0, 1.0);
    return out;
  }
  const double c = d1.dot(r);
  if (e <= 0.0) {
    out.s = std::clamp(-c / a, 0.0, 1.0);
    return out;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  out.s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  out.u = (b * out.s + f) / e;
  if (out.u < 0.0) {
    out.u = 0.0;
    out.s = std::clamp(-c / a, 0.0, 1.0);
  } else if (out.u > 1.0) {
    out.u = 1.0;
    out.s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return out;
}

}  // namespace weft
