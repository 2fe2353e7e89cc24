#!/usr/bin/env bash
# Benchmark of the cloth-cloth broad and narrow phase (MeshBvh, CCD): build, refit and query time per triangle and
# CCD time per query on a folded 32k-triangle sheet, at 1 and all threads. Not a test. Builds the bench_collide
# target (excluded from `all` and from ctest) in a Release build directory, build/ unless BUILD_DIR says otherwise.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" --target bench_collide -j"$(nproc)"
"$build/bin/bench_collide"
