#!/usr/bin/env bash
# elastix beside bench_trust on the same vessel-only pair and the same starts: bench_trust
# --write DIR writes fixed.nii.gz, moving.nii.gz, start_K.tfm (ITK, LPS) and the target points;
# here each start becomes elastix's initial transform (-t0, an AffineTransform parameter file in
# LPS, as ITK), elastix runs the rigid Mattes-MI set-up of elastix_rigid.txt without its
# centre-of-gravity initialisation (the start is the initialisation), and transformix maps the
# target points so the mean target error is computed exactly as bench_trust does.
#   tools/bench/elastix_trust.sh DIR [STARTS=10] [THREADS=2]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="$1"
starts="${2:-10}"
threads="${3:-2}"
command -v elastix >/dev/null || { echo "elastix_trust.sh: elastix is not installed" >&2; exit 1; }
sed -e 's/(AutomaticTransformInitialization "true")/(AutomaticTransformInitialization "false")/' \
  "$here/elastix_rigid.txt" > "$work/elastix_trust.txt"
for ((k = 0; k < starts; ++k)); do
  out="$work/elastix_$k"
  mkdir -p "$out"
  python3 - "$work/start_$k.tfm" "$out/init.txt" <<'PY'
import sys
params = None
for line in open(sys.argv[1]):
    if line.startswith("Parameters:"): params = line.split()[1:]
assert params and len(params) == 12
open(sys.argv[2], "w").write(
    '(Transform "AffineTransform")\n(NumberOfParameters 12)\n(TransformParameters %s)\n'
    '(InitialTransformParametersFileName "NoInitialTransform")\n(HowToCombineTransforms "Compose")\n'
    '(FixedImageDimension 3)\n(MovingImageDimension 3)\n(FixedInternalImagePixelType "float")\n'
    '(MovingInternalImagePixelType "float")\n(CenterOfRotationPoint 0 0 0)\n' % " ".join(params))
PY
  t0=$(date +%s.%N)
  if elastix -f "$work/fixed.nii.gz" -m "$work/moving.nii.gz" -p "$work/elastix_trust.txt" -t0 "$out/init.txt" \
      -out "$out" -threads "$threads" > "$out/elastix.log" 2>&1 &&
     transformix -def "$work/points_fixed_lps.txt" -tp "$out/TransformParameters.0.txt" -out "$out" > "$out/transformix.log" 2>&1; then
    t1=$(date +%s.%N)
    python3 - "$work" "$out" "$k" "$t0" "$t1" <<'PY'
import json, math, re, sys
work, out, k, t0, t1 = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
truth = [list(map(float, l.split())) for l in open(f"{work}/points_moving_truth_lps.txt") if l.strip()]
got = []
for line in open(f"{out}/outputpoints.txt"):
    m = re.search(r"OutputPoint = \[\s*([-\d.eE+]+)\s+([-\d.eE+]+)\s+([-\d.eE+]+)\s*\]", line)
    if m: got.append([float(v) for v in m.groups()])
d = [math.dist(a, b) for a, b in zip(got, truth)]
print(json.dumps({"tool": "elastix", "start": k, "seconds": round(t1 - t0, 3), "tre_mm": sum(d) / len(d), "correct": sum(d) / len(d) < 2.0}))
PY
  else
    echo "{\"tool\": \"elastix\", \"start\": $k, \"error\": \"see $out/elastix.log\"}"
  fi
done
