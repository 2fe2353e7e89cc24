#pragma once
// Helpers every test folder may share: tolerance checks that state abs and rel together, temporary folders, files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "weft/core/types.hpp"

namespace weft::test_support {

/// |actual - expected| <= abs + rel * |expected|.
inline ::testing::AssertionResult is_near(double actual, double expected, double abs, double rel) {
  const double error = std::abs(actual - expected);
  if (error <= abs + rel * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " differs from " << expected << " by " << error << " (allowed abs "
                                       << abs << " + rel " << rel << ")";
}

/// |actual - expected| <= abs + rel * |expected| in the Euclidean norm.
inline ::testing::AssertionResult is_near(const Vec3& actual, const Vec3& expected, double abs, double rel) {
  const double error = (actual - expected).norm();
  if (error <= abs + rel * expected.norm()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << actual.transpose() << ") differs from (" << expected.transpose()
                                       << ") by " << error << " (allowed abs " << abs << " + rel " << rel << ")";
}

/// A fresh, empty folder under ::testing::TempDir()/`area` named after the running test.
inline std::string fresh_temp_dir(const std::string& area) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / area / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// Writes `text` to `path`, creating parent folders.
inline void write_file(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

}  // namespace weft::test_support
