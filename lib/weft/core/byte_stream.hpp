#pragma once
// Byte strings of plain values (little-endian, as x86-64 lays them out): how a checkpoint writes its fields and the
// stages whose state it keeps write theirs (sticky zones, the cloth-cloth pair list), without the checkpoint knowing
// their types. Integers and doubles as their bytes; a string as uint64 length + bytes; a list of vectors as uint64
// count + count x 3 float64; a list of index pairs as uint64 count + count x 2 int32.
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "weft/core/types.hpp"

namespace weft {

/// Appends values to a byte string.
class ByteWriter {
 public:
  /// Appends the bytes of a trivially copyable value.
  template <class T>
  void put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_string(const std::string& s);
  void put_vectors(const Vec3s& x);
  void put_pairs(const std::vector<std::pair<int, int>>& pairs);
  /// Appends bytes as they are (no length).
  void put_raw(const std::string& bytes) { bytes_ += bytes; }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads values back in the order they were written; IoError "<what> is damaged (its contents do not parse)" when
/// the bytes run out or a count cannot fit in them.
class ByteReader {
 public:
  /// Reads `bytes`, which must outlive the reader; `what` names them in errors (e.g. "checkpoint 'a/b.bin'").
  ByteReader(const std::string& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  /// A uint64 count of items of `item_bytes` each, checked against the bytes left (0: not checked).
  std::uint64_t count(std::size_t item_bytes);
  std::string get_string();
  Vec3s get_vectors();
  std::vector<std::pair<int, int>> get_pairs();
  /// The bytes not read yet, which are then read.
  std::string rest();
  bool is_done() const { return at_ == bytes_.size(); }
  [[noreturn]] void damaged() const;

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) damaged();
  }
  const std::string& bytes_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace weft
