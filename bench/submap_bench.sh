#!/usr/bin/env bash
# Sub-maps and loop closure of the dpslam pipeline on the shared logs.
#   bash bench/submap_bench.sh [SEED]          (default seed 1; build first: make build)
# intel: offline_mapper --pipeline dpslam, then evaluate_submaps against intel-reference.tum
# (consecutive sub-map start poses within 0.05 m and 1 deg) and bench/submap_support.py (the same
# pairs against a match of their two start scans alone: whose relative pose the scans support). malaga and loop5: loop_check (the last
# 20 scans' endpoints at the final estimate against the first half's map). Prints each tool's
# RESULT line with the log's name and the wall seconds of the mapping.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
datasets="${SAR_SLAM_DATASETS:-$(cd "$root/.." && pwd)/shared/datasets}"
run="$root/scripts/run"
seed="${1:-1}"
work="${BENCH_DIR:-$(mktemp -d /tmp/sar_slam_submap_bench.XXXXXX)}"
echo "machine: $(nproc) cores, $(uname -m); seed $seed; work folder: $work"
wall() { /usr/bin/python3 -c "import json,sys; print('%.1f' % json.load(open(sys.argv[1]))['wall_seconds'])" "$1"; }

"$run" carmen_to_bag "$datasets/laser2d/radish/intel-noisy-odom.log" "$work/intel.bag" > /dev/null
"$run" offline_mapper --bag "$work/intel.bag" --pipeline dpslam --seed "$seed" --out "$work/intel" --no-progress > /dev/null
echo "intel ($(wall "$work/intel/stats.json") s wall): $("$run" evaluate_submaps \
  "$datasets/laser2d/radish/intel-reference.tum" "$work/intel/submaps.json" | tail -n 1)"
echo "intel support: $(/usr/bin/python3 "$root/bench/submap_support.py" "$datasets/laser2d/radish/intel-noisy-odom.log" \
  "$datasets/laser2d/radish/intel-reference.tum" "$work/intel" | tail -n 1)"
echo "intel ATE: $("$run" evaluate_trajectory "$datasets/laser2d/radish/intel-reference.tum" "$work/intel/trajectory.tum" | tail -n 1)"

"$run" carmen_to_bag "$datasets/laser2d/radish/malaga-campus-loop-raw.log" "$work/malaga.bag" > /dev/null
# Every hit up to the log's 81.9 m cap, as BENCHMARKS.md's figure was measured (the tool's default is 15 m).
result=$("$run" loop_check --bag "$work/malaga.bag" --seed "$seed" --max-range 0 --out "$work/malaga" | tail -n 1)
echo "malaga ($(wall "$work/malaga/stats.json") s wall): $result"

"$run" dataset_to_bag --format dpslam "$datasets/laser2d/dpslam/loop5.log" "$work/loop5.bag" > /dev/null
result=$("$run" loop_check --bag "$work/loop5.bag" --seed "$seed" --out "$work/loop5" | tail -n 1)
echo "loop5 ($(wall "$work/loop5/stats.json") s wall): $result"
