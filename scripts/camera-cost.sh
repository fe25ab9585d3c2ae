#!/usr/bin/env bash
# The detection cost per camera frame against the sensor's noise and blur: one 2 s trial of
# prob-visual-servoing (the default study's settings otherwise) per setting, on one thread, with
# the stages' own costs from its record. Prints a Markdown table (results/bench/camera_cost.md
# holds its output and the machine). Usage: bash scripts/camera-cost.sh [VFBENCH_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/vfbench}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| noise σ (grey levels) | blur σ (px) | render per frame (ms) | detection per frame (ms) |"
echo "|---:|---:|---:|---:|"
for setting in "0 1.2" "2 1.2" "16 1.2" "32 1.2" "32 0" "2 20" "32 20"; do
  set -- $setting
  python3 - "$1" "$2" "$work/c.json" <<'PY'
import json, sys
c = json.load(open("results/study/study.json"))["config"]
c.update(participants=1, trials_per_condition=1, conditions=["prob-visual-servoing"], floor=[])
c["trial"]["time_limit_s"] = 2.0
c["trial"]["camera"] = {"noise_sigma": float(sys.argv[1]), "blur_sigma_px": float(sys.argv[2])}
json.dump(c, open(sys.argv[3], "w"))
PY
  rm -rf "$work/s"
  "$bin" study --config "$work/c.json" --out "$work/s" --threads 1 --no-figures >/dev/null 2>&1
  python3 - "$1" "$2" "$work/s/trials.jsonl" <<'PY'
import json, sys
costs = json.loads(open(sys.argv[3]).readline())["costs"]
print(f"| {sys.argv[1]} | {sys.argv[2]} | {costs['render']['mean_us'] / 1e3:.1f} | {costs['detection']['mean_us'] / 1e3:.1f} |")
PY
done
