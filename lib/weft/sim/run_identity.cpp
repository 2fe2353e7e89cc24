#include "weft/sim/run_identity.hpp"

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "weft/cache/checkpoint.hpp"
#include "weft/core/error.hpp"
#include "weft/scene/resolved_json.hpp"

namespace weft::sim {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot read '" + path + "' to hash it: " + std::strerror(errno));
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

void describe_run(const scene::Scene& scene, const std::string& command_line, RunOptions& options) {
  cache::CacheMetadata& m = options.meta;
  m.scene = scene.text;
  m.resolved_scene = scene::resolved_json(scene).dump(2);
  m.weft_version = WEFT_VERSION;
  m.build = WEFT_BUILD;
  m.command_line = command_line;
  std::uint64_t hash = cache::fnv1a(scene.text);
  for (const std::string& asset : scene.assets) {
    const std::uint64_t h = cache::fnv1a(file_bytes(asset));
    m.asset_paths.push_back(asset);
    m.asset_hashes.push_back("fnv1a64:" + cache::hex_hash(h));
    hash = cache::fnv1a(asset + cache::hex_hash(h), hash);
  }
  options.scene_hash = cache::hex_hash(hash);
}

}  // namespace weft::sim
