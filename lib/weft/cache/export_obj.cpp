#include "weft/cache/export_obj.hpp"

#include <filesystem>

#include "weft/cache/cache_copy.hpp"
#include "weft/cache/ensure_directory.hpp"
#include "weft/cache/obj_writer.hpp"

namespace weft::cache {

ObjExport export_obj(const Hdf5Reader& reader, const std::string& dir, const std::optional<FrameRange>& range) {
  const std::vector<int> frames = reader.frames();
  std::vector<int> indices;
  if (range) {
    indices = frame_indices(frames, *range, reader.path());
  } else {
    for (std::size_t k = 0; k < frames.size(); ++k) indices.push_back(static_cast<int>(k));
  }
  // Topology first: a cache whose triangles cannot be read fails before any file is written.
  const int cloth_count = static_cast<int>(reader.cloth_names().size());
  std::vector<Tris> triangles;
  for (int c = 0; c < cloth_count; ++c) triangles.push_back(reader.triangles(c));
  // Every frame to export read once before the first file is written: a damaged cache writes nothing.
  verify_frames(reader, indices);
  ensure_directory((std::filesystem::path(dir) / "obj").string());

  ObjExport result;
  for (const int k : indices) {
    const int frame = frames[static_cast<std::size_t>(k)];
    for (int c = 0; c < cloth_count; ++c) {
      const std::string path = obj_frame_path(dir, reader.cloth_names()[static_cast<std::size_t>(c)], frame);
      write_obj(path, reader.positions(c, k), triangles[static_cast<std::size_t>(c)]);
      result.paths.push_back(path);
    }
    ++result.frames;
  }
  return result;
}

}  // namespace weft::cache
