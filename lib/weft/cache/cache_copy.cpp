#include "weft/cache/cache_copy.hpp"

#include <utility>

#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

// The statistics of the first `frames` frames, one column per name.
std::vector<std::vector<double>> stat_columns(const Hdf5Reader& reader) {
  std::vector<std::vector<double>> columns;
  for (const std::string& name : reader.stat_names()) columns.push_back(reader.stat(name));
  return columns;
}

std::string scalar_meta(const Hdf5Reader& reader, const std::string& name) {
  const std::vector<std::string> values = reader.meta(name);
  return values.empty() ? std::string() : values.front();
}

}  // namespace

std::vector<int> first_indices(int count) {
  std::vector<int> indices(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) indices[static_cast<std::size_t>(k)] = k;
  return indices;
}

void verify_frames(const Hdf5Reader& reader, const std::vector<int>& indices) {
  const std::vector<int> numbers = reader.frames();
  reader.times();
  stat_columns(reader);
  const int cloths = static_cast<int>(reader.cloth_names().size());
  for (const int k : indices) {
    WEFT_CHECK_LT(k, static_cast<int>(numbers.size()));
    try {
      for (int c = 0; c < cloths; ++c) reader.positions(c, k);
    } catch (const IoError& e) {
      throw IoError("cache '" + reader.path() + "' is damaged at frame " +
                    std::to_string(numbers[static_cast<std::size_t>(k)]) + ": " + e.what());
    }
  }
}

void copy_cache(const Hdf5Reader& reader, const std::string& path, const std::vector<ClothTopology>& cloths,
                int frames) {
  WEFT_CHECK_LE(frames, reader.frame_count());
  WEFT_CHECK_EQ(cloths.size(), reader.cloth_names().size());
  CacheMetadata meta;
  meta.scene = scalar_meta(reader, "scene");
  meta.resolved_scene = scalar_meta(reader, "resolved_scene");
  meta.weft_version = scalar_meta(reader, "weft_version");
  meta.build = scalar_meta(reader, "build");
  meta.command_line = scalar_meta(reader, "command_line");
  meta.asset_paths = reader.meta("asset_paths");
  meta.asset_hashes = reader.meta("asset_hashes");
  const std::vector<int> numbers = reader.frames();
  const std::vector<double> times = reader.times();
  const std::vector<std::vector<double>> stats = stat_columns(reader);

  Hdf5Writer out(path, cloths, reader.fps(), meta);
  for (int k = 0; k < frames; ++k) {
    const auto row = static_cast<std::size_t>(k);
    if (!stats.empty()) {
      std::vector<std::pair<std::string, double>> columns;
      for (std::size_t i = 0; i < stats.size(); ++i) columns.emplace_back(reader.stat_names()[i], stats[i][row]);
      out.write_stats(columns);
    }
    std::vector<Vec3s> positions;
    for (int c = 0; c < static_cast<int>(cloths.size()); ++c) positions.push_back(reader.positions(c, k));
    std::vector<const Vec3s*> views;
    for (const Vec3s& p : positions) views.push_back(&p);
    out.write_frame(numbers[row], times[row], views);
  }
  out.close();
}

}  // namespace weft::cache
