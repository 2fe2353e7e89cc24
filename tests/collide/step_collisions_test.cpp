// The whole broad + narrow phase on the Scalable-CCD cloth-funnel step (frames 227 -> 228): every pair the
// dataset's ground truth says collides is found.
#include "weft/collide/step_collisions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ply.hpp"

namespace weft::collide {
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
  const StepCollisions found = step_collisions(a.vertices, b.vertices, a.triangles, edges, 0.0);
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

TEST(StepCollisions, UniqueEdgesAreSortedByMaxThenMinVertex) {
  const std::vector<Edge> e = unique_edges({{0, 1, 2}, {2, 1, 3}});
  const std::vector<Edge> expected = {{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}};
  EXPECT_EQ(e, expected);
}

TEST(StepCollisions, AVertexThroughATriangleIsFoundAndNeighboursAreNot) {
  // Triangle 0 in z = 0, a separate vertex falling through it; triangle 1 shares vertices with triangle 0.
  const Vec3s x0 = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 0.5}, {1, 1, 0}};
  Vec3s x1 = x0;
  x1[3] = Vec3(0.2, 0.2, -0.5);
  const Tris t = {{0, 1, 2}, {1, 4, 2}};
  const StepCollisions s = step_collisions(x0, x1, t, unique_edges(t), 0.0);
  ASSERT_EQ(s.vertex_face.size(), 1u);
  EXPECT_EQ(s.vertex_face[0], std::make_pair(3, 0));
  EXPECT_TRUE(s.edge_edge.empty());
}

}  // namespace
}  // namespace weft::collide
