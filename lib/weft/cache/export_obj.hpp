#pragma once
// The OBJ sequence of a cache (`weft export`): the files a run with output.obj writes, from its HDF5 cache.
#include <optional>
#include <string>
#include <vector>

#include "weft/cache/frame_range.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace weft::cache {

/// What export_obj wrote.
struct ObjExport {
  int frames = 0;                  ///< frames exported
  std::vector<std::string> paths;  ///< files written, frame by frame, cloths in the cache's order
};

/// Writes obj_frame_path(dir, cloth, frame) for each cloth and each frame of `range` (all frames when empty).
/// InputError naming the cache for a frame it does not hold; IoError for damaged data or an unwritable file.
ObjExport export_obj(const Hdf5Reader& reader, const std::string& dir, const std::optional<FrameRange>& range);

}  // namespace weft::cache
