#!/usr/bin/env bash
# Ipopt iterations of the planner's warm starts against their stated targets (EHang 184, 20 km,
# collective pitch), measured with uam_trajopt_cli:
#   1. warm re-solve after an RTA change (CONOP 1, 1500 s -> 1510 s) against a cold solve at 1510 s:
#      target warm < cold;
#   2. warm re-solve on a refined mesh (CONOP 2, 1500 s -> 1510 s, mesh factor 0.5, which refines)
#      against the refined solve: target warm < refined / 3;
#   3. mesh refinement carrying the multipliers (primal-dual) against primal values only (CONOP 0 at
#      1500, 1680, 1800 s, each refines): target primal-dual < primal, summed over the three.
# The gtests (test_planner.cpp) assert the behaviour of these cases (same energies, same meshes);
# iteration counts depend on the machine's floating point and Ipopt build, so they are measured here.
#   benchmarks/trajopt_warmstart.sh        (needs uam_trajopt_cli built; UAM_TRAJOPT_CLI overrides)
# Exit 0 if every target holds, 1 if one misses.
set -euo pipefail
export PATH=/usr/bin:$PATH
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/find_binary.sh"
cli="$(find_binary uam_trajopt uam_trajopt_cli "${UAM_TRAJOPT_CLI:-}")" || exit 1

# iterations and warm_resolve_iterations of one CLI run (its last stdout line is a JSON object)
measure() {
  "$cli" --vehicle ehang184 "$@" | tail -1 | /usr/bin/python3 -c "
import json, sys
d = json.loads(sys.stdin.read())
if d['status'] != 'OPTIMAL':
    sys.exit('not optimal: ' + d['message'])
w = d['warm_resolve_iterations']
print(d['iterations'], int(w) if w is not None else 0, d['mesh_refinements'])"
}

failed=0
report() {  # name measured target verdict
  printf '| %s | %s | %s | %s |\n' "$1" "$2" "$3" "$4"
  [[ "$4" == yes ]] || failed=1
}
echo "| case | measured iterations | target | meets |"
echo "|---|---|---|---|"

read -r cold _ _ <<<"$(measure --conop 1 --time-to-arrival 1510)"
read -r _ warm _ <<<"$(measure --conop 1 --time-to-arrival 1500 --warm-resolve 10)"
report "CONOP 1 warm re-solve 1500 -> 1510 s vs cold 1510 s" "warm $warm, cold $cold" "warm < cold" \
  "$([[ $warm -lt $cold ]] && echo yes || echo no)"

read -r refined warm refinements <<<"$(measure --conop 2 --time-to-arrival 1500 --mesh-factor 0.5 --warm-resolve 10)"
report "CONOP 2 warm re-solve on the refined mesh ($refinements refinements)" "warm $warm, refined $refined" \
  "warm < refined / 3" "$([[ $((3 * warm)) -lt $refined ]] && echo yes || echo no)"

primal=0 dual=0
for rta in 1500 1680 1800; do
  read -r p _ _ <<<"$(measure --conop 0 --time-to-arrival "$rta" --coarser-mesh-start primal)"
  read -r d _ _ <<<"$(measure --conop 0 --time-to-arrival "$rta" --coarser-mesh-start primal-dual)"
  primal=$((primal + p))
  dual=$((dual + d))
done
report "CONOP 0 refinement, 1500/1680/1800 s summed" "primal-dual $dual, primal $primal" "primal-dual < primal" \
  "$([[ $dual -lt $primal ]] && echo yes || echo no)"
exit "$failed"
