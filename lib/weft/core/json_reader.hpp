#pragma once
// Strict, typed reading of JSON values: every object declares its keys (an unknown key is an error with a
// "did you mean" suggestion), every number its range, and every failure names file, line:column and pointer.
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "weft/core/document.hpp"
#include "weft/core/types.hpp"

namespace weft {

/// An interval of allowed numbers, open or closed at each end; infinite ends are unbounded.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  /// Any finite number.
  static Range any() { return {}; }
  /// x > lo.
  static Range greater(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
  /// x >= lo.
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  /// lo <= x <= hi.
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// lo < x <= hi.
  static Range left_open(double lo, double hi) { return {lo, hi, true, false}; }
  /// lo < x < hi.
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }

  /// Whether x lies in the range.
  bool contains(double x) const;
  /// "a number > 0", "an integer in [0, 9]", ...; `noun` is "number" or "integer".
  std::string describe(const std::string& noun) const;
};

/// Shortest decimal text that reads back as exactly `x` (0.1 prints as "0.1", 1/240 with 16 digits).
std::string format_number(double x);
/// "[a, b, c]" with format_number.
std::string format_vec3(const Vec3& v);

/// A finite number in `range` at `pointer`.
double read_number(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                   const Range& range = Range::any());
/// An integer (written without fraction or exponent) in `range`.
int read_integer(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                 const Range& range = Range::any());
/// true or false.
bool read_boolean(const Document& doc, const nlohmann::json& value, const std::string& pointer);
/// A non-empty string.
std::string read_string(const Document& doc, const nlohmann::json& value, const std::string& pointer);
/// An array of any length (`what` describes its elements, e.g. "motion keys").
const nlohmann::json& read_array(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                                 const std::string& what);
/// An array of exactly `n` numbers, each in `range`.
std::vector<double> read_numbers(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                                 std::size_t n, const Range& range = Range::any());
/// An array of exactly `n` integers, each in `range`.
std::vector<int> read_integers(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                               std::size_t n, const Range& range = Range::any());
/// An array of 3 finite numbers.
Vec3 read_vec3(const Document& doc, const nlohmann::json& value, const std::string& pointer);

/// Optimal string alignment distance (Levenshtein plus adjacent transpositions) between two keys.
int edit_distance(const std::string& a, const std::string& b);
/// The candidate closest to `word` if it is close enough to be a likely misspelling, else nullopt.
std::optional<std::string> closest_match(const std::string& word, const std::vector<std::string>& candidates);
/// "'a', 'b' or 'c'".
std::string quoted_list(const std::vector<std::string>& words, const std::string& last_separator = " or ");

/// Reads one JSON object whose allowed keys are declared up front, and tracks which of them were read.
class ObjectReader {
 public:
  /// Checks that `value` is an object whose keys all are in `keys`; throws InputError otherwise.
  ObjectReader(const Document& doc, const nlohmann::json& value, std::string pointer, std::vector<std::string> keys);

  /// JSON pointer of this object.
  const std::string& pointer() const { return pointer_; }
  /// JSON pointer of member `key`.
  std::string pointer_of(const std::string& key) const;
  /// The document, for reading nested values.
  const Document& document() const { return *doc_; }

  /// Whether `key` is present (marks it as read).
  bool has(const std::string& key);
  /// The member `key`, or nullptr if absent (marks it as read).
  const nlohmann::json* find(const std::string& key);
  /// The member `key`; throws "missing required key" located at this object if absent.
  const nlohmann::json& require(const std::string& key);
  /// Which one of `alternatives` is present; throws unless exactly one is.
  std::string exactly_one_of(const std::vector<std::string>& alternatives);

  /// Required number in `range`.
  double number(const std::string& key, const Range& range = Range::any());
  /// Optional number in `range`, `fallback` if absent.
  double number_or(const std::string& key, double fallback, const Range& range = Range::any());
  /// Optional number in `range`.
  std::optional<double> optional_number(const std::string& key, const Range& range = Range::any());
  /// Required integer in `range`.
  int integer(const std::string& key, const Range& range = Range::any());
  /// Optional integer in `range`, `fallback` if absent.
  int integer_or(const std::string& key, int fallback, const Range& range = Range::any());
  /// Optional boolean, `fallback` if absent.
  bool boolean_or(const std::string& key, bool fallback);
  /// Required non-empty string.
  std::string string(const std::string& key);
  /// Optional non-empty string, `fallback` if absent.
  std::string string_or(const std::string& key, const std::string& fallback);
  /// Optional array of 3 numbers, `fallback` if absent.
  Vec3 vec3_or(const std::string& key, const Vec3& fallback);
  /// Required nested object with its own allowed keys.
  ObjectReader object(const std::string& key, std::vector<std::string> keys);

  /// Checks that every key present was read: a key declared but never read is a bug in weft (InternalError).
  void finish() const;

 private:
  std::size_t index_of(const std::string& key) const;

  const Document* doc_;
  const nlohmann::json* value_;
  std::string pointer_;
  std::vector<std::string> keys_;
  std::vector<bool> is_read_;
};

}  // namespace weft
