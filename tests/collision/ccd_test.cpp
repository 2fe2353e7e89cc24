// Conservative CCD (lib/weft/collision/ccd.hpp): one-sided against exact ground truth (it may over-report, never
// miss), hand cases with known answers, a time of impact that is a lower bound, and the benchmark readers.
#include "weft/collision/ccd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "../support/files_and_tolerances.hpp"
#include "weft/collision/ccd_queries.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::collision {
namespace {

namespace fs = std::filesystem;
using Points = std::array<Vec3, 4>;

// ../shared/validation/ccd beside the project (../shared/validation/README.md); read in place, never copied.
fs::path validation_dir() { return fs::path(WEFT_SOURCE_DIR) / ".." / "shared" / "validation" / "ccd"; }

// The benchmark lives beside the project, not in it. Where the folder is absent the benchmark tests are reported
// as skipped with this reason (as the presets' CSV test is), so ctest's summary shows they did not run.
#define WEFT_REQUIRE_VALIDATION()                                          \
  if (!fs::exists(validation_dir()))                                       \
  GTEST_SKIP() << "validation data missing: " << validation_dir().string() \
               << " (the CCD benchmark tests read ../shared/validation/ccd relative to the project root)"

QueryFile read_benchmark(const std::string& relative) {
  const fs::path path = validation_dir() / relative;
  if (!fs::exists(path)) ADD_FAILURE() << "validation file missing: " << path.string();
  const auto kind = kind_from_path(path.string());
  EXPECT_TRUE(kind.has_value()) << path.string();
  return read_query_file(path.string(), kind.value_or(QueryKind::kVertexFace));
}

struct Counts {
  long queries = 0;
  long colliding = 0;
  long missed = 0;
  long false_alarms = 0;
};

Counts run(const QueryFile& file, const CcdSettings& settings = {}) {
  Counts c;
  for (const CcdQuery& q : file.queries) {
    double toi = -1.0;
    const bool is_hit = file.kind == QueryKind::kVertexFace ? vertex_face_ccd(q.t0, q.t1, 0.0, &toi, settings)
                                                            : edge_edge_ccd(q.t0, q.t1, 0.0, &toi, settings);
    ++c.queries;
    c.colliding += q.is_colliding;
    c.missed += q.is_colliding && !is_hit;
    c.false_alarms += !q.is_colliding && is_hit;
    if (is_hit) {
      EXPECT_TRUE(toi >= 0.0 && toi <= 1.0) << toi;
    }
  }
  return c;
}

// One benchmark file, its size and truth as on disk, and the false alarms measured at the default settings
// (tolerance 1e-6 m). The erleben sets' false alarms come within round-off of touching (offsets of 1e-17 on
// unit coordinates, below the 5e-15 inclusion bound) and do not change down to tolerance 1e-12; the funnel's
// non-colliding queries all come within 1e-6 (a contact-rich step) and fall to 4 at tolerance 1e-8, see below.
struct BenchmarkFile {
  const char* path;
  long queries;
  long colliding;
  long false_alarms;  // measured; the test allows no more
};

void PrintTo(const BenchmarkFile& f, std::ostream* os) { *os << f.path; }

class CcdBenchmark : public ::testing::TestWithParam<BenchmarkFile> {};

TEST_P(CcdBenchmark, MissesNoContact) {
  WEFT_REQUIRE_VALIDATION();
  const BenchmarkFile& expected = GetParam();
  const QueryFile file = read_benchmark(expected.path);
  const Counts c = run(file);
  EXPECT_EQ(c.queries, expected.queries);
  EXPECT_EQ(c.colliding, expected.colliding);
  EXPECT_EQ(c.missed, 0);
  EXPECT_LE(c.false_alarms, expected.false_alarms);
}

// The sample-query files on disk hold 1,000 vertex-face queries (182 colliding) and 824 edge-edge (110).
INSTANTIATE_TEST_SUITE_P(
    SampleQueries, CcdBenchmark,
    ::testing::Values(BenchmarkFile{"sample-queries/unit-tests/vertex-face/data_0_0.csv", 125, 35, 0},
                      BenchmarkFile{"sample-queries/unit-tests/vertex-face/data_0_1.csv", 125, 89, 0},
                      BenchmarkFile{"sample-queries/unit-tests/edge-edge/data_0_0.csv", 54, 21, 0},
                      BenchmarkFile{"sample-queries/unit-tests/edge-edge/data_0_1.csv", 20, 15, 0},
                      BenchmarkFile{"sample-queries/erleben-spikes/vertex-face/data_0_0.csv", 125, 11, 6},
                      BenchmarkFile{"sample-queries/erleben-spikes/vertex-face/data_0_1.csv", 125, 11, 0},
                      BenchmarkFile{"sample-queries/erleben-spikes/edge-edge/data_0_0.csv", 125, 12, 21},
                      BenchmarkFile{"sample-queries/erleben-spikes/edge-edge/data_0_1.csv", 125, 4, 0},
                      BenchmarkFile{"sample-queries/erleben-wedges/vertex-face/data_0_0.csv", 125, 8, 0},
                      BenchmarkFile{"sample-queries/erleben-wedges/vertex-face/data_0_1.csv", 125, 6, 0},
                      BenchmarkFile{"sample-queries/erleben-wedges/edge-edge/data_0_0.csv", 125, 16, 4},
                      BenchmarkFile{"sample-queries/erleben-wedges/edge-edge/data_0_1.csv", 125, 4, 0},
                      BenchmarkFile{"sample-queries/erleben-cube-cliff-edges/vertex-face/data_0_0.csv", 125, 15, 45},
                      BenchmarkFile{"sample-queries/erleben-cube-cliff-edges/vertex-face/data_0_1.csv", 125, 7, 27},
                      BenchmarkFile{"sample-queries/erleben-cube-cliff-edges/edge-edge/data_0_0.csv", 125, 18, 42},
                      BenchmarkFile{"sample-queries/erleben-cube-cliff-edges/edge-edge/data_0_1.csv", 125, 20, 58}));

// One step of a cloth simulation (Belgrod et al.), truth from mma_bool/ found by the dataset's layout.
INSTANTIATE_TEST_SUITE_P(
    ClothFunnel, CcdBenchmark,
    ::testing::Values(BenchmarkFile{"cloth-funnel-step/cloth-funnel/queries/227vf.csv", 92, 27, 65},
                      BenchmarkFile{"cloth-funnel-step/cloth-funnel/queries/227ee.csv", 263, 107, 156}));

// A tighter tolerance trades time for false alarms; measured: none of 65 (vertex-face), 4 of 156 (edge-edge, the
// ones that exhaust max_boxes while ruling out a near-parallel sliding pair).
TEST(CcdBenchmarkTolerance, TighterToleranceCutsFunnelFalseAlarms) {
  WEFT_REQUIRE_VALIDATION();
  CcdSettings tight;
  tight.tolerance = 1e-8;
  const Counts vf = run(read_benchmark("cloth-funnel-step/cloth-funnel/queries/227vf.csv"), tight);
  EXPECT_EQ(vf.missed, 0);
  EXPECT_EQ(vf.false_alarms, 0);
  const Counts ee = run(read_benchmark("cloth-funnel-step/cloth-funnel/queries/227ee.csv"), tight);
  EXPECT_EQ(ee.missed, 0);
  EXPECT_LE(ee.false_alarms, 4);
}

// The unit triangle in z = 0, at rest.
const Points kTriangle = {Vec3::Zero(), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};

Points vertex_and_triangle(const Vec3& v) {
  Points p = kTriangle;
  p[0] = v;
  return p;
}

// The time of impact is a lower bound; how far below comes from the tolerance (1e-6 m codomain over a relative
// speed of 1-2 m per step gives <= 1e-6 in t; 1e-5 leaves room for the last split's halving).
constexpr double kToiSlack = 1e-5;

TEST(VertexFaceCcd, VertexThroughTheInteriorHitsAtHalfStep) {
  double toi = -1.0;
  ASSERT_TRUE(
      vertex_face_ccd(vertex_and_triangle({0.25, 0.25, 1.0}), vertex_and_triangle({0.25, 0.25, -1.0}), 0.0, &toi));
  EXPECT_LE(toi, 0.5);  // the exact impact is t = 1/2
  EXPECT_GE(toi, 0.5 - kToiSlack);
}

TEST(VertexFaceCcd, TimeOfImpactAtMinimumDistanceIsALowerBound) {
  // Falling from z = 1 to z = 0, it comes within 0.1 of the triangle at t = 0.9.
  double toi = -1.0;
  ASSERT_TRUE(
      vertex_face_ccd(vertex_and_triangle({0.25, 0.25, 1.0}), vertex_and_triangle({0.25, 0.25, 0.0}), 0.1, &toi));
  EXPECT_LE(toi, 0.9);
  EXPECT_GE(toi, 0.9 - kToiSlack);
}

TEST(VertexFaceCcd, TimeOfImpactBudgetKeepsALowerBound) {
  CcdSettings settings;
  settings.max_toi_boxes = 1;  // guard: refinement stops at once, the bound stays valid
  double toi = -1.0;
  ASSERT_TRUE(vertex_face_ccd(vertex_and_triangle({0.25, 0.25, 1.0}), vertex_and_triangle({0.25, 0.25, -1.0}), 0.0,
                              &toi, settings));
  EXPECT_LE(toi, 0.5);
}

TEST(VertexFaceCcd, NearMissAtAKnownDistance) {
  // Sliding across the triangle 1 mm above it.
  const Points t0 = vertex_and_triangle({-0.5, 0.25, 1e-3}), t1 = vertex_and_triangle({1.5, 0.25, 1e-3});
  double toi = -1.0;
  EXPECT_FALSE(vertex_face_ccd(t0, t1, 0.0, &toi));
  EXPECT_FALSE(vertex_face_ccd(t0, t1, 0.9e-3, &toi));
  ASSERT_TRUE(vertex_face_ccd(t0, t1, 1.1e-3, &toi));
  EXPECT_LE(toi, 0.25);  // it enters over the triangle's edge x = 0 at t = 1/4
  // Beside the triangle, in its plane: passing 1 mm beyond the hypotenuse x + y = 1.
  const double off = 0.5 + 1e-3 / std::sqrt(2.0);
  const Points s0 = vertex_and_triangle({off + 1, off - 1, 0}), s1 = vertex_and_triangle({off - 1, off + 1, 0});
  EXPECT_FALSE(vertex_face_ccd(s0, s1, 0.0, &toi));
  EXPECT_TRUE(vertex_face_ccd(s0, s1, 1.1e-3, &toi));
}

TEST(VertexFaceCcd, TouchAtTheEndOfTheStepOnAnEdge) {
  // Reaches the hypotenuse's midpoint exactly at t = 1: a root on two domain boundaries at once.
  double toi = -1.0;
  ASSERT_TRUE(vertex_face_ccd(vertex_and_triangle({0.5, 0.5, 1.0}), vertex_and_triangle({0.5, 0.5, 0.0}), 0.0, &toi));
  EXPECT_GE(toi, 1.0 - kToiSlack);
}

TEST(VertexFaceCcd, FarFromTheOriginTheRoundOffBoundStillHolds) {
  // The same pass-through 1e4 m from the origin, where the inclusion's round-off widening is ~5e-12 m.
  const Vec3 far(1e4, -1e4, 1e4);
  Points t0 = vertex_and_triangle({0.25, 0.25, 1.0}), t1 = vertex_and_triangle({0.25, 0.25, -1.0});
  for (Vec3& p : t0) p += far;
  for (Vec3& p : t1) p += far;
  double toi = -1.0;
  ASSERT_TRUE(vertex_face_ccd(t0, t1, 0.0, &toi));
  EXPECT_LE(toi, 0.5);
}

TEST(VertexFaceCcd, ZeroMotion) {
  double toi = -1.0;
  const Points on = vertex_and_triangle({0.25, 0.25, 0.0}), above = vertex_and_triangle({0.25, 0.25, 0.1});
  ASSERT_TRUE(vertex_face_ccd(on, on, 0.0, &toi));
  EXPECT_EQ(toi, 0.0);  // touching from the start: exactly t = 0, the first box's lower end
  EXPECT_FALSE(vertex_face_ccd(above, above, 0.0, &toi));
  EXPECT_TRUE(vertex_face_ccd(above, above, 0.11, &toi));
  // A degenerate (zero-area) triangle at rest, the vertex passing through its segment.
  const Points sliver0 = {Vec3(0.5, 1, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0, 0)};
  const Points sliver1 = {Vec3(0.5, -1, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0, 0)};
  EXPECT_TRUE(vertex_face_ccd(sliver0, sliver1, 0.0, &toi));
}

TEST(EdgeEdgeCcd, ParallelEdgesCrossing) {
  // Edge a along x falls from z = 1 to z = -1 through edge b, also along x, at rest: they overlap at t = 1/2.
  const Points t0 = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0.5, 0, 0), Vec3(1.5, 0, 0)};
  const Points t1 = {Vec3(0, 0, -1), Vec3(1, 0, -1), Vec3(0.5, 0, 0), Vec3(1.5, 0, 0)};
  double toi = -1.0;
  ASSERT_TRUE(edge_edge_ccd(t0, t1, 0.0, &toi));
  EXPECT_LE(toi, 0.5);
  EXPECT_GE(toi, 0.5 - kToiSlack);
  // The same 1 mm apart in y: no contact, unless closer than 1.1 mm counts.
  Points s0 = t0, s1 = t1;
  s0[0].y() = s0[1].y() = s1[0].y() = s1[1].y() = 1e-3;
  EXPECT_FALSE(edge_edge_ccd(s0, s1, 0.0, &toi));
  EXPECT_FALSE(edge_edge_ccd(s0, s1, 0.9e-3, &toi));
  EXPECT_TRUE(edge_edge_ccd(s0, s1, 1.1e-3, &toi));
}

TEST(EdgeEdgeCcd, EndpointTouchesAtTheEndOfTheStep) {
  // a's end a0 comes down onto the middle of b exactly at t = 1 (u = 0, v = 1/2).
  const Points t0 = {Vec3(1, 0, 1), Vec3(2, 0, 1), Vec3(1, -1, 0), Vec3(1, 1, 0)};
  const Points t1 = {Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(1, -1, 0), Vec3(1, 1, 0)};
  double toi = -1.0;
  ASSERT_TRUE(edge_edge_ccd(t0, t1, 0.0, &toi));
  EXPECT_GE(toi, 1.0 - kToiSlack);
  // Stopping 1 mm short: a miss.
  Points s1 = t1;
  s1[0].z() = s1[1].z() = 1e-3;
  EXPECT_FALSE(edge_edge_ccd(t0, s1, 0.0, &toi));
}

TEST(EdgeEdgeCcd, ZeroMotion) {
  const Points crossing = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0)};
  const Points apart = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0.2), Vec3(0, 1, 0.2)};
  double toi = -1.0;
  ASSERT_TRUE(edge_edge_ccd(crossing, crossing, 0.0, &toi));
  EXPECT_EQ(toi, 0.0);
  EXPECT_FALSE(edge_edge_ccd(apart, apart, 0.0, &toi));
  EXPECT_TRUE(edge_edge_ccd(apart, apart, 0.21, &toi));
}

TEST(Ccd, BoxBudgetGivesUpAsAContact) {
  // Guard: with a budget of one box, a query that needs refining is reported (conservatively) at t = 0.
  CcdSettings settings;
  settings.max_boxes = 1;
  double toi = -1.0;
  const Points t0 = vertex_and_triangle({0.25, 0.25, 1.0}), t1 = vertex_and_triangle({0.25, 0.25, -1.0});
  EXPECT_TRUE(vertex_face_ccd(t0, t1, 0.0, &toi, settings));
  EXPECT_EQ(toi, 0.0);
  // Far apart, the first box already rules it out.
  EXPECT_FALSE(vertex_face_ccd(vertex_and_triangle({5, 5, 5}), vertex_and_triangle({5, 5, 6}), 0.0, &toi, settings));
}

TEST(Ccd, NonFiniteInputIsAContactAtOnce) {
  double toi = -1.0;
  const Points nan = vertex_and_triangle({std::numeric_limits<double>::quiet_NaN(), 0, 0});
  EXPECT_TRUE(vertex_face_ccd(nan, kTriangle, 0.0, &toi));
  EXPECT_EQ(toi, 0.0);
  EXPECT_TRUE(edge_edge_ccd(kTriangle, nan, 0.0, &toi));
  EXPECT_THROW(vertex_face_ccd(kTriangle, kTriangle, -1.0, &toi), InternalError);
}

TEST(Ccd, ThreadSafeAndDeterministic) {
  WEFT_REQUIRE_VALIDATION();
  const QueryFile file = read_benchmark("cloth-funnel-step/cloth-funnel/queries/227ee.csv");
  auto answers = [&] {
    std::vector<double> out;
    for (const CcdQuery& q : file.queries) {
      double toi = -1.0;
      out.push_back(edge_edge_ccd(q.t0, q.t1, 0.0, &toi) ? toi : -1.0);
    }
    return out;
  };
  const std::vector<double> serial = answers();
  std::vector<std::vector<double>> parallel(4);
  std::vector<std::thread> threads;
  for (auto& p : parallel) threads.emplace_back([&p, &answers] { p = answers(); });
  for (std::thread& t : threads) t.join();
  for (const auto& p : parallel) EXPECT_EQ(p, serial);  // bit for bit: no shared state
}

// ---- readers -----------------------------------------------------------------------------------------------

TEST(CcdQueries, DyadicRationalsAreExact) {
  EXPECT_EQ(dyadic_to_double("3", "4"), 0.75);
  EXPECT_EQ(dyadic_to_double("-5", "1"), -5.0);
  EXPECT_EQ(dyadic_to_double("0", "8"), 0.0);
  EXPECT_EQ(dyadic_to_double("1", "162259276829213363391578010288128"), std::ldexp(1.0, -107));
  EXPECT_EQ(dyadic_to_double("6896999465383287", "36028797018963968"), std::ldexp(6896999465383287.0, -55));
  EXPECT_THROW(dyadic_to_double("3", "6"), std::invalid_argument);
  EXPECT_THROW(dyadic_to_double("3", "0"), std::invalid_argument);
  EXPECT_THROW(dyadic_to_double("1x", "2"), std::invalid_argument);
  EXPECT_THROW(dyadic_to_double("9007199254740993", "1"), std::invalid_argument);  // 2^53 + 1: 54 bits
}

TEST(CcdQueries, KindAndTruthFromTheLayout) {
  EXPECT_EQ(kind_from_path("a/vertex-face/data_0_0.csv"), QueryKind::kVertexFace);
  EXPECT_EQ(kind_from_path("a/edge-edge/data_0_0.csv"), QueryKind::kEdgeEdge);
  EXPECT_EQ(kind_from_path("queries/227vf.csv"), QueryKind::kVertexFace);
  EXPECT_EQ(kind_from_path("queries/227ee.csv"), QueryKind::kEdgeEdge);
  EXPECT_FALSE(kind_from_path("queries/data.csv").has_value());
  EXPECT_EQ(default_truth_path("set/queries/227vf.csv"), "set/mma_bool/227vf_mma_bool.json");
}

// A valid 7-column query (8 rows, truth 1) with `row` replaced on line `line` (1-based) when given.
std::string sample_query(int line = 0, const std::string& row = "") {
  std::string text;
  for (int i = 1; i <= 8; ++i) text += (i == line ? row : std::string("1,2,-3,4,0,1,1")) + "\n";
  return text;
}

std::string error_of(const std::string& csv, QueryKind kind, const std::string& truth = "") {
  try {
    read_query_file(csv, kind, truth);
  } catch (const InputError& e) {
    return std::string("input: ") + e.what();
  } catch (const IoError& e) {
    return std::string("io: ") + e.what();
  }
  return "no error";
}

TEST(CcdQueries, ReadsBothLayouts) {
  const std::string dir = test_support::fresh_temp_dir("weft_collide");
  test_support::write_file(dir + "/q.csv", sample_query());
  const QueryFile seven = read_query_file(dir + "/q.csv", QueryKind::kEdgeEdge);
  ASSERT_EQ(seven.queries.size(), 1u);
  EXPECT_TRUE(seven.queries[0].is_colliding);
  EXPECT_EQ(seven.queries[0].t1[3], Vec3(0.5, -0.75, 0.0));
  EXPECT_TRUE(seven.truth_path.empty());

  std::string six;
  for (int i = 0; i < 16; ++i) six += "1, 2, 3, 4, 5, 8\r\n";  // spaces and CRLF as some exports have
  test_support::write_file(dir + "/set/queries/9vf.csv", six);
  test_support::write_file(dir + "/set/mma_bool/9vf_mma_bool.json", "[true,\n false]");
  const QueryFile funnel = read_query_file(dir + "/set/queries/9vf.csv", QueryKind::kVertexFace);
  ASSERT_EQ(funnel.queries.size(), 2u);
  EXPECT_TRUE(funnel.queries[0].is_colliding);
  EXPECT_FALSE(funnel.queries[1].is_colliding);
  EXPECT_EQ(funnel.queries[1].t0[0], Vec3(0.5, 0.75, 0.625));
}

TEST(CcdQueries, BadFilesNameFileAndLine) {
  const std::string dir = test_support::fresh_temp_dir("weft_collide");
  auto expect_error = [&](const std::string& text, const std::string& message, const std::string& truth = "") {
    const std::string path = dir + "/bad.csv";
    test_support::write_file(path, text);
    const std::string error = error_of(path, QueryKind::kVertexFace, truth);
    EXPECT_NE(error.find(message), std::string::npos) << "expected '" << message << "' in: " << error;
  };
  expect_error(sample_query(3, "1,2,3,4,5"), "input: " + dir + "/bad.csv:3: expected 7 columns like line 1, got 5");
  expect_error(sample_query(2, "1,3,-3,4,0,1,1"), "bad.csv:2: column 1: denominator 3 is not a positive power of two");
  expect_error(sample_query(5, "1,2,-3,4,0,1,0"), "bad.csv:5: truth 0 differs from the query's first row (line 1)");
  expect_error(sample_query(4, "1,2,-3,4,0,1,7"), "bad.csv:4: column 7: expected the truth 0 or 1");
  expect_error(sample_query() + "1,2,3,4,5,8,1\n", "bad.csv:9: 9 rows, not a multiple of 8");
  expect_error("1,2,3\n", "bad.csv:1: expected 6 columns");
  EXPECT_NE(error_of(dir + "/none.csv", QueryKind::kEdgeEdge).find("io: " + dir + "/none.csv: cannot open"),
            std::string::npos);

  std::string six;
  for (int i = 0; i < 8; ++i) six += "1,2,3,4,5,8\n";
  const std::string beside = (fs::path(dir).parent_path() / "mma_bool" / "bad_mma_bool.json").string();
  expect_error(six, "io: " + beside + ": cannot open");
  test_support::write_file(dir + "/t.json", "[true, false]");
  expect_error(six, dir + "/t.json: 2 truth values for the 1 queries of", dir + "/t.json");
  test_support::write_file(dir + "/t.json", "[\ntrue,\n  nope]");
  expect_error(six, dir + "/t.json:3: not valid JSON", dir + "/t.json");
  test_support::write_file(dir + "/t.json", "[1]");
  expect_error(six, dir + "/t.json: element 0: expected true or false, got 1", dir + "/t.json");
}

}  // namespace
}  // namespace weft::collision
