#include "parse_frame_range.hpp"

#include <charconv>

#include "weft/core/error.hpp"

namespace weft::app {

namespace {

// Whether all of [begin, end) is one int, stored in `value`.
bool parse_int(const char* begin, const char* end, int& value) {
  if (begin == end) return false;
  const auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc() && result.ptr == end;
}

}  // namespace

cache::FrameRange parse_frame_range(const std::string& text) {
  const auto colon = text.find(':');
  cache::FrameRange range;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (colon == std::string::npos || !parse_int(begin, begin + colon, range.first) ||
      !parse_int(begin + colon + 1, end, range.last)) {
    throw InputError("--frames: expected A:B with whole numbers A and B, got '" + text + "'");
  }
  if (range.first > range.last) throw InputError("--frames: expected A <= B in A:B, got '" + text + "'");
  return range;
}

}  // namespace weft::app
