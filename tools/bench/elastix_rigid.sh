#!/usr/bin/env bash
# elastix beside bench_registration: the same phantom pair (written by
# `bench_registration --mode write`), registered by elastix with the standard rigid Mattes-MI
# set-up of elastix_rigid.txt, timed, and its TRE computed on the same target points by mapping
# them through elastix's TransformParameters with transformix. elastix's transform maps fixed
# points to moving points (the movingFromFixed convention), in ITK's LPS physical space, so the
# points are written in LPS and compared with the truth in LPS.
#   tools/bench/elastix_rigid.sh [BUILD_DIR=build] [WORK_DIR=/tmp/af-elastix] [KIND=ct|mr] [SIZE=256] [THREADS=2]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-build}"
work="${2:-/tmp/af-elastix}"
kind="${3:-ct}"
size="${4:-256}"
threads="${5:-2}"
command -v elastix >/dev/null || { echo "elastix_rigid.sh: elastix is not installed (Debian package 'elastix')" >&2; exit 1; }
mkdir -p "$work/out"
"$build/tools/bench/bench_registration" --mode write --kind "$kind" --size "$size" --out "$work" > "$work/write.json"

start=$(date +%s.%N)
elastix -f "$work/fixed.nii.gz" -m "$work/moving.nii.gz" -p "$here/elastix_rigid.txt" -out "$work/out" \
  -threads "$threads" > "$work/elastix.log" 2>&1 || { echo "elastix failed; see $work/elastix.log" >&2; exit 1; }
end=$(date +%s.%N)
transformix -def "$work/tre_points_fixed_lps.txt" -tp "$work/out/TransformParameters.0.txt" -out "$work/out" \
  > "$work/transformix.log" 2>&1 || { echo "transformix failed; see $work/transformix.log" >&2; exit 1; }

python3 - "$work" "$start" "$end" "$kind" "$size" <<'PY'
import json, math, re, sys
work, start, end, kind, size = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], int(sys.argv[5])
truth = [list(map(float, l.split())) for l in open(f"{work}/tre_points_moving_truth_lps.txt") if l.strip()]
out = []
for line in open(f"{work}/out/outputpoints.txt"):
    m = re.search(r"OutputPoint = \[\s*([-\d.eE+]+)\s+([-\d.eE+]+)\s+([-\d.eE+]+)\s*\]", line)
    if m: out.append([float(v) for v in m.groups()])
assert len(out) == len(truth), (len(out), len(truth))
d = [math.dist(a, b) for a, b in zip(out, truth)]
params = open(f"{work}/out/TransformParameters.0.txt").read()
tp = re.search(r"\(TransformParameters ([^)]*)\)", params).group(1).split()
print(json.dumps({"tool": "elastix", "kind": kind, "size": size, "seconds": round(end - start, 3),
                  "tre_mean_mm": sum(d) / len(d), "tre_max_mm": max(d), "points": len(d),
                  "euler_parameters": [float(v) for v in tp], "parameter_file": "tools/bench/elastix_rigid.txt"}))
PY
