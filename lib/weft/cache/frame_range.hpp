#pragma once
// Choosing frames of a cache by frame number: the `--frames A:B` of `weft diff` and `weft export`.
#include <string>
#include <vector>

namespace weft::cache {

/// An inclusive range of frame numbers, first <= last.
struct FrameRange {
  int first = 0;
  int last = 0;
};

/// Index into `frames` (a cache's frame numbers) of each frame of `range`, in order; InputError
/// "<path>: --frames A:B: frame N is not in the cache (it has 1:48)" for the first one missing.
std::vector<int> frame_indices(const std::vector<int>& frames, const FrameRange& range, const std::string& path);

/// `frames` as runs of consecutive numbers for messages, e.g. "1:48", "1:10, 12:48", "7", or "none".
std::string describe_frames(const std::vector<int>& frames);

}  // namespace weft::cache
