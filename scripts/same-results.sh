#!/usr/bin/env bash
# Behaviour unchanged, byte for byte (issue 14): runs every experiment of resources/experiments with
# `cdhm run` on the simulated arm (lockstep: the same bytes on every run) and compares telemetry.csv
# and summary.json with those of an earlier build. summary.json's wall_time_s and observer.cost_us
# are the only fields that depend on the machine, program_version the only one that depends on the
# build; they are blanked on both sides before comparing. A restructuring records
# the figures before it starts and checks them after every step:
#   scripts/same-results.sh record DIR    run them all with build/default and keep the files in DIR
#   scripts/same-results.sh check DIR     run them again and compare with DIR; exit 1 on a difference
# Options after DIR go to every `cdhm run` (e.g. --arm FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
dir="${2:-}"
if [ "$mode" != record ] && [ "$mode" != check ] || [ -z "$dir" ]; then
  echo "usage: scripts/same-results.sh record|check DIR [cdhm run options...]" >&2
  exit 2
fi
shift 2
cdhm=build/default/bin/cdhm
[ -x "$cdhm" ] || { echo "same-results: $cdhm is not built (scripts/setup.sh default)" >&2; exit 2; }
if [ "$mode" = check ] && [ ! -d "$dir" ]; then
  echo "same-results: $dir does not exist: record it first, with the build before the change" >&2
  exit 2
fi

# summary.json without its wall-clock fields (wall_time_s, the observer's cost_us) and the build's
# version (program_version: the commit, -dirty), keys and layout as written.
normalise() { sed -E -e 's/("wall_time_s": )[-0-9.eE+]+/\1"(wall time)"/' -e 's/("program_version": )"[^"]*"/\1"(build)"/' -e '/"cost_us": \{/,/\}/ s/(": )[-0-9.eE+]+/\1"(wall time)"/' "$1"; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
differ=0
count=0
for experiment in resources/experiments/*.json; do
  name=$(basename "$experiment" .json)
  out="$work/$name"
  if ! "$cdhm" run "$experiment" --out "$out" "$@" >"$work/$name.log" 2>&1; then
    echo "same-results: $name: cdhm run failed:" >&2
    cat "$work/$name.log" >&2
    exit 1
  fi
  count=$((count + 1))
  if [ "$mode" = record ]; then
    mkdir -p "$dir/$name"
    cp "$out/telemetry.csv" "$dir/$name/telemetry.csv"
    normalise "$out/summary.json" >"$dir/$name/summary.json"
    echo "same-results: $name recorded ($(wc -l <"$out/telemetry.csv") telemetry lines)"
    continue
  fi
  before=$differ
  for file in telemetry.csv summary.json; do
    if [ "$file" = summary.json ]; then normalise "$out/$file" >"$work/$name.$file"; else cp "$out/$file" "$work/$name.$file"; fi
    if ! cmp -s "$dir/$name/$file" "$work/$name.$file"; then
      echo "same-results: $name/$file DIFFERS from $dir/$name/$file; first differences:"
      diff "$dir/$name/$file" "$work/$name.$file" | head -8 || true
      differ=$((differ + 1))
    fi
  done
  [ "$differ" -eq "$before" ] && echo "same-results: $name identical"
done
if [ "$mode" = record ]; then
  echo "same-results: $count experiments recorded in $dir"
elif [ "$differ" -eq 0 ]; then
  echo "same-results: all $count experiments identical to $dir (telemetry.csv, summary.json less wall_time_s)"
else
  echo "same-results: $differ files differ"
  exit 1
fi
