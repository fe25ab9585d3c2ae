#!/usr/bin/env bash
# The main job. At this stage of the project: render CAM1 and CAM2 in the home pose, run one
# closed-loop trial of each probabilistic condition, and the simulation benchmarks
# (results/bench/). Later: the default study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ensure-deps.sh
cargo build --release --locked -p vfbench
mkdir -p results/renders
./target/release/vfbench render --camera cam1 --out results/renders/cam1_home.png --depth-out results/renders/cam1_home_depth.png
./target/release/vfbench render --camera cam2 --out results/renders/cam2_home.png
./target/release/vfbench trial --condition prob-multi-modal --seed 1
./target/release/vfbench trial --condition prob-visual-servoing --seed 1
./target/release/vfbench bench "$@"
