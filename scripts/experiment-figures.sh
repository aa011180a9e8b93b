#!/usr/bin/env bash
# Reproduces the figures of docs/experiments.md: runs the paper's Section V experiments on the
# simulated arm with the paper's law and with the default controller, and plots them with cdhm-plot
# (Qt Charts, offscreen) into docs/images/experiments/. Usage: scripts/experiment-figures.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/default}"
bin="$build/bin"
out=docs/images/experiments
runs="$(mktemp -d)"
trap 'rm -rf "$runs"' EXIT
export QT_QPA_PLATFORM=offscreen
mkdir -p "$out"

# run NAME EXPERIMENT LAW: the experiment with controller.type = LAW (empty: the arm file's default).
run() {
  local name=$1 file=$2 law=$3 exp="$runs/$1.json"
  if [ -n "$law" ]; then
    python3 - "$file" "$law" "$exp" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
e.setdefault("controller", {})["type"] = sys.argv[2]
json.dump(e, open(sys.argv[3], "w"))
PY
  else
    cp "$file" "$exp"
  fi
  "$bin/cdhm" run "$exp" --out "$runs/$name" > /dev/null
}
plot() {  # plot RUN PNG TITLE YLABEL COLUMNS [extra cdhm-plot options]
  local name=$1 png=$2 title=$3 ylabel=$4 columns=$5
  shift 5
  "$bin/cdhm-plot" "$runs/$name/telemetry.csv" --out "$out/$png" --title "$title" --ylabel "$ylabel" \
    --columns "$columns" --size 900x420 "$@" 2> /dev/null
}

e=resources/experiments
for law in puller-follower puller-follower-ff; do
  run "alpha-$law" $e/single-joint-alpha-step.json $law
  run "beta-$law" $e/single-joint-beta-step.json $law
  run "sine-$law" $e/single-joint-trajectory.json $law
  run "six-$law" $e/six-joint-sequence.json $law
  plot "alpha-$law" "alpha-step-angle-$law.png" "α1 0→10° step, $law" "angle (°)" alpha_des_deg_1,alpha_deg_1,beta_deg_1
  plot "alpha-$law" "alpha-step-eps-$law.png" "α1 step: joint 1's cables, $law" "ε (mm)" eps_mm_1,eps_mm_13,eps_mm_25
  plot "beta-$law" "beta-step-angle-$law.png" "β1 0→10° step, $law" "angle (°)" beta_des_deg_1,beta_deg_1,alpha_deg_1
  plot "beta-$law" "beta-step-eps-$law.png" "β1 step: joint 1's cables, $law" "ε (mm)" eps_mm_1,eps_mm_13,eps_mm_25
  plot "sine-$law" "sine-angle-$law.png" "α1 sine ±10°, 8 s, $law" "angle (°)" alpha_des_deg_1,alpha_deg_1
  plot "sine-$law" "sine-eps-$law.png" "α1 sine: joint 1's cables, $law" "ε (mm)" eps_mm_1,eps_mm_13,eps_mm_25
  plot "six-$law" "six-joint-angle-$law.png" "six joints 0→10° in sequence, $law" "angle (°)" \
    alpha_deg_1,alpha_deg_2,alpha_deg_3,alpha_deg_4,alpha_deg_5,alpha_deg_6
  plot "six-$law" "six-joint-eps-$law.png" "six-joint sequence: the 18 cables of joints 1–6, $law" "ε (mm)" \
    "$(python3 -c "print(','.join('eps_mm_%d' % (j + 12 * k) for k in range(3) for j in range(1, 7)))")"
done
run six-angle-only $e/angle-only-slackness.json ""
plot six-angle-only six-joint-eps-angle-only.png "six-joint sequence: the 18 cables of joints 1–6, angle-only" "ε (mm)" \
  "$(python3 -c "print(','.join('eps_mm_%d' % (j + 12 * k) for k in range(3) for j in range(1, 7)))")"
plot six-angle-only six-joint-tension-angle-only.png "six-joint sequence, angle-only: the slack cables" "true tension (N)" \
  tension_N_25,tension_N_26,tension_N_27,tension_N_13,tension_N_14
run six-default $e/six-joint-sequence.json ""
plot six-default six-joint-tension-puller-follower-ff.png "six-joint sequence, puller-follower-ff: the same cables" "true tension (N)" \
  tension_N_25,tension_N_26,tension_N_27,tension_N_13,tension_N_14
run curve $e/curved-trajectory.json ""
plot curve curved-trajectory-tip.png "curved trajectory (Fig. 12): the tip while feeding in and backing out" "tip (mm)" \
  tip_x_mm,tip_y_mm,tip_z_mm
plot curve curved-trajectory-angles.png "curved trajectory: the planned and measured angles of joint 12" "angle (°)" \
  alpha_des_deg_12,alpha_deg_12,beta_des_deg_12,beta_deg_12
echo "figures written to $out"
