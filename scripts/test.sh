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
# The whole of CI takes about 40 minutes on the 2-core development machine (docs/reliability.md, "CI time").
# The real-time tests (label `can`: the runs over virtualcan against cdhm-armsim in its own process
# at 100 Hz; label `realtime`: the console's loop-timing test) run after the others, on a
# quiet machine, and a failed one runs up to twice more (ctest --repeat until-pass:3): a shared VM
# stalls every process now and then (docs/reliability.md, "CI time"). Any other failure fails the
# stage; the log shows every failed attempt.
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
    default)
      scripts/setup.sh default || rc=$?
      if [ "$rc" -eq 0 ]; then
        ctest --preset default -j "$(nproc)" -LE '^(can|realtime)$' || rc=$?
        echo "test.sh: the real-time tests (labels can, realtime), a failed one up to 3 times:"
        ctest --preset default -L '^(can|realtime)$' --repeat until-pass:3 || rc=$?
      fi ;;
    sanitize | tsan)
      (scripts/setup.sh "$stage" && ctest --preset "$stage" -j "$(nproc)") || rc=$? ;;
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
