#pragma once
// Helpers of the scene tests: the shared ones, with temporary folders under weft_scene_tests.
#include <string>

#include "../support/files_and_tolerances.hpp"

namespace weft::scene::test {

using test_support::is_near;
using test_support::write_file;

/// A fresh, empty folder for the running test.
inline std::string fresh_temp_dir() { return test_support::fresh_temp_dir("weft_scene_tests"); }

}  // namespace weft::scene::test
