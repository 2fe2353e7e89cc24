#!/usr/bin/env bash
# Fresh machine to a draped cloth: installs what is missing, builds Release, runs scenes/sphere_drape.json.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scene=${1:-scenes/sphere_drape.json}
build/bin/weft run "$scene"
echo "demo: outputs are in $(build/bin/weft check "$scene" | sed -n 's/^output dir: *//p')"
