#!/usr/bin/env bash
# Reproduces the figures of docs/observer.md ("Estimates against the truth"): runs the shipped
# curved-trajectory and six-joint experiments on the simulated arm and plots, with cdhm-plot (Qt
# Charts, offscreen), the tip's distance from the simulated arm's true tip (the observer's estimate
# and the sensors' forward kinematics) and the true and estimated tensions of two cables, into
# docs/images/. Usage: scripts/observer-figures.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/default}"
bin="$build/bin"
runs="$(mktemp -d)"
trap 'rm -rf "$runs"' EXIT
export QT_QPA_PLATFORM=offscreen
for e in curved-trajectory six-joint-sequence; do
  "$bin/cdhm" run "resources/experiments/$e.json" --out "$runs/$e" >/dev/null
done
# The tip errors from telemetry.csv's columns (design/observer.md), by name.
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; print "t_s,tip_error_sensors_mm,tip_error_observer_mm"; next }
  $c["tip_est_x_mm"] != "" && $c["tip_true_x_mm"] != "" {
    es = 0; eo = 0
    split("x y z", axes, " ")
    for (k = 1; k <= 3; ++k) {
      t = $c["tip_true_" axes[k] "_mm"]
      es += ($c["tip_" axes[k] "_mm"] - t) ^ 2
      eo += ($c["tip_est_" axes[k] "_mm"] - t) ^ 2
    }
    printf "%s,%.4f,%.4f\n", $c["t_s"], sqrt(es), sqrt(eo)
  }' "$runs/curved-trajectory/telemetry.csv" >"$runs/tip-error.csv"
rms() { grep -o "\"$1\": [0-9.]*" "$runs/curved-trajectory/summary.json" | head -1 | awk '{print $2}'; }
"$bin/cdhm-plot" "$runs/tip-error.csv" --columns tip_error_sensors_mm,tip_error_observer_mm --from-s 40 --to-s 45 \
  --title "Curved trajectory, 40-45 s: the tip's distance from the simulated arm's true tip (sensors alone: RMS $(rms sensor_tip_rms_mm) mm; observer: $(rms tip_rms_mm) mm)" \
  --ylabel "mm" --out docs/images/observer-tip-error.png
"$bin/cdhm-plot" "$runs/six-joint-sequence/telemetry.csv" --columns tension_N_1,tension_est_N_1,tension_N_14,tension_est_N_14 \
  --title "Six-joint sequence: the true (tension_N) and the estimated (tension_est_N) tension of cables 1 and 14" \
  --ylabel "N" --out docs/images/observer-tension.png
echo "observer-figures: wrote docs/images/observer-tip-error.png and docs/images/observer-tension.png"
