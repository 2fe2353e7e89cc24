#include "weft/scene/mesh_topology.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace weft::scene {

EdgeUse count_edge_uses(const Tris& triangles) {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * triangles.size());
  for (const Tri& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(std::min(t[k], t[(k + 1) % 3]));
      const auto b = static_cast<std::uint32_t>(std::max(t[k], t[(k + 1) % 3]));
      keys.push_back((std::uint64_t{a} << 32) | b);
    }
  }
  std::sort(keys.begin(), keys.end());
  EdgeUse use;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i == 1) ++use.boundary;
    if (j - i > 2) ++use.non_manifold;
    i = j;
  }
  return use;
}

}  // namespace weft::scene

namespace weft::scene {

void append_cap_vertices(const std::vector<std::vector<int>>& loops, Vec3s& x) {
  for (const std::vector<int>& loop : loops) {
    Vec3 mean = Vec3::Zero();
    for (int v : loop) mean += x[v];
    x.push_back(mean / double(loop.size()));
  }
}

CappedHoles cap_holes(const Tris& triangles, int vertex_count) {
  // Directed boundary edges a -> b as their one triangle runs them.
  std::vector<std::pair<std::uint64_t, std::pair<int, int>>> directed;
  for (const Tri& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
      directed.push_back({(std::uint64_t{lo} << 32) | hi, {a, b}});
    }
  }
  std::sort(directed.begin(), directed.end());
  std::vector<int> next(vertex_count, -1), outgoing(vertex_count, 0);
  std::vector<std::pair<int, int>> boundary;
  for (std::size_t i = 0; i < directed.size();) {
    std::size_t j = i;
    while (j < directed.size() && directed[j].first == directed[i].first) ++j;
    if (j - i == 1) boundary.push_back(directed[i].second);
    i = j;
  }
  for (const auto& [a, b] : boundary) {
    next[a] = b;
    ++outgoing[a];
  }
  CappedHoles out;
  out.triangles = triangles;
  std::vector<char> is_done(vertex_count, 0);
  for (const auto& [a0, b0] : boundary) {
    if (is_done[a0] || outgoing[a0] != 1) continue;
    std::vector<int> loop;
    int v = a0;
    bool is_simple = true;
    while (v >= 0 && !is_done[v]) {
      if (outgoing[v] != 1) is_simple = false;
      is_done[v] = 1;
      loop.push_back(v);
      v = next[v];
    }
    if (!is_simple || v != a0 || loop.size() < 3) continue;
    const int cap = vertex_count + static_cast<int>(out.loops.size());
    // The loop runs a -> b in its triangles, so the cap runs b -> a.
    for (std::size_t k = 0; k < loop.size(); ++k) out.triangles.push_back({loop[(k + 1) % loop.size()], loop[k], cap});
    out.loops.push_back(std::move(loop));
  }
  return out;
}

}  // namespace weft::scene
