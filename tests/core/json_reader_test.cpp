#include "weft/core/json_reader.hpp"

#include <gtest/gtest.h>

#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft {
namespace {

TEST(JsonReader, EditDistanceCountsTranspositionsAsOneEdit) {
  EXPECT_EQ(edit_distance("density", "density"), 0);
  EXPECT_EQ(edit_distance("densty", "density"), 1);
  EXPECT_EQ(edit_distance("desnity", "density"), 1);
  EXPECT_EQ(edit_distance("", "abc"), 3);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);
}

TEST(JsonReader, ClosestMatchSuggestsOnlyLikelyMisspellings) {
  const std::vector<std::string> keys = {"start", "end", "fps"};
  EXPECT_EQ(closest_match("fsp", keys), std::optional<std::string>("fps"));
  EXPECT_EQ(closest_match("strat", keys), std::optional<std::string>("start"));
  EXPECT_EQ(closest_match("duration", keys), std::nullopt);
}

TEST(JsonReader, RangesDescribeThemselves) {
  EXPECT_EQ(Range::greater(0).describe("number"), "a number > 0");
  EXPECT_EQ(Range::at_least(1).describe("integer"), "an integer >= 1");
  EXPECT_EQ(Range::left_open(0, 1).describe("number"), "a number in (0, 1]");
  EXPECT_EQ(Range::closed(0, 15).describe("integer"), "an integer in [0, 15]");
  EXPECT_EQ(Range::any().describe("number"), "a number");
  EXPECT_TRUE(Range::left_open(0, 1).contains(1.0));
  EXPECT_FALSE(Range::left_open(0, 1).contains(0.0));
  EXPECT_FALSE(Range::open(0, 1).contains(1.0));
}

TEST(JsonReader, FormatNumberIsShortestRoundTrip) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(-1), "-1");
  EXPECT_EQ(format_number(1e-7), "1e-07");
  EXPECT_EQ(format_number(1.0 / 240.0), "0.004166666666666667");
  EXPECT_EQ(format_vec3(Vec3(0, -9.81, 0.5)), "[0, -9.81, 0.5]");
}

TEST(JsonReader, IntegersRejectFractionsAndValuesBeyondInt) {
  const Document doc("{\"a\": 2.0, \"b\": 3000000000, \"c\": -7}", "t.json", ".");
  EXPECT_THROW(read_integer(doc, doc.root()["a"], "/a"), InputError);
  EXPECT_THROW(read_integer(doc, doc.root()["b"], "/b"), InputError);
  EXPECT_EQ(read_integer(doc, doc.root()["c"], "/c"), -7);
}

TEST(JsonReader, UnknownKeyWithoutCloseMatchListsTheKeys) {
  const Document doc("{\"frames\": {\"duration\": 2}}", "t.json", ".");
  try {
    ObjectReader(doc, doc.root()["frames"], "/frames", {"start", "end", "fps"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "t.json:1:13: /frames/duration: unknown key; expected one of 'start', 'end' or 'fps'");
  }
}

TEST(JsonReader, AKeyDeclaredButNeverReadIsAnInternalError) {
  const Document doc("{\"a\": 1, \"b\": 2}", "t.json", ".");
  ObjectReader r(doc, doc.root(), "", {"a", "b"});
  r.number("a");
  EXPECT_THROW(r.finish(), InternalError);
  r.number("b");
  EXPECT_NO_THROW(r.finish());
}

TEST(JsonReader, ReadingAnUndeclaredKeyIsAnInternalError) {
  const Document doc("{\"a\": 1}", "t.json", ".");
  ObjectReader r(doc, doc.root(), "", {"a"});
  EXPECT_THROW(r.find("z"), InternalError);
}

}  // namespace
}  // namespace weft
