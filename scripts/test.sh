#!/usr/bin/env bash
# Sets up and builds (scripts/setup.sh), then runs every test headless with ctest.
# Usage: scripts/test.sh [preset] (default: default; "sanitize" for ASan + UBSan).
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-default}"
scripts/setup.sh "$preset"
export QT_QPA_PLATFORM=offscreen
ctest --preset "$preset" -j "$(nproc)"
