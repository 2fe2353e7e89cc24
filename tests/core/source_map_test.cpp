#include "weft/core/source_map.hpp"

#include <gtest/gtest.h>

namespace weft {
namespace {

void expect_at(TextLocation where, int line, int column) {
  EXPECT_EQ(where.line, line);
  EXPECT_EQ(where.column, column);
}

TEST(SourceMap, LocatesValuesAndKeysByPointer) {
  const std::string text =
      "{\n"
      "  \"a\": 1,\n"
      "  \"b\": [10, {\"c\": true}],\n"
      "\t\"d\": \"x\"\n"
      "}\n";
  const SourceMap map(text);
  expect_at(map.value_location(""), 1, 1);
  expect_at(map.value_location("/a"), 2, 8);
  expect_at(map.key_location("/a"), 2, 3);
  expect_at(map.value_location("/b"), 3, 8);
  expect_at(map.value_location("/b/0"), 3, 9);
  expect_at(map.value_location("/b/1"), 3, 13);
  expect_at(map.value_location("/b/1/c"), 3, 19);
  expect_at(map.key_location("/b/1/c"), 3, 14);
  expect_at(map.value_location("/d"), 4, 7);  // a tab is one column
  EXPECT_EQ(map.raw("/b"), "[10, {\"c\": true}]");
  EXPECT_EQ(map.raw("/d"), "\"x\"");
  EXPECT_TRUE(map.raw("/nope").empty());
  expect_at(map.value_location("/nope"), 1, 1);
}

TEST(SourceMap, EscapesPointerTokensAndDecodesKeys) {
  // Keys "a/b", "m~n" and "\u00e9" (e-acute, two UTF-8 bytes but one column).
  const std::string text = "{\"a/b\": 1, \"m~n\": 2, \"\\u00e9\": 3, \"\xC3\xA9t\xC3\xA9\": 4}";
  const SourceMap map(text);
  EXPECT_EQ(map.raw("/a~1b"), "1");
  EXPECT_EQ(map.raw("/m~0n"), "2");
  EXPECT_EQ(map.raw("/\xC3\xA9"), "3");
  // "{"a/b": 1, "m~n": 2, "\u00e9": 3, "été": 4}": the last value is after 41 code points.
  expect_at(map.value_location("/\xC3\xA9t\xC3\xA9"), 1, 42);
}

TEST(SourceMap, SkipsByteOrderMarkAndCountsCrLfOnce) {
  const std::string text = "\xEF\xBB\xBF{\r\n\"k\": [1,\r\n 2]}";
  const SourceMap map(text);
  EXPECT_EQ(map.raw("/k/1"), "2");
  expect_at(map.value_location("/k/1"), 3, 2);
}

TEST(SourceMap, ReportsRepeatedKeys) {
  const std::string text = "{\"x\": {\"y\": 1},\n \"x\": 2}";
  const SourceMap map(text);
  ASSERT_EQ(map.duplicate_keys().size(), 1u);
  EXPECT_EQ(map.duplicate_keys()[0].pointer, "/x");
  expect_at(map.location_of(map.duplicate_keys()[0].first_key), 1, 2);
  expect_at(map.location_of(map.duplicate_keys()[0].second_key), 2, 2);
}

TEST(SourceMap, FindsOverflowingNumbersInTextOrder) {
  const SourceMap map("{\"a\": 1, \"b\": [2, -1e999], \"c\": 1e400}");
  const std::vector<std::string> expected = {"/b/1", "/c"};
  EXPECT_EQ(map.overflowing_numbers(), expected);
}

TEST(SourceMap, StopsAtTheNestingLimit) {
  const auto nested = [](std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); };
  const SourceMap deepest(nested(kMaxNesting));
  EXPECT_FALSE(deepest.too_deep_at().has_value());
  expect_at(deepest.value_location("/0/0/0"), 1, 4);
  // 100000 levels: the scan stops at the first bracket past the limit instead of storing 10^10 bytes of pointers.
  const SourceMap too_deep(nested(100000));
  ASSERT_TRUE(too_deep.too_deep_at().has_value());
  EXPECT_EQ(*too_deep.too_deep_at(), kMaxNesting);
}

TEST(SourceMap, LocationInTextPastTheEndIsAfterTheLastCharacter) {
  expect_at(location_in("ab\ncd", 99), 2, 3);
  expect_at(location_in("ab\ncd", 3), 2, 1);
}

}  // namespace
}  // namespace weft
