#!/usr/bin/env bash
# Builds the `fuzz` preset (clang, libFuzzer, ASan + UBSan) and runs every fuzz target of
# tests/fuzz for SECONDS_PER_TARGET seconds each, as many at once as there are cores (FUZZ_JOBS=N
# sets it; a libFuzzer run is one thread), on a COPY of its seed corpus (tests/fuzz/corpus/<target>/
# is never written). Fails on any crash, sanitizer report, leak,
# timeout (an input running over 10 s) or out-of-memory, and prints the path of the input that did
# it; replay it with `build/fuzz/bin/fuzz_<target> FILE`.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (default 60 s; every target)
# The runs are kept in out/fuzz/<date>/<target>/ (log, grown corpus, crash inputs); FUZZ_OUT=DIR
# puts them elsewhere.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
[ $# -gt 0 ] && shift
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]" >&2
  exit 2
fi

scripts/setup.sh fuzz
bin="$PWD/build/fuzz/bin"
if [ $# -gt 0 ]; then
  targets=("$@")
else
  targets=()
  for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi
out="${FUZZ_OUT:-$PWD/out/fuzz/$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
# Symbolized reports; UBSan findings abort (the preset builds with -fno-sanitize-recover).
symbolizer="$(command -v llvm-symbolizer || command -v llvm-symbolizer-14 || true)"
[ -n "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH="$symbolizer"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

jobs="${FUZZ_JOBS:-$(nproc)}"
if ! [[ "$jobs" =~ ^[0-9]+$ ]] || [ "$jobs" -lt 1 ]; then
  echo "fuzz.sh: FUZZ_JOBS must be a whole number of at least 1, not '$jobs'" >&2
  exit 2
fi

# One target: its run in $out/<target>/, its one-line verdict (and, when it failed, the lines that
# say why) in $out/<target>/result, whose first word is ok or FAIL.
fuzz_one() {
  local t="$1" exe="$bin/fuzz_$1" run="$out/$1"
  mkdir -p "$run/corpus" "$run/crashes" "$run/cwd"
  if [ ! -x "$exe" ] || [ ! -d "tests/fuzz/corpus/$t" ]; then
    echo "FAIL no target $t (expected $exe and tests/fuzz/corpus/$t/)" > "$run/result"
    return
  fi
  cp -R "tests/fuzz/corpus/$t/." "$run/corpus/"
  local seeds rc=0 crash stats corpus
  seeds=$(find "$run/corpus" -type f | wc -l)
  # An empty working directory: files an input names (an arm file's calibration_file, an
  # experiment's path file) are looked up there.
  (cd "$run/cwd" && "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$run/crashes/" "$run/corpus") > "$run/log" 2>&1 || rc=$?
  # What libFuzzer saves for a finding (slow-unit-* files are only reported, not failures).
  crash=$(find "$run/crashes" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
      -o -name 'oom-*' \) | head -n 1)
  stats=$( (grep -E '^#[0-9]+[[:space:]]+DONE' "$run/log" || true) | tail -n 1 |
      sed -E 's/^#([0-9]+)[[:space:]]+DONE[[:space:]]+/\1 runs, /')
  if [ "$rc" -ne 0 ] || [ -n "$crash" ]; then
    {
      echo "FAIL fuzz_$t (exit $rc)"
      (grep -E 'ERROR: |FUZZ_CHECK|runtime error|SUMMARY' "$run/log" || true) | head -n 8 | sed 's/^/    /'
      echo "    crash input: ${crash:-none saved (see $run/log)}"
      echo "    log: $run/log"
    } > "$run/result"
  else
    corpus=$(find "$run/corpus" -type f | wc -l)
    echo "ok   fuzz_$t: ${stats:-?}; corpus $seeds -> $corpus inputs" > "$run/result"
  fi
}

echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, $jobs at a time; runs in $out"
running=0
for t in "${targets[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz_one "$t" &
  running=$((running + 1))
done
wait
# The verdicts in the targets' order, whatever order they finished in.
failed=()
for t in "${targets[@]}"; do
  result="$out/$t/result"
  if [ -f "$result" ]; then
    sed '1s/^/fuzz.sh: /' "$result"
  else
    echo "fuzz.sh: FAIL fuzz_$t: its run left no verdict (see $out/$t/)"
  fi
  [ -f "$result" ] && [ "$(head -c 2 "$result")" = "ok" ] || failed+=("$t")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: ${#failed[@]} of ${#targets[@]} targets failed: ${failed[*]}"
  exit 1
fi
echo "fuzz.sh: all ${#targets[@]} targets ran ${seconds} s without a finding"
