#pragma once
// Readers for CCD benchmark queries with exact ground truth (../shared/validation/ccd/): the sample queries of
// Wang et al. 2021 (7 columns, the last the truth) and the Scalable-CCD time-of-impact dataset of Belgrod et al.
// (6 columns, truth in a JSON array of booleans beside them). Every query is 8 rows, one point each: the 4 points
// at t0, then the same 4 at t1, in the order vertex_face_ccd / edge_edge_ccd take. Each coordinate is a rational
// num,den with a power-of-two den, so it converts to an exact double.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::collision {

enum class QueryKind { kVertexFace, kEdgeEdge };

/// One CCD query with its ground truth.
struct CcdQuery {
  std::array<Vec3, 4> t0;     ///< v, f0, f1, f2 or a0, a1, b0, b1 at the start of the step, m
  std::array<Vec3, 4> t1;     ///< the same points at the end of the step, m
  bool is_colliding = false;  ///< the primitives touch for some t in [0, 1] (exact, symbolic ground truth)
};

/// A query file as read: its kind, queries, and where the truth came from.
struct QueryFile {
  std::string path;
  QueryKind kind = QueryKind::kVertexFace;
  std::vector<CcdQuery> queries;
  std::string truth_path;  ///< the JSON the truth came from; empty when the CSV has its own truth column
};

/// The exact double num / den for decimal integers `num` (optional sign) and `den` (a power of two). Throws
/// std::invalid_argument saying what is wrong (not an integer, den not a power of two, not exactly representable).
double dyadic_to_double(const std::string& num, const std::string& den);

/// The kind a path names: a folder `vertex-face` / `edge-edge` (sample queries) or a stem ending in `vf` / `ee`
/// (Scalable-CCD, e.g. `227vf.csv`); nothing when it names neither.
std::optional<QueryKind> kind_from_path(const std::string& path);

/// Where the Scalable-CCD layout keeps the truth of `queries/<stem>.csv`: `../mma_bool/<stem>_mma_bool.json`.
std::string default_truth_path(const std::string& csv);

/// Reads a query CSV of `kind`. With 7 columns the last is the truth (0 or 1, the same on all 8 rows); with 6 the
/// truth comes from `truth_json` (a JSON array of one boolean per query), or when that is empty from
/// default_truth_path(csv). Throws IoError for a file that cannot be opened, InputError naming file and line for
/// bad content (column count, numbers, a truth that disagrees within a query, a row count not a multiple of 8,
/// a truth array of the wrong length).
QueryFile read_query_file(const std::string& csv, QueryKind kind, const std::string& truth_json = "");

}  // namespace weft::collision
