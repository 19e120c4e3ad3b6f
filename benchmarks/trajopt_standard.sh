#!/usr/bin/env bash
# Standard OCP problems on the uam_trajopt core, exact Hessian vs Ipopt L-BFGS, then the iteration and
# time budgets of warm starts, mesh refinement and the time limit (measured vs target).
# usage: benchmarks/trajopt_standard.sh [path/to/uam_ocp_benchmark] [NODES]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-}"
if [[ -z "$bin" ]]; then
  bin="$(ls -t "$repo"/devel/lib/uam_trajopt/uam_ocp_benchmark "$repo"/devel_*/lib/uam_trajopt/uam_ocp_benchmark 2>/dev/null | head -1 || true)"
fi
[[ -x "$bin" ]] || { echo "uam_ocp_benchmark not found: build first or pass its path" >&2; exit 2; }
nodes="${2:-50}"
echo "| problem | hessian | intervals | value | status | iterations | solve time [s] | RK4 error (scaled) |"
echo "|---|---|---|---|---|---|---|---|"
for p in double_integrator bryson_denham brachistochrone goddard orbit_raising hang_glider; do
  for h in exact limited-memory; do
    # a solve that is not OPTIMAL exits 1 and is still a row of the table
    { "$bin" --problem "$p" --nodes "$nodes" --hessian "$h" || true; } | tail -1 | /usr/bin/python3 -c "
import json, sys
d = json.loads(sys.stdin.read())
print('| %s | %s | %d | %s = %.9g | %s | %d | %.4f | %.2g |' % (d['problem'], d['hessian'], d['nodes'], d['value_name'],
      d['value'], d['status'], d['iterations'], d['solve_time_s'], d['scaled_reintegration_error']))"
  done
done
echo
echo "Warm starts, mesh refinement, time limit (exact Hessian):"
echo
"$bin" --warm-start-checks --hessian exact | sed '$d'
