#include "weft/scene/grid.hpp"

#include <gtest/gtest.h>

#include <set>

#include "test_util.hpp"

namespace weft::scene {
namespace {

using test::is_near;

// Grid coordinates are -s/2 + i * s/(n-1): two roundings of O(1) values, so 4 ulp of 1 m suffices.
constexpr double kAbs = 1e-15;  // m
constexpr double kRel = 4e-16;

TEST(Grid, VertexPositionsFollowIPlusNxJ) {
  const TriangleMesh mesh = make_grid(2.0, 1.0, 3, 2);
  ASSERT_EQ(mesh.positions.size(), 6u);
  const Vec3 expected[6] = {{-1, 0, -0.5}, {0, 0, -0.5}, {1, 0, -0.5}, {-1, 0, 0.5}, {0, 0, 0.5}, {1, 0, 0.5}};
  for (int v = 0; v < 6; ++v) EXPECT_TRUE(is_near(mesh.positions[v], expected[v], kAbs, kRel)) << "vertex " << v;
}

TEST(Grid, TrianglesAlternateDiagonalsInCellOrder) {
  const TriangleMesh mesh = make_grid(2.0, 1.0, 3, 2);
  // Cell (0,0) has even parity: diagonal 0-4. Cell (1,0) is odd: diagonal 2-4.
  const Tris expected = {{0, 4, 1}, {0, 3, 4}, {1, 4, 2}, {2, 4, 5}};
  EXPECT_EQ(mesh.triangles, expected);
}

TEST(Grid, EveryTriangleFacesPlusYAndCoversItsCell) {
  const int nx = 5, nz = 4;
  const double sx = 1.2, sz = 0.9;
  const TriangleMesh mesh = make_grid(sx, sz, nx, nz);
  ASSERT_EQ(mesh.triangles.size(), static_cast<std::size_t>(2 * (nx - 1) * (nz - 1)));
  const double cell_area = sx / (nx - 1) * sz / (nz - 1);
  double total = 0.0;
  for (const Tri& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    const Vec3 n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
    // Each triangle is half a cell: twice its area is the cell area, and the normal is exactly along y.
    EXPECT_TRUE(is_near(n.y(), cell_area, 0.0, 1e-14));  // a few roundings of the cell sides
    EXPECT_EQ(n.x(), 0.0);                               // y = 0 for every vertex, so these products are exactly zero
    EXPECT_EQ(n.z(), 0.0);
    total += 0.5 * n.y();
  }
  EXPECT_TRUE(is_near(total, sx * sz, 0.0, 1e-13));  // sum of 24 areas, each within 1e-14
}

TEST(Grid, DiagonalDirectionAlternatesWithParity) {
  const int nx = 4, nz = 4;
  const TriangleMesh mesh = make_grid(1.0, 1.0, nx, nz);
  for (int j = 0; j + 1 < nz; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const std::size_t cell = static_cast<std::size_t>(i + (nx - 1) * j);
      const int v00 = i + nx * j;
      // The diagonal is the edge shared by the cell's two triangles.
      std::set<int> a(mesh.triangles[2 * cell].begin(), mesh.triangles[2 * cell].end());
      std::set<int> shared;
      for (int v : mesh.triangles[2 * cell + 1]) {
        if (a.count(v)) shared.insert(v);
      }
      const std::set<int> expected =
          (i + j) % 2 == 0 ? std::set<int>{v00, v00 + nx + 1} : std::set<int>{v00 + 1, v00 + nx};
      EXPECT_EQ(shared, expected) << "cell " << i << ", " << j;
    }
  }
}

}  // namespace
}  // namespace weft::scene
