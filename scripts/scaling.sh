#!/usr/bin/env bash
# Cost against the number of joints N (issue 31): runs cdhm-bench's scaling benchmarks
# (tests/bench/scaling_bench.cpp: arms of 6, 12, 24 and 36 joints) and prints a table of the times
# with the exponent b of a least-squares fit t = a·N^b on log-log axes, and issue 31's goals at
# N = 36: one control cycle's computation (controller + observer) ≤ 100 µs, the simulated arm at
# least 10× real time. Usage: scripts/scaling.sh [extra cdhm-bench options, e.g. --benchmark_repetitions=3]
set -euo pipefail
cd "$(dirname "$0")/.."
bench=build/default/bin/cdhm-bench
[ -x "$bench" ] || { echo "scaling: $bench is not built (scripts/setup.sh default)" >&2; exit 2; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$bench" --benchmark_filter='^(BM_Scaling|scalingController)' --benchmark_out="$out" --benchmark_out_format=json "$@" >/dev/null
python3 - "$out" <<'PY'
import json, math, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
rows = {}
for r in runs:
    if r.get("run_type") == "aggregate" and r.get("aggregate_name") != "mean":
        continue
    name, n = r["run_name"].rsplit("/", 1)
    rows.setdefault(name, {})[int(n)] = r["cpu_time"] * unit[r["time_unit"]]
def fmt(t):
    return f"{t * 1e3:.2f} ms" if t >= 1e-3 else f"{t * 1e6:.2f} µs"
ns = [6, 12, 24, 36]
print("| benchmark | " + " | ".join(f"N = {n}" for n in ns) + " | exponent b (t ∝ N^b) |")
print("|---|" + "---|" * (len(ns) + 1))
for name, by_n in rows.items():
    xs = [math.log(n) for n in ns if n in by_n]
    ys = [math.log(by_n[n]) for n in ns if n in by_n]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    print(f"| `{name}` | " + " | ".join(fmt(by_n[n]) if n in by_n else "—" for n in ns) + f" | {b:.2f} |")
ctrl = rows.get("scalingController/puller_follower_ff", {}).get(36)
obs = rows.get("BM_ScalingObserver", {}).get(36)
sim = rows.get("BM_ScalingSimulatedSecond", {}).get(36)
if ctrl and obs:
    total = ctrl + obs
    print(f"\nN = 36: puller-follower-ff + observer = {fmt(total)} a cycle (goal ≤ 100 µs: {'met' if total <= 100e-6 else 'not met'}; clearance not included)")
if sim:
    print(f"N = 36: a simulated second in {fmt(sim)}: {1.0 / sim:.1f}× real time (goal ≥ 10×: {'met' if sim <= 0.1 else 'not met'})")
PY
