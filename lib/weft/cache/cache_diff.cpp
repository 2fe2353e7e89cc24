#include "weft/cache/cache_diff.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return "(" + text + ")";
}

std::string triangle_text(const Tri& t) {
  return "(" + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + ")";
}

// `deviation` per metre of `diagonal`: 0 for no deviation on a degenerate box, inf for some, NaN stays NaN.
double relative(double deviation, double diagonal) {
  if (std::isnan(deviation) || diagonal > 0.0) return deviation / diagonal;
  return deviation == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
}

// Whether `row` deviates more than `current`; the first NaN beats every number.
bool is_worse(const FrameDiff& row, const FrameDiff& current) {
  if (std::isnan(current.max_deviation)) return false;
  return std::isnan(row.max_deviation) || row.max_deviation > current.max_deviation;
}

bool is_finite(const Vec3& x) { return std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z()); }

// Cloth index in B of each of A's cloths, after checking that both hold the same cloths with the same topology.
std::vector<int> matching_cloths(const Hdf5Reader& a, const Hdf5Reader& b) {
  const std::vector<std::string>& names_a = a.cloth_names();
  const std::vector<std::string>& names_b = b.cloth_names();
  std::vector<int> in_b;
  for (const std::string& name : names_a) in_b.push_back(b.cloth_index(name));
  bool is_same_set = names_a.size() == names_b.size();
  for (int c : in_b) is_same_set = is_same_set && c >= 0;
  if (!is_same_set) {
    throw InputError(b.path() + ": expected the cloths of " + a.path() + " " + join(names_a) + ", got " +
                     join(names_b));
  }
  for (std::size_t c = 0; c < names_a.size(); ++c) {
    const std::string where = b.path() + ": cloth '" + names_a[c] + "': ";
    const int va = a.vertex_count(static_cast<int>(c));
    const int vb = b.vertex_count(in_b[c]);
    if (va != vb) {
      throw InputError(where + "expected " + std::to_string(va) + " vertices as in " + a.path() + ", got " +
                       std::to_string(vb));
    }
    const Tris ta = a.triangles(static_cast<int>(c));
    const Tris tb = b.triangles(in_b[c]);
    if (ta.size() != tb.size()) {
      throw InputError(where + "expected " + std::to_string(ta.size()) + " triangles as in " + a.path() + ", got " +
                       std::to_string(tb.size()));
    }
    for (std::size_t t = 0; t < ta.size(); ++t) {
      if (ta[t] != tb[t]) {
        throw InputError(where + "expected triangle " + std::to_string(t) + " to be " + triangle_text(ta[t]) +
                         " as in " + a.path() + ", got " + triangle_text(tb[t]));
      }
    }
  }
  return in_b;
}

// Pairs of frame indices (A, B) to compare, after checking that the frames exist in both.
std::vector<std::pair<int, int>> matching_frames(const Hdf5Reader& a, const Hdf5Reader& b,
                                                 const std::optional<FrameRange>& range) {
  const std::vector<int> frames_a = a.frames();
  const std::vector<int> frames_b = b.frames();
  std::vector<std::pair<int, int>> pairs;
  if (range) {
    const std::vector<int> ia = frame_indices(frames_a, *range, a.path());
    const std::vector<int> ib = frame_indices(frames_b, *range, b.path());
    for (std::size_t k = 0; k < ia.size(); ++k) pairs.emplace_back(ia[k], ib[k]);
    return pairs;
  }
  if (frames_a != frames_b) {
    throw InputError(b.path() + ": expected the frames of " + a.path() + ", " + describe_frames(frames_a) + ", got " +
                     describe_frames(frames_b) + " (--frames A:B compares a range both hold)");
  }
  for (std::size_t k = 0; k < frames_a.size(); ++k) pairs.emplace_back(static_cast<int>(k), static_cast<int>(k));
  return pairs;
}

}  // namespace

CacheDiff diff_caches(const Hdf5Reader& a, const Hdf5Reader& b, const DiffOptions& options) {
  WEFT_CHECK_LE(0.0, options.tol_abs);
  WEFT_CHECK_LE(0.0, options.tol_rel);
  CacheDiff report;
  report.path_a = a.path();
  report.path_b = b.path();
  report.cloths = a.cloth_names();
  const std::vector<int> cloth_in_b = matching_cloths(a, b);
  const std::vector<std::pair<int, int>> frame_pairs = matching_frames(a, b, options.frames);
  for (std::size_t c = 0; c < cloth_in_b.size(); ++c) report.vertex_count += a.vertex_count(static_cast<int>(c));
  const std::vector<int> frame_numbers = a.frames();

  for (const auto& [index_a, index_b] : frame_pairs) {
    FrameDiff row;
    row.frame = frame_numbers[static_cast<std::size_t>(index_a)];
    Box3 box;
    box.setEmpty();
    double sum_squares = 0.0;
    for (std::size_t c = 0; c < cloth_in_b.size(); ++c) {
      const Vec3s xa = a.positions(static_cast<int>(c), index_a);
      const Vec3s xb = b.positions(cloth_in_b[c], index_b);
      for (std::size_t v = 0; v < xa.size(); ++v) {
        if (is_finite(xa[v])) box.extend(xa[v]);
        if (!is_finite(xa[v]) || !is_finite(xb[v])) {
          if (row.non_finite++ == 0) {
            row.max_cloth = static_cast<int>(c);
            row.max_vertex = static_cast<int>(v);
          }
          continue;
        }
        const double d2 = (xa[v] - xb[v]).squaredNorm();
        sum_squares += d2;
        const double d = std::sqrt(d2);
        if (row.non_finite == 0 && d > row.max_deviation) {
          row.max_deviation = d;
          row.max_cloth = static_cast<int>(c);
          row.max_vertex = static_cast<int>(v);
        }
      }
    }
    row.diagonal = box.isEmpty() ? 0.0 : box.diagonal().norm();
    if (row.non_finite > 0) {
      row.max_deviation = std::numeric_limits<double>::quiet_NaN();
      row.rms_deviation = std::numeric_limits<double>::quiet_NaN();
    } else if (report.vertex_count > 0) {
      row.rms_deviation = std::sqrt(sum_squares / report.vertex_count);
    }
    row.max_relative = relative(row.max_deviation, row.diagonal);
    row.rms_relative = relative(row.rms_deviation, row.diagonal);
    row.allowed = options.tol_abs + options.tol_rel * row.diagonal;
    row.is_within = row.non_finite == 0 && row.max_deviation <= row.allowed;

    const int k = static_cast<int>(report.frames.size());
    if (!row.is_within) {
      ++report.over_count;
      if (report.first_over < 0) report.first_over = k;
    }
    if (report.worst < 0 || is_worse(row, report.frames[static_cast<std::size_t>(report.worst)])) report.worst = k;
    report.frames.push_back(row);
  }
  return report;
}

CacheDiff diff_caches(const std::string& path_a, const std::string& path_b, const DiffOptions& options) {
  const Hdf5Reader a(path_a);
  const Hdf5Reader b(path_b);
  CacheDiff report = diff_caches(a, b, options);
  report.incomplete_rows_a = a.incomplete_rows();
  report.incomplete_rows_b = b.incomplete_rows();
  return report;
}

}  // namespace weft::cache
