#!/usr/bin/env bash
# Battery benchmark: wall time of the vectorized Monte Carlo feasibility assessment (500 samples x 1800 steps
# of 1 s, one electrochemistry cell at 8 W; target 20 ms on one core), the same with the margin search, the
# electrochemistry kernel alone (one step of all cells at a time, AVX2 + FMA and SSE2), the
# one-sample-at-a-time reference, and one cell simulated at 2 A to the end of discharge. Prints a markdown
# table and writes it to benchmarks/results/battery.md.
#   benchmarks/battery_bench.sh [--repeat N]   (needs the workspace built; uses devel/ or devel_*/)
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/find_binary.sh"
bin="$(find_binary uam_vehicle_models uam_battery_bench "${BATTERY_BENCH_BIN:-}")" || exit 1
repeat=15
if [[ "${1:-}" == "--repeat" && -n "${2:-}" ]]; then repeat=$2; fi
out="$here/results/battery.md"
mkdir -p "$here/results"
table="$("$bin" --repeat "$repeat" --samples 500 --steps 1800)"
load="$(cut -d' ' -f1-3 /proc/loadavg)"
cores="$(nproc)"
{
  echo "# Battery model wall times"
  echo
  echo "\`benchmarks/battery_bench.sh\` (uam_battery_bench --repeat $repeat): median and best of $repeat runs, one thread,"
  echo "Release build; machine: $cores cores, load average $load while measuring. Wall time, and the thread's CPU"
  echo "time (leaves out the time the thread waits for a core on a shared machine). docs/battery.md describes the models."
  echo
  echo "$table"
} >"$out"
cat "$out"
