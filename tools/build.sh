#!/usr/bin/env bash
# Configures and builds angiofuse (Release) in build/ after installing missing Debian packages.
# Used by tools/run-demo.sh and tools/run-tests.sh; extra arguments go to the CMake configure.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [[ ! -f "$root/build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$root/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
elif [[ $# -gt 0 ]]; then
  cmake -S "$root" -B "$root/build" "$@"
fi
cmake --build "$root/build" -j "$jobs"
