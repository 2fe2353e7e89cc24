#include "weft/obstacle/pseudonormals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace weft::obstacle {

Vec3 Pseudonormals::at(int f, const Tri& t, const Vec3& b) const {
  const int zeros = (b[0] == 0.0) + (b[1] == 0.0) + (b[2] == 0.0);
  if (zeros == 2) {
    for (int k = 0; k < 3; ++k)
      if (b[k] != 0.0) return vertex[t[k]];
  }
  if (zeros == 1) {
    for (int k = 0; k < 3; ++k)  // edge k (corners k, k+1) is the one opposite the zero weight k+2
      if (b[(k + 2) % 3] == 0.0) return edge[f][k];
  }
  return face[f];
}

std::optional<Pseudonormals> pseudonormals_of(const Vec3s& x, const Tris& triangles) {
  const int n_faces = static_cast<int>(triangles.size());
  Pseudonormals p;
  p.face.resize(n_faces);
  p.edge.resize(n_faces);
  p.vertex.assign(x.size(), Vec3::Zero());
  double volume = 0.0;
  for (int f = 0; f < n_faces; ++f) {
    const Tri& t = triangles[f];
    const Vec3 n = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
    p.face[f] = n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3::Zero();
    volume += x[t[0]].dot(x[t[1]].cross(x[t[2]])) / 6.0;
  }
  // Directed edges (a -> b) sorted by their undirected key: each must pair with its reverse exactly once.
  struct Directed {
    std::uint64_t key;
    int face, corner;
    bool is_forward;  // a < b
  };
  std::vector<Directed> edges;
  edges.reserve(3 * n_faces);
  for (int f = 0; f < n_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[f][k], b = triangles[f][(k + 1) % 3];
      const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
      edges.push_back({(std::uint64_t{lo} << 32) | hi, f, k, a < b});
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Directed& l, const Directed& r) { return l.key != r.key ? l.key < r.key : l.face < r.face; });
  for (std::size_t i = 0; i < edges.size(); i += 2) {
    if (i + 1 >= edges.size() || edges[i + 1].key != edges[i].key) return std::nullopt;
    if (i + 2 < edges.size() && edges[i + 2].key == edges[i].key) return std::nullopt;
    if (edges[i].is_forward == edges[i + 1].is_forward) return std::nullopt;  // same direction: flipped winding
    const Vec3 sum = p.face[edges[i].face] + p.face[edges[i + 1].face];
    p.edge[edges[i].face][edges[i].corner] = sum;
    p.edge[edges[i + 1].face][edges[i + 1].corner] = sum;
  }
  for (int f = 0; f < n_faces; ++f) {
    const Tri& t = triangles[f];
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = x[t[(k + 1) % 3]] - x[t[k]], v = x[t[(k + 2) % 3]] - x[t[k]];
      const double angle = std::atan2(u.cross(v).norm(), u.dot(v));  // the face's angle at corner k
      p.vertex[t[k]] += angle * p.face[f];
    }
  }
  if (volume < 0.0) {  // wound inward: flip every normal
    for (Vec3& n : p.face) n = -n;
    for (auto& e : p.edge)
      for (Vec3& n : e) n = -n;
    for (Vec3& n : p.vertex) n = -n;
  }
  return p;
}

}  // namespace weft::obstacle
