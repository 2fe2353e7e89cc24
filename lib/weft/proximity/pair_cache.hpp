#pragma once
// The candidate pairs of cloth-cloth contact, kept over many steps (a Verlet list over the refit hierarchy).
//
// Each search of mesh_bvh.hpp pays for a traversal in which every triangle meets its neighbours. Cloth moves
// coherently, so the cache gives every vertex a room, a ball around its path grown by a margin, searches once for
// the pairs whose rooms can come within reach of each other, and reuses that list for as long as each vertex's path
// of the current step, grown by what the caller asks, stays in its room: a pair that comes that close then is on
// the list. When a few vertices leave their rooms, only their pairs are searched again. Balls, unlike boxes, do not
// grow when the cloth is tilted against the axes, so neighbours a few edges apart on a flat patch stay off the
// list. Positions are taken relative to the mean motion of the step (a common translation, linear over the step,
// changes no pair's distance or collision), so a falling or carried cloth keeps its list.
//
// Within a step the list is narrowed once more: a select over every pair remembers those whose boxes overlapped,
// and a later select of the step (smaller pads, a few velocities changed) looks only at those and at the pairs of
// vertices whose box grew, or that were searched again, since. Results are sorted, so their order never depends on
// the list's history.
#include <functional>
#include <vector>

#include "weft/core/byte_stream.hpp"
#include "weft/core/types.hpp"
#include "weft/proximity/mesh_bvh.hpp"

namespace weft::proximity {

/// The pair list and its rooms as a checkpoint keeps them: which candidate pairs a step looks at depends on the
/// rooms the list was searched with, so a resumed run needs them to take the same steps.
struct PairList {
  Vec3s room_centers;                            ///< #V (or none before the first step), m, relative to the mean motion
  std::vector<double> room_radii;                ///< #V, m
  std::vector<std::pair<int, int>> vertex_face;  ///< (vertex, triangle), sorted
  std::vector<std::pair<int, int>> edge_edge;    ///< (edge, edge), sorted
};

/// Writes a pair list for a checkpoint: room centres (vector list), uint64 count and count float64 room radii, then
/// the vertex-face and the edge-edge pairs (pair lists).
void write_pair_list(const PairList& pairs, ByteWriter& out);
/// Reads what write_pair_list wrote.
PairList read_pair_list(ByteReader& in);

/// Whether a pair of four vertices (vertex + triangle, or edge + edge) is left out of a test.
using SkipPair = std::function<bool(const std::array<int, 4>&)>;

class PairCache {
 public:
  /// A cache over `triangles` at positions x (m); `margin` (m) is how far a vertex may move, relative to the
  /// mean motion, before its pairs are searched again.
  PairCache(Tris triangles, const Vec3s& x, double margin);

  const MeshBvh& bvh() const { return bvh_; }

  /// Starts a step from x0 to x1 (m): until the next call, boxes are taken relative to the mean motion from x0 to
  /// x1. Without a call, relative to none (sound too, as any common motion is).
  void begin_step(const Vec3s& x0, const Vec3s& x1);

  /// Makes the list hold every pair that may come within twice `pad` (m) over the step x0 -> x1 (m), vertices
  /// moving linearly; searches the tree again only when a vertex has left its room.
  void cover(const Vec3s& x0, const Vec3s& x1, double pad);

  /// Pairs of the list whose boxes over the step of the last cover(), grown by its pad, overlap (every pair that
  /// comes within twice the pad, and some that do not), each list sorted. With `dirty` (#V), only pairs with a
  /// dirty vertex; `skip` drops pairs too. Then `test` decides, in parallel.
  FeaturePairs select(const std::vector<char>* dirty, const SkipPair& skip, const PairTest& vertex_face,
                      const PairTest& edge_edge);

  /// The rooms and the list. What a select() passes to its test depends on what the list holds beyond the step's
  /// needs, hence on the rooms' history: a checkpoint keeps them, so a resumed run takes the same steps.
  PairList state() const;
  /// Takes the rooms and the list of state(); InputError when they do not fit this mesh.
  void restore(const PairList& state);

  long long searches() const { return searches_; }  ///< traversals so far (partial ones too)
  /// Vertices whose pairs were searched so far: all of them at a whole traversal, those that left at a partial one.
  long long searched_vertices() const { return searched_vertices_; }
  /// A search is partial (only the pairs of vertices that left their room) while fewer than 1 in this many left:
  /// on the drape a vertex's query costs about five times a whole traversal's share per vertex.
  static constexpr size_t kPartialSearchShare = 5;
  /// A select looks only at the remembered pairs while fewer than 1 in this many boxes grew.
  static constexpr size_t kPartialSelectShare = 8;
  size_t size() const { return entries_.size() - dead_; }  ///< pairs on the list

 private:
  struct Entry {
    int first, second;  ///< (vertex, triangle) or (edge, edge)
    bool is_vertex_face;
    std::array<int, 4> quad;  ///< its four vertices
    bool is_alive;
  };
  struct Room {
    Vec3 center;  ///< m, relative to the mean motion
    double radius;
  };
  Box3 room_box(size_t vertex) const;
  void fit_rooms();  ///< the tree's boxes to every room's
  void search(const std::vector<char>* left);
  void add(const FeaturePairs& found);
  void compact();
  void forget_seen();  ///< the next select looks at the whole list
  bool overlaps(const Entry& e) const;

  MeshBvh bvh_;
  double margin_;
  Vec3 c0_ = Vec3::Zero(), c1_ = Vec3::Zero();  ///< the step's reference motion (begin_step)
  std::vector<Entry> entries_;                  ///< the list, in the order found; dead ones wait for compact()
  size_t dead_ = 0;
  std::vector<Room> room_;  ///< per vertex, the ball its pairs were searched with
  std::vector<Box3> now_;   ///< per vertex, the box of the last cover()
  // The last select over the whole list: each vertex's box then, and the pairs whose boxes overlapped. A pair of the
  // list whose boxes overlap now has a vertex whose box is not inside its box then, or a vertex searched again since,
  // or was one of those pairs.
  std::vector<Box3> seen_box_;
  bool is_seen_now_ = false;  ///< they are now_'s, not seen_box_'s: no cover since (it swaps them in, for no copy)
  std::vector<Entry> seen_;
  // Vertices searched again since then. Their new pairs are not among those even when their boxes did not grow (a
  // vertex can leave its room's ball while its box stays inside the old one), so a later select takes them as grown.
  std::vector<char> renewed_;
  long long searches_ = 0, searched_vertices_ = 0;
};

}  // namespace weft::proximity
