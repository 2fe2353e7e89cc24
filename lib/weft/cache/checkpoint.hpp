#pragma once
// <dir>/checkpoint.bin: the full double-precision state at the end of a frame, from which `weft run --resume`
// continues so that the finished cache equals an uninterrupted run's bit for bit.
//
// Layout (little-endian, as written by x86-64): the 8 bytes "WEFTCKPT", uint32 format version (2), uint64 payload
// size P, P payload bytes, uint64 FNV-1a hash of the payload. Payload, in order: int32 frame; float64 time (s);
// float64 next dt (s); strings (uint64 length + bytes) scene_hash and weft_version; vectors (uint64 count, then
// count x 3 float64) x (m), v (m/s), warm_start (m/s); uint64 zone count, then per sticky zone: uint8 is_bound,
// uint64 point count, per point uint8 broken, then uint64 binding count (0 or the point count), per binding int32
// triangle, 3 float64 barycentric, 3 float64 local; the cloth-cloth pair list: vectors room centres (m), then uint64
// count and count float64 room radii (m), then uint64 count and count x 2 int32 vertex-face pairs, the same for
// edge-edge pairs (all empty without self-collision).
// Written to checkpoint.bin.tmp and renamed, so a killed run leaves the previous checkpoint or the new one.
#include <cstdint>
#include <string>
#include <vector>

#include "weft/core/binding.hpp"
#include "weft/core/pair_list.hpp"
#include "weft/core/types.hpp"

namespace weft::cache {

inline constexpr const char* kCheckpointFileName = "checkpoint.bin";

struct Checkpoint {
  int frame = 0;                   ///< the frame whose end this is
  double time = 0.0;               ///< s
  double dt = 0.0;                 ///< s, the step the stepper tries next
  std::string scene_hash;          ///< of the scene text and its assets, so a changed scene is not resumed
  std::string weft_version;        ///< the build that wrote it (bitwise resumption needs the same binary)
  Vec3s x, v;                      ///< #V x 3: m, m/s
  Vec3s warm_start;                ///< the damping solve's first guess for the next step, m/s
  std::vector<Attachments> zones;  ///< per sticky zone
  PairList pairs;                  ///< the cloth-cloth pair list (empty without self-collision)
};

/// Writes `c` to `path` atomically; IoError naming the path on failure.
void write_checkpoint(const std::string& path, const Checkpoint& c);
/// Reads a checkpoint; IoError naming the path when it is missing, truncated, of another format, or damaged.
Checkpoint read_checkpoint(const std::string& path);

/// FNV-1a (64 bit) of `bytes` continuing from `hash`, as 16 hex digits by hex_hash.
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t hash = 14695981039346656037ull);
std::string hex_hash(std::uint64_t hash);

}  // namespace weft::cache
