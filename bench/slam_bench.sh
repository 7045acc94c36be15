#!/usr/bin/env bash
# Accuracy, speed and memory of the mapping pipelines on the shared Radish logs, each beside the
# odometry baseline measured in the same run.
#   bash bench/slam_bench.sh [SEEDS...]          (default seeds: 1 2 3; build first: make build)
# Converts intel/aces noisy-odometry logs with carmen_to_bag, runs offline_mapper for the odometry
# and dpslam pipelines, scores each trajectory with evaluate_trajectory against the reference, and
# prints one table row per run (take the median over seeds). Run it on an otherwise idle machine:
# wall time is the whole offline_mapper process. steal_pct is the share of the machine's CPU time
# its hypervisor took during the run (/proc/stat): on a shared virtual machine wall time varies with
# it, CPU time much less.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
datasets="${SAR_SLAM_DATASETS:-$(cd "$root/.." && pwd)/shared/datasets}"
run="$root/scripts/run"
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(1 2 3)
work="${BENCH_DIR:-$(mktemp -d /tmp/sar_slam_bench.XXXXXX)}"
echo "machine: $(nproc) cores, $(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "work folder: $work"
# The hypervisor's share of all CPU time since boot, as "steal total" ticks.
steal_ticks() { awk '/^cpu /{t=0; for (i = 2; i <= NF; ++i) t += $i; print $9, t}' /proc/stat; }
printf '%-6s %-9s %-5s %8s %8s %8s %9s %8s %8s %8s %9s\n' log pipeline seed ate_m rel_m far_m matched wall_s cpu_s peak_mb steal_pct
for log in intel aces; do
  bag="$work/$log.bag"
  "$run" carmen_to_bag "$datasets/laser2d/radish/$log-noisy-odom.log" "$bag" > /dev/null
  for pipeline in odometry dpslam; do
    for seed in "${seeds[@]}"; do
      out="$work/$log-$pipeline-$seed"
      read -r steal0 total0 < <(steal_ticks)
      "$run" offline_mapper --bag "$bag" --pipeline "$pipeline" --out "$out" --seed "$seed" --no-progress > /dev/null
      read -r steal1 total1 < <(steal_ticks)
      steal=$(awk -v s="$((steal1 - steal0))" -v t="$((total1 - total0))" 'BEGIN { printf "%.0f", (t > 0 ? 100 * s / t : 0) }')
      result=$("$run" evaluate_trajectory "$datasets/laser2d/radish/$log-reference.tum" "$out/trajectory.tum" | tail -n 1)
      ate=$(sed -E 's/.*ate=([^ ]+).*/\1/' <<<"$result")
      rel=$(sed -E 's/.*rel=([^ ]+).*/\1/' <<<"$result")
      far=$(sed -E 's/.*far=([^ ]+).*/\1/' <<<"$result")
      matched=$(sed -E 's/.*matched=([^ ]+).*/\1/' <<<"$result")
      wall=$(/usr/bin/python3 -c "import json,sys; print('%.1f' % json.load(open(sys.argv[1]))['wall_seconds'])" "$out/stats.json")
      cpu=$(/usr/bin/python3 -c "import json,sys; print('%.1f' % json.load(open(sys.argv[1]))['cpu_seconds'])" "$out/stats.json")
      mem=$(/usr/bin/python3 -c "import json,sys; print('%.0f' % json.load(open(sys.argv[1]))['peak_memory_mb'])" "$out/stats.json")
      printf '%-6s %-9s %-5s %8s %8s %8s %9s %8s %8s %8s %9s\n' "$log" "$pipeline" "$seed" "$ate" "$rel" "$far" "$matched" "$wall" "$cpu" "$mem" "$steal"
    done
  done
done
