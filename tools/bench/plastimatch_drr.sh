#!/bin/sh
# plastimatch (Siddon, exact for nearest-neighbour voxels) against angiofuse's GPU DRR on the
# analytic sphere phantom of bench_drr, both scored against the closed-form line integrals.
#   tools/bench/plastimatch_drr.sh BUILD_DIR [OUT_DIR] [PIXELS]
# Needs the Debian package plastimatch (apt-get install -y plastimatch). Prints bench_drr's JSON
# (ours: run time and error per step), plastimatch's wall times and its error.
#
# Geometry: the C-arm at 0/0 of DESIGN.md, SID 1200, SOD 800, PIXELS^2 pixels of 0.6 mm, the
# isocenter at the origin. In plastimatch's LPS frame the source lies at +y (RAS -y), so
# --nrm "0 1 0" (isocenter to source) and --vup "0 0 1" (towards the top row). bench_drr writes
# the phantom with LPS-identity axes because plastimatch ignores direction cosines, and
# plastimatch integrates over cm (its output is 1/10 of the optical depth in mm), hence --scale 10.
# The orientation of its image is matched to ours by the best of the eight flips (reported).
set -eu
BUILD=${1:?usage: plastimatch_drr.sh BUILD_DIR [OUT_DIR] [PIXELS]}
OUT=${2:-/tmp/af-plastimatch-drr}
PIXELS=${3:-512}
BENCH=$BUILD/tools/bench/bench_drr
[ -x "$BENCH" ] || BENCH=$BUILD/bench_drr_dev
command -v plastimatch >/dev/null || { echo "plastimatch missing: apt-get install -y plastimatch" >&2; exit 1; }
mkdir -p "$OUT"
DETECTOR_MM=$(awk "BEGIN { print $PIXELS * 0.6 }")

"$BENCH" --skip-ct --pixels "$PIXELS" --analytic-out "$OUT" > "$OUT/angiofuse.json"

run_plastimatch() {  # $1 = algorithm (exact: Siddon; uniform: fixed-step sampling)
  OMP_NUM_THREADS=2 plastimatch drr -A cpu -t pfm -P none -i "$1" --sad 800 --sid 1200 \
    -r "$PIXELS $PIXELS" -z "$DETECTOR_MM $DETECTOR_MM" --nrm "0 1 0" --vup "0 0 1" -o "0 0 0" \
    -I "$OUT/spheres.nii" -O "$OUT/pm_$1_" > "$OUT/pm_$1.log" 2>&1
}
for ALGORITHM in exact uniform; do
  START=$(date +%s.%N)
  run_plastimatch "$ALGORITHM"
  END=$(date +%s.%N)
  echo "plastimatch $ALGORITHM: wall $(awk "BEGIN { print $END - $START }") s (process, includes reading the volume);" \
       "its own timer: $(grep -i 'total time' "$OUT/pm_$ALGORITHM.log" | tr '\n' ' ')"
  "$BENCH" --compare-pfm "$OUT/pm_${ALGORITHM}_0000.pfm" --truth "$OUT/truth.pfm" --scale 10 > "$OUT/pm_$ALGORITHM.json"
  grep -A4 error_vs_analytic "$OUT/pm_$ALGORITHM.json"
done
echo "angiofuse (GPU DRR, per step): $OUT/angiofuse.json"
cat "$OUT/angiofuse.json"
