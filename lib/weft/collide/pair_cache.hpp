#pragma once
// The candidate pairs of cloth-cloth contact, kept over many steps (a Verlet list over the refit hierarchy).
//
// Each search of mesh_bvh.hpp pays for a traversal in which every triangle meets its neighbours. Cloth moves
// coherently, so the cache searches with every vertex's box grown by a margin and reuses that list for as long as
// each vertex's box of the current step, grown by what the caller asks, stays inside the box it was searched
// with: a pair whose current boxes overlap then had overlapping boxes at the search, so it is on the list. When a
// few vertices leave their box, only their pairs are searched again. The
// boxes are taken relative to the mean motion of all vertices (a common translation, linear over the step, changes
// no pair's distance or collision), so a falling or carried cloth keeps its list. Deterministic: the list's order
// is the traversal's, and when to search again depends only on the positions.
#include <functional>
#include <vector>

#include "weft/collide/mesh_bvh.hpp"
#include "weft/collide/step_collisions.hpp"
#include "weft/core/types.hpp"

namespace weft::collide {

/// Whether a pair of four vertices (vertex + triangle, or edge + edge) is left out of a test.
using SkipPair = std::function<bool(const std::array<int, 4>&)>;

class PairCache {
 public:
  /// A cache over `triangles` at positions x (m); `margin` (m) is how far a vertex may move, relative to the
  /// mean motion, before the list is searched again.
  PairCache(Tris triangles, const Vec3s& x, double margin);

  const MeshBvh& bvh() const { return bvh_; }

  /// Makes the list hold every pair whose boxes over the step x0 -> x1 (m), grown by `pad` (m), overlap;
  /// searches the tree again only when a vertex has left the room it had.
  void cover(const Vec3s& x0, const Vec3s& x1, double pad);

  /// Pairs of the list whose boxes of the last cover() overlap (a superset of what that step needs). With
  /// `dirty` (#V), only pairs with a dirty vertex; `skip` drops pairs too. Then `test` decides, in parallel; the
  /// result keeps the list's order.
  FeaturePairs select(const std::vector<char>* dirty, const SkipPair& skip, const PairTest& vertex_face,
                      const PairTest& edge_edge) const;

  /// The pairs that come within `min_distance` (m) during the step of the last cover() (x0 -> x1), conservative
  /// (step_collisions.hpp), each list sorted; `dirty` and `skip` as for select().
  StepCollisions collisions(const Vec3s& x0, const Vec3s& x1, double min_distance,
                            const std::vector<char>* dirty = nullptr, const SkipPair& skip = {}) const;

  /// Forgets the list, so the next cover() searches everything: its order then depends only on the positions from
  /// here on (a resumed run and an uninterrupted one restart at the same frames and agree bit for bit).
  void restart() { room_.clear(); }

  long long searches() const { return searches_; }  ///< traversals so far (partial ones too)
  /// A search is partial (only the pairs of vertices that left their room) while fewer than 1 in this many left.
  static constexpr size_t kPartialShare = 8;
  size_t size() const { return entries_.size() - dead_; }  ///< pairs on the list

 private:
  struct Entry {
    int first, second;  ///< (vertex, triangle) or (edge, edge)
    bool is_vertex_face;
    std::array<int, 4> quad;  ///< its four vertices
    bool is_alive;
  };
  void add(const FeaturePairs& found);
  void compact();

  MeshBvh bvh_;
  double margin_;
  std::vector<Entry> entries_;  ///< the list, in the order found; dead ones wait for compact()
  size_t dead_ = 0;
  std::vector<std::vector<int>> of_vertex_;  ///< per vertex, its entries (dead ones too)
  std::vector<Box3> room_;  ///< per vertex, the box the list was searched with (relative to the mean motion)
  std::vector<Box3> now_;   ///< per vertex, the box of the last cover()
  std::vector<Box3> triangle_now_, edge_now_;  ///< the same per triangle and per edge
  long long searches_ = 0;
};

}  // namespace weft::collide
