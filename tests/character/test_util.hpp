#pragma once
// Helpers shared by the character tests: tolerance checks with abs and rel parts, temporary folders, files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "weft/core/types.hpp"

namespace weft::character::test {

/// |actual - expected| <= abs + rel * |expected| in the Euclidean norm.
inline ::testing::AssertionResult is_near(const Vec3& actual, const Vec3& expected, double abs, double rel) {
  const double error = (actual - expected).norm();
  if (error <= abs + rel * expected.norm()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << actual.transpose() << ") differs from (" << expected.transpose()
                                       << ") by " << error << " (allowed abs " << abs << " + rel " << rel << ")";
}

/// A fresh, empty folder under ::testing::TempDir() named after the running test.
inline std::string fresh_temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "weft_character_tests" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// Writes `text` to `path`.
inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

/// Bounding-box diagonal of `points`, m.
inline double diagonal(const Vec3s& points) {
  Vec3 lo = points.front(), hi = lo;
  for (const Vec3& x : points) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  return (hi - lo).norm();
}

/// The path of a model of the Debian package assimp-testmodels.
inline std::string assimp_model(const std::string& relative) { return "/usr/share/assimp/models/" + relative; }

}  // namespace weft::character::test
