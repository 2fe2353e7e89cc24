#include "weft/scene/grid.hpp"

#include "weft/core/check.hpp"

namespace weft::scene {

TriangleMesh make_grid(double sx, double sz, int nx, int nz) {
  WEFT_CHECK_LE(2, nx);
  WEFT_CHECK_LE(2, nz);
  WEFT_CHECK_LT(0.0, sx);
  WEFT_CHECK_LT(0.0, sz);
  TriangleMesh mesh;
  mesh.positions.reserve(static_cast<std::size_t>(nx) * nz);
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < nx; ++i) {
      mesh.uvs.emplace_back(static_cast<int>(mesh.positions.size()), Vec2(double(i) / (nx - 1), double(j) / (nz - 1)));
      mesh.positions.emplace_back(-0.5 * sx + i * sx / (nx - 1), 0.0, -0.5 * sz + j * sz / (nz - 1));
    }
  }
  mesh.triangles.reserve(2 * static_cast<std::size_t>(nx - 1) * (nz - 1));
  for (int j = 0; j + 1 < nz; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const int v00 = i + nx * j, v10 = v00 + 1, v01 = v00 + nx, v11 = v01 + 1;
      // Alternating diagonals, so that the mesh has no preferred shear direction. Every triangle runs
      // counter-clockwise seen from +y (from above with +x to the right, +z points down the page).
      if ((i + j) % 2 == 0) {  // diagonal v00-v11
        mesh.triangles.push_back({v00, v11, v10});
        mesh.triangles.push_back({v00, v01, v11});
      } else {  // diagonal v10-v01
        mesh.triangles.push_back({v00, v01, v10});
        mesh.triangles.push_back({v10, v01, v11});
      }
    }
  }
  return mesh;
}

}  // namespace weft::scene
