#pragma once
// Exact orientation predicates on double coordinates: a floating-point filter with Shewchuk's static error bound
// (Shewchuk 1997, "Adaptive precision floating-point arithmetic and fast robust geometric predicates"), and exact
// rational arithmetic (Boost.Multiprecision) when the filter cannot decide. Every double is a dyadic rational, so
// the fallback is exact: the sign is always right, which the intersection audit needs to be a proof.
#include "weft/core/types.hpp"

namespace weft::collision {

/// Sign of det[b - a, c - a, d - a]: +1 when d is on the side of plane (a, b, c) that (b - a) x (c - a) points to,
/// -1 on the other side, 0 when the four points are coplanar. Exact for finite input.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The same sign by exact rational arithmetic alone (what orient3d falls back to), for checks of the filter.
int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Sign of the 2D determinant det[b - a, c - a] of the points' coordinates (i, j), exact: +1 counter-clockwise.
int orient2d(const Vec3& a, const Vec3& b, const Vec3& c, int i, int j);

}  // namespace weft::collision
