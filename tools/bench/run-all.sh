#!/usr/bin/env bash
# Runs every benchmark of docs/BENCHMARKS.md in one session, peers beside ours, and collects
# their JSON in OUT (default bench-out/). Installs the peers first (tools/install-deps.sh --peers).
#   tools/bench/run-all.sh [BUILD_DIR=build] [OUT=bench-out]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
out=${2:-$root/bench-out}
mkdir -p "$out"
"$root/tools/install-deps.sh" --peers
cmake --build "$build" -j "$(nproc)" >/dev/null
b=$build/tools/bench
py=/usr/bin/python3  # Debian's python3 carries vtk, nibabel and skimage
data=${AF_SHARED_DATA:-$root/../shared/data}
log() { echo "== $*" >&2; }

log "C-arm matrix update";           "$b/bench_carm" > "$out/carm.json"
log "MIP and DRR vs CPU reference";  "$b/bench_projection" --repeat 5 > "$out/projection.json"
log "DRR vs plastimatch";            "$root/tools/bench/plastimatch_drr.sh" "$build" "$out/plastimatch" 512 > "$out/drr_plastimatch.json"
log "DRR of the CT phantom";         "$b/bench_drr" --repeat 5 > "$out/drr.json"
log "segmentation";                  "$b/bench_segmentation" --avm "$data/avm_angio.nii.gz" --repeats 9 > "$out/segmentation.json"
log "VTK flying edges";              $py "$root/tools/bench/vtk_flying_edges.py" --in "$data/avm_angio.nii.gz" --repeats 9 > "$out/vtk.json"
$py "$root/tools/bench/vtk_flying_edges.py" --in "$data/avm_angio.nii.gz" --repeats 9 --native > "$out/vtk_native.json"
log "MI evaluation";                 "$b/bench_registration" --mode eval --size 256 > "$out/registration_eval.json"
for kind in ct mr; do
  log "registration $kind";          "$b/bench_registration" --mode register --size 256 --kind $kind > "$out/registration_$kind.json"
  log "elastix $kind";               "$root/tools/bench/elastix_rigid.sh" "$build" "$out/elastix_$kind" $kind 256 2 > "$out/elastix_$kind.json"
done
log "registration sweep";            "$b/bench_registration" --mode sweep --size 256 > "$out/registration_sweep.json"
log "capture range (phantoms)"
"$b/bench_registration" --mode capture --size 128 --kind ct --trials 8 > "$out/capture_ct.json"
"$b/bench_registration" --mode capture --size 128 --kind mr --trials 8 > "$out/capture_mr.json"
log "capture range (stroke T2 -> T1)"
"$b/bench_registration" --mode capture --size 64 --kind stroke --trials 8 --data "$data" > "$out/capture_stroke.json"
log "fusion trace 512";              "$build/apps/angiofuse-trace" --out "$out/trace512" --size seed --width 512 --height 512 --frames 60 > "$out/trace512.json"
log "fusion trace 1024";             "$build/apps/angiofuse-trace" --out "$out/trace1024" --size seed --width 1024 --height 1024 --frames 30 > "$out/trace1024.json"
log "volume renderer time/error";   "$b/bench_volume_render" --in "$data/avm_angio.nii.gz" --label avm_angio --out "$out/volume_avm" --frames 10 > "$out/volume_avm.json"
window=$($py -c "import json; d=json.load(open('$out/volume_avm/results.json')); print(*d['window'])")
for mode in dvr mip; do
  log "VTK volume rendering $mode"
  xvfb-run -a -n 57 -s "-screen 0 1024x1024x24" $py "$root/tools/bench/vtk_volume_render.py" --in "$data/avm_angio.nii.gz" \
    --mode $mode --tf "$out/volume_avm/tf.json" --window $window --width 512 --height 512 --orbit-deg 0 --fov-deg 30 \
    --frames 10 --mapper both --sample-mm 0.5 --out-prefix "$out/volume_avm/vtk_$mode" > "$out/vtk_volume_$mode.json"
done
$py "$root/tools/bench/plot_time_error.py" "$out/volume_avm/time_error.csv" --out "$out/volume_avm/time_error.png" --goal-db 40
log "done: $out"
