#!/usr/bin/env bash
# Fresh machine to green tests: installs what is missing, builds Release with warnings as errors, runs ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
WEFT_CMAKE_ARGS="-DWEFT_WERROR=ON ${WEFT_CMAKE_ARGS:-}" scripts/setup.sh
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 600
