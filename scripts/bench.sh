#!/usr/bin/env bash
# Benchmarks the shipped scenes and prints a table. Not a test: figures depend on the machine.
# Usage: scripts/bench.sh [--threads N] [scene.json ...]   (default: every scenes/*.json, then the SDF benchmark)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=$(nproc)
if [ "${1:-}" = "--threads" ]; then threads=$2; shift 2; fi
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(scenes/*.json)
[ -x build/bin/weft ] || scripts/setup.sh >/dev/null

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Self-collision's cost: sphere_drape again with solver.self_collision off (it is on by default; issue 28's target:
# at most 1.3x off).
if [ $# -eq 0 ]; then
  python3 - scenes/sphere_drape.json "$out/sphere_drape-self.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s.setdefault("solver", {})["self_collision"] = False
json.dump(s, open(sys.argv[2], "w"))
PY
  scenes+=("$out/sphere_drape-self.json")
fi
printf "%-28s %8s %7s %10s %10s %11s %14s %6s %10s %12s %10s\n" scene vertices frames wall_s ms/frame substeps/fr \
  ns/vert/substep exit max_strain sdf_ms/frame sdf_Mvox
for scene in "${scenes[@]}"; do
  name=$(basename "$scene" .json)
  vertices=$(build/bin/weft check "$scene" | sed -n 's/^cloths: [0-9]* (\([0-9]*\) vertices.*/\1/p')
  set +e
  build/bin/weft run "$scene" -o "$out/$name" --threads "$threads" --quiet
  code=$?
  set -e
  python3 - "$out/$name/run.json" "$name" "$vertices" "$code" <<'PY'
import json, sys
log = json.load(open(sys.argv[1]))
frames = [f for f in log["frames"] if f["substeps"] > 0]
wall = sum(f["wall_seconds"] for f in frames)
steps = sum(f["substeps"] for f in frames)
v = int(sys.argv[3])
strain = max(f["max_strain"] for f in log["frames"])
# Distance-field builds (mesh obstacles only): per simulated frame, and the voxels held at the end.
sdf = ("%12.1f %10.2f" % (1e3 * sum(f["sdf_build_seconds"] for f in frames) / max(len(frames), 1),
                          log["frames"][-1]["sdf_voxels"] / 1e6)) if "sdf_voxels" in log["frames"][0] else "%12s %10s" % ("-", "-")
print("%-28s %8d %7d %10.2f %10.1f %11.1f %14.0f %6s %10.4f %s" % (
    sys.argv[2], v, len(frames), wall, 1e3 * wall / max(len(frames), 1), steps / max(len(frames), 1),
    1e9 * wall / max(steps * v, 1), sys.argv[4], strain, sdf))
PY
done
# The distance-field build on its own: a 50,000-triangle mesh at 5 mm voxels, half-width 3 (issue 3's figure);
# the cloth-cloth broad and narrow phase on their own: refit and query time per triangle, CCD time per query;
# self-collision's cost again, as the median of interleaved off/on pairs (one run each drifts with the machine).
if [ $# -eq 0 ]; then
  echo; scripts/bench_part.sh sdf
  echo; scripts/bench_part.sh collide
  echo; scripts/bench_self.sh --threads "$threads"
fi
