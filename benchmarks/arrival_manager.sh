#!/usr/bin/env bash
# ArrivalManager benchmark: answer latency (median / p99 of the wall time of the step that answers one
# ETA update, streamed after an initial load) and peak memory (VmHWM) for 100, 1000 and 5000 aircraft,
# expanded operations on 4 pads, ILS-TA k = 3 with the 60 s RTA hysteresis. Prints a markdown table and
# writes it to benchmarks/results/arrival_manager.md.
#   benchmarks/arrival_manager.sh        (needs the workspace built; uses devel/ or devel_*/)
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/find_binary.sh"
bin="$(find_binary uam_scheduler arrival_manager_bench "${ARRIVAL_MANAGER_BENCH_BIN:-}")" || exit 1
# Targets: an answer within two batch periods of the node (0.1 s) in the median, within 0.5 s at the 99th
# percentile; peak memory under 512 MiB.
TARGET_MEDIAN_S=0.1
TARGET_P99_S=0.5
TARGET_PEAK_MIB=512
out="$here/results/arrival_manager.md"
mkdir -p "$here/results"
runs=("100 200" "1000 200" "5000 20")
table="| aircraft | updates | initial batch [s] | answer latency median [s] | p99 [s] | max [s] | peak memory VmHWM [MiB] | LATE | meets targets |
|---:|---:|---:|---:|---:|---:|---:|---:|:--|"
for run in "${runs[@]}"; do
  read -r n u <<<"$run"
  json="$("$bin" --aircraft "$n" --updates "$u" --ops expanded --pads 4 --method ils-ta)"
  row="$(/usr/bin/python3 - "$json" "$TARGET_MEDIAN_S" "$TARGET_P99_S" "$TARGET_PEAK_MIB" <<'PY'
import json, sys
r = json.loads(sys.argv[1])
med, p99, peak = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
misses = [name for name, ok in (("median", r["latency_median_s"] <= med), ("p99", r["latency_p99_s"] <= p99),
                               ("memory", r["peak_rss_mib"] <= peak)) if not ok]
print("| %d | %d | %.3f | %.4f | %.4f | %.4f | %.0f | %d | %s |" % (
    r["aircraft"], r["updates"], r["initial_step_s"], r["latency_median_s"], r["latency_p99_s"],
    r["latency_max_s"], r["peak_rss_mib"], r["late"], "yes" if not misses else "no: " + ", ".join(misses)))
PY
)"
  table="$table
$row"
done
{
  echo "# ArrivalManager: answer latency and peak memory"
  echo
  echo "\`benchmarks/arrival_manager.sh\` ($(date -u +%Y-%m-%d), $(nproc) cores shared, Release build). Expanded"
  echo "operations, 4 pads, ILS-TA k = 3, 60 s RTA hysteresis, 600 s frozen horizon; N aircraft arrive in one"
  echo "batch with ETAs uniform over N x 60 s, then ETA updates of random aircraft stream in, one request per"
  echo "step (10 Hz of ROS time). Answer latency = wall time of the step that answers an update (every step"
  echo "reschedules every tracked aircraft). Targets: median <= ${TARGET_MEDIAN_S} s, p99 <= ${TARGET_P99_S} s,"
  echo "peak memory <= ${TARGET_PEAK_MIB} MiB."
  echo
  echo "$table"
  echo
  echo "Where the time goes: every step builds the scheduling Problem (separations per vehicle-class pair,"
  echo "memory linear in n), solves it with ILS-TA, and the RTA hysteresis solves it a second time with the"
  echo "kept slots fixed; both solves re-time the sequence in time linear in n per window. The load rostest"
  echo "(2000 aircraft at full speed, then 500 updates at 10 Hz) answers every request. The machine is shared"
  echo "with other jobs: wall times vary by up to a factor 2 between runs."
} > "$out"
cat "$out"
