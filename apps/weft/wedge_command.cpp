// `weft wedge SCENE --set POINTER=V1,V2 ... -o DIR`: one scene per combination and DIR/wedge.json
// (lib/weft/farm/wedge.hpp).
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "errors.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/wedge.hpp"

namespace weft::app {

int wedge_command(const WedgeArgs& args) {
  return guarded(args.scene, [&] {
    const std::string dir =
        args.output_dir.empty() ? "wedge/" + std::filesystem::path(args.scene).stem().string() : args.output_dir;
    const farm::Wedge wedge = farm::make_wedge(args.scene, args.sets, dir);
    for (const farm::WedgeVariant& v : wedge.variants) std::printf("  %s\n", v.name.c_str());
    std::printf("wrote %zu variants and %s; run them with weft farm submit %s --scheduler local|slurm\n",
                wedge.variants.size(), farm::wedge_manifest_path(dir).c_str(), farm::wedge_manifest_path(dir).c_str());
    return 0;
  });
}

}  // namespace weft::app
