// Regression suites: paths, defaults and per-scene tolerances, and located errors for bad content.
#include "weft/farm/suite.hpp"

#include <gtest/gtest.h>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/error.hpp"

namespace {

using weft::farm::parse_suite;

std::string error_of(const std::string& text) {
  try {
    parse_suite(text, "suite.json", "/s");
  } catch (const weft::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RegressionSuite, ReadsEntriesWithDefaultsAndOverrides) {
  const auto s = parse_suite(R"({"tol_abs": 1e-9, "scenes": [
      {"scene": "scenes/drape.json", "golden": "golden/drape.h5"},
      {"name": "pile", "scene": "/abs/pile.json", "golden": "g.h5", "tol_rel": 1e-6, "frames": [1, 12]}]})",
                             "suite.json", "/s");
  ASSERT_EQ(s.entries.size(), 2u);
  EXPECT_EQ(s.entries[0].name, "drape");
  EXPECT_EQ(s.entries[0].scene, "/s/scenes/drape.json");
  EXPECT_EQ(s.entries[0].golden, "/s/golden/drape.h5");
  EXPECT_EQ(s.entries[0].tol_abs, 1e-9);
  EXPECT_FALSE(s.entries[0].frames);
  EXPECT_EQ(s.entries[1].scene, "/abs/pile.json");
  EXPECT_EQ(s.entries[1].tol_abs, 1e-9);
  EXPECT_EQ(s.entries[1].tol_rel, 1e-6);
  ASSERT_TRUE(s.entries[1].frames);
  EXPECT_EQ(s.entries[1].frames->last, 12);
}

TEST(RegressionSuite, BadContentIsALocatedError) {
  EXPECT_EQ(error_of(R"({"scenes": [{"scene": "a.json", "golden": "a.h5", "tol": 1}]})"),
            "suite.json:1:51: /scenes/0/tol: unknown key; expected one of 'name', 'scene', 'golden', 'tol_abs', "
            "'tol_rel' or 'frames'");
  EXPECT_EQ(error_of(R"({"scenes": [{"scene": "a.json", "golden": "a.h5", "tol_abs": -1}]})"),
            "suite.json:1:62: /scenes/0/tol_abs: expected a number >= 0, got -1");
  EXPECT_EQ(error_of(R"({"scenes": [{"scene": "a.json"}]})"),
            "suite.json:1:13: /scenes/0/golden: missing required key");
  EXPECT_EQ(error_of(R"({"scenes": []})"), "suite.json:1:12: /scenes: expected at least one scene");
  EXPECT_EQ(error_of(R"({"scenes": [{"scene": "a.json", "golden": "a.h5"}, {"scene": "b/a.json", "golden": "b.h5"}]})"),
            "suite.json:1:62: /scenes/1/scene: the name 'a' is already used by /scenes/0; give each scene its own "
            "\"name\"");
  EXPECT_EQ(error_of(R"({"scene": []})"), "suite.json:1:2: /scene: unknown key; did you mean 'scenes'?");
}

TEST(RegressionSuite, AMissingGoldenCacheNamesTheEntryAndPath) {
  const auto s = parse_suite(R"({"scenes": [{"name": "drape", "scene": "a.json", "golden": "missing.h5"}]})",
                             "suite.json", "/nowhere");
  try {
    weft::farm::check_golden_caches(s);
    FAIL() << "no error";
  } catch (const weft::IoError& e) {
    EXPECT_STREQ(e.what(), "suite.json: /scenes/0 (drape): golden cache '/nowhere/missing.h5' does not exist");
  }
}

}  // namespace
