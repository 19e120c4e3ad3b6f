#!/usr/bin/env python3
"""uam_headless (src/uam_sim/README.md "Headless runs") on the emergent scenario, no ROS master:

    test_headless.py UAM_HEADLESS [--gtest_output=xml:FILE]

- the run ends with every aircraft landed or diverted, no separation violation, and the landing, diversion
  and LATE counts of `make run SCENARIO=emergent` (README.md "Results"; benchmarks/results/headless.md);
- its makespan lies within MAKESPAN_TOLERANCE_S (151 s, the shortest emergent separation: one landing slot)
  of that run's. The times differ because the ROS pipeline answers a request one scheduler batch later
  (batch_period_s = 0.05 s wall = 2.5 s simulated at time factor 50), flies a trajectory 1-5 s wall
  (50-250 s simulated) after its RTA and gets a battery assessment 0.2-2 s wall after the request, where the
  headless run does each at once; the sequence is the same, so the last landing moves by less than a slot;
- two runs with the same seed write identical aircraft CSVs;
- an unknown --set key fails with exit code 2 and a message naming the key, before any simulation.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

PKG = 'uam_sim'
# make run SCENARIO=emergent (benchmarks/results/headless.md): 10 aircraft, 7 landed, 3 diverted, makespan.
ROS_AIRCRAFT, ROS_LANDED, ROS_DIVERTED = 10, 7, 3
ROS_LATE = 0  # the aircraft that were LATE diverted: their last answer is WITHDRAWN
ROS_BELOW_RESERVE = 0
ROS_MAKESPAN_S = 2111.0
MAKESPAN_TOLERANCE_S = 151.0
BINARY = None


def start_headless(out_dir, name, *extra):
    cmd = [BINARY, '--scenario', 'emergent', '--out', out_dir, '--name', name] + list(extra)
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)


class Finished(object):
    def __init__(self, process):
        self.stdout, self.stderr = process.communicate(timeout=170)
        self.returncode = process.returncode


def run_headless(out_dir, name, *extra):
    return Finished(start_headless(out_dir, name, *extra))


class HeadlessEmergent(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix='uam_headless_test_')
        started = [start_headless(cls.tmp.name, name) for name in ('first', 'second')]  # in parallel
        cls.runs = [Finished(p) for p in started]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def summary(self, name):
        with open(os.path.join(self.tmp.name, name + '_summary.json')) as f:
            return json.load(f)

    def test_runs_succeed_and_end_with_a_json_line(self):
        for r in self.runs:
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            last = json.loads(r.stdout.strip().splitlines()[-1])
            self.assertEqual(last['aircraft'], ROS_AIRCRAFT)
            self.assertTrue(os.path.exists(last['aircraft_file']))

    def test_every_aircraft_lands_or_diverts_like_make_run(self):
        s = self.summary('first')
        self.assertEqual(s['aircraft'], ROS_AIRCRAFT)
        self.assertEqual(s['not_finished'], 0)
        self.assertEqual(s['landed'] + s['diverted'], s['aircraft'])
        self.assertEqual(s['landed'], ROS_LANDED)
        self.assertEqual(s['diverted'], ROS_DIVERTED)
        self.assertEqual(s['late'], ROS_LATE)
        self.assertEqual(s['landings_below_reserve'], ROS_BELOW_RESERVE)

    def test_separations_hold(self):
        s = self.summary('first')
        self.assertEqual(s['separation_violations'], 0, s['separation_violation_list'])
        # and with the CSV itself: consecutive landings on a pad at least the trailer's descent time apart
        with open(os.path.join(self.tmp.name, 'first_aircraft.csv')) as f:
            rows = [r for r in csv.DictReader(f) if r['landing_time_s']]
        rows.sort(key=lambda r: float(r['landing_time_s']))
        for lead, trail in zip(rows, rows[1:]):
            need = float(trail['scheduled_landing_s']) - float(trail['rta_s'])
            self.assertGreaterEqual(float(trail['landing_time_s']) - float(lead['landing_time_s']), need - 1.0)

    def test_makespan_near_make_run(self):
        s = self.summary('first')
        self.assertLess(abs(s['makespan_s'] - ROS_MAKESPAN_S), MAKESPAN_TOLERANCE_S)

    def test_same_seed_gives_identical_csv(self):
        with open(os.path.join(self.tmp.name, 'first_aircraft.csv')) as a, \
                open(os.path.join(self.tmp.name, 'second_aircraft.csv')) as b:
            first, second = a.read(), b.read()
        self.assertEqual(first, second)
        self.assertEqual(len(first.strip().splitlines()), ROS_AIRCRAFT + 1)


class HeadlessBadKey(unittest.TestCase):
    def test_unknown_keys_fail_with_exit_code_2(self):
        with tempfile.TemporaryDirectory() as tmp:
            for key in ('scheduler.no_such_key', 'traffic.no_such_key', 'no_such_key', 'sim.no_such_key',
                        'vertiport.no_such_key', 'trajectory.x'):
                r = run_headless(tmp, 'bad', '--set', key + '=1')
                self.assertEqual(r.returncode, 2, key)
                self.assertIn("unknown key '%s'" % key, r.stderr)
                self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
                self.assertFalse(os.path.exists(os.path.join(tmp, 'bad.bag')))

    def test_known_key_changes_the_run_input(self):
        with tempfile.TemporaryDirectory() as tmp:
            # emergent operations have exactly one pad: three pads is an error naming the pad count
            r = run_headless(tmp, 'pads', '--set', 'scheduler.num_pads=3')
            self.assertEqual(r.returncode, 2)
            self.assertIn('pad', r.stderr)


if __name__ == '__main__':
    BINARY = sys.argv.pop(1)
    import rosunit
    rosunit.unitrun(PKG, 'headless', '__main__', sysargs=sys.argv)
