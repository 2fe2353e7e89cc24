#!/usr/bin/env bash
# Benchmark of the OpenVDB mesh distance fields (MeshSdf): build time of ~20k-80k-triangle spheres at 5 mm voxels
# with 1 and 2 TBB threads, and the time per query. Not a test. Builds the bench_sdf target (excluded from `all`
# and from ctest) in a Release build directory, build/ unless BUILD_DIR says otherwise.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" --target bench_sdf -j"$(nproc)"
"$build/bin/bench_sdf"
