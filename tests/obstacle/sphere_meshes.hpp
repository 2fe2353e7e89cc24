#pragma once
// Test meshes with known geometry: icospheres, latitude/longitude spheres and hemispheres, a quad, a fin.
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "weft/core/types.hpp"

namespace weft::obstacle::test {

struct Mesh {
  Vec3s vertices;  ///< #V x 3, m
  Tris triangles;  ///< #F, outward (counter-clockwise seen from outside) where that applies
};

/// Icosahedron of circumradius `radius` (m) subdivided `levels` times (each triangle into 4, new vertices pushed
/// onto the sphere): 20 * 4^levels triangles, every vertex exactly on the sphere.
inline Mesh icosphere(double radius, int levels) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.vertices = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
  for (Vec3& v : m.vertices) v = radius * v.normalized();
  m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto mid = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      m.vertices.push_back(radius * (m.vertices[a] + m.vertices[b]).normalized());
      const int i = static_cast<int>(m.vertices.size()) - 1;
      midpoint.emplace(key, i);
      return i;
    };
    Tris next;
    next.reserve(4 * m.triangles.size());
    for (const Tri& t : m.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

/// Latitude/longitude sphere of `radius` (m) centred at the origin, with `stacks` bands from pole to pole and
/// `slices` segments around: 2 * slices * (stacks - 1) triangles. With `upper_half_only` (stacks even) only the
/// bands above the equator, with no cap: an open mesh whose boundary is the `slices` edges of the equator.
inline Mesh lat_long_sphere(double radius, int stacks, int slices, bool upper_half_only = false) {
  const double pi = 3.14159265358979323846;
  Mesh m;
  m.vertices.push_back(Vec3(0, radius, 0));  // north pole, index 0
  const int rings = upper_half_only ? stacks / 2 : stacks - 1;
  for (int i = 1; i <= rings; ++i) {
    const double theta = pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2.0 * pi * j / slices;
      m.vertices.push_back(radius *
                           Vec3(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)));
    }
  }
  const auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < slices; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  if (!upper_half_only) {
    m.vertices.push_back(Vec3(0, -radius, 0));  // south pole
    const int s = static_cast<int>(m.vertices.size()) - 1;
    for (int j = 0; j < slices; ++j) m.triangles.push_back({s, ring(rings, j + 1), ring(rings, j)});
  }
  return m;
}

/// The square [-h, h]^2 in the plane z = 0 as two triangles: 4 boundary edges and one interior diagonal.
inline Mesh square(double h) { return {{{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}}, {{0, 1, 2}, {0, 2, 3}}}; }

/// Three triangles sharing the edge from (0, 0, 0) to (0, 0, 0.1) m: one non-manifold edge, 6 boundary edges.
inline Mesh fin() {
  return {{{0, 0, 0}, {0, 0, 0.1}, {0.1, 0, 0.05}, {-0.05, 0.08, 0.05}, {-0.05, -0.08, 0.05}},
          {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}}};
}

}  // namespace weft::obstacle::test
