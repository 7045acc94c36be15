#!/usr/bin/env bash
# Seed spread of the default DP-SLAM configuration (offline_mapper --pipeline dpslam, no --config)
# on the intel and aces noisy-odometry logs: one row per log and seed (ATE, far and matched poses from
# evaluate_trajectory against the reference, wall seconds from stats.json), then the median, minimum
# and maximum over the seeds per log.
#   bash bench/dpslam_seeds.sh [SEEDS...]   (default seeds: 0 1 ... 9; build first: make build)
# LOGS="intel" limits the logs; MAX_LINES=N maps only the first N lines of each CARMEN log (a quick
# check of the script; the figures then cover a prefix only). ODOMETRY=scale, drift or both maps the
# log with that systematic odometry error taken out first (bench/odometry_variant.py; a robustness
# check: the filter should do at least as well on better odometry); ODOMETRY_TERMS="SCALE DRIFT"
# takes out those values instead of the fitted ones. Run on an otherwise idle
# machine: the wall time is the whole offline_mapper process.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
datasets="${SAR_SLAM_DATASETS:-$(cd "$root/.." && pwd)/shared/datasets}"
run="$root/scripts/run"
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(0 1 2 3 4 5 6 7 8 9)
read -r -a logs <<<"${LOGS:-intel aces}"
work="${BENCH_DIR:-$(mktemp -d /tmp/sar_slam_seeds.XXXXXX)}"
mkdir -p "$work"
echo "machine: $(nproc) cores, $(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "work folder: $work${MAX_LINES:+ (first $MAX_LINES lines of each log only)}${ODOMETRY:+ (odometry without its $ODOMETRY error)}"
# Median (the mean of the two middle values for an even count), minimum and maximum of stdin's numbers.
summary() {
  /usr/bin/python3 -c '
import statistics, sys
v = [float(x) for x in sys.stdin.read().split()]
print("%.4f %.4f %.4f" % (statistics.median(v), min(v), max(v)))'
}
printf '%-6s %-6s %8s %8s %9s %8s\n' log seed ate_m far_m matched wall_s
for log in "${logs[@]}"; do
  source_log="$datasets/laser2d/radish/$log-noisy-odom.log"
  if [[ -n "${MAX_LINES:-}" ]]; then
    head -n "$MAX_LINES" "$source_log" > "$work/$log.log"
    source_log="$work/$log.log"
  fi
  if [[ -n "${ODOMETRY:-}" ]]; then
    /usr/bin/python3 "$root/bench/odometry_variant.py" "$source_log" "$datasets/laser2d/radish/$log-reference.tum" \
      "$work/$log-$ODOMETRY.log" "$ODOMETRY" ${ODOMETRY_TERMS:-}
    source_log="$work/$log-$ODOMETRY.log"
  fi
  bag="$work/$log.bag"
  "$run" carmen_to_bag "$source_log" "$bag" > /dev/null
  ates=() fars=() walls=()
  for seed in "${seeds[@]}"; do
    out="$work/$log-dpslam-$seed"
    "$run" offline_mapper --bag "$bag" --pipeline dpslam --out "$out" --seed "$seed" --no-progress > /dev/null
    result=$("$run" evaluate_trajectory "$datasets/laser2d/radish/$log-reference.tum" "$out/trajectory.tum" | tail -n 1)
    ate=$(sed -E 's/.*ate=([^ ]+).*/\1/' <<<"$result")
    far=$(sed -E 's/.*far=([^ ]+).*/\1/' <<<"$result")
    matched=$(sed -E 's/.*matched=([^ ]+).*/\1/' <<<"$result")
    wall=$(/usr/bin/python3 -c "import json,sys; print('%.1f' % json.load(open(sys.argv[1]))['wall_seconds'])" "$out/stats.json")
    printf '%-6s %-6s %8s %8s %9s %8s\n' "$log" "$seed" "$ate" "$far" "$matched" "$wall"
    ates+=("$ate") fars+=("$far") walls+=("$wall")
  done
  read -r ate_med ate_min ate_max <<<"$(summary <<<"${ates[*]}")"
  read -r far_med far_min far_max <<<"$(summary <<<"${fars[*]}")"
  read -r wall_med wall_min wall_max <<<"$(summary <<<"${walls[*]}")"
  echo "RESULT $log${ODOMETRY:+ odometry=without-$ODOMETRY} seeds=${#seeds[@]} ate median=$ate_med min=$ate_min max=$ate_max" \
       "far median=$far_med min=$far_min max=$far_max wall median=$wall_med min=$wall_min max=$wall_max"
done
