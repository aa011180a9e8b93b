#!/usr/bin/env bash
# The long lockstep soak of docs/reliability.md: builds the default preset and runs cdhm-soak for
# one simulated hour at 1 kHz (random targets and paths on the puller-follower controller),
# writing the figures to out/soak/soak.json. ctest runs the two-minute version (soak.short).
# Usage: scripts/soak.sh [SIMULATED_MINUTES] [cdhm-soak options...]   (default 60)
set -euo pipefail
cd "$(dirname "$0")/.."
minutes="${1:-60}"
[ $# -gt 0 ] && shift
scripts/setup.sh default
mkdir -p out/soak
exec build/default/bin/cdhm-soak --minutes "$minutes" --json out/soak/soak.json "$@"
