#!/usr/bin/env bash
# One part of weft on its own, as a benchmark table. Not a test.
#   scripts/bench_part.sh sdf       OpenVDB mesh distance fields (MeshSdf): build time of ~20k-80k-triangle spheres
#                                   at 5 mm voxels with 1 and 2 TBB threads, and the time per query
#   scripts/bench_part.sh collide   cloth-cloth broad and narrow phase (MeshBvh, CCD): build, refit and query time
#                                   per triangle and CCD time per query on a folded 32k-triangle sheet
# Builds the bench_<part> target (excluded from `all` and from ctest) in a Release build directory, build/ unless
# BUILD_DIR says otherwise.
set -euo pipefail
case "${1:-}" in
  sdf | collide) target="bench_$1" ;;
  *) echo "usage: scripts/bench_part.sh sdf|collide" >&2; exit 2 ;;
esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" --target "$target" -j"$(nproc)"
"$build/bin/$target"
