// The stages' state a checkpoint keeps, through its bytes and back: every field, and a clear error for bytes that
// end early or run on.
#include "weft/sim/stage_state.hpp"

#include <gtest/gtest.h>

#include <string>

#include "weft/core/error.hpp"

namespace weft::sim {
namespace {

StageState sample() {
  StageState s;
  response::Attachments bound;
  bound.is_bound = true;
  bound.bindings = {{3, Vec3(0.25, 0.5, 0.25), Vec3(0.0, 0.01, -0.02)}, {-1, Vec3::Zero(), Vec3(1.5, -2.0, 0.125)}};
  bound.is_broken = {0, 1};
  response::Attachments waiting;
  waiting.is_broken = {0, 0, 0};
  s.zones = {bound, waiting};
  s.pairs.room_centers = {Vec3(0.1, 0.2, 0.3), Vec3(-1.0, 0.0, 1e-9)};
  s.pairs.room_radii = {0.01, 0.02};
  s.pairs.vertex_face = {{0, 1}, {1, 0}};
  s.pairs.edge_edge = {{2, 5}};
  return s;
}

TEST(StageState, BytesReadBackToEveryField) {
  const StageState a = sample();
  const StageState b = read_stage_state(write_stage_state(a), "test bytes");
  ASSERT_EQ(b.zones.size(), 2u);
  for (size_t z = 0; z < 2; ++z) {
    EXPECT_EQ(b.zones[z].is_bound, a.zones[z].is_bound);
    EXPECT_EQ(b.zones[z].is_broken, a.zones[z].is_broken);
    ASSERT_EQ(b.zones[z].bindings.size(), a.zones[z].bindings.size());
    for (size_t i = 0; i < a.zones[z].bindings.size(); ++i) {
      EXPECT_EQ(b.zones[z].bindings[i].triangle, a.zones[z].bindings[i].triangle);
      // Doubles go through as their bytes: equal bit for bit, no tolerance.
      EXPECT_TRUE(b.zones[z].bindings[i].barycentric == a.zones[z].bindings[i].barycentric);
      EXPECT_TRUE(b.zones[z].bindings[i].local == a.zones[z].bindings[i].local);
    }
  }
  EXPECT_TRUE(b.pairs.room_centers == a.pairs.room_centers);
  EXPECT_TRUE(b.pairs.room_radii == a.pairs.room_radii);
  EXPECT_EQ(b.pairs.vertex_face, a.pairs.vertex_face);
  EXPECT_EQ(b.pairs.edge_edge, a.pairs.edge_edge);
}

TEST(StageState, BytesThatEndEarlyOrRunOnAreDamaged) {
  const std::string bytes = write_stage_state(sample());
  for (const std::string& bad : {bytes.substr(0, bytes.size() - 1), bytes + '\0'}) {
    try {
      read_stage_state(bad, "checkpoint 'x/checkpoint.bin'");
      FAIL() << "no error for " << bad.size() << " of " << bytes.size() << " bytes";
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()), "checkpoint 'x/checkpoint.bin' is damaged (its contents do not parse)");
    }
  }
}

}  // namespace
}  // namespace weft::sim
