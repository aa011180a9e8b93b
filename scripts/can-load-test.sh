#!/usr/bin/env bash
# The CAN arm under load (issue 18): cdhm-armsim's emulated EPOS2 drives and sensor boards on a
# virtualcan bus, `cdhm run --hardware` driving them in real time with joint 1 on a sine for the
# whole run, while stress-ng (Debian) keeps every core busy. Prints, from summary.json: faults
# (a fault ends the run with exit status 1), late and missed feedback frames against all feedback
# expected, the pacer's overruns and lateness (p50/p99/max), and the CAN arm's feedback→setpoint
# time (p50/p99/max). Usage:
#   scripts/can-load-test.sh [SECONDS] [--no-stress] [--can-log] [--interpolated]
#   (default 600 s, with stress-ng, the drives in Position Mode)
# Not part of CI: real time and long. Figures of runs: docs/reliability.md, docs/performance.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
stress=1
can_log=0
mode=position
for a in "${@:2}"; do
  case "$a" in
    --interpolated) mode=interpolated ;;  # the drives in Interpolated Position Mode
    --no-stress) stress=0 ;;
    --can-log) can_log=1 ;;  # the console's CAN log on too (written by the CAN I/O thread)
    *) echo "can-load-test: unknown option $a" >&2; exit 2 ;;
  esac
done
scripts/setup.sh default >/dev/null
if [ "$stress" = 1 ] && ! command -v stress-ng >/dev/null; then
  echo "can-load-test: stress-ng is not installed (apt-get install stress-ng)" >&2
  exit 2
fi
bin=build/default/bin
out=out/can-load-test/$(date -u +%Y%m%d-%H%M%S)$([ "$stress" = 1 ] && echo -stress || echo -quiet)-$mode
mkdir -p "$out"
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
spec="virtualcan:tcp://127.0.0.1:$port/can0,tcp://127.0.0.1:$port/can1"
python3 - "$seconds" >"$out/experiment.json" <<'PY'
import json, sys
s = float(sys.argv[1])
print(json.dumps({"name": "can-load-test", "duration_s": s, "sim": {"seed": 1},
                  "waveforms": [{"joint": 1, "axis": "alpha", "shape": "sine", "amplitude_deg": 10,
                                 "period_s": 8, "start_s": 2, "cycles": max(1, int((s - 4) // 8))}]}))
PY
pids=""
trap 'kill $pids 2>/dev/null || true' EXIT
"$bin/cdhm-armsim" --can "$spec" --exit-with-parent --log "$out/armsim-can.log" >"$out/armsim.log" 2>&1 &
pids="$pids $!"
for _ in $(seq 100); do grep -q "cdhm-armsim: ready" "$out/armsim.log" && break; sleep 0.1; done
grep "cdhm-armsim: ready" "$out/armsim.log"
if [ "$stress" = 1 ]; then
  stress-ng --cpu "$(nproc)" --cpu-method matrixprod --timeout "$((${seconds%.*} + 30))s" --quiet &
  pids="$pids $!"
  sleep 1
fi
status=0
log_args=()
[ "$can_log" = 1 ] && log_args=(--can-log "$out/console-can.log")
"$bin/cdhm" run "$out/experiment.json" --out "$out/run" --hardware "$spec" --home-feed --drive-mode "$mode" "${log_args[@]}" >"$out/summary.json" 2>"$out/run.log" || status=$?
cat "$out/run.log"
python3 - "$out/run/summary.json" "$seconds" "$stress" <<'PY' || true
import json, sys
s = json.load(open(sys.argv[1]))
can, loop = s["can"], s["loop"]
nodes = 37 + 6
expected = can["syncs"] * nodes
late, missed = can["frames_late"], can["feedback_missed"]
j, l = loop["jitter_ms"], can["feedback_to_setpoint_us"]
print(f"can-load-test: {sys.argv[2]} s {'under stress-ng on every core' if sys.argv[3] == '1' else 'without load'}: "
      f"{loop['cycles']:.0f} cycles, {loop['overruns']:.0f} overruns; "
      f"late frames {late:.0f} ({100.0 * late / expected:.3f} % of {expected:.0f}), missed {missed:.0f}; "
      f"lateness p50 {j['p50']:.3f} ms, p99 {j['p99']:.3f} ms, max {j['max']:.3f} ms; "
      f"feedback→setpoint p50 {l['p50']:.0f} µs, p99 {l['p99']:.0f} µs, max {l['max']:.0f} µs")
PY
# What cdhm-armsim received, from its candump log: the longest gaps between the console's
# heartbeats (77F, every 20 ms) and between SYNCs on can0 (every 10 ms). A drive faults after
# 100 ms without the heartbeat (0x1016).
python3 - "$out/armsim-can.log" <<'PY' || true
import sys
last = {}
worst = {"77F": (0.0, 0.0), "080": (0.0, 0.0)}
for line in open(sys.argv[1]):
    parts = line.split()
    if len(parts) < 3 or parts[1] != "can0":
        continue
    t = float(parts[0].strip("()"))
    cob = parts[2].split("#")[0]
    if cob in worst:
        if cob in last and t - last[cob] > worst[cob][0]:
            worst[cob] = (t - last[cob], t)
        last[cob] = t
print(f"can-load-test: as cdhm-armsim received them on can0: longest gap between the console's heartbeats "
      f"{1000 * worst['77F'][0]:.1f} ms, between SYNCs {1000 * worst['080'][0]:.1f} ms")
PY
echo "can-load-test: exit status $status (0: no fault); files in $out"
exit $status
