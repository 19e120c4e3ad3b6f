#!/usr/bin/env bash
# Cell UKF benchmark: CPU and wall time per filter step (predict at the measured current, update with the
# measured voltage and temperature, SoC mean and std from 17 sigma points) of CellStateEstimator on a 2 A
# discharge (target 50 us per step on one core), and the parts alone. Prints a markdown table and writes it
# to benchmarks/results/battery_estimator.md. docs/battery_estimation.md describes the filter.
#   benchmarks/battery_estimator.sh [--repeat N]   (needs the workspace built; uses devel/ or devel_*/)
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/find_binary.sh"
bin="$(find_binary uam_vehicle_models uam_battery_estimator_bench "${BATTERY_ESTIMATOR_BENCH_BIN:-}")" || exit 1
repeat=15
if [[ "${1:-}" == "--repeat" && -n "${2:-}" ]]; then repeat=$2; fi
out="$here/results/battery_estimator.md"
mkdir -p "$here/results"
table="$("$bin" --repeat "$repeat" --steps 3000)"
load="$(cut -d' ' -f1-3 /proc/loadavg)"
cores="$(nproc)"
{
  echo "# Cell UKF cost per step"
  echo
  echo "\`benchmarks/battery_estimator.sh\` (uam_battery_estimator_bench --repeat $repeat --steps 3000): median and best"
  echo "of $repeat runs of 3000 filter steps (2 A discharge, 10 mV / 0.05 A / 0.1 K measurement noise, filter started"
  echo "0.2 low), per step, one thread, Release build; machine: $cores cores, load average $load while measuring."
  echo "Wall time, and the thread's CPU time (leaves out the time the thread waits for a core on a shared machine)."
  echo "docs/battery_estimation.md describes the filter."
  echo
  echo "$table"
} >"$out"
cat "$out"
