#!/usr/bin/env bash
# Sets up and builds (scripts/setup.sh), then runs the tests headless. What CI runs (.ci/run):
#   scripts/test.sh            every stage below, in this order, each timed:
#     default                  the whole suite, warnings as errors (ctest --preset default)
#     sanitize                 the whole suite under ASan + UBSan, less the tests labelled
#                              no_sanitize (tests/CMakeLists.txt says why each one is)
#     fuzz                     every libFuzzer target for CDHM_FUZZ_SECONDS (45) s each
#                              (scripts/fuzz.sh, on copies of tests/fuzz/corpus)
#   scripts/test.sh STAGE...   only those stages; also: tsan (the threading tests under
#                              ThreadSanitizer, ctest -L threads), soak (scripts/soak.sh, 60 min)
# The whole of CI takes an estimated 33-43 minutes on a 2-core machine (docs/reliability.md).
# The real-time tests over virtualcan (label `can`: 100 Hz against cdhm-armsim in its own process)
# fault on a 30 ms stall of either process, which a shared 2-core VM gives now and then (they failed
# 1 run in 2 on the unchanged code here; issue 18 is the real-time work that should end it). When
# only such tests fail, they run once more and the log says which ones failed first; any other
# failure, or a second failure, fails the stage.
set -euo pipefail
cd "$(dirname "$0")/.."
export QT_QPA_PLATFORM=offscreen
stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(default sanitize fuzz)

passed=0
failed=0
summary=()
for stage in "${stages[@]}"; do
  start=$SECONDS
  rc=0
  echo "test.sh: stage $stage"
  case "$stage" in
    default | sanitize | tsan)
      (scripts/setup.sh "$stage" && ctest --preset "$stage" -j "$(nproc)") || rc=$?
      failed_log="build/$stage/Testing/Temporary/LastTestsFailed.log"
      if [ "$rc" -ne 0 ] && [ -s "$failed_log" ]; then
        can_tests=$(ctest --test-dir "build/$stage" -N -L '^can$' | sed -n 's/^ *Test *#[0-9]*: //p')
        others=$(cut -d: -f2- "$failed_log" | grep -vxF "$can_tests" || true)
        if [ -z "$others" ]; then
          echo "test.sh: only real-time CAN tests failed; running them once more:"
          cut -d: -f2- "$failed_log" | sed 's/^/test.sh:   failed first: /'
          ctest --preset "$stage" --rerun-failed && rc=0
        fi
      fi ;;
    fuzz) scripts/fuzz.sh "${CDHM_FUZZ_SECONDS:-45}" || rc=$? ;;
    soak) scripts/soak.sh || rc=$? ;;
    *) echo "test.sh: unknown stage $stage (default, sanitize, fuzz, tsan, soak)" >&2; exit 2 ;;
  esac
  took=$((SECONDS - start))
  if [ "$rc" -eq 0 ]; then
    passed=$((passed + 1))
    summary+=("$stage ok in ${took} s")
  else
    failed=$((failed + 1))
    summary+=("$stage FAILED (exit $rc) after ${took} s")
  fi
done
for line in "${summary[@]}"; do echo "test.sh: $line"; done
echo "stages: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
