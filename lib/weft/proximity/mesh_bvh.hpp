#pragma once
// The broad phase of cloth-cloth contact (Bridson, Fedkiw, Anderson 2002, Sec. 5): a hierarchy over the triangles
// of a mesh whose topology never changes, built once and refit before every query, so a step pays O(n) for the
// boxes instead of a rebuild. Its self-traversal yields vertex-face and edge-edge feature pairs directly: every
// vertex and edge is owned by one triangle, so each feature pair comes from exactly one triangle pair, and no list
// of pairs has to be sorted or deduplicated. A vertex in no triangle is never tested (cloth meshes have none:
// mesh_import rejects them).
#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "weft/core/types.hpp"
#include "weft/proximity/tree.hpp"

namespace weft::proximity {

using Edge = std::array<int, 2>;

/// The unique edges of `triangles`, each as (min vertex, max vertex), sorted by (max vertex, min vertex): the order
/// the Scalable-CCD dataset numbers them in (../shared/validation/ccd/README.md), kept so its ids can be checked.
std::vector<Edge> unique_edges(const Tris& triangles);

struct FeaturePairs {
  std::vector<std::pair<int, int>> vertex_face;  ///< (vertex, triangle) that passed the narrow test
  std::vector<std::pair<int, int>> edge_edge;    ///< (edge, edge), first < second, that passed it
  long long vertex_face_candidates = 0;          ///< pairs whose boxes overlapped (given to the narrow test)
  long long edge_edge_candidates = 0;
};

/// A narrow-phase test on a (vertex, triangle) or (edge, edge) pair; called concurrently, so it must be pure.
using PairTest = std::function<bool(int, int)>;

class MeshBvh {
 public:
  /// The tree over `triangles`, split by their centroids at positions x (m); its boxes are those of x until refit.
  MeshBvh(Tris triangles, const Vec3s& x);

  const Tris& triangles() const { return triangles_; }
  const std::vector<Edge>& edges() const { return edges_; }  ///< unique_edges(triangles)
  int vertex_count() const { return static_cast<int>(vertex_box_.size()); }

  /// Each vertex's box is x grown by `pad` (m) on every side: pairs closer than 2 pad have overlapping boxes.
  void refit(const Vec3s& x, double pad);
  /// Each vertex's box holds its straight path from x0 to x1, grown by `pad`.
  void refit(const Vec3s& x0, const Vec3s& x1, double pad);
  /// Given boxes, one per vertex.
  void refit(const std::vector<Box3>& vertex_boxes);
  /// New boxes for a few vertices only (`boxes[k]` for vertex `vertices[k]`): they cost their edges and triangles
  /// and the node boxes, not every primitive.
  void refit(const std::vector<int>& vertices, const std::vector<Box3>& boxes);

  /// Every vertex-face and edge-edge pair sharing no vertex whose boxes overlap and that passes its test; with
  /// `dirty` (#V), only those with a dirty vertex, found by one query per dirty vertex. The traversal runs
  /// in parallel over fixed subtrees, so the order of the result does not depend on the thread count.
  FeaturePairs pairs(const PairTest& vertex_face, const PairTest& edge_edge,
                     const std::vector<char>* dirty = nullptr) const;

  static constexpr int kLeafSize = 4;  ///< triangles per leaf at most

 private:
  struct Visit;
  struct VertexQuery;
  void refit_nodes();

  void edge_fit(int rank);      ///< the box of the edge of that rank, from its vertices' boxes
  void triangle_fit(int slot);  ///< the box of the triangle in that slot, from its vertices' boxes

  Tris triangles_;  ///< by index, as given
  std::vector<Edge> edges_;
  std::vector<int> order_;  ///< triangle index per slot (position in tree order)
  // Per slot:
  Tris slot_triangles_;
  std::vector<std::array<int, 3>> slot_corner_ranks_;  ///< its vertices' ranks
  std::vector<Box3> triangle_box_;
  // The vertices and the edges, ranked in the order of the slots that own them: slot k owns the vertices of ranks
  // [owned_vertex_start_[k], owned_vertex_start_[k + 1]), and so for edges.
  std::vector<int> owned_vertex_start_, owned_edge_start_;
  std::vector<int> vertex_rank_;                    ///< per vertex index
  std::vector<int> vertex_at_, edge_at_;            ///< per rank, the index
  std::vector<Edge> ranked_edges_;                  ///< per rank, its vertices
  std::vector<std::array<int, 2>> edge_end_ranks_;  ///< per rank, its vertices' ranks
  std::vector<Box3> vertex_box_, edge_box_;         ///< per rank
  std::vector<TreeNode> nodes_;                     ///< pre-order: a child's index is larger than its parent's
  // Per vertex, the edges (by rank) and the slots that hold it: CSR offsets, then the ranks or slots.
  std::vector<int> vertex_edge_start_, vertex_edge_ranks_, vertex_slot_start_, vertex_slots_;
};

}  // namespace weft::proximity
