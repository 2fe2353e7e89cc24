// The intersection audit: exact predicates, the exact triangle test against an independent separating-axis test,
// and the BVH audit against all pairs.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>

#include "weft/collision/predicates.hpp"
#include "weft/collision/triangle_intersection.hpp"
#include "weft/failsafe/intersection_audit.hpp"
#include "weft/proximity/bvh.hpp"

namespace weft::failsafe {
using namespace weft::proximity;
using namespace weft::collision;
namespace {

TEST(Predicates, Orient3dSignConvention) {
  EXPECT_EQ(orient3d(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)), 1);  // on the normal's side
  EXPECT_EQ(orient3d(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, -1)), -1);
  EXPECT_EQ(orient3d(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 7, 0)), 0);
  EXPECT_EQ(orient2d(Vec3(0, 0, 9), Vec3(1, 0, 9), Vec3(0, 1, 9), 0, 1), 1);
}

TEST(Predicates, Orient3dIsExactOnNearlyCoplanarPoints) {
  // Shewchuk's hard case lifted to 3D: the plane x = y through (12, 12, 0), (24, 24, 0), (0, 0, 1), and points
  // (0.5 + i eps, 0.5 + j eps, 0.3) with eps = 2^-53, off it by (i - j) eps. The differences from (12, 12, 0) lose
  // those bits in double, so only exact arithmetic gets the sign, sign(i - j) (the plane's normal is (12, -12, 0)).
  const Vec3 b(12, 12, 0), c(24, 24, 0), e(0, 0, 1);
  const double eps = std::ldexp(1.0, -53);
  int lost_by_doubles = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const Vec3 d(0.5 + i * eps, 0.5 + j * eps, 0.3);
      const int expected = i > j ? 1 : (i < j ? -1 : 0);
      ASSERT_EQ(orient3d_exact(b, c, e, d), expected);
      ASSERT_EQ(orient3d(b, c, e, d), expected) << i << ", " << j;
      const double naive = (c - b).cross(e - b).dot(d - b);
      lost_by_doubles += (naive > 0 ? 1 : (naive < 0 ? -1 : 0)) != expected;
    }
  EXPECT_GT(lost_by_doubles, 1000);  // the naive sign is wrong for most of these: the test means something
  // And random nearly coplanar points far from the origin agree with the rational determinant.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const Vec3 shift = Vec3::Constant(1e6 * u(rng));
    const Vec3 p = shift + Vec3(u(rng), u(rng), u(rng)), q = p + Vec3(u(rng), u(rng), u(rng)),
               r = p + Vec3(u(rng), u(rng), u(rng));
    const Vec3 d = p + u(rng) * (q - p) + u(rng) * (r - p);
    ASSERT_EQ(orient3d(p, q, r, d), orient3d_exact(p, q, r, d)) << "trial " << trial;
  }
}

// Independent reference for well-separated random triangles: the separating axis theorem in double (normals and
// the 9 edge-edge cross products). Only used where no projection gap is within 1e-9, so rounding cannot flip it.
int sat_reference(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  std::vector<Vec3> axes = {(a[1] - a[0]).cross(a[2] - a[0]), (b[1] - b[0]).cross(b[2] - b[0])};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) axes.push_back((a[(i + 1) % 3] - a[i]).cross(b[(j + 1) % 3] - b[j]));
  bool near = false;
  for (const Vec3& n : axes) {
    if (n.norm() < 1e-6) continue;
    const Vec3 m = n.normalized();
    double lo_a = 1e300, hi_a = -1e300, lo_b = 1e300, hi_b = -1e300;
    for (int k = 0; k < 3; ++k) {
      lo_a = std::min(lo_a, a[k].dot(m));
      hi_a = std::max(hi_a, a[k].dot(m));
      lo_b = std::min(lo_b, b[k].dot(m));
      hi_b = std::max(hi_b, b[k].dot(m));
    }
    const double gap = std::max(lo_b - hi_a, lo_a - hi_b);
    if (gap > 1e-9) return 0;
    if (gap > -1e-9) near = true;
  }
  return near ? -1 : 1;  // -1: too close to call
}

TEST(TriangleIntersection, MatchesTheSeparatingAxisTestOnRandomTriangles) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int meets = 0, compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<Vec3, 3> a, b;
    for (auto& p : a) p = Vec3(u(rng), u(rng), u(rng));
    for (auto& p : b) p = Vec3(u(rng), u(rng), u(rng)) * 0.7 + Vec3(0.3, 0, 0);
    const int expected = sat_reference(a, b);
    if (expected < 0) continue;
    ++compared;
    const bool got = triangles_intersect(a[0], a[1], a[2], b[0], b[1], b[2]);
    ASSERT_EQ(got, expected == 1) << "trial " << trial;
    meets += got;
  }
  EXPECT_GT(compared, 19000);
  EXPECT_GT(meets, 1000);  // both outcomes are well represented
  EXPECT_LT(meets, compared - 1000);
}

TEST(TriangleIntersection, TouchingAndCoplanarCases) {
  const Vec3 o(0, 0, 0), x(1, 0, 0), y(0, 1, 0);
  // A vertex exactly on the other's interior: touching is intersecting.
  EXPECT_TRUE(triangles_intersect(o, x, y, Vec3(0.25, 0.25, 0), Vec3(0.25, 0.25, 1), Vec3(1, 1, 1)));
  // The same a hair above: apart.
  EXPECT_FALSE(triangles_intersect(o, x, y, Vec3(0.25, 0.25, 1e-300), Vec3(0.25, 0.25, 1), Vec3(1, 1, 1)));
  // Coplanar, overlapping; coplanar, apart; coplanar, one inside the other.
  EXPECT_TRUE(triangles_intersect(o, x, y, Vec3(0.4, 0.4, 0), Vec3(2, 0.4, 0), Vec3(0.4, 2, 0)));
  EXPECT_FALSE(triangles_intersect(o, x, y, Vec3(0.6, 0.6, 0), Vec3(2, 0.6, 0), Vec3(0.6, 2, 0)));
  EXPECT_TRUE(triangles_intersect(o, x, y, Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0), Vec3(0.1, 0.2, 0)));
  // Edges crossing through each other (a cross), no vertex inside the other.
  EXPECT_TRUE(triangles_intersect(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, -1, 0.5), Vec3(0, 1, 0.5),
                                  Vec3(0, 0, -1)));
  // A degenerate (collinear) triangle through the other's interior.
  EXPECT_TRUE(triangles_intersect(o, x, y, Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 0), Vec3(0.2, 0.2, 1)));
}

// Two grids: a horizontal sheet and a vertical one that crosses it along a line.
struct CrossingSheets {
  Vec3s x;
  Tris triangles;
  CrossingSheets(int n) {
    for (int sheet = 0; sheet < 2; ++sheet) {
      const int base = static_cast<int>(x.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          const double s = double(i) / n, t = double(j) / n;
          x.push_back(sheet == 0 ? Vec3(s, 0.013, t) : Vec3(s * 0.9 + 0.05, t - 0.5, 0.31));
        }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int v = base + i * (n + 1) + j;
          triangles.push_back({v, v + n + 1, v + 1});
          triangles.push_back({v + 1, v + n + 1, v + n + 2});
        }
    }
  }
};

TEST(IntersectionAudit, FindsEveryCrossingPairThatAllPairsFind) {
  const CrossingSheets s(8);
  int brute = 0;
  for (size_t f = 0; f < s.triangles.size(); ++f)
    for (size_t g = f + 1; g < s.triangles.size(); ++g) {
      const Tri &a = s.triangles[f], &b = s.triangles[g];
      bool shared = false;
      for (int i : a)
        for (int j : b) shared = shared || i == j;
      if (!shared) brute += triangles_intersect(s.x[a[0]], s.x[a[1]], s.x[a[2]], s.x[b[0]], s.x[b[1]], s.x[b[2]]);
    }
  const AuditReport r = audit_self_intersections(s.x, s.triangles);
  EXPECT_EQ(r.intersecting_pairs, brute);
  EXPECT_GT(brute, 8);  // the crossing line cuts at least one triangle pair per column
  for (const auto& p : r.pairs) EXPECT_LT(p.first, p.second);
}

TEST(IntersectionAudit, AFlatSheetHasNone) {
  CrossingSheets s(16);
  s.triangles.resize(s.triangles.size() / 2);  // the horizontal sheet only
  const AuditReport r = audit_self_intersections(s.x, s.triangles);
  EXPECT_EQ(r.intersecting_pairs, 0);
  EXPECT_GT(r.candidate_pairs, 0);  // boxes of triangles a row apart touch: the exact test did run
}

TEST(IntersectionAudit, RefitToNewPositionsEqualsABuildAtThem) {
  // Built with the vertical sheet lifted clear of the other, then audited where it crosses it, and back.
  const CrossingSheets s(12);
  Vec3s apart = s.x;
  for (size_t i = apart.size() / 2; i < apart.size(); ++i) apart[i].y() += 2.0;
  IntersectionAudit audit(apart, s.triangles);
  EXPECT_EQ(audit.run(apart).intersecting_pairs, 0);
  const AuditReport crossing = audit.run(s.x), built = audit_self_intersections(s.x, s.triangles);
  EXPECT_GT(built.intersecting_pairs, 8);
  EXPECT_EQ(crossing.pairs, built.pairs);
  EXPECT_EQ(crossing.candidate_pairs, built.candidate_pairs);
  EXPECT_EQ(audit.run(apart).intersecting_pairs, 0);
}

TEST(IntersectionAudit, SameAnswerAtAnyThreadCount) {
  const CrossingSheets s(24);
  AuditReport one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = audit_self_intersections(s.x, s.triangles);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = audit_self_intersections(s.x, s.triangles);
  }
  EXPECT_EQ(one.pairs, two.pairs);
  EXPECT_EQ(one.candidate_pairs, two.candidate_pairs);
}

}  // namespace
}  // namespace weft::failsafe
