#include "weft/cache/frame_range.hpp"

#include <cstddef>
#include <unordered_map>

#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {

std::vector<int> frame_indices(const std::vector<int>& frames, const FrameRange& range, const std::string& path) {
  WEFT_CHECK_LE(range.first, range.last);
  // The first row of a frame number wins; a writer never repeats one.
  std::unordered_map<int, int> index_of;
  for (std::size_t i = 0; i < frames.size(); ++i) index_of.emplace(frames[i], static_cast<int>(i));
  // No reserve: a range far beyond the cache (--frames 1:2000000000) stops at its first missing frame.
  std::vector<int> indices;
  for (long long f = range.first; f <= range.last; ++f) {
    const auto found = index_of.find(static_cast<int>(f));
    if (found == index_of.end()) {
      throw InputError(path + ": --frames " + std::to_string(range.first) + ":" + std::to_string(range.last) +
                       ": frame " + std::to_string(f) + " is not in the cache (it has " + describe_frames(frames) +
                       ")");
    }
    indices.push_back(found->second);
  }
  return indices;
}

std::string describe_frames(const std::vector<int>& frames) {
  if (frames.empty()) return "none";
  // Long lists with many gaps are cut after a few runs: the message names the frames, it does not list them.
  constexpr int kMaxRuns = 4;
  std::string text;
  int runs = 0;
  std::size_t i = 0;
  while (i < frames.size()) {
    std::size_t j = i;
    while (j + 1 < frames.size() && static_cast<long long>(frames[j + 1]) == static_cast<long long>(frames[j]) + 1) ++j;
    if (runs == kMaxRuns) {
      text += ", ... (" + std::to_string(frames.size()) + " frames in all)";
      break;
    }
    text += (runs > 0 ? ", " : "") + std::to_string(frames[i]);
    if (j > i) text += ":" + std::to_string(frames[j]);
    ++runs;
    i = j + 1;
  }
  return text;
}

}  // namespace weft::cache
