// diff_caches on small caches written with Hdf5Writer: closed-form deviations, verdicts, incompatible caches.
#include "weft/cache/cache_diff.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../support/files_and_tolerances.hpp"
#include "weft/cache/hdf5_writer.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

using test_support::is_near;

// Round-off of a deviation d added to a coordinate and subtracted again: coordinates here are at most 12 m, whose
// ulp is 8 eps (1.8e-15 m); the sum and the difference each round by at most half of that, and the norm and square
// root add a few eps relative. Two ulp of 12 m absolute (a margin of 2), 4 eps relative.
constexpr double kRoundOffAbs = 2 * 8 * std::numeric_limits<double>::epsilon();  // m
constexpr double kRoundOffRel = 4 * std::numeric_limits<double>::epsilon();

constexpr int kFirstFrame = 10;  // frame numbers differ from frame indices, so reports must use the former
constexpr int kFrameCount = 3;

// "sheet": a 3 m x 4 m rectangle, "cape": a small triangle inside it; at frame index k everything is scaled by
// (1 + k), so A's bounding box is [0, 3(1+k)] x [0, 4(1+k)] x {0}, with diagonal 5 (1 + k) m.
std::vector<ClothTopology> cloths() {
  return {ClothTopology{"sheet", 4, {{0, 1, 2}, {0, 2, 3}}}, ClothTopology{"cape", 3, {{0, 1, 2}}}};
}
constexpr int kVertexCount = 7;

std::vector<Vec3s> positions_at(int k) {
  std::vector<Vec3s> x = {{Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0), Vec3(0, 4, 0)},
                          {Vec3(1, 1, 0), Vec3(2, 1, 0), Vec3(1, 2, 0)}};
  for (Vec3s& cloth : x)
    for (Vec3& p : cloth) p *= 1.0 + k;
  return x;
}

double diagonal_at(int k) { return 5.0 * (1 + k); }

// A moved vertex: at frame index `k`, vertex `vertex` of cloth `cloth` gets `offset` added, m.
struct Move {
  int k;
  int cloth;
  int vertex;
  Vec3 offset;
};

// Writes a cache of `frames` frame numbers (default kFirstFrame.. for kFrameCount) with `moves` applied.
std::string write_cache(const std::string& path, const std::vector<Move>& moves = {},
                        const std::vector<ClothTopology>& topology = cloths(), std::vector<int> frames = {}) {
  if (frames.empty())
    for (int k = 0; k < kFrameCount; ++k) frames.push_back(kFirstFrame + k);
  Hdf5Writer writer(path, topology, 24.0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::vector<Vec3s> x = positions_at(static_cast<int>(k));
    for (const Move& m : moves)
      if (m.k == static_cast<int>(k)) x[m.cloth][m.vertex] += m.offset;
    std::vector<const Vec3s*> views;
    for (std::size_t c = 0; c < topology.size(); ++c) {
      x[c].resize(static_cast<std::size_t>(topology[c].vertex_count), Vec3::Zero());
      views.push_back(&x[c]);
    }
    writer.write_frame(frames[k], frames[k] / 24.0, views);
  }
  writer.close();
  return path;
}

std::string dir() { return test_support::fresh_temp_dir("weft_cache_diff"); }

// The message of the InputError that diffing `a` and `b` throws, or a failure when there is none.
std::string input_error(const std::string& a, const std::string& b, const DiffOptions& options = {}) {
  try {
    diff_caches(a, b, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

TEST(CacheDiff, IdenticalCachesAreWithinZeroTolerance) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  const std::string b = write_cache(d + "/b.h5");
  for (const std::string& other : {a, b}) {
    const CacheDiff report = diff_caches(a, other, DiffOptions{});
    EXPECT_TRUE(report.is_within());
    EXPECT_EQ(report.first_over, -1);
    EXPECT_EQ(report.over_count, 0);
    EXPECT_EQ(report.vertex_count, kVertexCount);
    ASSERT_EQ(report.frames.size(), std::size_t(kFrameCount));
    for (int k = 0; k < kFrameCount; ++k) {
      const FrameDiff& row = report.frames[static_cast<std::size_t>(k)];
      EXPECT_EQ(row.frame, kFirstFrame + k);
      // Equal positions subtract to exactly 0: these are not tolerances but exact values.
      EXPECT_EQ(row.max_deviation, 0.0);
      EXPECT_EQ(row.rms_deviation, 0.0);
      EXPECT_EQ(row.max_relative, 0.0);
      EXPECT_EQ(row.max_cloth, -1);
      EXPECT_TRUE(row.is_within);
      EXPECT_TRUE(is_near(row.diagonal, diagonal_at(k), 0.0, kRoundOffRel));
    }
  }
}

TEST(CacheDiff, OneVertexMovedByAMillimetre) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  // Frame index 1 (frame 11): cape vertex 2 moved by 1e-3 m along a diagonal direction.
  const Vec3 offset = Vec3(1, 2, 2) / 3.0 * 1e-3;
  const std::string b = write_cache(d + "/b.h5", {{1, 1, 2, offset}});
  const CacheDiff report = diff_caches(a, b, DiffOptions{});
  ASSERT_EQ(report.frames.size(), std::size_t(kFrameCount));
  const FrameDiff& moved = report.frames[1];
  EXPECT_EQ(moved.frame, kFirstFrame + 1);
  EXPECT_TRUE(is_near(moved.max_deviation, 1e-3, kRoundOffAbs, kRoundOffRel));
  // RMS by hand: one of 7 vertices deviates by 1e-3 m, so sqrt(1e-6 / 7).
  EXPECT_TRUE(is_near(moved.rms_deviation, 1e-3 / std::sqrt(7.0), kRoundOffAbs, kRoundOffRel));
  EXPECT_TRUE(is_near(moved.diagonal, 10.0, 0.0, kRoundOffRel));
  EXPECT_TRUE(is_near(moved.max_relative, 1e-4, kRoundOffAbs / 10.0, 2 * kRoundOffRel));
  EXPECT_TRUE(is_near(moved.rms_relative, 1e-4 / std::sqrt(7.0), kRoundOffAbs / 10.0, 2 * kRoundOffRel));
  EXPECT_EQ(report.cloths[static_cast<std::size_t>(moved.max_cloth)], "cape");
  EXPECT_EQ(moved.max_vertex, 2);
  EXPECT_FALSE(moved.is_within);  // default tolerances are 0
  EXPECT_EQ(report.frames[0].max_deviation, 0.0);
  EXPECT_EQ(report.frames[2].max_deviation, 0.0);
  EXPECT_EQ(report.first_over, 1);
  EXPECT_EQ(report.worst, 1);
  EXPECT_EQ(report.over_count, 1);
  EXPECT_FALSE(report.is_within());
}

TEST(CacheDiff, RmsOverAllClothsAndTheLargestDeviationWins) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  // Frame index 0: sheet vertex 3 by 1e-3 m along x, cape vertex 0 by 2e-3 m along z.
  const std::string b = write_cache(d + "/b.h5", {{0, 0, 3, Vec3(1e-3, 0, 0)}, {0, 1, 0, Vec3(0, 0, 2e-3)}});
  const FrameDiff row = diff_caches(a, b, DiffOptions{}).frames.at(0);
  EXPECT_TRUE(is_near(row.max_deviation, 2e-3, kRoundOffAbs, kRoundOffRel));
  EXPECT_TRUE(is_near(row.rms_deviation, std::sqrt((1e-6 + 4e-6) / 7.0), kRoundOffAbs, kRoundOffRel));
  EXPECT_EQ(row.max_cloth, 1);
  EXPECT_EQ(row.max_vertex, 0);
}

TEST(CacheDiff, VerdictsAgainstAbsoluteAndRelativeTolerances) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  // 1e-3 m at frame index 2, where the diagonal is 15 m.
  const std::string b = write_cache(d + "/b.h5", {{2, 0, 1, Vec3(0, 1e-3, 0)}});
  struct Case {
    double tol_abs;
    double tol_rel;
    bool is_within;
  };
  // Margins of a factor 2 either side of 1e-3 m, far beyond round-off.
  const Case cases[] = {
      {2e-3, 0.0, true},              // absolute alone
      {5e-4, 0.0, false},             //
      {0.0, 2e-3 / 15.0, true},       // relative alone: 2e-3 m allowed on a 15 m diagonal
      {0.0, 5e-4 / 15.0, false},      //
      {5e-4, 1e-3 / 15.0, true},      // together: 1.5e-3 m allowed, though each alone fails
      {2.5e-4, 2.5e-4 / 15.0, false}  // together: 5e-4 m allowed
  };
  for (const Case& c : cases) {
    DiffOptions options;
    options.tol_abs = c.tol_abs;
    options.tol_rel = c.tol_rel;
    const CacheDiff report = diff_caches(a, b, options);
    EXPECT_EQ(report.is_within(), c.is_within) << "tol_abs " << c.tol_abs << ", tol_rel " << c.tol_rel;
    EXPECT_EQ(report.first_over, c.is_within ? -1 : 2);
    const FrameDiff& row = report.frames.at(2);
    EXPECT_TRUE(is_near(row.allowed, c.tol_abs + c.tol_rel * 15.0, kRoundOffAbs, kRoundOffRel));
  }
}

TEST(CacheDiff, FirstFrameOverToleranceIsTheEarliest) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  // 2e-4 m at frame 10 (within 1e-3), 3e-3 m at frame 11, 5e-3 m at frame 12: first over is 11, worst is 12.
  const std::string b =
      write_cache(d + "/b.h5", {{0, 0, 0, Vec3(2e-4, 0, 0)}, {1, 0, 0, Vec3(3e-3, 0, 0)}, {2, 0, 0, Vec3(5e-3, 0, 0)}});
  DiffOptions options;
  options.tol_abs = 1e-3;
  const CacheDiff report = diff_caches(a, b, options);
  EXPECT_EQ(report.over_count, 2);
  ASSERT_EQ(report.first_over, 1);
  EXPECT_EQ(report.frames[1].frame, 11);
  ASSERT_EQ(report.worst, 2);
  EXPECT_EQ(report.frames[2].frame, 12);
}

TEST(CacheDiff, NonFinitePositionsAreOverAnyTolerance) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string b = write_cache(d + "/b.h5", {{1, 0, 2, Vec3(nan, 0, 0)}});
  DiffOptions options;
  options.tol_abs = 1e3;  // would pass any finite deviation here
  const CacheDiff report = diff_caches(a, b, options);
  const FrameDiff& row = report.frames.at(1);
  EXPECT_EQ(row.non_finite, 1);
  EXPECT_TRUE(std::isnan(row.max_deviation));
  EXPECT_FALSE(row.is_within);
  EXPECT_EQ(row.max_cloth, 0);
  EXPECT_EQ(row.max_vertex, 2);
  EXPECT_TRUE(report.frames[0].is_within);
  EXPECT_EQ(report.first_over, 1);
  EXPECT_EQ(report.worst, 1);
}

TEST(CacheDiff, ClothsAreMatchedByName) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  // The same cloths written in the other order, with the same positions per name.
  const std::string b_path = d + "/b.h5";
  {
    const std::vector<ClothTopology> c = cloths();
    Hdf5Writer writer(b_path, {c[1], c[0]}, 24.0);
    for (int k = 0; k < kFrameCount; ++k) {
      const std::vector<Vec3s> x = positions_at(k);
      writer.write_frame(kFirstFrame + k, (kFirstFrame + k) / 24.0, {&x[1], &x[0]});
    }
  }
  const CacheDiff report = diff_caches(a, b_path, DiffOptions{});
  EXPECT_TRUE(report.is_within());
  for (const FrameDiff& row : report.frames) EXPECT_EQ(row.max_deviation, 0.0);  // exact: same numbers
}

TEST(CacheDiff, IncompatibleTopologyNamesClothAndDifference) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");

  std::vector<ClothTopology> renamed = cloths();
  renamed[1].name = "coat";
  const std::string b1 = write_cache(d + "/renamed.h5", {}, renamed);
  EXPECT_EQ(input_error(a, b1), b1 + ": expected the cloths of " + a + " (sheet, cape), got (sheet, coat)");

  std::vector<ClothTopology> fewer = cloths();
  fewer.pop_back();
  const std::string b2 = write_cache(d + "/fewer.h5", {}, fewer);
  EXPECT_EQ(input_error(a, b2), b2 + ": expected the cloths of " + a + " (sheet, cape), got (sheet)");

  std::vector<ClothTopology> more_vertices = cloths();
  more_vertices[1].vertex_count = 4;
  const std::string b3 = write_cache(d + "/vertices.h5", {}, more_vertices);
  EXPECT_EQ(input_error(a, b3), b3 + ": cloth 'cape': expected 3 vertices as in " + a + ", got 4");

  std::vector<ClothTopology> flipped = cloths();
  flipped[0].triangles[1] = {0, 3, 2};
  const std::string b4 = write_cache(d + "/flipped.h5", {}, flipped);
  EXPECT_EQ(input_error(a, b4), b4 + ": cloth 'sheet': expected triangle 1 to be (0 2 3) as in " + a + ", got (0 3 2)");

  std::vector<ClothTopology> one_triangle = cloths();
  one_triangle[0].triangles.pop_back();
  const std::string b5 = write_cache(d + "/one_triangle.h5", {}, one_triangle);
  EXPECT_EQ(input_error(a, b5), b5 + ": cloth 'sheet': expected 2 triangles as in " + a + ", got 1");
}

TEST(CacheDiff, DifferentFrameListsNeedACommonRange) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");                          // frames 10:12
  const std::string b = write_cache(d + "/b.h5", {}, cloths(), {10, 11});  // frames 10:11
  EXPECT_EQ(input_error(a, b),
            b + ": expected the frames of " + a + ", 10:12, got 10:11 (--frames A:B compares a range both hold)");

  DiffOptions options;
  options.frames = FrameRange{10, 11};
  const CacheDiff report = diff_caches(a, b, options);
  EXPECT_TRUE(report.is_within());
  ASSERT_EQ(report.frames.size(), 2u);
  EXPECT_EQ(report.frames[1].frame, 11);

  options.frames = FrameRange{11, 12};
  EXPECT_EQ(input_error(a, b, options), b + ": --frames 11:12: frame 12 is not in the cache (it has 10:11)");
  options.frames = FrameRange{9, 11};
  EXPECT_EQ(input_error(a, b, options), a + ": --frames 9:11: frame 9 is not in the cache (it has 10:12)");
}

TEST(CacheDiff, FramesAreComparedByNumberWithinARange) {
  const std::string d = dir();
  // B holds frames 8..12 with the shapes of A's indices 0..4, so B's frame 10 is scaled by 3 where A's is by 1:
  // pairing frames by number, sheet vertex 2 at (3, 4, 0) moves by 2 x 5 m; pairing by index would see nothing.
  const std::string a = write_cache(d + "/a.h5");
  const std::string b = write_cache(d + "/b.h5", {}, cloths(), {8, 9, 10, 11, 12});
  DiffOptions options;
  options.frames = FrameRange{10, 12};
  const CacheDiff report = diff_caches(a, b, options);
  ASSERT_EQ(report.frames.size(), 3u);
  EXPECT_TRUE(is_near(report.frames[0].max_deviation, 10.0, kRoundOffAbs, kRoundOffRel));
  EXPECT_EQ(report.frames[0].frame, 10);
  EXPECT_EQ(report.frames[2].frame, 12);
}

TEST(CacheDiff, MissingFileIsAnIoErrorNamingIt) {
  const std::string d = dir();
  const std::string a = write_cache(d + "/a.h5");
  try {
    diff_caches(a, d + "/none.h5", DiffOptions{});
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(d + "/none.h5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace weft::cache
