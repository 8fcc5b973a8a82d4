#!/usr/bin/env bash
# Fuzz smoke run: builds build-fuzz (clang, AF_FUZZ=ON: libFuzzer + ASan + UBSan), seeds one
# corpus per target from tests/data and ../shared/data, runs each target and prints per-target
# executions and findings. Not part of ctest (it is far too long for the test command).
#
#   tools/fuzz.sh [--seconds N | --runs N] [--timeout S] [--jobs J] [target...]
#     --seconds N   -max_total_time per target (default 60)
#     --runs N      -runs per target instead of a time limit
#     --timeout S   -timeout per input in wall-clock seconds (default 1: an input over 1 s is a
#                   finding). libFuzzer measures wall time, so a run niced under other work can
#                   see a false timeout when it is starved; long background runs use a larger
#                   value and judge per-input time by stat::slowest_unit_time_sec instead.
#     targets       nifti dicom dicom_walk dicom_layout dicom_answer raw scene calibration pose transform frames ply tf
#                   (default: all)
# Each run uses -rss_limit_mb=2500. Crashes, leaks, timeouts and OOMs land in
# build-fuzz/findings/<target>/; corpora grow in build-fuzz/corpus/. Targets that read files
# write their input to $AF_FUZZ_TMP, by default /dev/shm when it exists (3.3x the executions per
# second of a disk-backed /tmp for fuzz_ply), else $TMPDIR or /tmp.
# Exit status: 0 when no target had a finding.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build-fuzz"
shared="${AF_SHARED_DATA:-$root/../shared/data}"
seconds=60
runs=""
timeout=1
jobs=2
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[[ ${#targets[@]} -eq 0 ]] && targets=(nifti dicom dicom_walk dicom_layout dicom_answer raw scene calibration pose transform frames ply tf)

if [[ ! -f "$build/build.ninja" ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DAF_FUZZ=ON -DAF_BUILD_TESTS=OFF -DAF_BUILD_VIEWER=OFF >/dev/null
fi
nice -n 10 ninja -C "$build" -j"$jobs" $(printf 'fuzz_%s ' "${targets[@]}")

# --- seed corpora ------------------------------------------------------------------------------
seed() {  # seed <target> <files...>: copies regular files (at most 1 MiB each) into the corpus
  local dir="$build/corpus/$1"; shift
  mkdir -p "$dir"
  local f
  for f in "$@"; do
    [[ -f "$f" ]] || continue
    [[ $(stat -c %s "$f") -le 1048576 ]] || continue
    cp -n "$f" "$dir/$(echo "$f" | md5sum | cut -c1-16)_$(basename "$f")" 2>/dev/null || true
  done
}
bad="$root/tests/data/bad"
shopt -s nullglob globstar
seed nifti "$bad"/*.nii "$bad"/*.nii.gz
# Small NIfTI seeds: the shared volumes are too large to fuzz whole, so their first 64 KiB
# (header + start of the voxels) are used.
mkdir -p "$build/corpus/nifti"
for f in "$shared"/*.nii.gz; do
  [[ -f "$f" ]] && zcat "$f" 2>/dev/null | head -c 65536 > "$build/corpus/nifti/shared_$(basename "$f" .gz)" || true
done
seed dicom "$bad"/**/*.dcm "$shared"/dicom_mr_series/IM-0001-000[1-3].dcm
seed dicom_walk "$bad"/**/*.dcm "$shared"/dicom_mr_series/IM-0001-000[1-3].dcm "$build"/corpus/dicom/*
mkdir -p "$build/corpus/dicom_layout"  # structured input: libFuzzer starts from nothing
# dicom_answer: parser-child streams (io/parser_protocol.h): a volume after file and log lines,
# an error, and a volume of each voxel type.
mkdir -p "$build/corpus/dicom_answer"
python3 - "$build/corpus/dicom_answer" <<'PY'
import struct, sys
out = sys.argv[1]
def msg(tag, payload): return tag + struct.pack('<Q', len(payload)) + payload
def volume(dims, code, size):
    m = [0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 2.0, 0, -10, 20, 1e5, 1]
    head = struct.pack('<3qB16d2d', *dims, code, *m, 1.0, -1024.0)
    n = dims[0] * dims[1] * dims[2] * size
    return msg(b'V', head) + msg(b'B', bytes((i * 7) & 255 for i in range(n)))
open(out + '/volume', 'wb').write(msg(b'F', b'/series/IM1.dcm') + msg(b'N', b'gap') + volume((2, 2, 2), 1, 2))
open(out + '/error', 'wb').write(msg(b'F', b'/series/IM1.dcm') + msg(b'E', struct.pack('<i', 2) + b'cannot read'))
for code, size in ((0, 1), (2, 2), (3, 4)):
    open(out + '/type%d' % code, 'wb').write(volume((3, 1, 2), code, size))
PY
seed scene "$root"/assets/**/*scene*.json "$root"/tests/**/*scene*.json
seed calibration "$root"/assets/**/*calib*.json
seed pose "$root"/assets/**/*pose*.json "$root"/tests/**/*pose*.json
seed transform "$root"/tests/**/*transform*.json "$root"/assets/**/*transform*.json
seed frames "$root"/assets/**/*.png "$root"/tests/**/*.png "$root"/tests/**/*.tif "$root"/tests/**/*.tiff
seed ply "$root"/tests/**/*.ply "$root"/assets/**/*.ply
seed tf "$root"/assets/tf/*.json "$root"/docs/examples/*.json
# raw: <uint16 sidecar length><sidecar><data>, one per sidecar of the bad corpus (with the data
# file it names when present) plus a valid 4x4x4 uint16 volume.
mkdir -p "$build/corpus/raw"
python3 - "$bad" "$build/corpus/raw" <<'PY'
import json, os, struct, sys
bad, out = sys.argv[1], sys.argv[2]
def emit(name, sidecar, data):
    open(os.path.join(out, name), 'wb').write(struct.pack('<H', len(sidecar)) + sidecar + data)
good = json.dumps({"file": "in.raw", "dims": [4, 4, 4], "voxel_type": "uint16", "spacing_mm": [1, 1, 2],
                   "origin_mm": [0, 0, 0], "byte_order": "little"}).encode()
emit('valid_uint16', good, bytes(range(128)))
for n in sorted(os.listdir(bad)):
    if not n.endswith('.json'): continue
    s = open(os.path.join(bad, n), 'rb').read()
    data = b''
    try:
        j = json.loads(s)
        f = os.path.join(bad, j.get('file', ''))
        if isinstance(j.get('file'), str) and os.path.isfile(f): data = open(f, 'rb').read()[:65536]
        j['file'] = 'in.raw'; s = json.dumps(j).encode()
    except Exception: pass
    if len(s) < 65536: emit(n, s, data)
PY
# Hand-written minimal seeds where the repository has none.
cs="$build/corpus"
[[ -n "$(ls -A "$cs/transform")" ]] || echo '{"moving_from_fixed": [[1,0,0,10],[0,1,0,0],[0,0,1,-5],[0,0,0,1]]}' > "$cs/transform/seed.json"
[[ -n "$(ls -A "$cs/pose")" ]] || echo '{"primary_deg": 30, "secondary_deg": -20, "sid_mm": 1200, "sod_mm": 800, "detector_px": [256, 256], "pixel_mm": 0.6}' > "$cs/pose/seed.json"
[[ -n "$(ls -A "$cs/ply")" ]] || printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$cs/ply/seed.ply"
if [[ -z "$(ls -A "$cs/frames")" ]]; then
  python3 - "$cs/frames" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
raw = b''.join(b'\x00' + bytes((x * 16 + y) & 255 for x in range(8)) for y in range(8))
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 8, 8, 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')
open(sys.argv[1] + '/seed.png', 'wb').write(png)
PY
fi

# --- run -----------------------------------------------------------------------------------------
limit=(-max_total_time="$seconds")
[[ -n "$runs" ]] && limit=(-runs="$runs")
status=0
fuzz_tmp="${TMPDIR:-/tmp}"
[[ -d /dev/shm && -w /dev/shm ]] && fuzz_tmp=/dev/shm
printf '%-12s %12s %8s %8s %10s %s\n' target executions exec/s slowest findings corpus
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"; findings="$build/findings/$t"; log="$build/fuzz_$t.log"
  mkdir -p "$corpus" "$findings"
  # close_fd_mask=2 keeps the readers' (GDCM, OpenCV, libpng) stderr chatter out of the log;
  # sanitizer reports still reach the log through the fuzzer's own descriptor.
  set +e
  AF_FUZZ_TMP="${AF_FUZZ_TMP:-$fuzz_tmp}" nice -n 10 "$build/tests/fuzz/fuzz_$t" "${limit[@]}" -rss_limit_mb=2500 -timeout="$timeout" \
    -artifact_prefix="$findings/" -print_final_stats=1 -close_fd_mask=2 "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  slowest=$(grep -o 'stat::slowest_unit_time_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  nfind=$(find "$findings" -type f | wc -l)
  printf '%-12s %12s %8s %7ss %10s %s\n' "$t" "${execs:-?}" "${rate:-?}" "${slowest:-?}" "$nfind" "$(ls "$corpus" | wc -l) files"
  if [[ $rc -ne 0 || $nfind -ne 0 ]]; then
    status=1
    grep -m3 -E 'ERROR|SUMMARY|threw|failed' "$log" | sed 's/^/    /' || true
  fi
done
exit $status
