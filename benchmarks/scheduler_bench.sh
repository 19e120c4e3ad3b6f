#!/usr/bin/env bash
# Scheduler benchmark: makespan and solve time of FCFS, ILS-TA (k = 2..8), ILS-MILP (k = 3)
# and the exact solver on seeded Poisson traffic, plus the landing-pad study (80 arrivals/h, N = 1..6).
# The instances are traffic CSVs of `uam_traffic` (uam_sim's Poisson process; ETA = entry time):
# config/scenarios/emergent.yaml (seeds 1..20), config/scenarios/expanded.yaml (seed 1) and
# benchmarks/scenarios/*.yaml (seed 1), written to build/scheduler_bench_instances/ first.
# Writes benchmarks/results/scheduler_bench.md, scheduler_pads.csv, scheduler_pads.png and scheduler_studies.md (the
# dissertation's landing-pad and window-size studies on 5 seeds beside its published numbers).
#   benchmarks/scheduler_bench.sh [--quick]      (needs the workspace built; uses devel_*/ or devel/)
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(dirname "$here")"
source "$here/find_binary.sh"
bin="$(find_binary uam_scheduler scheduler_bench "${SCHEDULER_BENCH_BIN:-}")" || exit 1
traffic="$(find_binary uam_sim uam_traffic "${UAM_TRAFFIC_BIN:-}")" || exit 1
instances="${SCHEDULER_BENCH_INSTANCES:-$repo/build/scheduler_bench_instances}"
mkdir -p "$instances"
write_instance() {  # CASE SCENARIO SEED
  "$traffic" --scenario "$2" --config-dir "$repo/config" --seed "$3" --output "$instances/$1_s$3.csv" >/dev/null
}
for seed in $(seq 1 20); do write_instance emergent_10 emergent "$seed"; done
write_instance expanded_100 expanded 1
for case in emergent_100 expanded_1000 pads_80; do write_instance "$case" "$here/scenarios/$case.yaml" 1; done
studies_seeds=5  # the dissertation's studies (scheduler_studies.md) on seeds 1..5
for seed in $(seq 1 $studies_seeds); do
  write_instance pads_80 "$here/scenarios/pads_80.yaml" "$seed"
  write_instance window_8 "$here/scenarios/window_8.yaml" "$seed"
  write_instance expanded_100 expanded "$seed"
done
out="$here/results"
mkdir -p "$out"
"$bin" "$out" --instances "$instances" --studies "$studies_seeds" "$@"
/usr/bin/python3 "$here/scheduler_pads_plot.py" "$out/scheduler_pads.csv" "$out/scheduler_pads.png"
echo "wrote $out/scheduler_bench.md $out/scheduler_pads.csv $out/scheduler_pads.png $out/scheduler_studies.md"
