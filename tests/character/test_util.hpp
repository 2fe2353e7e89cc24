#pragma once
// Helpers shared by the character tests: tolerance checks with abs and rel parts, temporary folders, files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/types.hpp"

namespace weft::character::test {

using test_support::is_near;
using test_support::write_file;

/// A fresh, empty folder for the running test.
inline std::string fresh_temp_dir() { return test_support::fresh_temp_dir("weft_character_tests"); }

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
