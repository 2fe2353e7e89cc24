#include "weft/core/byte_stream.hpp"

#include "weft/core/error.hpp"

namespace weft {

void ByteWriter::put_string(const std::string& s) {
  put<std::uint64_t>(s.size());
  bytes_ += s;
}

void ByteWriter::put_vectors(const Vec3s& x) {
  put<std::uint64_t>(x.size());
  for (const Vec3& p : x) put(p.x()), put(p.y()), put(p.z());
}

void ByteWriter::put_pairs(const std::vector<std::pair<int, int>>& pairs) {
  put<std::uint64_t>(pairs.size());
  for (const auto& [a, b] : pairs) put<std::int32_t>(a), put<std::int32_t>(b);
}

std::uint64_t ByteReader::count(std::size_t item_bytes) {
  const std::uint64_t n = get<std::uint64_t>();
  if (item_bytes > 0 && n > (bytes_.size() - at_) / item_bytes) damaged();
  return n;
}

std::string ByteReader::get_string() {
  const std::uint64_t n = count(1);
  std::string s = bytes_.substr(at_, n);
  at_ += n;
  return s;
}

Vec3s ByteReader::get_vectors() {
  Vec3s x(count(3 * sizeof(double)));
  for (Vec3& p : x) {
    const double a = get<double>(), b = get<double>(), c = get<double>();
    p = Vec3(a, b, c);
  }
  return x;
}

std::vector<std::pair<int, int>> ByteReader::get_pairs() {
  std::vector<std::pair<int, int>> pairs(count(2 * sizeof(std::int32_t)));
  for (auto& [a, b] : pairs) {
    a = get<std::int32_t>();
    b = get<std::int32_t>();
  }
  return pairs;
}

std::string ByteReader::rest() {
  std::string s = bytes_.substr(at_);
  at_ = bytes_.size();
  return s;
}

void ByteReader::damaged() const { throw IoError(what_ + " is damaged (its contents do not parse)"); }

}  // namespace weft
