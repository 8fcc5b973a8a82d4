#!/usr/bin/env bash
# Sanitizer runs: build-asan (-DAF_SANITIZER=address: ASan + UBSan) runs the whole ctest suite;
# build-tsan (-DAF_SANITIZER=thread) runs the threaded parts: segmentation, sim, registration,
# io (loaders). Prints each ctest summary and the sanitizer reports found in the logs.
#
#   tools/sanitize.sh [asan|tsan]...      (default: both)
#   environment: JOBS (default 2), CTEST_ARGS (extra ctest arguments, e.g. "-R io")
# Exit status: 0 when every ctest passed and no sanitizer report was found.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${JOBS:-2}"
modes=("$@")
[[ ${#modes[@]} -eq 0 ]] && modes=(asan tsan)
status=0

run_mode() {
  local mode="$1" build sanitizer targets regex
  case "$mode" in
    asan) build="$root/build-asan"; sanitizer=address; targets=""; regex="" ;;
    tsan) build="$root/build-tsan"; sanitizer=thread
          targets="test_segmentation test_sim test_registration test_io"
          regex="^(segmentation|sim|registration|io)$" ;;
    *) echo "unknown mode $mode"; return 1 ;;
  esac
  if [[ ! -f "$build/build.ninja" ]]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAF_SANITIZER=$sanitizer \
      -DAF_BUILD_VIEWER=OFF >/dev/null || return 1
  fi
  nice -n 10 ninja -C "$build" -j"$jobs" $targets || return 1
  local log="$build/sanitize_ctest.log"
  # halt_on_error: the first report fails the test that caused it. detect_leaks: LSan at exit.
  # Lavapipe's JIT and Mesa threads: see tools/tsan.supp.
  export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=1"
  # The validation layer's never-freed globals: see tools/lsan.supp (vk::Context keeps the layer
  # mapped in sanitizer builds so that their frames stay named).
  export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export TSAN_OPTIONS="halt_on_error=0:second_deadlock_stack=1:suppressions=$root/tools/tsan.supp:report_signal_unsafe=0"
  # TSan on lavapipe: one llvmpipe thread keeps the reports (and run time) down.
  [[ $mode == tsan ]] && export LP_NUM_THREADS=1
  (cd "$build" && nice -n 10 ctest --output-on-failure ${regex:+-R "$regex"} ${CTEST_ARGS:-}) >"$log" 2>&1
  local rc=$?
  local reports
  reports=$(grep -cE '^(==[0-9]+==ERROR: (Address|Leak)Sanitizer|WARNING: ThreadSanitizer|SUMMARY: UndefinedBehaviorSanitizer|.*runtime error:)' "$log")
  echo "== $mode: ctest rc=$rc, sanitizer reports: $reports (log: $log)"
  grep -E 'tests passed|tests failed|\*\*\*Failed|Skipped' "$log" | sed 's/^/   /'
  grep -E 'SUMMARY: (Address|Thread|UndefinedBehavior|Leak)Sanitizer|runtime error:' "$log" | sort | uniq -c | head -20 | sed 's/^/   /'
  [[ $rc -eq 0 && $reports -eq 0 ]] || status=1
}

for m in "${modes[@]}"; do run_mode "$m"; done
exit $status
