#!/usr/bin/env bash
# The main job: install what is missing, build, and run `angiofuse demo` headless on generated
# phantoms. Output (images, volumes, timing JSON) goes to ${1:-demo-out}.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/demo-out}
"$root/tools/build.sh" >&2  # keep stdout for the demo's JSON
"$root/build/apps/angiofuse" demo --out "$out" --size "${ANGIOFUSE_DEMO_SIZE:-seed}"
