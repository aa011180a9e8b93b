#!/usr/bin/env bash
# Sets up and builds (scripts/setup.sh), then starts the console on the embedded simulated arm.
# Without a display it runs the console under Xvfb and saves a screenshot to out/console.png.
# Extra arguments go to cdhm-console.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh default
bin=build/default/bin
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec "$bin/cdhm-console" --sim "$@"
fi
# No display (a server, CI): run the console under Xvfb for a few seconds and save what it showed.
mkdir -p out
echo "run.sh: no display; running the console under xvfb-run and saving out/console.png"
xvfb-run -a -s "-screen 0 1920x1080x24" "$bin/cdhm-console" --sim --screenshot out/console.png --after-s 8 --preset six-joint "$@"
echo "run.sh: wrote out/console.png"
