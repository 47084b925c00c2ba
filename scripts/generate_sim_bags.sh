#!/usr/bin/env bash
# Writes the simulated datasets into DIR (default .build/bags): one rosbag and one ground-truth file per
# shipped scene/script pair, all seeded, so the same checkout always produces the same bags.
#   scripts/generate_sim_bags.sh [DIR] [SEED]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$here/.build/bags}"
seed="${2:-1}"
mkdir -p "$out"
while read -r scene script; do
  "$here/scripts/dpn" simulate --scene "$here/config/scenes/$scene.yaml" --script "$here/config/scripts/$script.yaml" \
    --out "$out/$script.bag" --ground-truth "$out/${script}_truth.json" --seed "$seed"
done <<'PAIRS'
thesis_room thesis_sweep
corridor corridor_drive
laser_blind laser_blind_approach
dynamic dynamic_crossing
PAIRS
