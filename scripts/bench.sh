#!/usr/bin/env bash
# Builds the release preset and runs every benchmark of docs/performance.md (cdhm-bench), which
# prints Google Benchmark's output and then the table of figures: each with its goal, the measured
# value, whether it meets the goal, and the machine. The table also goes to out/bench/<date>-<HHMMSS>.md
# (UTC).
#
# Usage: scripts/bench.sh [--filter REGEX] [--repetitions N] [--build-dir DIR] [cdhm-bench args…]
#   --filter REGEX     only the benchmarks whose name matches (Google Benchmark's --benchmark_filter)
#   --repetitions N    run each benchmark N times; the table shows the medians
#   --build-dir DIR    use an already configured build directory: build only cdhm-bench there
#                      (CDHM_JOBS jobs, default one per core) instead of scripts/setup.sh release
# Further arguments go to cdhm-bench as they are (e.g. --benchmark_min_time=2).
# The figures are CPU and wall times: on a machine that other work shares, they are upper bounds;
# the table records the load average at the start and the end.
set -euo pipefail
cd "$(dirname "$0")/.."

filter="" repetitions="" build_dir=""
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --filter) filter="$2"; shift 2 ;;
    --filter=*) filter="${1#*=}"; shift ;;
    --repetitions) repetitions="$2"; shift 2 ;;
    --repetitions=*) repetitions="${1#*=}"; shift ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --build-dir=*) build_dir="${1#*=}"; shift ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done

if [ -n "$build_dir" ]; then
  cmake --build "$build_dir" -j "${CDHM_JOBS:-$(nproc)}" --target cdhm-bench
  bench="$build_dir/bin/cdhm-bench"
else
  scripts/setup.sh release
  bench=build/release/bin/cdhm-bench
fi

run=(--benchmark_min_time=0.5)
[ -n "$filter" ] && run+=("--benchmark_filter=$filter")
[ -n "$repetitions" ] && run+=("--benchmark_repetitions=$repetitions")
mkdir -p out/bench
table="out/bench/$(date -u +%F-%H%M%S).md"  # the date and UTC time of the run
"$bench" "${run[@]}" "--cdhm_table_out=$table" ${args[@]+"${args[@]}"}
echo
echo "bench: the table is in $table"
