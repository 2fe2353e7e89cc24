#include "weft/cache/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "weft/core/atomic_file.hpp"
#include "weft/core/byte_stream.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

constexpr char kMagic[8] = {'W', 'E', 'F', 'T', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kVersion = 3;  // 2: a zone's broken flags, then its bindings; 3: the pair list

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
  ByteWriter payload;
  payload.put<std::int32_t>(c.frame);
  payload.put(c.time);
  payload.put(c.dt);
  payload.put_string(c.scene_hash);
  payload.put_string(c.weft_version);
  payload.put_vectors(c.x);
  payload.put_vectors(c.v);
  payload.put_vectors(c.warm_start);
  payload.put_raw(c.stages);
  ByteWriter file;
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
  ByteReader header(bytes, "checkpoint '" + path + "'");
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
  ByteReader in(payload_bytes, "checkpoint '" + path + "'");
  Checkpoint c;
  c.frame = in.get<std::int32_t>();
  c.time = in.get<double>();
  c.dt = in.get<double>();
  c.scene_hash = in.get_string();
  c.weft_version = in.get_string();
  c.x = in.get_vectors();
  c.v = in.get_vectors();
  c.warm_start = in.get_vectors();
  c.stages = in.rest();
  return c;
}

}  // namespace weft::cache
