#!/usr/bin/env bash
# The test command: install what is missing, build, and run the whole suite with ctest
# (CPU unit tests, GPU kernel tests on lavapipe under the validation layer, golden tests).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/build.sh"
cd "$root/build"
ctest --output-on-failure -j "${ANGIOFUSE_TEST_JOBS:-2}" "$@"
