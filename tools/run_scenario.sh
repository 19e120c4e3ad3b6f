#!/usr/bin/env bash
# Runs one scenario end to end (called by `make run`). Usage: run_scenario.sh SCENARIO [roslaunch args...]
#   SCENARIO: emergent (default), expanded or any other config/scenarios/<SCENARIO>.yaml (launch/scenario.launch)
# Records runs/<SCENARIO>-<UTC time>.bag (runs/latest.bag points at it), analyses it with
# `rosrun uam_sim analyze_bag` and prints the summary and where the bag, CSV, JSON and plots are.
# Extra arguments go to roslaunch, e.g. use_trajopt:=false time_factor:=100 traffic_file:=runs/x_traffic.csv
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
scenario=${1:-emergent}
shift || true
export PATH=/usr/bin:$PATH
# setup.bash reads unset variables: not under `set -u`.
set +u
source "${UAM_DEVEL_DIR:-devel}/setup.bash"  # UAM_DEVEL_DIR: a private devel space
set -u
if [ ! -f "config/scenarios/${scenario}.yaml" ]; then
  echo "[run] unknown scenario '${scenario}': available: $(ls config/scenarios/*.yaml | xargs -n1 basename | sed 's/\.yaml$//' | tr '\n' ' ')" >&2
  exit 2
fi
mkdir -p runs
export ROS_HOME=${ROS_HOME:-$repo/build/ros_home}
mkdir -p "$ROS_HOME"
stamp=$(date -u +%Y%m%dT%H%M%SZ)
bag="$repo/runs/${scenario}-${stamp}.bag"
summary="$repo/runs/${scenario}-${stamp}_sim_summary.json"
# A private master on a free port, so a running roscore (or another run) is not disturbed.
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:${port}
echo "[run] scenario ${scenario}: roslaunch launch/scenario.launch scenario:=${scenario} (master port ${port}) $*"
start=$(date +%s)
echo "[run] the sim is the launch's required node: when every aircraft has landed it ends, and roslaunch"
echo "[run] prints 'REQUIRED process [uam_sim-N] has died ... finished cleanly' and stops the rest (expected)"
launch_log="${bag%.bag}_launch.log"
roslaunch -p "${port}" launch/scenario.launch scenario:="${scenario}" bag:="${bag}" summary_file:="${summary}" "$@" 2>&1 | tee "${launch_log}"
echo "[run] launch finished after $(( $(date +%s) - start )) s wall"
# rosbag record closes the bag on SIGINT from roslaunch; wait for the .active file to be renamed.
for _ in $(seq 1 60); do
  [ -f "${bag}" ] && [ ! -f "${bag}.active" ] && break
  sleep 0.5
done
if [ ! -f "${bag}" ]; then
  echo "[run] ERROR: the bag ${bag} was not written (see the roslaunch output above)" >&2
  exit 1
fi
ln -sfn "$(basename "${bag}")" runs/latest.bag
echo "[run] analysing ${bag}"
rosrun uam_sim analyze_bag "${bag}"
prefix="${bag%.bag}"
echo
echo "[run] bag:       ${bag}   (runs/latest.bag -> $(basename "${bag}"))"
echo "[run] aircraft:  ${prefix}_aircraft.csv"
echo "[run] summary:   ${prefix}_summary.json   (sim's own: ${summary})"
echo "[run] traffic:   ${prefix}_traffic.csv   (re-run: make run SCENARIO=${scenario} ... or roslaunch launch/scenario.launch scenario:=${scenario} traffic_file:=${prefix}_traffic.csv)"
echo "[run] plots:     ${prefix}_altitude_speed.png ${prefix}_landing_timeline.png ${prefix}_energy.png ${prefix}_soc.png"
echo "[run] log:       ${launch_log}"
/usr/bin/python3 - "${prefix}" <<'PY'
import json, sys
prefix = sys.argv[1]
s = json.load(open(prefix + "_summary.json"))
soc = s.get("min_soc_landing")
print("[run] battery:   %d landed below reserve, %s reached end of discharge, %d priority landings, %d diverted, "
      "lowest SoC at landing %s; SoC per aircraft %s_soc.png, %s_soc_trace.csv"
      % (s["landings_below_reserve"], s["end_of_discharge"], s["priority_landings"], s["diverted"],
         "n/a" if soc is None else "%.3f" % soc, prefix, prefix))
PY
# A node that crashed (not the sim, whose end stops the launch) makes the run a failure, although
# the sim's fallback trajectories still landed every aircraft.
crashed=$(grep -a '\] process has died \[pid' "${launch_log}" | sed 's/\x1b\[[0-9;]*m//g' || true)
if [ -n "${crashed}" ]; then
  echo "[run] ERROR: a node crashed during the run (its aircraft flew the sim's fallback):" >&2
  echo "${crashed}" >&2
  exit 1
fi
