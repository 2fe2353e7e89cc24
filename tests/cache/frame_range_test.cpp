// frame_indices and describe_frames: choosing frames by number, and naming a cache's frames in messages.
#include "weft/cache/frame_range.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

TEST(FrameRange, IndicesFollowFrameNumbersNotPositions) {
  const std::vector<int> frames = {5, 6, 7, 9, 10};
  EXPECT_EQ(frame_indices(frames, {6, 7}, "c.h5"), (std::vector<int>{1, 2}));
  EXPECT_EQ(frame_indices(frames, {9, 10}, "c.h5"), (std::vector<int>{3, 4}));
  EXPECT_EQ(frame_indices(frames, {5, 5}, "c.h5"), (std::vector<int>{0}));
}

TEST(FrameRange, MissingFrameNamesTheFrameAndTheCache) {
  const std::vector<int> frames = {5, 6, 7, 9, 10};
  try {
    frame_indices(frames, {6, 10}, "c.h5");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "c.h5: --frames 6:10: frame 8 is not in the cache (it has 5:7, 9:10)");
  }
  // A range far beyond the cache stops at its first missing frame rather than allocating for the whole range.
  EXPECT_THROW(frame_indices(frames, {5, 2000000000}, "c.h5"), InputError);
  EXPECT_THROW(frame_indices({}, {1, 1}, "c.h5"), InputError);
}

TEST(FrameRange, DescribesRunsOfConsecutiveFrames) {
  EXPECT_EQ(describe_frames({}), "none");
  EXPECT_EQ(describe_frames({7}), "7");
  EXPECT_EQ(describe_frames({1, 2, 3, 4}), "1:4");
  EXPECT_EQ(describe_frames({1, 2, 4, 6, 7}), "1:2, 4, 6:7");
  EXPECT_EQ(describe_frames({1, 3, 5, 7, 9, 11}), "1, 3, 5, 7, ... (6 frames in all)");
}

}  // namespace
}  // namespace weft::cache
