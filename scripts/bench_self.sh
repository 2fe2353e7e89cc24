#!/usr/bin/env bash
# Self-collision's cost (issue 28's target: at most 1.3 times the run with it off): scenes/sphere_drape.json with
# solver.self_collision off and on, in K interleaved pairs, so that a machine whose speed drifts (a shared VM)
# slows both runs of a pair alike. Prints each pair's wall time per frame (run.json) and CPU time (user + system,
# of the weft process), then the medians and their ratios, and the ratio of each frame's fastest wall time over the
# pairs, summed ("fastest"). Not a test: figures depend on the machine.
# Usage: scripts/bench_self.sh [--threads N] [--pairs K]   (defaults: nproc threads, 3 pairs)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=$(nproc)
pairs=3
while [ $# -gt 0 ]; do
  case "$1" in
    --threads) threads=$2; shift 2 ;;
    --pairs) pairs=$2; shift 2 ;;
    *) echo "usage: scripts/bench_self.sh [--threads N] [--pairs K]" >&2; exit 2 ;;
  esac
done
[ -x build/bin/weft ] || scripts/setup.sh >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$threads" "$pairs" "$out" <<'PY'
import json, os, resource, statistics, subprocess, sys

threads, pairs, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
scene = json.load(open("scenes/sphere_drape.json"))
paths = {}
for name, is_on in (("off", False), ("on", True)):  # said either way: the default is on
    scene.setdefault("solver", {})["self_collision"] = is_on
    paths[name] = os.path.join(out, "sphere_drape_%s.json" % name)
    json.dump(scene, open(paths[name], "w"))

def run(path, name):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    code = subprocess.call(["build/bin/weft", "run", path, "-o", os.path.join(out, name), "--threads", threads,
                            "--quiet"])
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if code != 0:
        sys.exit(f"bench_self: weft run {path} exited {code}")
    frames = [f["wall_seconds"] for f in json.load(open(os.path.join(out, name, "run.json")))["frames"]
              if f["substeps"] > 0]
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return 1e3 * sum(frames) / len(frames), cpu, frames  # ms per frame, s, each frame's s

print(f"self-collision cost: sphere_drape off and on, {threads} threads, {pairs} interleaved pairs")
print("%-8s %13s %13s %10s %10s %10s %10s" % ("pair", "off_ms/frame", "on_ms/frame", "ratio", "off_cpu_s",
                                             "on_cpu_s", "cpu_ratio"))
rows = []
for k in range(pairs):
    off, on = run(paths["off"], "off"), run(paths["on"], "on")
    rows.append((off, on))
    print("%-8d %13.1f %13.1f %10.2f %10.2f %10.2f %10.2f" % (k + 1, off[0], on[0], on[0] / off[0], off[1], on[1],
                                                             on[1] / off[1]))
median = lambda values: statistics.median(values)
off_wall, on_wall = median([r[0][0] for r in rows]), median([r[1][0] for r in rows])
off_cpu, on_cpu = median([r[0][1] for r in rows]), median([r[1][1] for r in rows])
print("%-8s %13.1f %13.1f %10.2f %10.2f %10.2f %10.2f" % ("median", off_wall, on_wall, on_wall / off_wall, off_cpu,
                                                         on_cpu, on_cpu / off_cpu))
# Each frame's fastest run over the pairs, summed: a shared machine's slow spells last a few frames, so this is the
# least disturbed estimate of each run's cost.
fastest = lambda runs: 1e3 * sum(min(times) for times in zip(*runs)) / len(runs[0])
off_min, on_min = fastest([r[0][2] for r in rows]), fastest([r[1][2] for r in rows])
print("%-8s %13.1f %13.1f %10.2f" % ("fastest", off_min, on_min, on_min / off_min))
PY
