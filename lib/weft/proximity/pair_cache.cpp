#include "weft/proximity/pair_cache.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "weft/core/closest_point.hpp"
#include "weft/core/error.hpp"
#include "weft/core/mean.hpp"

namespace weft::proximity {
namespace {

// Slack on the rooms' distance test: above the round-off of a closest-point distance (near-parallel edges, about
// sqrt(machine epsilon) x length), far below a margin.
constexpr double kRoomSlack = 1e-7;  // m

// How far a new room's centre leads the vertex along its motion, in margins: cloth moves smoothly, so a vertex stays
// longer in a room ahead of it. Below 1, the room still holds the step's whole path with the pad.
constexpr double kLead = 0.8;

// Whether a pair's four vertices include a flagged one. Scanning the list with this costs about what lists of
// entries per vertex would, and those cost as much again to keep up at every search.
bool has_flagged(const std::vector<char>& flagged, const std::array<int, 4>& q) {
  return flagged[q[0]] | flagged[q[1]] | flagged[q[2]] | flagged[q[3]];
}

// The squared distance from c of the farther end of the path a -> b.
double farthest_squared(const Vec3& c, const Vec3& a, const Vec3& b) {
  return std::max((a - c).squaredNorm(), (b - c).squaredNorm());
}

// Whether the path a -> b, grown by pad, stays in the ball: squared, as this runs for every vertex at every cover.
bool stays_in(const Vec3& center, double radius, const Vec3& a, const Vec3& b, double pad) {
  return radius >= pad && farthest_squared(center, a, b) <= (radius - pad) * (radius - pad);
}

}  // namespace

PairCache::PairCache(Tris triangles, const Vec3s& x, double margin) : bvh_(std::move(triangles), x), margin_(margin) {}

void write_pair_list(const PairList& pairs, ByteWriter& out) {
  out.put_vectors(pairs.room_centers);
  out.put<std::uint64_t>(pairs.room_radii.size());
  for (double r : pairs.room_radii) out.put(r);
  out.put_pairs(pairs.vertex_face);
  out.put_pairs(pairs.edge_edge);
}

PairList read_pair_list(ByteReader& in) {
  PairList pairs;
  pairs.room_centers = in.get_vectors();
  pairs.room_radii.resize(in.count(sizeof(double)));
  for (double& r : pairs.room_radii) r = in.get<double>();
  pairs.vertex_face = in.get_pairs();
  pairs.edge_edge = in.get_pairs();
  return pairs;
}

PairList PairCache::state() const {
  PairList s;
  for (const Room& r : room_) {
    s.room_centers.push_back(r.center);
    s.room_radii.push_back(r.radius);
  }
  for (const Entry& e : entries_)
    if (e.is_alive) (e.is_vertex_face ? s.vertex_face : s.edge_edge).emplace_back(e.first, e.second);
  std::sort(s.vertex_face.begin(), s.vertex_face.end());
  std::sort(s.edge_edge.begin(), s.edge_edge.end());
  return s;
}

void PairCache::restore(const PairList& s) {
  const int n = bvh_.vertex_count();
  const int faces = static_cast<int>(bvh_.triangles().size()), edges = static_cast<int>(bvh_.edges().size());
  const bool fits =
      (s.room_centers.empty() || static_cast<int>(s.room_centers.size()) == n) &&
      s.room_radii.size() == s.room_centers.size() &&
      std::all_of(s.vertex_face.begin(), s.vertex_face.end(),
                  [&](const auto& p) { return p.first >= 0 && p.first < n && p.second >= 0 && p.second < faces; }) &&
      std::all_of(s.edge_edge.begin(), s.edge_edge.end(),
                  [&](const auto& p) { return p.first >= 0 && p.first < edges && p.second >= 0 && p.second < edges; });
  if (!fits) throw InputError("the checkpoint's cloth-cloth pair list does not fit the scene's cloths");
  room_.clear();
  for (size_t i = 0; i < s.room_centers.size(); ++i) room_.push_back({s.room_centers[i], s.room_radii[i]});
  if (!room_.empty()) fit_rooms();  // a later search of a few vertices takes the others' boxes from the tree
  now_.assign(room_.size(), Box3());
  entries_.clear();
  dead_ = 0;
  FeaturePairs found;
  found.vertex_face = s.vertex_face;
  found.edge_edge = s.edge_edge;
  add(found);
  forget_seen();
}

void PairCache::begin_step(const Vec3s& x0, const Vec3s& x1) {
  c0_ = mean(x0);
  c1_ = mean(x1);
}

void PairCache::cover(const Vec3s& x0, const Vec3s& x1, double pad) {
  const size_t n = x0.size();
  const bool is_new = room_.size() != n;
  if (is_seen_now_) {  // the last select's boxes are kept, and the buffer they replaced takes this cover's
    seen_box_.swap(now_);
    is_seen_now_ = false;
  }
  now_.resize(n);
  std::vector<char> left(n, 0);  // vertices whose box of this step left their room
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const Vec3 a = x0[i] - c0_, b = x1[i] - c1_;
      const Box3 box(a.cwiseMin(b).array() - pad, a.cwiseMax(b).array() + pad);
      now_[i] = box;
      left[i] = is_new || !stays_in(room_[i].center, room_[i].radius, a, b, pad);
    }
  });
  const size_t left_count = std::count(left.begin(), left.end(), 1);
  if (left_count == 0) return;
  room_.resize(n);
  const auto new_room = [&](size_t i) {
    const Vec3 a = x0[i] - c0_, b = x1[i] - c1_, c = 0.5 * (a + b);
    room_[i] = {c + kLead * margin_ * (b - a).normalized(), std::sqrt(farthest_squared(c, a, b)) + pad + margin_};
  };
  ++searches_;
  // Few vertices out of room: the pairs of the others stay (their rooms did not change); those of the vertices that
  // left are dropped and searched again, by one tree query per such vertex (MeshBvh::pairs with `dirty`).
  if (!is_new && left_count * kPartialSearchShare < n) {
    searched_vertices_ += static_cast<long long>(left_count);
    renewed_.resize(n, 0);
    for (size_t v = 0; v < n; ++v)
      if (left[v]) {
        new_room(v);
        renewed_[v] = 1;
      }
    std::atomic<size_t> dropped{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, entries_.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
      size_t count = 0;
      for (size_t k = r.begin(); k < r.end(); ++k) {
        Entry& e = entries_[k];
        if (!e.is_alive || !has_flagged(left, e.quad)) continue;
        e.is_alive = false;
        ++count;
      }
      dropped += count;
    });
    dead_ += dropped;
    search(&left);
    if (4 * dead_ > entries_.size()) compact();
    return;
  }
  searched_vertices_ += static_cast<long long>(n);
  for (size_t i = 0; i < n; ++i) new_room(i);
  entries_.clear();
  dead_ = 0;
  forget_seen();  // every entry is new
  search(nullptr);
}

void PairCache::forget_seen() {
  seen_box_.clear();
  is_seen_now_ = false;
  seen_.clear();
  renewed_.clear();
}

Box3 PairCache::room_box(size_t i) const {
  return Box3(room_[i].center.array() - room_[i].radius, room_[i].center.array() + room_[i].radius);
}

void PairCache::fit_rooms() {
  std::vector<Box3> boxes(room_.size());
  for (size_t i = 0; i < room_.size(); ++i) boxes[i] = room_box(i);
  bvh_.refit(boxes);
}

void PairCache::search(const std::vector<char>* left) {
  // The tree over the rooms' boxes proposes; the rooms themselves decide. While each vertex's path stays in its
  // room shrunk by the pad, every point of a triangle or an edge stays within the largest room radius of its
  // vertices (less the pad) of the same point of the primitive spanned by the rooms' centres (a point of a
  // primitive is a convex combination of its vertices). So two primitives come within twice the pad only if
  // those spanned by the centres come within the sum of those radii.
  // The tree holds the rooms' boxes; only those of the vertices that left have changed.
  if (left) {
    std::vector<int> moved;
    std::vector<Box3> boxes;
    for (size_t i = 0; i < room_.size(); ++i)
      if ((*left)[i]) {
        moved.push_back(static_cast<int>(i));
        boxes.push_back(room_box(i));
      }
    bvh_.refit(moved, boxes);
  } else {
    fit_rooms();
  }
  const Tris& triangles = bvh_.triangles();
  const std::vector<Edge>& edges = bvh_.edges();
  const auto c = [&](int v) -> const Vec3& { return room_[v].center; };
  const auto r = [&](int v) { return room_[v].radius; };
  // A triangle spanned by the centres lies in the ball around its centroid through its farthest centre: a vertex
  // beyond reach of that ball is decided without the closest point (about 1 in 5 on the drape). Edges are not
  // prefiltered so: their boxes already overlap, and only 1 in 20 would be decided that way.
  add(bvh_.pairs(
      [&](int p, int f) {
        const Tri& t = triangles[f];
        const double reach = r(p) + std::max({r(t[0]), r(t[1]), r(t[2])}) + kRoomSlack;
        const Vec3 g = (c(t[0]) + c(t[1]) + c(t[2])) / 3.0;
        const double spread = std::sqrt(
            std::max({(c(t[0]) - g).squaredNorm(), (c(t[1]) - g).squaredNorm(), (c(t[2]) - g).squaredNorm()}));
        if ((c(p) - g).squaredNorm() > (spread + reach) * (spread + reach)) return false;
        return (c(p) - closest_point_on_triangle(c(p), c(t[0]), c(t[1]), c(t[2])).point).squaredNorm() < reach * reach;
      },
      [&](int i, int j) {
        const Edge &a = edges[i], &b = edges[j];
        const double reach = std::max(r(a[0]), r(a[1])) + std::max(r(b[0]), r(b[1])) + kRoomSlack;
        const SegmentPoints q = closest_points_on_segments(c(a[0]), c(a[1]), c(b[0]), c(b[1]));
        const Vec3 gap = c(a[0]) + q.s * (c(a[1]) - c(a[0])) - c(b[0]) - q.u * (c(b[1]) - c(b[0]));
        return gap.squaredNorm() < reach * reach;
      },
      left));
}

void PairCache::add(const FeaturePairs& found) {
  const Tris& triangles = bvh_.triangles();
  const std::vector<Edge>& edges = bvh_.edges();
  const size_t start = entries_.size(), faces = found.vertex_face.size();
  const auto entry = [&](size_t k) -> Entry {
    if (k < faces) {
      const auto& [p, f] = found.vertex_face[k];
      const Tri& t = triangles[f];
      return {p, f, true, {p, t[0], t[1], t[2]}, true};
    }
    const auto& [i, j] = found.edge_edge[k - faces];
    return {i, j, false, {edges[i][0], edges[i][1], edges[j][0], edges[j][1]}, true};
  };
  entries_.resize(start + faces + found.edge_edge.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, entries_.size() - start, 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t k = r.begin(); k < r.end(); ++k) entries_[start + k] = entry(k);
                    });
}

void PairCache::compact() {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](const Entry& e) { return !e.is_alive; }),
                 entries_.end());
  dead_ = 0;
}

bool PairCache::overlaps(const Entry& e) const {
  const std::array<int, 4>& q = e.quad;
  return e.is_vertex_face ? touch(now_[q[0]], now_[q[1]].merged(now_[q[2]]).merged(now_[q[3]]))
                          : touch(now_[q[0]].merged(now_[q[1]]), now_[q[2]].merged(now_[q[3]]));
}

FeaturePairs PairCache::select(const std::vector<char>* dirty, const SkipPair& skip, const PairTest& vertex_face,
                               const PairTest& edge_edge) {
  const size_t n = now_.size();
  FeaturePairs out;
  // Looks at the entries of `list` that `look_at` takes, in fixed chunks run in parallel, each keeping what it
  // found; the chunks are then joined in order. With `seen`, the entries whose boxes overlap are kept there too.
  struct Part {
    FeaturePairs found;
    std::vector<int> overlapping;
  };
  constexpr size_t kChunk = 512;
  const auto scan = [&](const std::vector<Entry>& list, std::vector<Entry>* seen, const auto& look_at) {
    std::vector<Part> parts((list.size() + kChunk - 1) / kChunk);
    tbb::parallel_for(size_t(0), parts.size(), [&](size_t c) {
      Part& part = parts[c];
      for (size_t k = c * kChunk; k < std::min(list.size(), (c + 1) * kChunk); ++k) {
        const Entry& e = list[k];
        if (!look_at(e) || !overlaps(e)) continue;
        if (seen) part.overlapping.push_back(static_cast<int>(k));
        if (skip && skip(e.quad)) continue;
        FeaturePairs& f = part.found;
        if (e.is_vertex_face) {
          ++f.vertex_face_candidates;
          if (vertex_face(e.first, e.second)) f.vertex_face.emplace_back(e.first, e.second);
        } else {
          ++f.edge_edge_candidates;
          if (edge_edge(e.first, e.second)) f.edge_edge.emplace_back(e.first, e.second);
        }
      }
    });
    for (const Part& part : parts) {
      const FeaturePairs& f = part.found;
      out.vertex_face.insert(out.vertex_face.end(), f.vertex_face.begin(), f.vertex_face.end());
      out.edge_edge.insert(out.edge_edge.end(), f.edge_edge.begin(), f.edge_edge.end());
      out.vertex_face_candidates += f.vertex_face_candidates;
      out.edge_edge_candidates += f.edge_edge_candidates;
    }
    if (!seen) return;
    // Thousands of entries at a whole select: copied in parallel, each chunk's into its place.
    std::vector<size_t> at(parts.size() + 1, seen->size());
    for (size_t c = 0; c < parts.size(); ++c) at[c + 1] = at[c] + parts[c].overlapping.size();
    seen->resize(at.back());
    tbb::parallel_for(size_t(0), parts.size(), [&](size_t c) {
      for (size_t k = 0; k < parts[c].overlapping.size(); ++k) (*seen)[at[c] + k] = list[parts[c].overlapping[k]];
    });
  };
  if (dirty) {
    scan(entries_, nullptr, [&](const Entry& e) { return e.is_alive && has_flagged(*dirty, e.quad); });
  } else {
    std::vector<char> grew(n, 1);
    size_t grew_count = n;
    const std::vector<Box3>& seen_box = is_seen_now_ ? now_ : seen_box_;
    if (seen_box.size() == n) {
      std::atomic<size_t> grown{0};
      tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
        size_t count = 0;
        for (size_t i = r.begin(); i < r.end(); ++i) count += grew[i] = renewed_[i] || !seen_box[i].contains(now_[i]);
        grown += count;
      });
      grew_count = grown;
    }
    if (grew_count * kPartialSelectShare < n) {
      if (grew_count > 0)
        scan(entries_, nullptr, [&](const Entry& e) { return e.is_alive && has_flagged(grew, e.quad); });
      scan(seen_, nullptr, [&](const Entry& e) { return !has_flagged(grew, e.quad); });
    } else {
      // The whole list, the pairs whose boxes overlapped remembered with the boxes for the step's later selects.
      seen_.clear();
      scan(entries_, &seen_, [](const Entry& e) { return e.is_alive; });
      is_seen_now_ = true;
      renewed_.assign(n, 0);
    }
  }
  std::sort(out.vertex_face.begin(), out.vertex_face.end());
  std::sort(out.edge_edge.begin(), out.edge_edge.end());
  return out;
}

}  // namespace weft::proximity
