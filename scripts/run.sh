#!/usr/bin/env bash
# The main job (README): train the robot for 1000 simulated seconds and test
# it on 100 unseen scenarios, with the simulator and brain nodes in one
# process over DDS (loopback only, domain $ROS_DOMAIN_ID or 77), then run the
# baselines on the same scenarios; prints the results table and writes
# results/ (results.json, episodes.csv, figures as PNG and SVG).
#
#   scripts/run.sh                       # the paper's protocol, 3 obstacles
#   scripts/run.sh -p launcher:seed:=2   # another training seed
#   scripts/run.sh -p launcher:obstacles:=5
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked -p snn-nav
exec target/release/snn-nav run --out results "$@"
