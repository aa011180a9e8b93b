#!/usr/bin/env bash
# Builds the release preset and runs every benchmark of docs/performance.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh release
build/release/bin/cdhm-bench --benchmark_min_time=0.5 "$@"
