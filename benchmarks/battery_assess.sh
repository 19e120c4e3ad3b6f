#!/usr/bin/env bash
# Battery assessment benchmark: wall time of one ArrivalAssessor answer (uam_trajopt_cli --assess) cold (every
# trajectory of the grid planned) and cached (a second aircraft from the same entry point: no optimizer call,
# the Monte Carlo runs again), against the target of 0.3 s cached. Prints a markdown table and writes it to
# benchmarks/results/battery_assess.md.
#   benchmarks/battery_assess.sh [--repeat N]   (answers per case, the first cold; default 4; needs the build)
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/find_binary.sh"
bin="$(find_binary uam_trajopt uam_trajopt_cli "${TRAJOPT_CLI_BIN:-}")" || exit 1
repeat=4
if [[ "${1:-}" == "--repeat" && -n "${2:-}" ]]; then repeat=$2; fi
target=0.3
out="$here/results/battery_assess.md"
mkdir -p "$here/results"
# vehicle conop soc time_to_arrival [s] (the time the go / margin / SoC answer is for) threads
cases=(
  "ehang184 1 0.95 900 1"
  "ehang184 1 0.95 900 2"
  "ehang184 1 0.95 1500 1"
  "ehang184 3 0.95 900 1"
  "ehang184 0 0.80 900 1"
  "ehang184 1 0.30 1800 1"
  "vahana 1 0.95 1500 1"
  "vahana 1 0.95 1500 2"
)
rows=""
for c in "${cases[@]}"; do
  read -r vehicle conop soc tta threads <<<"$c"
  json="$("$bin" --vehicle "$vehicle" --conop "$conop" --time-to-arrival "$tta" --state-of-charge "$soc" --assess \
    --assess-repeat "$repeat" --assess-threads "$threads" --seed 7 2>/dev/null | tail -1 || true)"
  rows+="$(python3 - "$vehicle" "$conop" "$soc" "$tta" "$threads" "$target" "$json" <<'PY'
import json, statistics, sys
vehicle, conop, soc, tta, threads, target, line = sys.argv[1:]
d = json.loads(line)
times = d["answer_times_s"]
cold, cached = times[0], statistics.median(times[1:]) if len(times) > 1 else float("nan")
fmt = lambda v: "-" if v is None else "%.1f" % v
print("| %s | %s | %s | %s | %s | %s | %d | %d | %s | %s | %s | %.3f | %.3f | %.0f | %s |" % (
    vehicle, conop, soc, tta, threads, d["assessment_status"], len(d["grid"]), d["monte_carlo_runs"],
    fmt(d["earliest_feasible_arrival_s"]), fmt(d["latest_battery_arrival_s"]),
    "%.3f" % d["p_success"], cold, cached, 1e3 * cached / max(1, d["monte_carlo_runs"]),
    "yes" if cached <= float(target) else "no"))
PY
)"$'\n'
done
load="$(cut -d' ' -f1-3 /proc/loadavg)"
cores="$(nproc)"
{
  echo "# Battery assessment wall times"
  echo
  echo "\`benchmarks/battery_assess.sh\` (uam_trajopt_cli --assess --assess-repeat $repeat --seed 7): one ArrivalAssessor"
  echo "answer with the default parameters (60 s grid, 5 s bisection, 500 samples, 1 s Euler step) from the vehicle's"
  echo "default start, cold (first answer: plans the window, the grid and the bisection) and cached (median of the"
  echo "other $((repeat - 1)): the power profiles come from the cache, the Monte Carlo runs again). Target: <= $target s cached."
  echo "Machine: $cores cores, load average $load while measuring; Release build."
  echo
  echo "| vehicle | CONOP | SoC | time to arrival [s] | threads | status | grid points | Monte Carlo runs | earliest [s] | latest battery [s] | P_success | cold [s] | cached [s] | cached per run [ms] | cached <= $target s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  printf "%s" "$rows"
  echo
  echo "A cached answer is its Monte Carlo runs (one per grid point, one per bisection step, one with the margin"
  echo "search at the requested time), each 500 samples over the whole profile; the cached time is about runs x the"
  echo "time of one run, so it follows the speed of assessFeasibility (docs/battery.md \"Feasibility\", target 20 ms"
  echo "for 500 x 1800 steps)."
} >"$out"
cat "$out"
