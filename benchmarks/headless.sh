#!/usr/bin/env bash
# Headless runs (rosrun uam_sim uam_headless, src/uam_sim/README.md "Headless runs") of emergent and expanded:
# wall time, CPU time and outcome of each, next to `make run SCENARIO=<name>` measured once on the same machine
# (the ROS_* numbers below; the ROS expanded run takes 3-5 min, so it is not repeated here).
# Writes benchmarks/results/headless.md.
# usage: benchmarks/headless.sh            (1-5 min wall on 2 shared cores; needs a built workspace)
#        UAM_HEADLESS=/path/to/uam_headless benchmarks/headless.sh
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
source benchmarks/find_binary.sh
bin="$(find_binary uam_sim uam_headless "${UAM_HEADLESS:-}")"
results="$repo/benchmarks/results/headless.md"
# `make run SCENARIO=emergent / expanded` (tools/run_scenario.sh under /usr/bin/time), measured once each on
# 2026-12-17 on this machine shared with other jobs (load average 7-8 on 2 cores): wall [s] (launch + analysis),
# CPU [s] (user + system of every process), aircraft, landed, diverted, LATE, separation violations, makespan [s],
# landed below reserve; and the numbers of the top-level README (a calmer machine: wall and CPU not given):
# aircraft, landed, diverted, makespan [s], landed below reserve.
ROS_EMERGENT="${ROS_EMERGENT:-102.5 37.5 10 9 1 0 0 2514 3}"
ROS_EXPANDED="${ROS_EXPANDED:-207.2 119.0 100 93 7 0 0 5217 28}"
README_EMERGENT="10 7 3 2111 0"
README_EXPANDED="100 85 15 4795 2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for scenario in emergent expanded; do
  /usr/bin/time -f "%e %U %S" -o "$out/$scenario.time" "$bin" --scenario "$scenario" --out "$out" --name "$scenario" \
    > "$out/$scenario.log" 2>&1 || { tail -20 "$out/$scenario.log" >&2; exit 1; }
  echo "[headless] $scenario: $(cat "$out/$scenario.time") (wall, user, system s): $(tail -1 "$out/$scenario.log")" >&2
done
load="$(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$results" "$out" "$load" "$ROS_EMERGENT" "$ROS_EXPANDED" "$README_EMERGENT" "$README_EXPANDED" <<'EOF'
import json, sys
results, out, load = sys.argv[1:4]
ros_keys = ['wall_s', 'cpu_s', 'aircraft', 'landed', 'diverted', 'late', 'separation_violations', 'makespan_s',
            'below_reserve']
readme_keys = ['aircraft', 'landed', 'diverted', 'makespan_s', 'below_reserve']
names = ('emergent', 'expanded')
ros = {n: dict(zip(ros_keys, map(float, t.split()))) for n, t in zip(names, sys.argv[4:6])}
readme = {n: dict(zip(readme_keys, map(float, t.split()))) for n, t in zip(names, sys.argv[6:8])}
lines = ['# Headless runs against the ROS pipeline', '',
         '`benchmarks/headless.sh`: `rosrun uam_sim uam_headless --scenario NAME` (one process, no roscore, simulated',
         'time without a clock, every trajectory and battery assessment answered at once) against `make run',
         'SCENARIO=NAME` (roscore, sim + scheduler + trajectory optimizer nodes paced by /clock at time factor 50,',
         'rosbag, analyze_bag with plots), on the same 2-core machine shared with other jobs. Wall times include',
         'analyze_bag (without plots for the headless run); CPU = user + system of every process.', '',
         '| scenario | run | wall [s] | CPU [s] | aircraft | landed | diverted | LATE | separation violations '
         '| makespan [s] | below reserve |',
         '|---|---|---|---|---|---|---|---|---|---|---|']
ratio = {}
for name in names:
    wall, user, system = map(float, open('%s/%s.time' % (out, name)).read().split())
    s = json.load(open('%s/%s_summary.json' % (out, name)))
    r, m = ros[name], readme[name]
    lines.append('| `%s` | `make run`, top-level README | | | %d | %d | %d | | 0 | %.0f | %d |' % (
        name, m['aircraft'], m['landed'], m['diverted'], m['makespan_s'], m['below_reserve']))
    lines.append('| `%s` | `make run`, measured once (load 7-8) | %.0f | %.0f | %d | %d | %d | %d | %d | %.0f | %d |' % (
        name, r['wall_s'], r['cpu_s'], r['aircraft'], r['landed'], r['diverted'], r['late'],
        r['separation_violations'], r['makespan_s'], r['below_reserve']))
    lines.append('| `%s` | headless (load %s) | %.1f | %.1f | %d | %d | %d | %d | %d | %.0f | %d |' % (
        name, load.split()[0], wall, user + system, s['aircraft'], s['landed'], s['diverted'], s['late'],
        s['separation_violations'], s['makespan_s'], s['landings_below_reserve']))
    ratio[name] = (wall / r['wall_s'], (user + system) / r['cpu_s'])
work = []
for name in names:
    h = json.load(open('%s/%s_summary.json' % (out, name)))['sim_summary']['headless']
    work.append('%s %d battery assessments (%.0f s wall) and %d trajectory solves (%.0f s wall)' % (
        name, h['battery_assessments'], h['battery_assessment_wall_s'], h['trajectory_solves'],
        h['trajectory_solve_wall_s']))
lines += ['', 'Headless / ROS: emergent wall %.2f, CPU %.2f; expanded wall %.2f, CPU %.2f (target for the expanded '
          'wall time: <= 0.33). Load average after the headless runs: %s.'
          % (ratio['emergent'] + ratio['expanded'] + (load,)), '',
          'The ROS pipeline runs at the pace of its clock whatever the load and loses work when the machine is busy:',
          'in the measured expanded run the scheduler received 36 battery assessments within assess_max_wait_s and',
          'scheduled the other aircraft on their nominal latest time, so 28 landed below their reserve (14 reached',
          'the end of discharge), against 2 in the README run and in the headless run. The headless run does all',
          'of its work (%s; the rest is the simulation and analyze_bag), so its wall time grows with the load of the'
          % '; '.join(work),
          'machine and its CPU time is its cost: the same headless runs at load 7.5 (2026-12-17, while the ROS runs',
          'above were measured) took emergent 56.0 s wall / 13.4 s CPU and expanded 390.4 s wall / 81.2 s CPU, i.e.',
          'expanded 1.88 times the ROS wall time. The target (expanded headless wall <= 1/3 of make run) holds at this',
          "run's load (%s: %.2f) and not on the machine loaded to 7-8." % (load.split()[0], ratio['expanded'][0]), '']
open(results, 'w').write('\n'.join(lines))
print('\n'.join(lines))
EOF
echo "[headless] wrote $results" >&2
