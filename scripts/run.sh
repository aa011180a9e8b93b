#!/usr/bin/env bash
# Sets up and builds (scripts/setup.sh), then starts the program on the embedded simulated arm.
# Until the console exists this prints the kinematics of an example pose and the simulated arm's
# static state. Extra arguments go to the program.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh default
bin=build/default/bin
if [ -x "$bin/cdhm-console" ]; then
  exec "$bin/cdhm-console" --sim "$@"
fi
echo "== cdhm kinematics --angles-deg 10,0,0,10 (the console is not built yet) =="
"$bin/cdhm" kinematics --angles-deg 10,0,0,10 "$@"
