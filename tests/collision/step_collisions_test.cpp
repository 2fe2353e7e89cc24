// The whole broad + narrow phase on the Scalable-CCD cloth-funnel step (frames 227 -> 228): every pair the
// dataset's ground truth says collides is found.
#include "weft/collision/step_collisions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "ply.hpp"
#include "weft/collision/ccd.hpp"
#include "weft/core/closest_point.hpp"

namespace weft::collision {
using namespace weft::proximity;
namespace {

namespace fs = std::filesystem;

fs::path funnel() {
  return fs::path(WEFT_SOURCE_DIR) / ".." / "shared" / "validation" / "ccd" / "cloth-funnel-step" / "cloth-funnel";
}

// The dataset's colliding pairs: box id pairs with their mma_bool truth.
std::vector<std::pair<long, long>> true_pairs(const std::string& kind) {
  const nlohmann::json boxes = nlohmann::json::parse(std::ifstream(funnel() / "boxes" / ("227" + kind + ".json")));
  const nlohmann::json truth =
      nlohmann::json::parse(std::ifstream(funnel() / "mma_bool" / ("227" + kind + "_mma_bool.json")));
  EXPECT_EQ(boxes.size(), truth.size());
  std::vector<std::pair<long, long>> out;
  for (size_t k = 0; k < boxes.size() && k < truth.size(); ++k)
    if (truth[k].get<bool>()) out.emplace_back(boxes[k][0].get<long>(), boxes[k][1].get<long>());
  return out;
}

TEST(StepCollisions, FindsEveryCollidingPairOfTheClothFunnelStep) {
  if (!fs::exists(funnel())) GTEST_SKIP() << "validation data missing: " << funnel().string();
  const test::PlyMesh a = test::read_binary_ply((funnel() / "frames" / "227.ply").string());
  const test::PlyMesh b = test::read_binary_ply((funnel() / "frames" / "228.ply").string());
  ASSERT_EQ(a.vertices.size(), 9450u);
  ASSERT_EQ(a.triangles.size(), 18484u);
  ASSERT_EQ(a.triangles, b.triangles);
  const std::vector<Edge> edges = unique_edges(a.triangles);
  const long nv = long(a.vertices.size()), ne = long(edges.size());

  const auto start = std::chrono::steady_clock::now();
  const StepCollisions found = step_collisions(a.vertices, b.vertices, a.triangles, 0.0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("  [measured] candidates vf %lld ee %lld, found vf %zu ee %zu, %.3f s\n", found.vertex_face_candidates,
              found.edge_edge_candidates, found.vertex_face.size(), found.edge_edge.size(), seconds);

  const std::vector<std::pair<long, long>> vf = true_pairs("vf"), ee = true_pairs("ee");
  EXPECT_EQ(vf.size(), 27u);  // the dataset's README
  EXPECT_EQ(ee.size(), 107u);
  for (const auto& [v, id] : vf) {  // ids: vertex v, face nV + nE + f
    const int f = int(id - nv - ne);
    ASSERT_TRUE(v >= 0 && v < nv && f >= 0 && f < long(a.triangles.size())) << v << ", " << id;
    EXPECT_TRUE(std::binary_search(found.vertex_face.begin(), found.vertex_face.end(), std::make_pair(int(v), f)))
        << "missed vertex " << v << " face " << f;
  }
  for (const auto& [i, j] : ee) {  // ids: edge nV + e
    const int e0 = int(std::min(i, j) - nv), e1 = int(std::max(i, j) - nv);
    ASSERT_TRUE(e0 >= 0 && e1 < ne) << i << ", " << j;
    EXPECT_TRUE(std::binary_search(found.edge_edge.begin(), found.edge_edge.end(), std::make_pair(e0, e1)))
        << "missed edges " << e0 << ", " << e1;
  }
}

// Every candidate through the CCD itself (with the step's settings), without the bounds that spare most of them.
StepCollisions ccd_on_every_candidate(const Vec3s& x0, const Vec3s& x1, const Tris& t, double min_distance) {
  MeshBvh bvh(t, x0);
  bvh.refit(x0, x1, 0.5 * min_distance);
  const std::vector<Edge>& e = bvh.edges();
  StepCollisions out = bvh.pairs(
      [&](int p, int f) {
        return vertex_face_ccd({x0[p], x0[t[f][0]], x0[t[f][1]], x0[t[f][2]]},
                               {x1[p], x1[t[f][0]], x1[t[f][1]], x1[t[f][2]]}, min_distance, nullptr,
                               step_ccd_settings());
      },
      [&](int i, int j) {
        return edge_edge_ccd({x0[e[i][0]], x0[e[i][1]], x0[e[j][0]], x0[e[j][1]]},
                             {x1[e[i][0]], x1[e[i][1]], x1[e[j][0]], x1[e[j][1]]}, min_distance, nullptr,
                             step_ccd_settings());
      });
  std::sort(out.vertex_face.begin(), out.vertex_face.end());
  std::sort(out.edge_edge.begin(), out.edge_edge.end());
  return out;
}

// The smallest distance of a pair over the step, from 4000 steps of t, less what the pair can close between two of
// them (half a step times its largest relative vertex displacement): a rigorous lower bound, by brute force.
double least_gap(const std::array<Vec3, 4>& a, const std::array<Vec3, 4>& b, bool is_vertex_face) {
  const int split = is_vertex_face ? 1 : 2, n = 4000;
  double far = 0.0, least = 1e30;
  for (int i = 0; i < split; ++i)
    for (int j = split; j < 4; ++j) far = std::max(far, ((b[i] - a[i]) - (b[j] - a[j])).norm());
  for (int k = 0; k <= n; ++k) {
    std::array<Vec3, 4> p;
    for (int q = 0; q < 4; ++q) p[q] = a[q] + (double(k) / n) * (b[q] - a[q]);
    double d;
    if (is_vertex_face) {
      d = (p[0] - closest_point_on_triangle(p[0], p[1], p[2], p[3]).point).norm();
    } else {
      const SegmentPoints c = closest_points_on_segments(p[0], p[1], p[2], p[3]);
      d = (p[0] + c.s * (p[1] - p[0]) - p[2] - c.u * (p[3] - p[2])).norm();
    }
    least = std::min(least, d);
  }
  return least - 0.5 * far / n;
}

// `bounded` holds a subset of `full` (CCD on every candidate), and what it leaves out stays farther apart than d:
// the CCD's false alarms (it reports pairs that come within its tolerance of touching).
void expect_only_false_alarms_left_out(const StepCollisions& bounded, const StepCollisions& full, const Vec3s& x0,
                                       const Vec3s& x1, const Tris& t, double d) {
  const std::vector<Edge> e = unique_edges(t);
  for (const auto& p : bounded.vertex_face)
    EXPECT_TRUE(std::binary_search(full.vertex_face.begin(), full.vertex_face.end(), p));
  for (const auto& p : bounded.edge_edge)
    EXPECT_TRUE(std::binary_search(full.edge_edge.begin(), full.edge_edge.end(), p));
  for (const auto& [v, f] : full.vertex_face) {
    if (std::binary_search(bounded.vertex_face.begin(), bounded.vertex_face.end(), std::make_pair(v, f))) continue;
    EXPECT_GT(
        least_gap({x0[v], x0[t[f][0]], x0[t[f][1]], x0[t[f][2]]}, {x1[v], x1[t[f][0]], x1[t[f][1]], x1[t[f][2]]}, true),
        d)
        << "vertex " << v << " face " << f;
  }
  for (const auto& [i, j] : full.edge_edge) {
    if (std::binary_search(bounded.edge_edge.begin(), bounded.edge_edge.end(), std::make_pair(i, j))) continue;
    EXPECT_GT(least_gap({x0[e[i][0]], x0[e[i][1]], x0[e[j][0]], x0[e[j][1]]},
                        {x1[e[i][0]], x1[e[i][1]], x1[e[j][0]], x1[e[j][1]]}, false),
              d)
        << "edges " << i << ", " << j;
  }
}

TEST(StepCollisions, TheDistanceBoundsDropOnlyPairsThatStayApart) {
  // Two stacked 12 x 12 layers 1 mm apart (parallel edges everywhere), jittered and closing at random speeds, and
  // the funnel step when its data is there: the search with its distance bounds and coplanarity test finds what CCD
  // on every candidate finds, but for pairs a brute-force scan of the step shows apart (CCD false alarms).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    Vec3s x0, x1;
    Tris t;
    for (int layer = 0; layer < 2; ++layer) {
      const int base = int(x0.size());
      for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) {
          x0.push_back(Vec3(0.02 * i, 1e-3 * layer + 2e-4 * u(rng), 0.02 * j));
          x1.push_back(x0.back() + Vec3(1e-3 * u(rng), -1.5e-3 * layer + 1e-3 * u(rng), 1e-3 * u(rng)));
        }
      for (int i = 0; i < 11; ++i)
        for (int j = 0; j < 11; ++j) {
          const int a = base + 12 * i + j;
          t.push_back({a, a + 12, a + 1});
          t.push_back({a + 1, a + 12, a + 13});
        }
    }
    for (double d : {0.0, 5e-4}) {
      const StepCollisions bounded = step_collisions(x0, x1, t, d), full = ccd_on_every_candidate(x0, x1, t, d);
      ASSERT_GT(bounded.vertex_face.size() + bounded.edge_edge.size(), 10u);  // the layers do collide
      expect_only_false_alarms_left_out(bounded, full, x0, x1, t, d);
    }
  }
  if (!fs::exists(funnel())) GTEST_SKIP() << "validation data missing: " << funnel().string();
  const test::PlyMesh a = test::read_binary_ply((funnel() / "frames" / "227.ply").string());
  const test::PlyMesh b = test::read_binary_ply((funnel() / "frames" / "228.ply").string());
  const StepCollisions bounded = step_collisions(a.vertices, b.vertices, a.triangles, 0.0);
  const StepCollisions full = ccd_on_every_candidate(a.vertices, b.vertices, a.triangles, 0.0);
  expect_only_false_alarms_left_out(bounded, full, a.vertices, b.vertices, a.triangles, 0.0);
}

TEST(StepCollisions, UniqueEdgesAreSortedByMaxThenMinVertex) {
  const std::vector<Edge> e = unique_edges({{0, 1, 2}, {2, 1, 3}});
  const std::vector<Edge> expected = {{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}};
  EXPECT_EQ(e, expected);
}

TEST(StepCollisions, ATriangleThroughATriangleIsFoundAndNeighboursAreNot) {
  // Triangle 0 in z = 0; a small triangle (vertices 3, 5, 6) inside its footprint falls through it; triangle 1
  // shares vertices with triangle 0 and lies away from the fall. (Every vertex is in a triangle: cloth meshes
  // have no loose vertices, mesh_import rejects them.)
  const Vec3s x0 = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 0.5}, {1, 1, 0}, {0.3, 0.2, 0.5}, {0.2, 0.3, 0.5}};
  Vec3s x1 = x0;
  for (int v : {3, 5, 6}) x1[v].z() = -0.5;
  const Tris t = {{0, 1, 2}, {1, 4, 2}, {3, 5, 6}};
  const StepCollisions s = step_collisions(x0, x1, t, 0.0);
  const std::vector<std::pair<int, int>> expected = {{3, 0}, {5, 0}, {6, 0}};
  EXPECT_EQ(s.vertex_face, expected);
  EXPECT_TRUE(s.edge_edge.empty());  // the small triangle's edges stay inside triangle 0
}

}  // namespace
}  // namespace weft::collision
