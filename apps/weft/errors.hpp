#pragma once
// Maps weft's error types to messages on stderr and documented exit codes.
#include <functional>
#include <string>

namespace weft::app {

/// Runs `body`, printing any weft error as `weft: error: ...` and returning its exit code.
/// `scene` prefixes messages of errors found after loading (which carry a JSON pointer but no file).
int guarded(const std::string& scene, const std::function<int()>& body);

}  // namespace weft::app
