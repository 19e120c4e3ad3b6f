#!/usr/bin/env bash
# Headless runs (rosrun uam_sim uam_headless, src/uam_sim/README.md "Headless runs") of emergent and expanded:
# wall time and outcome of each, next to `make run SCENARIO=<name>` measured once on the same machine
# (the ROS_* numbers below; the ROS expanded run takes about 5 min, so it is not repeated here).
# Writes benchmarks/results/headless.md.
# usage: benchmarks/headless.sh            (about 2-4 min wall on 2 shared cores; needs a built workspace)
#        UAM_HEADLESS=/path/to/uam_headless benchmarks/headless.sh
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
source benchmarks/find_binary.sh
bin="$(find_binary uam_sim uam_headless "${UAM_HEADLESS:-}")"
results="$repo/benchmarks/results/headless.md"
# make run SCENARIO=emergent / expanded, 2026-12-17 on this machine (wall = "[run] launch finished after N s
# wall" + analyze_bag), with the outcome its _summary.json gives: wall_s aircraft landed diverted late violations makespan_s
ROS_EMERGENT="${ROS_EMERGENT:-60 10 7 3 3 0 2111}"
ROS_EXPANDED="${ROS_EXPANDED:-300 100 85 15 15 0 4795}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for scenario in emergent expanded; do
  start=$(date +%s.%N)
  "$bin" --scenario "$scenario" --out "$out" --name "$scenario" > "$out/$scenario.log" 2>&1 ||
    { tail -20 "$out/$scenario.log" >&2; exit 1; }
  end=$(date +%s.%N)
  echo "$end - $start" | bc > "$out/$scenario.wall"
  echo "[headless] $scenario: $(cat "$out/$scenario.wall") s wall: $(tail -1 "$out/$scenario.log")" >&2
done
/usr/bin/python3 - "$results" "$out" "$ROS_EMERGENT" "$ROS_EXPANDED" <<'PY'
import json, sys
results, out, ros_emergent, ros_expanded = sys.argv[1:]
keys = ['wall_s', 'aircraft', 'landed', 'diverted', 'late', 'separation_violations', 'makespan_s']
ros = {'emergent': dict(zip(keys, map(float, ros_emergent.split()))),
       'expanded': dict(zip(keys, map(float, ros_expanded.split())))}
lines = ['# Headless runs against the ROS pipeline', '',
         '`benchmarks/headless.sh`: `rosrun uam_sim uam_headless --scenario NAME` (one process, no roscore, simulated',
         'time driven by the events; trajectories flown at once) against `make run SCENARIO=NAME` (roscore, sim +',
         'scheduler + trajectory optimizer nodes paced by /clock, rosbag, analyze_bag), each measured on the same',
         'shared 2-core machine. Wall times include analyze_bag (without plots for the headless run).', '',
         '| scenario | run | wall [s] | aircraft | landed | diverted | LATE | separation violations | makespan [s] | on optimized trajectory |',
         '|---|---|---|---|---|---|---|---|---|---|']
ratio = {}
for name in ('emergent', 'expanded'):
    wall = float(open('%s/%s.wall' % (out, name)).read())
    s = json.load(open('%s/%s_summary.json' % (out, name)))
    r = ros[name]
    lines.append('| `%s` | `make run` (measured once) | %.0f | %d | %d | %d | %d | %d | %.0f | |' % (
        name, r['wall_s'], r['aircraft'], r['landed'], r['diverted'], r['late'], r['separation_violations'],
        r['makespan_s']))
    lines.append('| `%s` | headless | %.1f | %d | %d | %d | %d | %d | %.0f | %d of %d |' % (
        name, wall, s['aircraft'], s['landed'], s['diverted'], s['late'], s['separation_violations'],
        s['makespan_s'], s['landed_on_optimized_trajectory'], s['landed']))
    ratio[name] = wall / r['wall_s']
lines += ['', 'Headless wall time / ROS wall time: emergent %.2f, expanded %.2f (target for expanded: <= 0.33).'
          % (ratio['emergent'], ratio['expanded']), '']
open(results, 'w').write('\n'.join(lines))
print('\n'.join(lines))
PY
echo "[headless] wrote $results" >&2
