#!/usr/bin/env bash
# Cost against mesh resolution (issue 28): the sphere drape (scenes/sphere_drape.json: a 2 m cotton sheet dropped on
# a 0.5 m sphere) at N x N vertices, 24 frames, with weft's two integrators, self-collision off and on, and, when
# `blender` is installed, Blender 3.4 cloth (quality 5, no self-collision) on the same shot through
# ../shared/anchors/blender/run_blender_cloth.py, each configuration run in turn in one go so that the ratios share
# the machine's load. Prints a table. Not a test: the figures depend on the machine.
#
#   scripts/bench_scaling.sh [--sizes 64,128,256] [--frames 24] [--threads N] [--no-blender] [--keep DIR]
#
# Columns: ms_frame (wall time per simulated frame), substeps and cg (CG iterations) per frame, factors (sparse
# Cholesky factorizations per frame), ns_vs (nanoseconds per vertex and substep), us_vf (microseconds per vertex and
# frame), pen (penetrating vertices, largest over the frames), selfx (self-intersecting triangle pairs at the last
# frame, with self-collision), limit (what set most steps' dt, run.json step_limits) and vs_blender (weft's
# ms_frame over Blender's at that N).
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=64,128,256
frames=24
threads=$(nproc)
blender=1
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) sizes=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --no-blender) blender=0; shift ;;
    --keep) keep=$2; shift 2 ;;
    *) echo "bench_scaling: unknown option $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done
[ -x build/bin/weft ] || scripts/setup.sh >/dev/null
harness=../shared/anchors/blender/run_blender_cloth.py
if [ "$blender" = 1 ] && ! { command -v blender >/dev/null && [ -f "$harness" ]; }; then
  echo "bench_scaling: no blender or no $harness: weft only" >&2
  blender=0
fi
out=${keep:-$(mktemp -d)}
mkdir -p "$out"
[ -n "$keep" ] || trap 'rm -rf "$out"' EXIT

configs=()
for n in ${sizes//,/ }; do
  for integrator in bridson2003 backward_euler; do
    for self in false true; do configs+=("weft:$n:$integrator:$self"); done
  done
  [ "$blender" = 0 ] || configs+=("blender:$n")
done

for cfg in "${configs[@]}"; do
  IFS=: read -r tool n integrator self <<< "$cfg"
  if [ "$tool" = blender ]; then
    d="$out/blender_$n"
    mkdir -p "$d"
    blender -b --factory-startup -t "$threads" --python "$harness" -- --scene sphere --res "$n" --frames "$frames" \
      --quality 5 --self-collision 0 --obj-every 0 --out "$d" >"$d/blender.log" 2>&1 ||
      echo "bench_scaling: blender failed at N=$n (see $d/blender.log)" >&2
    continue
  fi
  d="$out/weft_${n}_${integrator}_${self}"
  mkdir -p "$d"
  python3 - scenes/sphere_drape.json "$d/scene.json" "$n" "$frames" "$integrator" "$self" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
n, frames = int(sys.argv[3]), int(sys.argv[4])
s["cloths"][0]["mesh"]["grid"]["resolution"] = [n, n]
s["frames"]["end"] = s["frames"]["start"] + frames
s.setdefault("solver", {}).update({"integrator": sys.argv[5], "self_collision": sys.argv[6] == "true"})
s["output"] = {"hdf5": False, "obj": False}
json.dump(s, open(sys.argv[2], "w"))
PY
  set +e
  build/bin/weft run "$d/scene.json" -o "$d/out" --threads "$threads" --quiet >"$d/weft.log" 2>&1
  echo $? >"$d/exit"
  set -e
done

python3 - "$out" "$sizes" <<'PY'
import glob, json, os, sys
out, sizes = sys.argv[1], [int(x) for x in sys.argv[2].split(",")]

def blender_ms(n):
    try:
        st = json.load(open(os.path.join(out, f"blender_{n}", "stats.json")))
    except (OSError, ValueError):
        return None
    ms = st.get("totals", {}).get("ms_per_frame")
    return float(ms) if ms else None

print("%-6s %-15s %-5s %9s %9s %7s %7s %7s %7s %5s %6s %-13s %10s" % (
    "N", "integrator", "self", "ms_frame", "substeps", "cg", "factors", "ns_vs", "us_vf", "pen", "selfx", "limit",
    "vs_blender"))
for n in sizes:
    b = blender_ms(n)
    for integrator in ("bridson2003", "backward_euler"):
        for self in ("false", "true"):
            d = os.path.join(out, f"weft_{n}_{integrator}_{self}")
            code = open(os.path.join(d, "exit")).read().strip()
            try:
                log = json.load(open(os.path.join(d, "out", "run.json")))
            except (OSError, ValueError):
                print("%-6d %-15s %-5s run failed (exit %s, see %s)" % (n, integrator, self, code, d))
                continue
            fr = [f for f in log["frames"] if f["substeps"] > 0]
            k = max(len(fr), 1)
            wall = sum(f["wall_seconds"] for f in fr)
            steps = sum(f["substeps"] for f in fr)
            v = n * n
            limits = {}
            for f in fr:
                for name, c in f.get("step_limits", {}).items():
                    limits[name] = limits.get(name, 0) + c
            limit = max(limits, key=limits.get) if limits else "-"
            selfx = log["frames"][-1].get("self_intersections", "-")
            ratio = "%10.2f" % (1e3 * wall / k / b) if b else "%10s" % "-"
            print("%-6d %-15s %-5s %9.0f %9.1f %7.0f %7.1f %7.0f %7.1f %5d %6s %-13s %s" % (
                n, integrator, self, 1e3 * wall / k, steps / k, sum(f["cg_iterations"] for f in fr) / k,
                sum(f.get("factorizations", 0) for f in fr) / k, 1e9 * wall / max(steps * v, 1), 1e6 * wall / k / v,
                max(f["penetrating_vertices"] for f in log["frames"]), selfx, limit, ratio))
    if b:
        print("%-6d %-15s %-5s %9.0f" % (n, "blender 3.4 q5", "false", b))
PY
