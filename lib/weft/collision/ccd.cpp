#include "weft/collision/ccd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "weft/core/check.hpp"

namespace weft::collision {
namespace {

constexpr double kUnitRoundoff = 0x1p-53;
// Round-off of F at a box corner per unit of M u (46 vertex-face, 42 edge-edge, ccd.hpp), with margin.
constexpr double kRoundoffFactor = 50.0;
// Underflow: each of the ~10 operations per corner may lose half a subnormal unit.
constexpr double kUnderflowMargin = 16.0 * std::numeric_limits<double>::denorm_min();

enum Var { kT = 0, kU = 1, kV = 2 };

/// A box of (t, u, v) with what its corner evaluation found.
struct Box {
  std::array<std::array<double, 2>, 3> range;  ///< [lo, hi] of t, u, v
  std::array<double, 3> spread{};              ///< largest change of any coordinate of F along t, u, v
  int level = 0;
  bool is_resolved = false;  ///< the inclusion lies within the tolerance cube
};

/// Earliest t first; among equal t the deeper box, so a contact's chain of boxes is followed to the end.
struct LaterFirst {
  bool operator()(const Box& a, const Box& b) const {
    if (a.range[kT][0] != b.range[kT][0]) return a.range[kT][0] > b.range[kT][0];
    return a.level < b.level;
  }
};

/// The multilinear F(t, u, v) of one query and its inclusion over boxes (ccd.hpp).
class Inclusion {
 public:
  Inclusion(const std::array<Vec3, 4>& t0, const std::array<Vec3, 4>& t1, bool is_vertex_face, double min_distance,
            double tolerance)
      : is_vertex_face_(is_vertex_face) {
    for (int axis = 0; axis < 3; ++axis) {
      double m = 0.0;
      for (int k = 0; k < 4; ++k) {
        start_[k][axis] = t0[k][axis];
        motion_[k][axis] = t1[k][axis] - t0[k][axis];
        m = std::max({m, std::abs(t0[k][axis]), std::abs(t1[k][axis])});
      }
      const double eps = kRoundoffFactor * (m * kUnitRoundoff) + kUnderflowMargin;
      // (d + eps) rounded up, so the exact comparisons below stay conservative.
      hit_bound_[axis] = (min_distance + eps) * (1.0 + 0x1p-50);
      resolved_bound_[axis] = hit_bound_[axis] + std::max(tolerance, 4.0 * eps);
    }
  }

  /// Evaluates F at the box's corners; false when the inclusion misses the cube [-d, d]^3 (no contact in the box).
  bool evaluate(Box& box) const {
    box.spread = {0.0, 0.0, 0.0};
    box.is_resolved = true;
    for (int axis = 0; axis < 3; ++axis) {
      double f[2][2][2];  // [t][u][v]
      for (int i = 0; i < 2; ++i) {
        const double t = box.range[kT][i];
        double p[4];
        for (int k = 0; k < 4; ++k) p[k] = start_[k][axis] + motion_[k][axis] * t;
        for (int j = 0; j < 2; ++j) {
          const double u = box.range[kU][j];
          for (int l = 0; l < 2; ++l) {
            const double v = box.range[kV][l];
            if (is_vertex_face_) {
              const double e1 = p[2] - p[1], e2 = p[3] - p[1];
              f[i][j][l] = p[0] - ((p[1] + e1 * u) + e2 * v);
            } else {
              const double ea = p[1] - p[0], eb = p[3] - p[2];
              f[i][j][l] = (p[0] + ea * u) - (p[2] + eb * v);
            }
          }
        }
      }
      double lo = f[0][0][0], hi = lo;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          for (int l = 0; l < 2; ++l) {
            lo = std::min(lo, f[i][j][l]);
            hi = std::max(hi, f[i][j][l]);
          }
      if (lo > hit_bound_[axis] || hi < -hit_bound_[axis]) return false;
      if (lo < -resolved_bound_[axis] || hi > resolved_bound_[axis]) box.is_resolved = false;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          box.spread[kT] = std::max(box.spread[kT], std::abs(f[1][a][b] - f[0][a][b]));
          box.spread[kU] = std::max(box.spread[kU], std::abs(f[a][1][b] - f[a][0][b]));
          box.spread[kV] = std::max(box.spread[kV], std::abs(f[a][b][1] - f[a][b][0]));
        }
    }
    return true;
  }

  /// False for a vertex-face box that holds no point of the triangle (u + v <= 1). u, v are dyadic, so the sum
  /// is exact; where it is not, rounding keeps a true sum <= 1 at <= 1.
  bool meets_domain(const Box& box) const { return !is_vertex_face_ || box.range[kU][0] + box.range[kV][0] <= 1.0; }

 private:
  bool is_vertex_face_;
  double start_[4][3];   // x_t0 per point and axis, m
  double motion_[4][3];  // x_t1 - x_t0, m
  double hit_bound_[3];
  double resolved_bound_[3];
};

bool is_finite(const std::array<Vec3, 4>& points) {
  for (const Vec3& p : points)
    if (!p.allFinite()) return false;
  return true;
}

bool inclusion_ccd(const std::array<Vec3, 4>& t0, const std::array<Vec3, 4>& t1, bool is_vertex_face,
                   double min_distance, double* toi, const CcdSettings& settings) {
  WEFT_CHECK(std::isfinite(min_distance) && min_distance >= 0.0);
  WEFT_CHECK(settings.tolerance > 0.0 && settings.max_boxes > 0);
  auto report = [&](double t) {
    if (toi) *toi = t;
    return true;
  };
  // A NaN or infinite position is an upstream bug; the answer that cannot tunnel is "contact at once".
  if (!is_finite(t0) || !is_finite(t1)) return report(0.0);

  const Inclusion inclusion(t0, t1, is_vertex_face, min_distance, settings.tolerance);
  Box root;
  root.range = {{{0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}}};
  long boxes = 1;
  if (!inclusion.evaluate(root)) return false;

  // Splits `box` in t while it is wider in t than `t_width`, else in the variable that widens its inclusion most;
  // appends the children that may hold a contact, the later one in t first. False when the box cannot be split
  // (then it stands as a contact, conservatively).
  auto split = [&](const Box& box, double t_width, std::vector<Box>& out) {
    const int var = box.range[kT][1] - box.range[kT][0] > t_width
                        ? int(kT)
                        : int(std::max_element(box.spread.begin(), box.spread.end()) - box.spread.begin());
    const double lo = box.range[var][0], hi = box.range[var][1];
    const double mid = 0.5 * (lo + hi);
    if (!(lo < mid && mid < hi)) return false;
    for (int half = 1; half >= 0; --half) {
      Box child = box;
      child.range[var] = half == 0 ? std::array<double, 2>{lo, mid} : std::array<double, 2>{mid, hi};
      child.level = box.level + 1;
      if (!inclusion.meets_domain(child)) continue;
      ++boxes;
      if (inclusion.evaluate(child)) out.push_back(child);
    }
    return true;
  };

  // Decide, depth first (earliest t first among siblings): the fastest way to a resolved box when there is one;
  // without one every box must be ruled out, in any order.
  std::vector<Box> stack{root};
  std::vector<Box> queue;  // what remains once a box stands as a contact
  while (!stack.empty()) {
    const Box box = stack.back();
    stack.pop_back();
    if (box.is_resolved || boxes >= settings.max_boxes || !split(box, 1.0, stack)) {
      queue = std::move(stack);
      queue.push_back(box);
      break;
    }
  }
  if (queue.empty()) return false;
  if (!toi) return true;  // a contact stands (or the budget ran out): the answer, without its time
  const double standing_t_width = queue.back().range[kT][1] - queue.back().range[kT][0];

  // Time of impact: every contact lies in a box of `queue`. Refine them earliest t first: the earliest box's t is
  // a lower bound, and once that box is a resolved one (at the latest the one found above) it is the answer.
  // Splitting in t first, down to the standing box's width in t, lifts that front fastest: a box that ends before
  // the contact is then mostly ruled out whole, where splits in u and v would tile the front with boxes.
  std::make_heap(queue.begin(), queue.end(), LaterFirst{});
  const long toi_budget = boxes + settings.max_toi_boxes;
  while (!queue.empty()) {
    std::pop_heap(queue.begin(), queue.end(), LaterFirst{});
    const Box box = queue.back();
    queue.pop_back();
    const double t_lower = box.range[kT][0];
    if (box.is_resolved || boxes >= toi_budget || boxes >= settings.max_boxes) return report(t_lower);
    const std::size_t before = queue.size();
    if (!split(box, standing_t_width, queue)) return report(t_lower);
    for (std::size_t i = before + 1; i <= queue.size(); ++i)
      std::push_heap(queue.begin(), queue.begin() + long(i), LaterFirst{});
  }
  return false;  // not reached: the box that stood as a contact stays queued until it is the earliest
}

}  // namespace

bool vertex_face_ccd(const std::array<Vec3, 4>& t0, const std::array<Vec3, 4>& t1, double min_distance, double* toi,
                     const CcdSettings& settings) {
  return inclusion_ccd(t0, t1, true, min_distance, toi, settings);
}

bool edge_edge_ccd(const std::array<Vec3, 4>& t0, const std::array<Vec3, 4>& t1, double min_distance, double* toi,
                   const CcdSettings& settings) {
  return inclusion_ccd(t0, t1, false, min_distance, toi, settings);
}

}  // namespace weft::collision
