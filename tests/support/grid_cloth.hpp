#pragma once
// A cloth of a regular grid (scene::make_grid: centred, in the XZ plane, alternating diagonals) for module tests.
#include <string>

#include "weft/scene/grid.hpp"
#include "weft/scene/scene.hpp"

namespace weft::test {

inline scene::Cloth grid_cloth(const std::string& name, double width, double depth, int nx, int nz,
                               const scene::Material& material) {
  scene::Cloth c;
  c.name = name;
  c.pointer = "/cloths/0";
  const scene::TriangleMesh mesh = scene::make_grid(width, depth, nx, nz);
  c.positions = mesh.positions;
  c.triangles = mesh.triangles;
  c.material = material;
  return c;
}

}  // namespace weft::test
