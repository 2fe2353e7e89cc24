#include "weft/collision/predicates.hpp"

// Boost's rational arithmetic trips GCC 12's maybe-uninitialized analysis inside its own headers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/multiprecision/cpp_int.hpp>
#pragma GCC diagnostic pop
#include <cmath>

namespace weft::collision {
namespace {

using Rational = boost::multiprecision::cpp_rational;

// Shewchuk's static bounds on the rounding error of the double determinant, relative to its permanent.
constexpr double kEpsilon = 1.1102230246251565e-16;  // 2^-53
constexpr double kOrient3dBound = (7.0 + 56.0 * kEpsilon) * kEpsilon;
constexpr double kOrient2dBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;

int sign(const Rational& r) { return r > 0 ? 1 : (r < 0 ? -1 : 0); }

}  // namespace

int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Rational m[3][3];
  for (int k = 0; k < 3; ++k) {
    m[0][k] = Rational(b[k]) - Rational(a[k]);
    m[1][k] = Rational(c[k]) - Rational(a[k]);
    m[2][k] = Rational(d[k]) - Rational(a[k]);
  }
  const Rational det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  return sign(det);
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Four points in one axis-aligned plane (a flat sheet at rest) are coplanar, exactly: skip the slow path.
  for (int k = 0; k < 3; ++k)
    if (a[k] == b[k] && b[k] == c[k] && c[k] == d[k]) return 0;
  // Shewchuk's orient3d filter, with d as the origin of the differences.
  const Vec3 ad = a - d, bd = b - d, cd = c - d;
  const double bc = bd.x() * cd.y() - cd.x() * bd.y(), ca = cd.x() * ad.y() - ad.x() * cd.y(),
               ab = ad.x() * bd.y() - bd.x() * ad.y();
  const double det = ad.z() * bc + bd.z() * ca + cd.z() * ab;
  const double permanent = (std::abs(bd.x() * cd.y()) + std::abs(cd.x() * bd.y())) * std::abs(ad.z()) +
                           (std::abs(cd.x() * ad.y()) + std::abs(ad.x() * cd.y())) * std::abs(bd.z()) +
                           (std::abs(ad.x() * bd.y()) + std::abs(bd.x() * ad.y())) * std::abs(cd.z());
  // det(a - d, b - d, c - d) = -det(b - a, c - a, d - a).
  if (det > kOrient3dBound * permanent) return -1;
  if (-det > kOrient3dBound * permanent) return 1;
  return orient3d_exact(a, b, c, d);
}

int orient2d(const Vec3& a, const Vec3& b, const Vec3& c, int i, int j) {
  if ((a[i] == b[i] && b[i] == c[i]) || (a[j] == b[j] && b[j] == c[j])) return 0;  // on one axis-parallel line
  const double l = (b[i] - a[i]) * (c[j] - a[j]), r = (b[j] - a[j]) * (c[i] - a[i]);
  const double det = l - r;
  if (std::abs(det) > kOrient2dBound * (std::abs(l) + std::abs(r))) return det > 0 ? 1 : -1;
  const Rational e = (Rational(b[i]) - Rational(a[i])) * (Rational(c[j]) - Rational(a[j])) -
                     (Rational(b[j]) - Rational(a[j])) * (Rational(c[i]) - Rational(a[i]));
  return sign(e);
}

}  // namespace weft::collision
