#include "weft/collision/ccd_queries.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "weft/core/error.hpp"

namespace weft::collision {
namespace {

namespace fs = std::filesystem;

/// A non-negative decimal integer of any length in 32-bit limbs, least significant first.
std::vector<std::uint32_t> parse_magnitude(const std::string& digits) {
  if (digits.empty()) throw std::invalid_argument("expected an integer, got an empty field");
  std::vector<std::uint32_t> limbs;
  for (char c : digits) {
    if (c < '0' || c > '9') throw std::invalid_argument("expected an integer, got '" + digits + "'");
    std::uint64_t carry = std::uint64_t(c - '0');
    for (std::uint32_t& limb : limbs) {
      const std::uint64_t x = std::uint64_t(limb) * 10 + carry;
      limb = std::uint32_t(x);
      carry = x >> 32;
    }
    if (carry) limbs.push_back(std::uint32_t(carry));
  }
  return limbs;
}

bool bit(const std::vector<std::uint32_t>& limbs, long i) { return (limbs[std::size_t(i / 32)] >> (i % 32)) & 1u; }

/// Index of the lowest and highest set bit; the number must not be zero.
std::pair<long, long> bit_span(const std::vector<std::uint32_t>& limbs) {
  const long bits = long(limbs.size()) * 32;
  long low = 0, high = bits - 1;
  while (low < bits && !bit(limbs, low)) ++low;
  while (high >= 0 && !bit(limbs, high)) --high;
  return {low, high};
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(path + ": cannot read file");
  return text.str();
}

/// The truth array of a Scalable-CCD `mma_bool` JSON file.
std::vector<bool> read_truth(const std::string& path) {
  const std::string text = read_text(path);
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t at = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const long line = 1 + long(std::count(text.begin(), text.begin() + long(at), '\n'));
    throw InputError(path + ":" + std::to_string(line) + ": not valid JSON (" + e.what() + ")");
  }
  if (!json.is_array()) throw InputError(path + ":1: expected a JSON array of true/false, one per query");
  std::vector<bool> truth;
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (!json[i].is_boolean())
      throw InputError(path + ": element " + std::to_string(i) + ": expected true or false, got " + json[i].dump());
    truth.push_back(json[i].get<bool>());
  }
  return truth;
}

}  // namespace

double dyadic_to_double(const std::string& num, const std::string& den) {
  const bool is_negative = !num.empty() && num[0] == '-';
  const std::string num_digits = !num.empty() && (num[0] == '-' || num[0] == '+') ? num.substr(1) : num;
  const std::vector<std::uint32_t> n = parse_magnitude(num_digits);
  const std::vector<std::uint32_t> d = parse_magnitude(den);
  const auto [den_low, den_high] = bit_span(d);
  if (den_high < 0 || den_low != den_high)
    throw std::invalid_argument("denominator " + den + " is not a positive power of two");
  const auto [num_low, num_high] = bit_span(n);
  if (num_high < 0) return 0.0;
  if (num_high - num_low >= 53)
    throw std::invalid_argument(num + "/" + den + " needs more than 53 bits: not exactly a double");
  std::uint64_t mantissa = 0;
  for (long i = num_high; i >= num_low; --i) mantissa = (mantissa << 1) | std::uint64_t(bit(n, i));
  const long exponent = num_low - den_low;
  const double x = std::ldexp(double(mantissa), int(std::max(-2000L, std::min(2000L, exponent))));
  // Overflow or a loss of bits to underflow would make the value inexact.
  if (!std::isfinite(x) || std::ldexp(x, int(-exponent)) != double(mantissa))
    throw std::invalid_argument(num + "/" + den + " is outside the range of exact doubles");
  return is_negative ? -x : x;
}

std::optional<QueryKind> kind_from_path(const std::string& path) {
  const fs::path p(path);
  for (const fs::path& part : p.parent_path()) {
    if (part == "vertex-face") return QueryKind::kVertexFace;
    if (part == "edge-edge") return QueryKind::kEdgeEdge;
  }
  const std::string stem = p.stem().string();
  auto ends_with = [&](const char* s) { return stem.size() >= 2 && stem.compare(stem.size() - 2, 2, s) == 0; };
  if (ends_with("vf")) return QueryKind::kVertexFace;
  if (ends_with("ee")) return QueryKind::kEdgeEdge;
  return std::nullopt;
}

std::string default_truth_path(const std::string& csv) {
  const fs::path p(csv);
  return (p.parent_path() / ".." / "mma_bool" / (p.stem().string() + "_mma_bool.json")).lexically_normal().string();
}

QueryFile read_query_file(const std::string& csv, QueryKind kind, const std::string& truth_json) {
  QueryFile file;
  file.path = csv;
  file.kind = kind;
  const std::string text = read_text(csv);

  std::vector<std::array<double, 3>> rows;
  std::vector<int> row_truth, row_line;
  std::size_t columns = 0;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (trimmed(line).empty()) continue;
    const std::string where = csv + ":" + std::to_string(number) + ": ";
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(trimmed(cell));
    if (!line.empty() && trimmed(line).back() == ',') fields.push_back("");
    if (columns == 0) {
      if (fields.size() != 6 && fields.size() != 7)
        throw InputError(where + "expected 6 columns (x, y, z as num,den) or 7 (and the truth), got " +
                         std::to_string(fields.size()));
      columns = fields.size();
    } else if (fields.size() != columns) {
      throw InputError(where + "expected " + std::to_string(columns) + " columns like line " +
                       std::to_string(row_line.front()) + ", got " + std::to_string(fields.size()));
    }
    std::array<double, 3> x{};
    for (int axis = 0; axis < 3; ++axis) {
      try {
        x[std::size_t(axis)] = dyadic_to_double(fields[std::size_t(2 * axis)], fields[std::size_t(2 * axis + 1)]);
      } catch (const std::invalid_argument& e) {
        throw InputError(where + "column " + std::to_string(2 * axis + 1) + ": " + e.what());
      }
    }
    if (columns == 7) {
      if (fields[6] != "0" && fields[6] != "1")
        throw InputError(where + "column 7: expected the truth 0 or 1, got '" + fields[6] + "'");
      row_truth.push_back(fields[6] == "1");
    }
    rows.push_back(x);
    row_line.push_back(number);
  }
  if (rows.size() % 8 != 0)
    throw InputError(csv + ":" + std::to_string(row_line.empty() ? 1 : row_line.back()) + ": " +
                     std::to_string(rows.size()) + " rows, not a multiple of 8 (8 rows per query)");

  const std::size_t count = rows.size() / 8;
  file.queries.resize(count);
  for (std::size_t q = 0; q < count; ++q)
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& a = rows[8 * q + k];
      const auto& b = rows[8 * q + 4 + k];
      file.queries[q].t0[k] = Vec3(a[0], a[1], a[2]);
      file.queries[q].t1[k] = Vec3(b[0], b[1], b[2]);
    }

  if (columns == 7 && truth_json.empty()) {
    for (std::size_t q = 0; q < count; ++q) {
      for (std::size_t k = 1; k < 8; ++k)
        if (row_truth[8 * q + k] != row_truth[8 * q])
          throw InputError(csv + ":" + std::to_string(row_line[8 * q + k]) + ": truth " +
                           std::to_string(row_truth[8 * q + k]) + " differs from the query's first row (line " +
                           std::to_string(row_line[8 * q]) + ")");
      file.queries[q].is_colliding = row_truth[8 * q] == 1;
    }
    return file;
  }
  file.truth_path = truth_json.empty() ? default_truth_path(csv) : truth_json;
  const std::vector<bool> truth = read_truth(file.truth_path);
  if (truth.size() != count)
    throw InputError(file.truth_path + ": " + std::to_string(truth.size()) + " truth values for the " +
                     std::to_string(count) + " queries of " + csv);
  for (std::size_t q = 0; q < count; ++q) file.queries[q].is_colliding = truth[q];
  return file;
}

}  // namespace weft::collision
