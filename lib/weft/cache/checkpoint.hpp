#pragma once
// <dir>/checkpoint.bin: the full double-precision state at the end of a frame, from which `weft run --resume`
// continues so that the finished cache equals an uninterrupted run's bit for bit.
//
// Layout (core/byte_stream.hpp): the 8 bytes "WEFTCKPT", uint32 format version (3), uint64 payload size P, P payload
// bytes, uint64 FNV-1a hash of the payload. Payload, in order: int32 frame; float64 time (s); float64 next dt (s);
// strings scene_hash and weft_version; vector lists x (m), v (m/s), warm_start (m/s); then, to the payload's end, the
// stages' own state as World::save_stages writes it (sticky zones, then the cloth-cloth pair list), which the cache
// keeps as bytes without knowing their types.
// Written to checkpoint.bin.tmp and renamed, so a killed run leaves the previous checkpoint or the new one.
#include <cstdint>
#include <string>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::cache {

inline constexpr const char* kCheckpointFileName = "checkpoint.bin";

struct Checkpoint {
  int frame = 0;             ///< the frame whose end this is
  double time = 0.0;         ///< s
  double dt = 0.0;           ///< s, the step the stepper tries next
  std::string scene_hash;    ///< of the scene text and its assets, so a changed scene is not resumed
  std::string weft_version;  ///< the build that wrote it (bitwise resumption needs the same binary)
  Vec3s x, v;                ///< #V x 3: m, m/s
  Vec3s warm_start;          ///< the damping solve's first guess for the next step, m/s
  std::string stages;        ///< the stages' own state (sim::World::save_stages), as bytes
};

/// Writes `c` to `path` atomically; IoError naming the path on failure.
void write_checkpoint(const std::string& path, const Checkpoint& c);
/// Reads a checkpoint; IoError naming the path when it is missing, truncated, of another format, or damaged.
Checkpoint read_checkpoint(const std::string& path);

/// FNV-1a (64 bit) of `bytes` continuing from `hash`, as 16 hex digits by hex_hash.
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t hash = 14695981039346656037ull);
std::string hex_hash(std::uint64_t hash);

}  // namespace weft::cache
