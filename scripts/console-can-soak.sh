#!/usr/bin/env bash
# The console beside a CAN arm for a while, as an operator leaves it (issue 19): cdhm-armsim on a
# virtualcan bus, cdhm-console --can on it under Xvfb at 1920×1080 with software GL, the window
# filling the screen, enabled and running the α1 sine preset, recording its events. At the end it
# prints the state transitions and the faults of the run, and the CPU both processes used. Where
# cyclictest is installed (Debian rt-tests), it runs beside them at a real-time priority above
# theirs, one thread per CPU, and its worst wake-up latencies say what the machine itself did: a
# stall of 30 ms there (a hypervisor taking a CPU away) is 3 missed cycles for any process on it.
# With --stress, stress-ng (Debian) keeps every core busy all along (issue 18).
# Usage: scripts/console-can-soak.sh [SECONDS] [--stress]   (default 600). Not part of CI (real
# time, long).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
stress=0
[ "${2:-}" = "--stress" ] && stress=1
if [ "$stress" = 1 ] && ! command -v stress-ng >/dev/null; then
  echo "console-can-soak: stress-ng is not installed (apt-get install stress-ng)" >&2
  exit 2
fi
scripts/setup.sh default >/dev/null
bin=build/default/bin
out=out/console-can-soak/$(date -u +%Y%m%d-%H%M%S)
mkdir -p "$out"
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
spec="virtualcan:tcp://127.0.0.1:$port/can0,tcp://127.0.0.1:$port/can1"
display=93
while [ -e /tmp/.X11-unix/X$display ]; do display=$((display + 1)); done
Xvfb :$display -screen 0 1920x1080x24 -nolisten tcp &>/dev/null &
xvfb=$!
cyclic=""
stressor=""
console=""
armsim=""
trap 'kill $console $armsim $xvfb $cyclic $stressor 2>/dev/null || true' EXIT
if command -v cyclictest >/dev/null; then
  cyclictest -m -S -p 90 -i 1000 -D "${seconds}s" -q >"$out/cyclictest.txt" 2>&1 &
  cyclic=$!
fi
if [ "$stress" = 1 ]; then
  stress-ng --cpu "$(nproc)" --cpu-method matrixprod --timeout "$((seconds + 30))s" --quiet &
  stressor=$!
  echo "console-can-soak: stress-ng on $(nproc) cores all along"
fi
sleep 1
"$bin/cdhm-armsim" --can "$spec" >"$out/armsim.log" 2>&1 &
armsim=$!
for _ in $(seq 100); do grep -q "cdhm-armsim: ready" "$out/armsim.log" && break; sleep 0.1; done
DISPLAY=:$display QT_QPA_PLATFORM=xcb HOME="$out/home" "$bin/cdhm-console" --can "$spec" --home-feed --run --preset sine \
  --fill-screen --lang en --record "$out/recording" >"$out/console.log" 2>&1 &
console=$!
sleep "$seconds"
ticks=$(getconf CLK_TCK)
cpu() { awk -v t="$ticks" '{print ($14 + $15) / t}' "/proc/$1/stat"; }
echo "console-can-soak: $seconds s; CPU seconds: console $(cpu $console), armsim $(cpu $armsim)"
kill -TERM $console; wait $console 2>/dev/null || true
echo "console-can-soak: transitions:"
grep -E "→" "$out/recording/events.log" || true
if [ -n "$cyclic" ]; then
  wait $cyclic 2>/dev/null || true
  echo "console-can-soak: the machine (cyclictest, SCHED_FIFO 90, a thread per CPU, 1 ms): worst" \
    "wake-up latency per CPU: $(sed -n 's/^T: *\([0-9]*\) .*Max: *\([0-9]*\).*/CPU\1 \2 µs/p' "$out/cyclictest.txt" | paste -sd, -)"
else
  echo "console-can-soak: no cyclictest (apt-get install rt-tests): the machine's own stalls unknown"
fi
faults=$(grep -cE "→ Fault" "$out/recording/events.log" || true)
echo "console-can-soak: $faults faults; files in $out"
[ "$faults" -eq 0 ]
