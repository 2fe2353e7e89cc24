#pragma once
// Compares the vertex positions of two caches frame by frame, for regression runs (`weft diff`).
#include <optional>
#include <string>
#include <vector>

#include "weft/cache/frame_range.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace weft::cache {

/// How strictly to compare, and which frames.
struct DiffOptions {
  double tol_abs = 0.0;  ///< allowed max deviation, m (>= 0)
  double tol_rel = 0.0;  ///< allowed max deviation per metre of A's bounding-box diagonal at the frame (>= 0)
  std::optional<FrameRange> frames;  ///< frames to compare, each in both caches; empty: all, and the lists must match
};

/// The deviation |x_A - x_B| over all vertices of all cloths at one frame.
struct FrameDiff {
  int frame = 0;               ///< frame number
  double max_deviation = 0.0;  ///< max over vertices, m (NaN when a position is not finite)
  double rms_deviation = 0.0;  ///< root mean square over vertices, m
  double diagonal = 0.0;       ///< diagonal of the bounding box of A's positions, m
  double max_relative = 0.0;   ///< max_deviation / diagonal (0 when both are 0, inf when only the diagonal is)
  double rms_relative = 0.0;   ///< rms_deviation / diagonal, likewise
  double allowed = 0.0;        ///< tol_abs + tol_rel * diagonal, m
  int non_finite = 0;          ///< vertices with a NaN or infinite coordinate in A or B
  /// cloth of the largest (or the first non-finite) deviation, an index into CacheDiff::cloths; -1 if all are 0
  int max_cloth = -1;
  int max_vertex = -1;    ///< that vertex's index within its cloth, or -1
  bool is_within = true;  ///< max_deviation <= allowed and every position finite
};

/// The report of diff_caches: one row per compared frame, in order.
struct CacheDiff {
  std::string path_a;               ///< the reference cache
  std::string path_b;               ///< the cache compared with it
  std::vector<std::string> cloths;  ///< A's cloth names; max_cloth indexes this
  int vertex_count = 0;             ///< vertices per frame, all cloths
  std::vector<FrameDiff> frames;    ///< compared frames
  int first_over = -1;              ///< index into frames of the first frame over tolerance, -1 if none
  int worst = -1;                   ///< index into frames of the largest max_deviation (the first NaN), -1 if none
  int over_count = 0;               ///< frames over tolerance
  int incomplete_rows_a = 0;        ///< rows of a killed run's unfinished frame in A, left out (Hdf5Reader)
  int incomplete_rows_b = 0;        ///< the same in B

  /// whether every compared frame is within tolerance
  bool is_within() const { return over_count == 0; }
};

/// Compares B against A. Cloths are matched by name. InputError naming B's path and what differs when the caches
/// are not comparable: another set of cloth names, vertex count or triangles of a cloth, another frame list (or,
/// with options.frames, a frame missing from either); IoError from the readers for a damaged file.
CacheDiff diff_caches(const Hdf5Reader& a, const Hdf5Reader& b, const DiffOptions& options);

/// Opens both caches (IoError naming the path that cannot be read) and compares them.
CacheDiff diff_caches(const std::string& path_a, const std::string& path_b, const DiffOptions& options);

}  // namespace weft::cache
