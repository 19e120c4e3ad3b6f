#!/usr/bin/env python3
"""A stand-in for uam_headless in test_study.py: the same arguments, output files and last JSON line, with
numbers made from the arguments (makespan_s = 1000 + 100 x + seed for --set x=X, 0 without it).

Environment:
  FAKE_HEADLESS_RUNS   append one line per run: the --set arguments and the seed (which tasks ran)
  FAKE_HEADLESS_KILL   a file; while it exists and holds KEY=VALUE (KEY a --set key or `seed`), the run with that
                       value SIGKILLs itself (a run killed mid-way)
  FAKE_HEADLESS_SLEEP  seconds to sleep before writing the summary
A --set key that starts with `bad.` is refused like uam_headless does: one line on stderr, exit code 2.
"""
import argparse
import json
import os
import signal
import sys
import time


def main():
    p = argparse.ArgumentParser()
    p.add_argument('--scenario', required=True)
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--set', action='append', default=[])
    p.add_argument('--out', default='runs')
    p.add_argument('--name', default='fake')
    p.add_argument('--config-dir')
    p.add_argument('--threads')
    p.add_argument('--no-trajopt', action='store_true')
    p.add_argument('--battery-blind', action='store_true')
    a = p.parse_args()
    sets = dict(s.split('=', 1) for s in a.set)
    for k in sets:
        if k.startswith('bad.'):
            print("uam_headless: error: unknown key '%s' (scenario keys: ...)" % k, file=sys.stderr)
            return 2
    values = dict(sets, seed=str(a.seed))
    if os.environ.get('FAKE_HEADLESS_RUNS'):
        with open(os.environ['FAKE_HEADLESS_RUNS'], 'a') as f:
            f.write(' '.join(a.set + ['seed=%d' % a.seed]) + '\n')
    print('[headless] scenario %s, seed %d' % (a.scenario, a.seed), flush=True)
    kill = os.environ.get('FAKE_HEADLESS_KILL')
    if kill and os.path.exists(kill):
        with open(kill) as f:
            key, _, value = f.read().strip().partition('=')
        if values.get(key) == value:
            os.kill(os.getpid(), signal.SIGKILL)
    if os.environ.get('FAKE_HEADLESS_SLEEP'):
        time.sleep(float(os.environ['FAKE_HEADLESS_SLEEP']))
    x = float(sets.get('x', 0))
    os.makedirs(a.out, exist_ok=True)
    prefix = os.path.abspath(os.path.join(a.out, a.name))
    summary = {'aircraft': 10, 'landed': 9, 'diverted': 1, 'late': a.seed % 2, 'makespan_s': 1000.0 + 100.0 * x + a.seed,
               'mean_delay_s': 10.0 * x, 'end_of_discharge': 0, 'landings_below_reserve': 0,
               'no_trajopt': a.no_trajopt, 'late_ids': ['A', 'B']}
    with open(prefix + '_summary.json', 'w') as f:
        json.dump(summary, f)
    with open(prefix + '.bag', 'w') as f:
        f.write('not a bag\n')
    line = {k: summary[k] for k in ('aircraft', 'landed', 'diverted', 'late', 'makespan_s', 'mean_delay_s')}
    line.update(scenario=a.scenario, seed=a.seed, wall_time_s=time.time() % 1.0,
                summary_file=prefix + '_summary.json', aircraft_file=prefix + '_aircraft.csv')
    print(json.dumps(line))
    return 0


if __name__ == '__main__':
    sys.exit(main())
