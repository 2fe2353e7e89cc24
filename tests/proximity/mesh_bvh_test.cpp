// The refit hierarchy's feature pairs equal the all-pairs box test exactly: none missed, none twice, for point and
// swept boxes and after the mesh has moved far from the shape the tree was built on; the pair cache holds every
// pair a step needs while searching only now and then, and what it selects does not depend on its history.
#include "weft/proximity/mesh_bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "weft/collision/step_collisions.hpp"
#include "weft/core/closest_point.hpp"
#include "weft/core/error.hpp"
#include "weft/proximity/pair_cache.hpp"

namespace weft::proximity {
namespace {

// A 10 x 10 grid crumpled by random offsets of up to half a cell, so that distant parts of it overlap.
struct Crumpled {
  Vec3s x;
  Tris t;
  explicit Crumpled(unsigned seed, double amplitude) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) x.push_back(Vec3(0.1 * i + u(rng), u(rng), 0.1 * j + u(rng)));
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) {
        const int a = 10 * i + j;
        t.push_back({a, a + 10, a + 1});
        t.push_back({a + 1, a + 10, a + 11});
      }
  }
};

Box3 box_of(const Vec3s& x, std::initializer_list<int> vertices, double pad) {
  Box3 b;
  for (int v : vertices) b.extend(x[v]);
  b.min().array() -= pad;
  b.max().array() += pad;
  return b;
}

Box3 swept_box(const Vec3s& x0, const Vec3s& x1, std::initializer_list<int> vertices, double pad) {
  return box_of(x0, vertices, pad).merged(box_of(x1, vertices, pad));
}

// Every pair by brute force: the swept box of a vertex (x0 to x1) against that of a triangle, and of an edge
// against an edge, each grown by pad per vertex.
void all_pairs(const Vec3s& x0, const Vec3s& x1, const Tris& t, const std::vector<Edge>& e, double pad,
               std::set<std::pair<int, int>>& vf, std::set<std::pair<int, int>>& ee) {
  for (int p = 0; p < int(x0.size()); ++p)
    for (int f = 0; f < int(t.size()); ++f) {
      const Tri& tri = t[f];
      if (tri[0] == p || tri[1] == p || tri[2] == p) continue;
      if (swept_box(x0, x1, {p}, pad).intersects(swept_box(x0, x1, {tri[0], tri[1], tri[2]}, pad))) vf.insert({p, f});
    }
  for (int a = 0; a < int(e.size()); ++a)
    for (int b = a + 1; b < int(e.size()); ++b) {
      const Edge &ea = e[a], &eb = e[b];
      if (ea[0] == eb[0] || ea[0] == eb[1] || ea[1] == eb[0] || ea[1] == eb[1]) continue;
      if (swept_box(x0, x1, {ea[0], ea[1]}, pad).intersects(swept_box(x0, x1, {eb[0], eb[1]}, pad))) ee.insert({a, b});
    }
}

void expect_same(const FeaturePairs& found, const std::set<std::pair<int, int>>& vf,
                 const std::set<std::pair<int, int>>& ee) {
  const std::set<std::pair<int, int>> got_vf(found.vertex_face.begin(), found.vertex_face.end());
  const std::set<std::pair<int, int>> got_ee(found.edge_edge.begin(), found.edge_edge.end());
  EXPECT_EQ(found.vertex_face.size(), got_vf.size()) << "a vertex-face pair was visited twice";
  EXPECT_EQ(found.edge_edge.size(), got_ee.size()) << "an edge-edge pair was visited twice";
  EXPECT_EQ(got_vf, vf);
  EXPECT_EQ(got_ee, ee);
}

const PairTest kAll = [](int, int) { return true; };

TEST(MeshBvh, PairsEqualTheAllPairsBoxTest) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Crumpled rest(seed, 0.0), moved(seed, 0.08);
    MeshBvh bvh(rest.t, rest.x);  // built on the flat grid, refit to the crumpled one
    const double pad = 0.01;
    bvh.refit(moved.x, pad);
    std::set<std::pair<int, int>> vf, ee;
    all_pairs(moved.x, moved.x, moved.t, bvh.edges(), pad, vf, ee);
    ASSERT_GT(vf.size() + ee.size(), 100u);  // the crumpling makes many distant parts overlap
    expect_same(bvh.pairs(kAll, kAll), vf, ee);
  }
}

TEST(MeshBvh, SweptBoxesHoldBothEnds) {
  const Crumpled a(7, 0.05), b(8, 0.05);
  MeshBvh bvh(a.t, a.x);
  bvh.refit(a.x, b.x, 0.002);
  std::set<std::pair<int, int>> vf, ee;
  all_pairs(a.x, b.x, a.t, bvh.edges(), 0.002, vf, ee);
  ASSERT_GT(vf.size() + ee.size(), 20u);
  expect_same(bvh.pairs(kAll, kAll), vf, ee);
}

// The pairs that come within `reach` at one of `samples` + 1 evenly spaced times of the step x0 -> x1 (each one
// surely comes that close, so the cache must hold it).
void close_pairs(const Vec3s& x0, const Vec3s& x1, const Tris& t, const std::vector<Edge>& e, double reach, int samples,
                 std::set<std::pair<int, int>>& vf, std::set<std::pair<int, int>>& ee) {
  for (int k = 0; k <= samples; ++k) {
    const double s = double(k) / samples;
    Vec3s x(x0.size());
    for (size_t i = 0; i < x.size(); ++i) x[i] = x0[i] + s * (x1[i] - x0[i]);
    for (int p = 0; p < int(x.size()); ++p)
      for (int f = 0; f < int(t.size()); ++f) {
        const Tri& tri = t[f];
        if (tri[0] == p || tri[1] == p || tri[2] == p) continue;
        if ((x[p] - closest_point_on_triangle(x[p], x[tri[0]], x[tri[1]], x[tri[2]]).point).norm() < reach)
          vf.insert({p, f});
      }
    for (int a = 0; a < int(e.size()); ++a)
      for (int b = a + 1; b < int(e.size()); ++b) {
        const Edge &ea = e[a], &eb = e[b];
        if (ea[0] == eb[0] || ea[0] == eb[1] || ea[1] == eb[0] || ea[1] == eb[1]) continue;
        const SegmentPoints c = closest_points_on_segments(x[ea[0]], x[ea[1]], x[eb[0]], x[eb[1]]);
        const Vec3 gap = x[ea[0]] + c.s * (x[ea[1]] - x[ea[0]]) - x[eb[0]] - c.u * (x[eb[1]] - x[eb[0]]);
        if (gap.norm() < reach) ee.insert({a, b});
      }
  }
}

TEST(PairCache, HoldsEveryPairEachStepNeedsAndSearchesSeldom) {
  // 40 steps of a crumpling grid that also falls 5 mm per step: every pair that comes within twice the pad during a
  // step (found at 11 times of it) is selected, with each list sorted, and the pairs of few vertices are
  // searched again (the fall does not count).
  const Crumpled rest(9, 0.0), far(9, 0.06);
  const double pad = 0.01;
  PairCache cache(rest.t, rest.x, 0.01);
  Vec3s x0 = rest.x;
  size_t needed = 0;
  for (int step = 1; step <= 40; ++step) {
    Vec3s x1(x0.size());
    for (size_t i = 0; i < x0.size(); ++i)
      x1[i] = rest.x[i] + (far.x[i] - rest.x[i]) * (step / 40.0) - Vec3(0, 5e-3 * step, 0);
    cache.begin_step(x0, x1);
    cache.cover(x0, x1, pad);
    std::set<std::pair<int, int>> vf, ee;
    close_pairs(x0, x1, rest.t, cache.bvh().edges(), 2 * pad, 10, vf, ee);
    needed += vf.size() + ee.size();
    const FeaturePairs got = cache.select(nullptr, {}, kAll, kAll);
    EXPECT_TRUE(std::is_sorted(got.vertex_face.begin(), got.vertex_face.end()));
    EXPECT_TRUE(std::is_sorted(got.edge_edge.begin(), got.edge_edge.end()));
    const std::set<std::pair<int, int>> got_vf(got.vertex_face.begin(), got.vertex_face.end());
    const std::set<std::pair<int, int>> got_ee(got.edge_edge.begin(), got.edge_edge.end());
    for (const auto& p : vf) EXPECT_TRUE(got_vf.count(p)) << "step " << step << ": vertex " << p.first;
    for (const auto& p : ee) EXPECT_TRUE(got_ee.count(p)) << "step " << step << ": edges " << p.first;
    x0 = x1;
  }
  EXPECT_GT(needed, 200u);  // the crumpling brings many pairs that close
  // Searched for fewer than a fifth of the 40 x 100 vertex steps (412 now), yet more than once.
  EXPECT_LT(cache.searched_vertices(), static_cast<long long>(40 * rest.x.size() / 5));
  EXPECT_GT(cache.searches(), 1);  // the crumpling does make it search again
}

// A vertex above a triangle, both still, then both moving toward each other along the diagonal of their boxes (so
// no box grows) until the vertex passes through the triangle; `filler` adds a grid far away.
struct DiagonalApproach {
  Vec3s x0, x1;
  Tris t;
  explicit DiagonalApproach(bool filler, double pad) {
    const Vec3 n = Vec3(1, 1, 1).normalized(), u = Vec3(1, -1, 0).normalized(), w = n.cross(u);
    x0 = {-0.5 * u - 0.3 * w, 0.5 * u - 0.3 * w, 0.6 * w, 0.13 * n, 0.13 * n + Vec3(3, 0, 0), 0.13 * n + Vec3(3, 1, 0)};
    t = {{0, 1, 2}, {3, 4, 5}};
    if (filler) {
      const Crumpled far(1, 0.0);
      for (const Tri& f : far.t) t.push_back({f[0] + 6, f[1] + 6, f[2] + 6});
      for (const Vec3& p : far.x) x0.push_back(p + Vec3(10, 10, 10));
    }
    x1 = x0;
    const Vec3 along = 0.98 * pad * Vec3(1, 1, 1);  // inside the box of the wide pad, toward the other
    for (int i : {0, 1, 2}) x1[i] += along;
    x1[3] -= along;
  }
};

TEST(PairCache, ALaterSelectOfTheStepHoldsThePairsOfVerticesSearchedAgain) {
  // A select over the whole list at a wide pad, everything still; then a cover of the step's collision pass (pad 0)
  // in which the vertex and the triangle move toward each other and meet. Each box stays inside its first one, yet
  // the paths leave their rooms (balls): the cover searches their pairs again, and the select must hold the new
  // pair, as the vertex passes through the triangle. Both with a partial search (a grid far away makes the four
  // vertices few) and a whole one.
  const double wide = 0.05;
  for (bool filler : {true, false}) {
    const DiagonalApproach scene(filler, wide);
    ASSERT_TRUE(collision::vertex_face_meets(scene.x0, scene.x1, 3, scene.t[0], 0.0));
    PairCache cache(scene.t, scene.x0, 0.01);
    cache.begin_step(scene.x0, scene.x0);
    cache.cover(scene.x0, scene.x0, wide);
    const FeaturePairs first = cache.select(nullptr, {}, kAll, kAll);
    ASSERT_FALSE(std::count(first.vertex_face.begin(), first.vertex_face.end(), std::pair<int, int>(3, 0)));
    const long long searched = cache.searched_vertices();
    cache.cover(scene.x0, scene.x1, 0.0);
    EXPECT_EQ(cache.searched_vertices() - searched, filler ? 4 : static_cast<long long>(scene.x0.size()));
    const FeaturePairs later = cache.select(nullptr, {}, kAll, kAll);
    EXPECT_TRUE(std::count(later.vertex_face.begin(), later.vertex_face.end(), std::pair<int, int>(3, 0)))
        << (filler ? "after a partial search" : "after a whole search");
  }
}

TEST(PairCache, ARestoredCacheSelectsAsTheOriginal) {
  // A cache carried through 20 steps of crumpling, and one restored from its state, select the same pairs in the
  // same order over the next 10 steps: the state holds all of the list's history that shows (a checkpoint keeps
  // it). One searched afresh at step 20 selects other pairs: the history does show.
  const Crumpled rest(4, 0.0), far(4, 0.07);
  const auto at = [&](int step) {
    Vec3s x(rest.x.size());
    for (size_t i = 0; i < x.size(); ++i) x[i] = rest.x[i] + (far.x[i] - rest.x[i]) * (step / 30.0);
    return x;
  };
  const PairTest even = [](int a, int b) { return (a + b) % 2 == 0; };
  const auto step_of = [&](PairCache& c, int step) {
    c.begin_step(at(step - 1), at(step));
    c.cover(at(step - 1), at(step), 0.005);
    return c.select(nullptr, {}, even, even);
  };
  PairCache carried(rest.t, rest.x, 0.01);
  for (int step = 1; step <= 20; ++step) step_of(carried, step);
  PairCache restored(rest.t, rest.x, 0.01), fresh(rest.t, rest.x, 0.01);
  restored.restore(carried.state());
  bool is_fresh_different = false;
  for (int step = 21; step <= 30; ++step) {
    const FeaturePairs a = step_of(carried, step), b = step_of(restored, step), c = step_of(fresh, step);
    ASSERT_GT(a.vertex_face.size() + a.edge_edge.size(), 10u);
    EXPECT_EQ(a.vertex_face, b.vertex_face) << "step " << step;
    EXPECT_EQ(a.edge_edge, b.edge_edge) << "step " << step;
    is_fresh_different = is_fresh_different || c.vertex_face != a.vertex_face || c.edge_edge != a.edge_edge;
  }
  EXPECT_TRUE(is_fresh_different);
  PairList bad = carried.state();
  bad.vertex_face.emplace_back(0, 100000);
  EXPECT_THROW(restored.restore(bad), InputError);
}

TEST(MeshBvh, DirtyPairsAreThePairsWithADirtyVertex) {
  // The queries of the triangles holding dirty vertices find exactly the pairs of a full traversal that have one,
  // each once.
  const Crumpled rest(6, 0.0), moved(6, 0.08);
  MeshBvh bvh(rest.t, rest.x);
  bvh.refit(moved.x, 0.02);
  std::vector<char> dirty(rest.x.size(), 0);
  for (int v : {3, 27, 28, 55, 91}) dirty[v] = 1;
  const FeaturePairs all = bvh.pairs(kAll, kAll);
  std::set<std::pair<int, int>> vf, ee;
  for (const auto& [p, f] : all.vertex_face)
    if (dirty[p] || dirty[rest.t[f][0]] || dirty[rest.t[f][1]] || dirty[rest.t[f][2]]) vf.insert({p, f});
  for (const auto& [a, b] : all.edge_edge) {
    const Edge &ea = bvh.edges()[a], &eb = bvh.edges()[b];
    if (dirty[ea[0]] || dirty[ea[1]] || dirty[eb[0]] || dirty[eb[1]]) ee.insert({a, b});
  }
  ASSERT_GT(vf.size() + ee.size(), 50u);
  expect_same(bvh.pairs(kAll, kAll, &dirty), vf, ee);
}

TEST(MeshBvh, RefittingAFewVerticesEqualsRefittingAll) {
  // New boxes for a few vertices, far from where they were: the pairs are those of a tree refit to all the boxes.
  const Crumpled rest(9, 0.0), moved(9, 0.08);
  const double pad = 0.02;
  MeshBvh few(rest.t, rest.x), all(rest.t, rest.x);
  few.refit(rest.x, pad);
  Vec3s x = rest.x;
  std::vector<int> vertices;
  std::vector<Box3> boxes;
  for (int v : {0, 12, 45, 46, 99}) {
    x[v] = moved.x[v] + Vec3(0.0, 0.3, 0.0);  // lifted onto the other side of the sheet's neighbours
    vertices.push_back(v);
    boxes.push_back(box_of(x, {v}, pad));
  }
  few.refit(vertices, boxes);
  all.refit(x, pad);
  std::set<std::pair<int, int>> vf, ee;
  all_pairs(x, x, rest.t, all.edges(), pad, vf, ee);
  const FeaturePairs by_all = all.pairs(kAll, kAll);
  expect_same(by_all, vf, ee);
  expect_same(few.pairs(kAll, kAll), vf, ee);
  // And what changed shows in the pairs: the lifted vertices' flat neighbours are no longer near them.
  MeshBvh flat(rest.t, rest.x);
  flat.refit(rest.x, pad);
  EXPECT_NE(flat.pairs(kAll, kAll).vertex_face, by_all.vertex_face);
}

TEST(MeshBvh, TheNarrowTestDecidesAndTheOrderIsFixed) {
  const Crumpled rest(4, 0.0), moved(4, 0.08);
  MeshBvh bvh(rest.t, rest.x);
  bvh.refit(moved.x, 0.01);
  const FeaturePairs all = bvh.pairs(kAll, kAll);
  const FeaturePairs even = bvh.pairs([](int p, int) { return p % 2 == 0; }, [](int a, int) { return a % 2 == 0; });
  EXPECT_EQ(even.vertex_face_candidates, all.vertex_face_candidates);
  EXPECT_EQ(even.edge_edge_candidates, all.edge_edge_candidates);
  std::vector<std::pair<int, int>> expected;
  for (const auto& p : all.vertex_face)
    if (p.first % 2 == 0) expected.push_back(p);
  EXPECT_EQ(even.vertex_face, expected);  // same traversal order, run twice
}

}  // namespace
}  // namespace weft::proximity
