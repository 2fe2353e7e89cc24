#include "weft/core/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft {

bool Range::contains(double x) const {
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string Range::describe(const std::string& noun) const {
  const std::string article = (noun.front() == 'i' ? "an " : "a ");
  // Integer bounds as integers ("10000000", not "1e+07").
  const auto bound = [&noun](double x) {
    const bool is_whole = noun == "integer" && std::abs(x) < 1e15 && std::floor(x) == x;
    return is_whole ? std::to_string(static_cast<long long>(x)) : format_number(x);
  };
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return article + noun + " in " + (lo_open ? "(" : "[") + bound(lo) + ", " + bound(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return article + noun + (lo_open ? " > " : " >= ") + bound(lo);
  if (has_hi) return article + noun + (hi_open ? " < " : " <= ") + bound(hi);
  return article + noun;
}

std::string format_number(double x) {
  char buffer[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  return buffer;
}

std::string format_vec3(const Vec3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
}

double read_number(const Document& doc, const nlohmann::json& value, const std::string& pointer, const Range& range) {
  if (!value.is_number()) doc.fail_expected(pointer, value, range.describe("number"));
  const double x = value.get<double>();
  // A huge unsigned integer converts to a finite double; only range checks can reject it.
  if (!std::isfinite(x) || !range.contains(x)) doc.fail_expected(pointer, value, range.describe("number"));
  return x;
}

int read_integer(const Document& doc, const nlohmann::json& value, const std::string& pointer, const Range& range) {
  const Range bounded{std::max(range.lo, static_cast<double>(std::numeric_limits<int>::min())),
                      std::min(range.hi, static_cast<double>(std::numeric_limits<int>::max())), range.lo_open,
                      range.hi_open};
  if (!value.is_number_integer()) doc.fail_expected(pointer, value, range.describe("integer"));
  // Compare as double: every int is exact in a double, and an out-of-int-range value just fails the test.
  const double x = value.is_number_unsigned() ? static_cast<double>(value.get<std::uint64_t>())
                                              : static_cast<double>(value.get<std::int64_t>());
  if (!bounded.contains(x)) doc.fail_expected(pointer, value, range.describe("integer"));
  return static_cast<int>(x);
}

bool read_boolean(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  if (!value.is_boolean()) doc.fail_expected(pointer, value, "true or false");
  return value.get<bool>();
}

std::string read_string(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  if (!value.is_string() || value.get_ref<const std::string&>().empty()) {
    doc.fail_expected(pointer, value, "a non-empty string");
  }
  return value.get<std::string>();
}

const nlohmann::json& read_array(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                                 const std::string& what) {
  if (!value.is_array()) doc.fail_expected(pointer, value, "an array of " + what);
  return value;
}

std::vector<double> read_numbers(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                                 std::size_t n, const Range& range) {
  if (!value.is_array() || value.size() != n) {
    doc.fail_expected(pointer, value, "an array of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(read_number(doc, value[i], append_pointer(pointer, std::to_string(i)), range));
  }
  return out;
}

std::vector<int> read_integers(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                               std::size_t n, const Range& range) {
  if (!value.is_array() || value.size() != n) {
    doc.fail_expected(pointer, value, "an array of " + std::to_string(n) + " integers");
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(read_integer(doc, value[i], append_pointer(pointer, std::to_string(i)), range));
  }
  return out;
}

Vec3 read_vec3(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  const std::vector<double> xyz = read_numbers(doc, value, pointer, 3);
  return Vec3(xyz[0], xyz[1], xyz[2]);
}

int edit_distance(const std::string& a, const std::string& b) {
  // d[i][j]: distance between the first i characters of a and the first j of b.
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::optional<std::string> closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  // Close enough: about one edit per three characters, at least one ("fsp" -> "fps", "densty" -> "density").
  const int threshold = std::max(1, static_cast<int>(word.size()) / 3);
  std::optional<std::string> best;
  int best_distance = threshold + 1;
  for (const std::string& c : candidates) {
    // The distance is at least the difference in length: skip what cannot be close without the O(n m) table (a
    // 20 MiB key against short ones took 1.9 GB and 29 s).
    const std::size_t longer = std::max(word.size(), c.size()), shorter = std::min(word.size(), c.size());
    if (longer - shorter > static_cast<std::size_t>(threshold)) continue;
    const int d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string quoted_list(const std::vector<std::string>& words, const std::string& last_separator) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += (i + 1 == words.size()) ? last_separator : ", ";
    out += "'" + words[i] + "'";
  }
  return out;
}

ObjectReader::ObjectReader(const Document& doc, const nlohmann::json& value, std::string pointer,
                           std::vector<std::string> keys)
    : doc_(&doc), value_(&value), pointer_(std::move(pointer)), keys_(std::move(keys)), is_read_(keys_.size()) {
  if (!value.is_object()) doc.fail_expected(pointer_, value, "an object");
  for (const auto& item : value.items()) {
    if (std::find(keys_.begin(), keys_.end(), item.key()) != keys_.end()) continue;
    const std::string where = pointer_of(item.key());
    const auto suggestion = closest_match(item.key(), keys_);
    std::string message;
    if (suggestion) {
      message = "unknown key; did you mean '" + *suggestion + "'?";
    } else if (keys_.empty()) {
      message = "unknown key; this object takes no keys";
    } else if (keys_.size() == 1) {
      message = "unknown key; the only key here is '" + keys_.front() + "'";
    } else {
      message = "unknown key; expected one of " + quoted_list(keys_);
    }
    throw InputError(doc.message_at_key(where, message));
  }
}

std::string ObjectReader::pointer_of(const std::string& key) const { return append_pointer(pointer_, key); }

std::size_t ObjectReader::index_of(const std::string& key) const {
  const auto it = std::find(keys_.begin(), keys_.end(), key);
  // Reading an undeclared key is a bug in the loader, not in the scene.
  if (it == keys_.end()) {
    const std::string what = "key '" + key + "' is declared for " + pointer_;
    ::weft::detail::check_failed(what.c_str(), __FILE__, __LINE__);
  }
  return static_cast<std::size_t>(it - keys_.begin());
}

bool ObjectReader::has(const std::string& key) { return find(key) != nullptr; }

const nlohmann::json* ObjectReader::find(const std::string& key) {
  is_read_[index_of(key)] = true;
  const auto it = value_->find(key);
  return it == value_->end() ? nullptr : &*it;
}

const nlohmann::json& ObjectReader::require(const std::string& key) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    throw InputError(
        doc_->message_at(doc_->source_map().value_location(pointer_), pointer_of(key), "missing required key"));
  }
  return *value;
}

std::string ObjectReader::exactly_one_of(const std::vector<std::string>& alternatives) {
  std::vector<std::string> present;
  for (const std::string& key : alternatives) {
    if (has(key)) present.push_back(key);
  }
  if (present.size() != 1) {
    doc_->fail(pointer_, "expected exactly one of " + quoted_list(alternatives) + ", got " +
                             (present.empty() ? std::string("none") : quoted_list(present, " and ")));
  }
  return present.front();
}

double ObjectReader::number(const std::string& key, const Range& range) {
  return read_number(*doc_, require(key), pointer_of(key), range);
}

double ObjectReader::number_or(const std::string& key, double fallback, const Range& range) {
  return optional_number(key, range).value_or(fallback);
}

std::optional<double> ObjectReader::optional_number(const std::string& key, const Range& range) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) return std::nullopt;
  return read_number(*doc_, *value, pointer_of(key), range);
}

int ObjectReader::integer(const std::string& key, const Range& range) {
  return read_integer(*doc_, require(key), pointer_of(key), range);
}

int ObjectReader::integer_or(const std::string& key, int fallback, const Range& range) {
  const nlohmann::json* value = find(key);
  return value == nullptr ? fallback : read_integer(*doc_, *value, pointer_of(key), range);
}

bool ObjectReader::boolean_or(const std::string& key, bool fallback) {
  const nlohmann::json* value = find(key);
  return value == nullptr ? fallback : read_boolean(*doc_, *value, pointer_of(key));
}

std::string ObjectReader::string(const std::string& key) { return read_string(*doc_, require(key), pointer_of(key)); }

std::string ObjectReader::string_or(const std::string& key, const std::string& fallback) {
  const nlohmann::json* value = find(key);
  return value == nullptr ? fallback : read_string(*doc_, *value, pointer_of(key));
}

Vec3 ObjectReader::vec3_or(const std::string& key, const Vec3& fallback) {
  const nlohmann::json* value = find(key);
  return value == nullptr ? fallback : read_vec3(*doc_, *value, pointer_of(key));
}

ObjectReader ObjectReader::object(const std::string& key, std::vector<std::string> keys) {
  return ObjectReader(*doc_, require(key), pointer_of(key), std::move(keys));
}

void ObjectReader::finish() const {
  for (const auto& item : value_->items()) {
    if (!is_read_[index_of(item.key())]) {
      const std::string what = "the loader reads " + pointer_of(item.key());
      ::weft::detail::check_failed(what.c_str(), __FILE__, __LINE__);
    }
  }
}

}  // namespace weft
