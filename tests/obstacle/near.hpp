#pragma once
// Tolerance checks for the obstacle tests: every bound has an absolute and a relative part.
#include <gtest/gtest.h>

#include <cmath>

#include "weft/core/types.hpp"
#include "weft/scene/scene.hpp"

namespace weft::obstacle::test {

/// A tolerance: |actual - expected| <= abs + rel * |expected|.
struct Tol {
  double abs = 0.0;
  double rel = 0.0;
};

/// Scalar check, reporting both values, the difference and the bound.
inline ::testing::AssertionResult is_near(double actual, double expected, Tol tol) {
  const double bound = tol.abs + tol.rel * std::abs(expected);
  const double diff = std::abs(actual - expected);
  if (diff <= bound) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "actual " << actual << " vs expected " << expected << ": |diff| " << diff
                                       << " > " << bound << " (abs " << tol.abs << ", rel " << tol.rel << ")";
}

/// Vector check on the Euclidean norm of the difference, relative to |expected|.
inline ::testing::AssertionResult is_near(const Vec3& actual, const Vec3& expected, Tol tol) {
  const double bound = tol.abs + tol.rel * expected.norm();
  const double diff = (actual - expected).norm();
  if (diff <= bound) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "actual (" << actual.transpose() << ") vs expected (" << expected.transpose()
                                       << "): |diff| " << diff << " > " << bound << " (abs " << tol.abs << ", rel "
                                       << tol.rel << ")";
}

/// A motion key at `time` (s) with offset `translate` (m) and `rotate` (Euler degrees).
inline scene::MotionKey key(double time, const Vec3& translate, const Vec3& rotate) {
  scene::MotionKey k;
  k.time = time;
  k.translate = translate;
  k.rotate = rotate;
  return k;
}

}  // namespace weft::obstacle::test
