#!/usr/bin/env bash
# Scheduler benchmark: makespan and solve time of FCFS, ILS-TA (k = 2..8), ILS-MILP (k = 3)
# and the exact solver on seeded Poisson traffic, plus the landing-pad study (80 arrivals/h, N = 1..6).
# Writes benchmarks/results/scheduler_bench.md, scheduler_pads.csv and scheduler_pads.png.
#   benchmarks/scheduler_bench.sh [--quick]      (needs the workspace built; uses devel_*/ or devel/)
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/find_binary.sh"
bin="$(find_binary uam_scheduler scheduler_bench "${SCHEDULER_BENCH_BIN:-}")" || exit 1
out="$here/results"
mkdir -p "$out"
"$bin" "$out" "$@"
/usr/bin/python3 "$here/scheduler_pads_plot.py" "$out/scheduler_pads.csv" "$out/scheduler_pads.png"
echo "wrote $out/scheduler_bench.md $out/scheduler_pads.csv $out/scheduler_pads.png"
