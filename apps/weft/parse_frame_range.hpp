#pragma once
// The `--frames A:B` option of the cache subcommands.
#include <string>

#include "weft/cache/frame_range.hpp"

namespace weft::app {

/// "A:B" (whole numbers, A <= B) -> {A, B}; InputError "--frames: expected A:B ..., got 'text'" otherwise.
cache::FrameRange parse_frame_range(const std::string& text);

}  // namespace weft::app
