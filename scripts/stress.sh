#!/usr/bin/env bash
# The stress suite of issue 7 (stability on stiff and extreme cases): runs every scenes/stress/*.json and prints a
# table, one row per case. Not a benchmark: the verdict does not depend on the machine, only wall_s does.
# Usage: scripts/stress.sh [--timeout S] [--threads N] [--keep DIR] [--max-speed V] [--max-escape D] [scene.json ...]
#   --timeout S     time limit per case, s (default 300): a case still running then is reported as a hang
#   --threads N     worker threads per run (default: all cores)
#   --keep DIR      leave every case's outputs (cache.h5, run.json, stdout/stderr, exported OBJ) in DIR/<case>
#   --max-speed V   explosion: a vertex faster than V between two frames, m/s (default 50)
#   --max-escape D  explosion: a vertex farther than D from the cloths' bounding box at the first frame, m (default 3)
#
# Acceptance, per case (scenes/stress/README.md): weft exits 0, 4 (a quality check failed, its reason on stderr) or
# 1 (simulation failed, with its `weft: error: simulation failed at frame ...` diagnostic; a failed internal check
# is a bug, not a clean failure); and there is no hang (the time limit), no crash (a signal, or any other exit code),
# no NaN or infinite position in the cache, no explosion, and no vertex through a thin obstacle.
# - Explosion: the fastest forcing of the suite is the 20 m/s sphere and no drop in it reaches 5 m/s, so 50 m/s
#   between frames is energy from nowhere; every case keeps its cloth within about 1 m of where it starts (on the
#   ground, on an obstacle or pinned), so 3 m away is too.
# - Through: a vertex that starts over a static, unrotated box at least 0.1 m inside its footprint and ends the shot
#   under the box's bottom face, within its footprint (the 1 mm plate of thin_obstacle).
# Positions are read from the cache through `weft export` (OBJ files), so no Python package is needed.
# The script exits 1 when any case violates the acceptance, 0 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=300
threads=$(nproc)
keep=""
max_speed=50
max_escape=3
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) limit=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    --max-speed) max_speed=$2; shift 2 ;;
    --max-escape) max_escape=$2; shift 2 ;;
    -*) echo "stress.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(scenes/stress/*.json)
[ -x build/bin/weft ] || scripts/setup.sh >/dev/null

if [ -n "$keep" ]; then
  out=$keep
  mkdir -p "$out"
else
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi

printf "%-20s %-8s %4s %7s %4s %10s %6s %5s %7s %9s %8s %9s %8s  %s\n" case status exit frames nan max_strain penetr \
  selfx through substeps wall_s max_v_m/s escape_m verdict
failures=0
for scene in "${scenes[@]}"; do
  name=$(basename "$scene" .json)
  dir="$out/$name"
  rm -rf "$dir"
  mkdir -p "$dir"
  t0=$(date +%s.%N)
  set +e
  # SIGTERM first (weft stops after the current step, exit 5); SIGKILL 10 s later if that does not end it.
  timeout --kill-after=10 "$limit" build/bin/weft run "$scene" -o "$dir" --threads "$threads" --quiet \
    >"$dir/stdout.txt" 2>"$dir/stderr.txt"
  code=$?
  set -e
  t1=$(date +%s.%N)
  timed_out=0
  if [ "$code" -eq 124 ] || [ "$code" -eq 137 ]; then timed_out=1; fi
  # The cache's positions as OBJ files (every complete frame); an unreadable cache is reported by the check below.
  if [ -f "$dir/cache.h5" ]; then
    build/bin/weft export "$dir/cache.h5" --obj "$dir/export" >/dev/null 2>"$dir/export_stderr.txt" || true
  fi
  set +e
  python3 - "$scene" "$dir" "$code" "$timed_out" "$t0" "$t1" "$max_speed" "$max_escape" <<'PY'
import glob, json, math, os, re, sys

scene_path, out, code, timed_out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1"
wall = float(sys.argv[6]) - float(sys.argv[5])
max_speed_limit, max_escape_limit = float(sys.argv[7]), float(sys.argv[8])
name = os.path.basename(scene_path)[:-5]
scene = json.load(open(scene_path))
fr = scene["frames"]
start, end, fps = fr.get("start", 1), fr["end"], fr.get("fps", 24)
expected = end - start + 1
stderr = open(os.path.join(out, "stderr.txt"), errors="replace").read().strip()
problems = []

log = None
try:
    log = json.load(open(os.path.join(out, "run.json")))
except (OSError, ValueError):
    pass
frames = log["frames"] if log else []

def column_max(key):
    values = [f.get(key) for f in frames if key in f]
    if not values:
        return None
    if any(v is None for v in values):
        return float("nan")
    return max(values)

strain = column_max("max_strain")
penetr = column_max("penetrating_vertices")
selfx = column_max("self_intersections")
if log and "totals" in log:
    substeps = log["totals"]["substeps"]
else:
    substeps = sum(f["substeps"] for f in frames)
if strain is not None and math.isnan(strain):
    problems.append("max_strain null (NaN) in run.json")

# Positions per frame, all cloths together, from the exported OBJ sequence.
per_frame = {}
for path in glob.glob(os.path.join(out, "export", "obj", "*.obj")):
    frame = int(re.search(r"\.(\d+)\.obj$", path).group(1))
    cloth = os.path.basename(path)[: -len(".0000.obj")]
    xs = [tuple(float(t) for t in line.split()[1:4]) for line in open(path) if line.startswith("v ")]
    per_frame.setdefault(frame, {})[cloth] = xs
has_nan = any(not math.isfinite(c) for cloths in per_frame.values() for xs in cloths.values() for p in xs for c in p)
if has_nan:
    problems.append("NaN or infinite position in the cache")
if os.path.exists(os.path.join(out, "cache.h5")) and not per_frame and frames:
    problems.append("cache not readable: " + open(os.path.join(out, "export_stderr.txt")).read().strip())

max_v, escape, through = 0.0, 0.0, 0
if per_frame and not has_nan:
    order = sorted(per_frame)
    first = per_frame[order[0]]
    lo = [min(p[k] for xs in first.values() for p in xs) for k in range(3)]
    hi = [max(p[k] for xs in first.values() for p in xs) for k in range(3)]
    for a, b in zip(order, order[1:]):
        for cloth, xs in per_frame[b].items():
            for p, q in zip(per_frame[a][cloth], xs):
                max_v = max(max_v, math.dist(p, q) * fps / (b - a))
    for cloths in per_frame.values():
        for xs in cloths.values():
            for p in xs:
                d = math.sqrt(sum(max(lo[k] - p[k], 0.0, p[k] - hi[k]) ** 2 for k in range(3)))
                escape = max(escape, d)
    if max_v > max_speed_limit:
        problems.append("explosion: a vertex moved at %.3g m/s between frames (limit %g)" % (max_v, max_speed_limit))
    if escape > max_escape_limit:
        problems.append("explosion: a vertex %.3g m outside the first frame's bounding box (limit %g)" %
                        (escape, max_escape_limit))
    # Through a thin obstacle: a vertex that starts over a static, unrotated box at least 0.1 m inside its
    # footprint and ends the shot under the box's bottom face, within the footprint.
    last = per_frame[order[-1]]
    for o in scene.get("obstacles", []):
        t = o.get("transform", {})
        if "box" not in o["shape"] or "motion" in o or "rotate" in t:
            continue
        c = t.get("translate", [0, 0, 0])
        h = [0.5 * t.get("scale", 1) * e for e in o["shape"]["box"]["size"]]
        lo, hi = [c[k] - h[k] for k in range(3)], [c[k] + h[k] for k in range(3)]
        m, count = 0.1, 0
        for cloth, xs in first.items():
            for p, q in zip(xs, last[cloth]):
                over = p[1] >= hi[1] and lo[0] + m < p[0] < hi[0] - m and lo[2] + m < p[2] < hi[2] - m
                under = q[1] < lo[1] and lo[0] < q[0] < hi[0] and lo[2] < q[2] < hi[2]
                count += over and under
        if count:
            problems.append("%d vertices went through the box '%s'" % (count, o["name"]))
        through += count

if timed_out:
    status = "hang"
    problems.append("no exit within the time limit")
elif code >= 128:
    status = "crash"
    problems.append("killed by signal %d" % (code - 128))
elif code in (0, 4):
    status = "finished"
    if len(frames) != expected:
        problems.append("exit %d with %d of %d frames in run.json" % (code, len(frames), expected))
    if code == 4 and "weft: quality check failed:" not in stderr:
        problems.append("exit 4 without a reason on stderr")
elif code == 1:
    status = "failed"
    if "internal error" in stderr:
        problems.append("a failed internal check (a bug): " + stderr.splitlines()[-1][:200])
    elif "weft: error: simulation failed at frame" not in stderr:
        problems.append("exit 1 without a diagnostic on stderr")
else:
    status = "error"
    problems.append("exit %d (bad scene, I/O or interrupt): %s" % (code, stderr.splitlines()[-1] if stderr else ""))

def fmt(v, spec):
    return "-" if v is None else spec % v

verdict = "ok" if not problems else "FAIL: " + "; ".join(problems)
if not problems and code in (1, 4):
    verdict = "ok (" + stderr.splitlines()[-1][:140] + ")"
print("%-20s %-8s %4d %7s %4s %10s %6s %5s %7d %9d %8.1f %9s %8s  %s" % (
    name, status, code, "%d/%d" % (len(frames), expected), "yes" if has_nan else "no", fmt(strain, "%.4f"),
    fmt(penetr, "%d"), fmt(selfx, "%d"), through, substeps, wall, "%.3g" % max_v, "%.3g" % escape, verdict))
sys.exit(1 if problems else 0)
PY
  [ $? -eq 0 ] || failures=$((failures + 1))
  set -e
done
echo
if [ "$failures" -gt 0 ]; then
  echo "stress: $failures of ${#scenes[@]} cases violate the acceptance (finish with exit 0/4, or exit 1 with a diagnostic; no hang, crash, NaN or explosion)"
  exit 1
fi
echo "stress: all ${#scenes[@]} cases pass (finish with exit 0/4, or exit 1 with a diagnostic; no hang, crash, NaN or explosion)"
