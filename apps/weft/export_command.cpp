// `weft export CACHE --obj DIR`: the OBJ sequence of a cache (lib/weft/cache/export_obj.hpp).
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "errors.hpp"
#include "incomplete_note.hpp"
#include "parse_frame_range.hpp"
#include "weft/cache/export_obj.hpp"
#include "weft/core/error.hpp"

namespace weft::app {

int export_command(const ExportArgs& args) {
  return guarded("", [&] {
    std::optional<cache::FrameRange> range;
    if (!args.frames.empty()) range = parse_frame_range(args.frames);
    const cache::Hdf5Reader reader(args.cache);
    note_incomplete(args.cache, reader.incomplete_rows());
    const cache::ObjExport result = cache::export_obj(reader, args.dir, range);
    std::printf("exported %d frames of %zu cloths from %s: %zu files in %s/obj\n", result.frames,
                reader.cloth_names().size(), args.cache.c_str(), result.paths.size(), args.dir.c_str());
    return int(ExitCode::kOk);
  });
}

}  // namespace weft::app
