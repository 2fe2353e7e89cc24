#pragma once
// The stderr note of `diff` and `export` on a cache that a killed run left with an unfinished frame.
#include <cstdio>
#include <string>

namespace weft::app {

/// Says on stderr that `rows` rows past the complete frames of the cache at `path` are left out (nothing if 0).
inline void note_incomplete(const std::string& path, int rows) {
  if (rows > 0)
    std::fprintf(stderr,
                 "weft: note: cache '%s' holds an unfinished frame (a killed run's, not counted): it is left out\n",
                 path.c_str());
}

}  // namespace weft::app
