#pragma once
// Regression suites (`weft regress`, `weft farm submit SUITE.json`): scenes with their golden caches and
// tolerances. README.md, "Regression suites", documents the format key by key.
#include <optional>
#include <string>
#include <vector>

#include "weft/cache/frame_range.hpp"

namespace weft::farm {

/// One scene of a suite.
struct SuiteEntry {
  std::string name;                         ///< unique within the suite; its task id
  std::string pointer;                      ///< JSON pointer of the entry in the suite, for messages (/scenes/0)
  std::string scene;                        ///< resolved against the suite's folder
  std::string golden;                       ///< the golden cache.h5, resolved likewise
  double tol_abs = 0.0;                     ///< m, as `weft diff --tol-abs`
  double tol_rel = 0.0;                     ///< per metre of the golden cache's bounding-box diagonal, as `--tol-rel`
  std::optional<cache::FrameRange> frames;  ///< frames run and compared; empty: the scene's
};

struct Suite {
  std::string path;  ///< the suite file as given
  std::vector<SuiteEntry> entries;
};

/// Reads a suite file: IoError when it cannot be read, InputError "path:line:column: pointer: ..." for bad
/// content (unknown keys with a suggestion, wrong types, negative tolerances, repeated names).
Suite read_suite(const std::string& path);
/// Same, from text; relative paths resolve against `base_dir`.
Suite parse_suite(const std::string& text, const std::string& path, const std::string& base_dir);

/// IoError "SUITE: /scenes/K (name): golden cache 'path' does not exist" for the first entry whose golden cache is
/// missing.
void check_golden_caches(const Suite& suite);

}  // namespace weft::farm
