#include "weft/collision/pair_collisions.hpp"

#include <map>
#include <mutex>

namespace weft::collision {

TimedCollisions pair_collisions(proximity::PairCache& cache, const Vec3s& x0, const Vec3s& x1, double min_distance,
                                const std::vector<char>* dirty, const proximity::SkipPair& skip) {
  const Tris& triangles = cache.bvh().triangles();
  const std::vector<proximity::Edge>& edges = cache.bvh().edges();
  // The tests run concurrently; the few pairs that collide leave their times here, keyed, so the order of the
  // tests does not matter.
  std::mutex guard;
  std::map<std::pair<int, int>, double> vertex_face_toi, edge_edge_toi;
  const auto keep = [&](std::map<std::pair<int, int>, double>& times, int first, int second, double toi) {
    const std::lock_guard<std::mutex> lock(guard);
    times[{first, second}] = toi;
  };
  TimedCollisions out;
  out.pairs = cache.select(
      dirty, skip,
      [&](int p, int f) {
        double toi = 0.0;
        const bool meets = vertex_face_meets(x0, x1, p, triangles[f], min_distance, &toi);
        if (meets) keep(vertex_face_toi, p, f, toi);
        return meets;
      },
      [&](int i, int j) {
        double toi = 0.0;
        const bool meets = edge_edge_meets(x0, x1, edges[i], edges[j], min_distance, &toi);
        if (meets) keep(edge_edge_toi, i, j, toi);
        return meets;
      });
  for (const auto& p : out.pairs.vertex_face) out.vertex_face_toi.push_back(vertex_face_toi.at(p));
  for (const auto& p : out.pairs.edge_edge) out.edge_edge_toi.push_back(edge_edge_toi.at(p));
  return out;
}

}  // namespace weft::collision
