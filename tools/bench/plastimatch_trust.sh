#!/usr/bin/env bash
# plastimatch beside bench_trust and elastix_trust.sh on the same pair and the same starts:
# bench_trust --write DIR writes fixed.nii.gz, moving.nii.gz, start_K.tfm (ITK, LPS) and the
# target points. plastimatch's rigid ITK stage (versor optimiser, Mattes MI) takes each start as
# its xform_in (converted to a VersorRigid3DTransform: plastimatch cannot start a rigid stage from
# an affine one), at the given resolutions in voxels (default 4 then 2; "4 2 1" adds the full
# grid); the result's transform maps the fixed target points so the mean target error is
# computed exactly as bench_trust does.
#   tools/bench/plastimatch_trust.sh DIR [STARTS=10] [MAX_ITS=100] [RESOLUTIONS="4 2"]
set -euo pipefail
work="$1"
starts="${2:-10}"
its="${3:-100}"
resolutions="${4:-4 2}"
command -v plastimatch >/dev/null || { echo "plastimatch_trust.sh: plastimatch is not installed" >&2; exit 1; }
for ((k = 0; k < starts; ++k)); do
  out="$work/plastimatch_$k"
  mkdir -p "$out"
  python3 - "$work/start_$k.tfm" "$out/init.tfm" <<'PY'
import math, sys
params = None
for line in open(sys.argv[1]):
    if line.startswith("Parameters:"): params = [float(v) for v in line.split()[1:]]
assert params and len(params) == 12
r = [params[0:3], params[3:6], params[6:9]]
t = params[9:12]
# Rotation matrix -> unit quaternion (w >= 0); the versor is its vector part.
w = math.sqrt(max(0.0, 1.0 + r[0][0] + r[1][1] + r[2][2])) / 2.0
x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0][0] - r[1][1] - r[2][2])) / 2.0, r[2][1] - r[1][2])
y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0][0] + r[1][1] - r[2][2])) / 2.0, r[0][2] - r[2][0])
z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0][0] - r[1][1] + r[2][2])) / 2.0, r[1][0] - r[0][1])
open(sys.argv[2], "w").write(
    "#Insight Transform File V1.0\n#Transform 0\nTransform: VersorRigid3DTransform_double_3_3\n"
    "Parameters: %r %r %r %r %r %r\nFixedParameters: 0 0 0\n" % (x, y, z, t[0], t[1], t[2]))
PY
  {
    printf '[GLOBAL]\nfixed=%s\nmoving=%s\nxform_in=%s\nxform_out=%s\n' \
      "$work/fixed.nii.gz" "$work/moving.nii.gz" "$out/init.tfm" "$out/result.tfm"
    first=1
    for r in $resolutions; do
      printf '\n[STAGE]\n'
      if ((first)); then printf 'xform=rigid\noptim=versor\nimpl=itk\nmetric=mi\n'; first=0; fi
      printf 'max_its=%s\nres=%s %s %s\n' "$its" "$r" "$r" "$r"
    done
  } > "$out/parms.txt"
  t0=$(date +%s.%N)
  if plastimatch register "$out/parms.txt" > "$out/plastimatch.log" 2>&1; then
    t1=$(date +%s.%N)
    python3 - "$work" "$out" "$k" "$t0" "$t1" <<'PY'
import json, math, sys
work, out, k, t0, t1 = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
kind, params, fixed = None, None, [0.0, 0.0, 0.0]
for line in open(f"{out}/result.tfm"):
    if line.startswith("Transform:"): kind = line.split()[1]
    if line.startswith("Parameters:"): params = [float(v) for v in line.split()[1:]]
    if line.startswith("FixedParameters:"): fixed = [float(v) for v in line.split()[1:]]
if kind.startswith("VersorRigid3D"):
    x, y, z = params[0:3]
    w = math.sqrt(max(0.0, 1.0 - x * x - y * y - z * z))
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    t = params[3:6]
elif kind.startswith("Affine"):
    r = [params[0:3], params[3:6], params[6:9]]
    t = params[9:12]
else:
    raise SystemExit(f"unexpected transform {kind}")
c = fixed[:3]
lines = [l for l in open(f"{work}/points_fixed_lps.txt").read().split("\n")[2:] if l.strip()]
pts = [list(map(float, l.split())) for l in lines]
truth = [list(map(float, l.split())) for l in open(f"{work}/points_moving_truth_lps.txt") if l.strip()]
got = [[sum(r[i][j] * (p[j] - c[j]) for j in range(3)) + c[i] + t[i] for i in range(3)] for p in pts]
d = [math.dist(a, b) for a, b in zip(got, truth)]
print(json.dumps({"tool": "plastimatch", "start": k, "seconds": round(t1 - t0, 3), "tre_mm": sum(d) / len(d),
                  "correct": sum(d) / len(d) < 2.0}))
PY
  else
    echo "{\"tool\": \"plastimatch\", \"start\": $k, \"error\": \"see $out/plastimatch.log\"}"
  fi
done
