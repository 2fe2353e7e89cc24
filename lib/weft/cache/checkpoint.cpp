#include "weft/cache/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

constexpr char kMagic[8] = {'W', 'E', 'F', 'T', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kVersion = 3;  // 2: a zone's broken flags, then its bindings; 3: the pair list

class Out {
 public:
  template <class T>
  void put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  void put_vectors(const Vec3s& x) {
    put<std::uint64_t>(x.size());
    for (const Vec3& p : x) put(p.x()), put(p.y()), put(p.z());
  }
  void put_pairs(const std::vector<std::pair<int, int>>& pairs) {
    put<std::uint64_t>(pairs.size());
    for (const auto& [a, b] : pairs) put<std::int32_t>(a), put<std::int32_t>(b);
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class In {
 public:
  In(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::uint64_t count(std::size_t item_bytes) {
    const std::uint64_t n = get<std::uint64_t>();
    if (item_bytes > 0 && n > (bytes_.size() - at_) / item_bytes) damaged();
    return n;
  }
  std::string get_string() {
    const std::uint64_t n = count(1);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  Vec3s get_vectors() {
    Vec3s x(count(3 * sizeof(double)));
    for (Vec3& p : x) {
      const double a = get<double>(), b = get<double>(), c = get<double>();
      p = Vec3(a, b, c);
    }
    return x;
  }
  std::vector<std::pair<int, int>> get_pairs() {
    std::vector<std::pair<int, int>> pairs(count(2 * sizeof(std::int32_t)));
    for (auto& [a, b] : pairs) {
      a = get<std::int32_t>();
      b = get<std::int32_t>();
    }
    return pairs;
  }
  bool is_done() const { return at_ == bytes_.size(); }
  [[noreturn]] void damaged() const {
    throw IoError("checkpoint '" + path_ + "' is damaged (its contents do not parse)");
  }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) damaged();
  }
  const std::string& bytes_;
  std::string path_;
  std::size_t at_ = 0;
};

}  // namespace

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t hash) {
  for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

std::string hex_hash(std::uint64_t hash) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, hash >>= 4) s[i] = digits[hash & 15];
  return s;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  Out payload;
  payload.put<std::int32_t>(c.frame);
  payload.put(c.time);
  payload.put(c.dt);
  payload.put_string(c.scene_hash);
  payload.put_string(c.weft_version);
  payload.put_vectors(c.x);
  payload.put_vectors(c.v);
  payload.put_vectors(c.warm_start);
  payload.put<std::uint64_t>(c.zones.size());
  for (const Attachments& z : c.zones) {
    payload.put<std::uint8_t>(z.is_bound);
    payload.put<std::uint64_t>(z.is_broken.size());
    for (char broken : z.is_broken) payload.put<std::uint8_t>(broken);
    payload.put<std::uint64_t>(z.bindings.size());
    for (const Binding& b : z.bindings) {
      payload.put<std::int32_t>(b.triangle);
      for (int k = 0; k < 3; ++k) payload.put(b.barycentric[k]);
      for (int k = 0; k < 3; ++k) payload.put(b.local[k]);
    }
  }
  payload.put_vectors(c.pairs.room_centers);
  payload.put<std::uint64_t>(c.pairs.room_radii.size());
  for (double r : c.pairs.room_radii) payload.put(r);
  payload.put_pairs(c.pairs.vertex_face);
  payload.put_pairs(c.pairs.edge_edge);
  Out file;
  file.bytes().append(kMagic, sizeof kMagic);
  file.put(kVersion);
  file.put<std::uint64_t>(payload.bytes().size());
  file.bytes() += payload.bytes();
  file.put(fnv1a(payload.bytes()));
  write_file_atomically(path, file.bytes());
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot read checkpoint '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << f.rdbuf();
  const std::string bytes = text.str();
  const std::size_t head = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() < head || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw IoError("'" + path + "' is not a weft checkpoint");
  In header(bytes, path);
  for (std::size_t i = 0; i < sizeof kMagic; ++i) header.get<char>();
  const std::uint32_t version = header.get<std::uint32_t>();
  if (version != kVersion)
    throw IoError("checkpoint '" + path + "' has format version " + std::to_string(version) + "; this build reads " +
                  std::to_string(kVersion));
  const std::uint64_t size = header.get<std::uint64_t>();
  if (bytes.size() != head + size + sizeof(std::uint64_t))
    throw IoError("checkpoint '" + path + "' is truncated or has trailing bytes");
  const std::string payload_bytes = bytes.substr(head, size);
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + head + size, sizeof stored);
  if (stored != fnv1a(payload_bytes)) throw IoError("checkpoint '" + path + "' is damaged (its hash does not match)");
  In in(payload_bytes, path);
  Checkpoint c;
  c.frame = in.get<std::int32_t>();
  c.time = in.get<double>();
  c.dt = in.get<double>();
  c.scene_hash = in.get_string();
  c.weft_version = in.get_string();
  c.x = in.get_vectors();
  c.v = in.get_vectors();
  c.warm_start = in.get_vectors();
  c.zones.resize(in.count(1));
  for (Attachments& z : c.zones) {
    z.is_bound = in.get<std::uint8_t>() != 0;
    z.is_broken.resize(in.count(1));
    for (char& broken : z.is_broken) broken = static_cast<char>(in.get<std::uint8_t>());
    z.bindings.resize(in.count(4 + 6 * sizeof(double)));
    for (Binding& b : z.bindings) {
      b.triangle = in.get<std::int32_t>();
      for (int k = 0; k < 3; ++k) b.barycentric[k] = in.get<double>();
      for (int k = 0; k < 3; ++k) b.local[k] = in.get<double>();
    }
  }
  c.pairs.room_centers = in.get_vectors();
  c.pairs.room_radii.resize(in.count(sizeof(double)));
  for (double& r : c.pairs.room_radii) r = in.get<double>();
  c.pairs.vertex_face = in.get_pairs();
  c.pairs.edge_edge = in.get_pairs();
  if (!in.is_done()) in.damaged();
  return c;
}

}  // namespace weft::cache
