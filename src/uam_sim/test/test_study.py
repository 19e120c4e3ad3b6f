#!/usr/bin/env python3
"""uam_study (src/uam_sim/README.md "Studies"), local backend:

    test_study.py UAM_HEADLESS [--gtest_output=xml:FILE]

The logic tests run uam_study against test/fake_headless.py (numbers made from the arguments, a run that kills
itself on request); one test runs a tiny study of the real uam_headless (test_short, --no-trajopt) twice.
- expansion: the grid's cartesian product in file order (last key fastest), seeds innermost, ids t0000..,
  fixed keys, flag keys, linked keys (`set`) and per-value keys (`with`);
- validation: unknown study keys, empty grid values, seeds in the grid, an unknown metric after the first
  result and a configuration uam_headless refuses exit with code 2 and a line naming the problem;
- resume: a second run runs nothing; with one result deleted only that task runs again;
- a task killed mid-run is failed, listed with its log path, not re-run without --retry-failed and re-run
  with it; a study stopped by SIGTERM leaves no result or failure of its running tasks, the re-run runs them;
- merge statistics on hand-made result files: mean and 95 % t-interval derived by hand;
- two runs of one study write identical results.csv (fake and real uam_headless).
"""
import csv
import importlib.machinery
import importlib.util
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

PKG = 'uam_sim'
HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(HERE, '..', 'scripts', 'uam_study')
FAKE = os.path.join(HERE, 'fake_headless.py')
BINARY = None


def load_module():
    loader = importlib.machinery.SourceFileLoader('uam_study', STUDY)
    spec = importlib.util.spec_from_loader('uam_study', loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


study_mod = load_module()

SMALL = """
name: small
base_scenario: test_short
grid:
  x: [1, 2]
seeds: [1, 2]
metrics: [makespan_s, late]
"""


def write(path, text):
    with open(path, 'w') as f:
        f.write(text)
    return path


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class Tmp(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix='uam_study_test_')
        self.runs = os.path.join(self.tmp, 'runs.txt')
        self.kill = os.path.join(self.tmp, 'kill.txt')

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def env(self, **extra):
        env = dict(os.environ, FAKE_HEADLESS_RUNS=self.runs, FAKE_HEADLESS_KILL=self.kill)
        env.update(extra)
        return env

    def study(self, text=SMALL, name='s.yaml'):
        return write(os.path.join(self.tmp, name), text)

    def uam_study(self, *args, headless=FAKE, env=None):
        cmd = ['/usr/bin/python3', STUDY] + list(args)
        if headless:
            cmd += ['--headless', headless]
        return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                              env=env or self.env(), timeout=300)

    def ran(self):
        if not os.path.exists(self.runs):
            return []
        with open(self.runs) as f:
            return f.read().splitlines()


class Expansion(Tmp):
    def test_cartesian_product_in_file_order_seeds_innermost(self):
        study = study_mod.load_study(self.study("""
name: order
base_scenario: test_short
grid:
  scheduler.window_k: [3, 5]
  traffic.count: [1, 2, 4]
seeds: [7, 8]
metrics: [makespan_s]
fixed:
  max_duration_s: 9000
  no_trajopt: true
"""))
        tasks = study_mod.expand(study)
        self.assertEqual(len(tasks), 12)
        self.assertEqual([t['id'] for t in tasks], ['t%04d' % i for i in range(12)])
        got = [(t['params'][0][1], t['params'][1][1], t['seed']) for t in tasks]
        want = [(k, c, s) for k in (3, 5) for c in (1, 2, 4) for s in (7, 8)]
        self.assertEqual(got, want)
        self.assertEqual(tasks[3]['args'], ['--scenario', 'test_short', '--seed', '8', '--set', 'max_duration_s=9000',
                                            '--no-trajopt', '--set', 'scheduler.window_k=3',
                                            '--set', 'traffic.count=2'])

    def test_linked_and_per_value_keys(self):
        study = study_mod.load_study(self.study("""
name: linked
base_scenario: test_short
grid:
  entry_soc:
    values: [0.5, 0.9]
    set: [traffic.initial_soc_min, traffic.initial_soc_max]
  pads:
    values: [1, 2]
    set: scheduler.num_pads
    with:
      1: {scheduler.operations: emergent}
  battery_blind: [false, true]
seeds: [1]
metrics: [makespan_s]
"""))
        tasks = study_mod.expand(study)
        self.assertEqual(len(tasks), 8)
        self.assertEqual(tasks[0]['params'], [['entry_soc', 0.5], ['pads', 1], ['battery_blind', False]])
        self.assertEqual(tasks[0]['args'][4:], ['--set', 'traffic.initial_soc_min=0.5',
                                                '--set', 'traffic.initial_soc_max=0.5',
                                                '--set', 'scheduler.num_pads=1',
                                                '--set', 'scheduler.operations=emergent'])
        self.assertEqual(tasks[3]['args'][4:], ['--set', 'traffic.initial_soc_min=0.5',
                                                '--set', 'traffic.initial_soc_max=0.5',
                                                '--set', 'scheduler.num_pads=2', '--battery-blind'])

    def test_shipped_studies_load(self):
        config = os.path.join(HERE, '..', '..', '..', 'config', 'studies')
        names = sorted(f for f in os.listdir(config) if f.endswith('.yaml'))
        self.assertIn('landing_pads.yaml', names)
        for name in names:
            study = study_mod.load_study(os.path.join(config, name))
            self.assertTrue(study_mod.expand(study), name)


class Validation(Tmp):
    def assertRefused(self, text, *needles):
        r = self.uam_study(self.study(text), '--out', os.path.join(self.tmp, 'out'))
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        for n in needles:
            self.assertIn(n, r.stderr)
        return r

    def test_unknown_top_level_key(self):
        self.assertRefused(SMALL + 'seed_list: [1]\n', "unknown key 'seed_list'")

    def test_empty_grid_values(self):
        self.assertRefused(SMALL.replace('x: [1, 2]', 'x: []'), 'grid key x', 'non-empty list')

    def test_missing_key_and_seed_in_grid(self):
        self.assertRefused(SMALL.replace('seeds: [1, 2]\n', ''), "'seeds'")
        self.assertRefused(SMALL.replace('x: [1, 2]', 'seed: [1, 2]'), "'seed'", 'seeds')

    def test_unknown_metric_after_the_first_result(self):
        r = self.assertRefused(SMALL.replace('[makespan_s, late]', '[makespan_s, no_such_metric]'),
                               "unknown metric 'no_such_metric'", 'makespan_s')
        self.assertIn('end_of_discharge', r.stderr)  # the summary file's scalars are metrics too
        self.assertLessEqual(len(self.ran()), 2)  # stopped after the first result (2 jobs)

    def test_configuration_refused_by_uam_headless(self):
        self.assertRefused(SMALL.replace('x: [1, 2]', 'bad.key: [1, 2]'), "unknown key 'bad.key'", 'refused its configuration')

    def test_refused_task_runs_once_the_study_is_corrected(self):
        out = os.path.join(self.tmp, 'out')
        bad = SMALL.replace('x: [1, 2]', 'x:\n    values: [1, 2]\n    with:\n      2: {bad.key: 1}')
        r = self.uam_study(self.study(bad), '--out', out, '--jobs', '1')
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn("unknown key 'bad.key'", r.stderr)
        self.assertEqual(sorted(self.ran()), ['x=1 seed=1', 'x=1 seed=2'])
        os.remove(self.runs)
        r = self.uam_study(self.study(), '--out', out)  # corrected: the x = 2 tasks run, x = 1 kept
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(sorted(self.ran()), ['x=2 seed=1', 'x=2 seed=2'])

    def test_unknown_base_scenario(self):
        self.assertRefused(SMALL.replace('test_short', 'no_such_scenario'), 'no_such_scenario', 'test_short')

    def test_changed_study_in_the_same_out_dir(self):
        out = os.path.join(self.tmp, 'out')
        self.assertEqual(self.uam_study(self.study(), '--out', out).returncode, 0)
        r = self.uam_study(self.study(SMALL.replace('[1, 2]\nseeds', '[1, 3]\nseeds')), '--out', out)
        self.assertEqual(r.returncode, 2)
        self.assertIn('holds results of other tasks (t0002 first)', r.stderr)


class Resume(Tmp):
    def test_second_run_skips_and_a_deleted_result_reruns_alone(self):
        out = os.path.join(self.tmp, 'out')
        r = self.uam_study(self.study(), '--out', out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(sorted(self.ran()), sorted(['x=%d seed=%d' % (x, s) for x in (1, 2) for s in (1, 2)]))
        first = open(os.path.join(out, 'results.csv')).read()
        os.remove(self.runs)
        r = self.uam_study(self.study(), '--out', out)
        self.assertEqual(r.returncode, 0)
        self.assertEqual(self.ran(), [])
        self.assertIn('resuming: 4 with a result', r.stdout)
        os.remove(os.path.join(out, 'tasks', 't0002', 'result.json'))
        r = self.uam_study(self.study(), '--out', out)
        self.assertEqual(r.returncode, 0)
        self.assertEqual(self.ran(), ['x=2 seed=1'])
        self.assertEqual(open(os.path.join(out, 'results.csv')).read(), first)

    def test_killed_task_is_reported_and_rerun_with_retry_failed(self):
        out = os.path.join(self.tmp, 'out')
        write(self.kill, 'seed=2\n')
        r = self.uam_study(self.study(), '--out', out)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        for tid in ('t0001', 't0003'):  # seed 2 of x = 1 and x = 2
            log = os.path.join(out, 'tasks', tid, 'log.txt')
            self.assertIn('FAILED %s (killed by signal 9): %s' % (tid, log), r.stdout)
            self.assertFalse(os.path.exists(os.path.join(out, 'tasks', tid, 'result.json')))
            failed = json.load(open(os.path.join(out, 'tasks', tid, 'failed.json')))
            self.assertEqual(failed['signal'], 9)
            self.assertTrue(os.path.exists(log))
        self.assertIn('--retry-failed', r.stdout)
        rows = read_csv(os.path.join(out, 'results.csv'))
        self.assertEqual([row['status'] for row in rows], ['ok', 'failed', 'ok', 'failed'])
        self.assertEqual(rows[1]['makespan_s'], '')
        # without --retry-failed nothing runs again
        os.remove(self.runs)
        r = self.uam_study(self.study(), '--out', out)
        self.assertEqual(r.returncode, 1)
        self.assertEqual(self.ran(), [])
        os.remove(self.kill)
        r = self.uam_study(self.study(), '--out', out, '--retry-failed')
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(sorted(self.ran()), ['x=1 seed=2', 'x=2 seed=2'])
        rows = read_csv(os.path.join(out, 'results.csv'))
        self.assertEqual([row['status'] for row in rows], ['ok'] * 4)
        self.assertFalse(any(os.path.exists(os.path.join(out, 'tasks', t, 'failed.json')) for t in ('t0001', 't0003')))

    def test_stopped_study_leaves_no_half_result(self):
        out = os.path.join(self.tmp, 'out')
        cmd = ['/usr/bin/python3', STUDY, self.study(), '--out', out, '--headless', FAKE, '--jobs', '2']
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                             env=self.env(FAKE_HEADLESS_SLEEP='60'))
        deadline = time.time() + 60
        while len(self.ran()) < 2 and time.time() < deadline:
            time.sleep(0.1)
        self.assertEqual(len(self.ran()), 2)
        p.send_signal(signal.SIGTERM)
        p.communicate(timeout=60)
        self.assertNotEqual(p.returncode, 0)
        tasks = os.path.join(out, 'tasks')
        for tid in os.listdir(tasks):
            self.assertEqual(sorted(f for f in os.listdir(os.path.join(tasks, tid))
                                    if f.endswith('.json') or '.tmp' in f), [], tid)
        os.remove(self.runs)
        r = self.uam_study(self.study(), '--out', out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(len(self.ran()), 4)


class Merge(Tmp):
    def hand_made(self, values):
        """tasks.json of a 2-point x 3-seed study and result files with makespan_s values[task] (None: no file)."""
        study = study_mod.load_study(self.study(SMALL.replace('[1, 2]\nmetrics', '[1, 2, 3]\nmetrics')))
        tasks = study_mod.expand(study)
        out = os.path.join(self.tmp, 'out')
        study_mod.write_tasks_file(out, study, tasks, FAKE, None, False)
        for t, v in zip(tasks, values):
            if v is None:
                continue
            os.makedirs(study_mod.task_dir(out, t), exist_ok=True)
            study_mod.write_json_atomic(study_mod.result_path(out, t), {
                'id': t['id'], 'params': t['params'], 'seed': t['seed'], 'status': 'ok', 'exit_code': 0,
                'wall_time_s': 1.0, 'summary': {'makespan_s': v, 'late': 1}})
        return out

    def test_mean_and_t_interval_by_hand(self):
        # x = 1: 10, 12, 14 -> mean 12, s = 2, half width t(0.975, 2) 2 / sqrt(3) = 4.302652730 * 1.154700538
        # x = 2: 100 and no result -> n = 1, no interval
        out = self.hand_made([10.0, 12.0, 14.0, 100.0, None, None])
        r = self.uam_study(self.study(SMALL.replace('[1, 2]\nmetrics', '[1, 2, 3]\nmetrics')), '--out', out,
                           '--collect', headless=None)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)  # two tasks have no result
        self.assertIn('no result yet: t0004', r.stdout)
        rows = read_csv(os.path.join(out, 'summary.csv'))
        self.assertEqual(len(rows), 2)
        self.assertEqual((rows[0]['x'], rows[0]['n'], rows[0]['tasks']), ('1', '3', '3'))
        self.assertAlmostEqual(float(rows[0]['makespan_s_mean']), 12.0, places=6)
        self.assertAlmostEqual(float(rows[0]['makespan_s_ci95']), 4.968275, places=5)
        self.assertAlmostEqual(float(rows[0]['makespan_s_ci95_low']), 12.0 - 4.968275, places=5)
        self.assertAlmostEqual(float(rows[0]['makespan_s_ci95_high']), 12.0 + 4.968275, places=5)
        self.assertAlmostEqual(float(rows[0]['late_ci95']), 0.0)
        self.assertEqual((rows[1]['n'], rows[1]['makespan_s_mean'], rows[1]['makespan_s_ci95']), ('1', '100.0', ''))
        md = open(os.path.join(out, 'summary.md')).read()
        self.assertIn('| 1 | 3 | 12.0 ± 4.97 | 1 ± 0 |', md)
        self.assertIn('| 2 | 1 | 100.0 | 1 |', md)
        self.assertIn('Student t', md)
        results = read_csv(os.path.join(out, 'results.csv'))
        self.assertEqual([r['status'] for r in results], ['ok'] * 4 + ['missing'] * 2)
        self.assertEqual([r['makespan_s'] for r in results], ['10.0', '12.0', '14.0', '100.0', '', ''])
        self.assertTrue(os.path.exists(os.path.join(out, 'plots', 'makespan_s_vs_x.png')))

    def test_two_seeds_and_quantiles(self):
        n, mean, half = study_mod.mean_interval([1.0, 3.0])  # s = sqrt 2, half = 12.706 sqrt(2) / sqrt(2)
        self.assertEqual((n, mean), (2, 2.0))
        self.assertAlmostEqual(half, 12.706204736, places=8)
        self.assertAlmostEqual(study_mod.t975(10), 2.228138852)
        self.assertAlmostEqual(study_mod.t975(60), 2.000297822, places=5)
        self.assertAlmostEqual(study_mod.t975(1000), 1.962339081, places=5)
        self.assertEqual(study_mod.mean_interval([5]), (1, 5.0, None))

    def test_identical_results_for_two_runs(self):
        a, b = os.path.join(self.tmp, 'a'), os.path.join(self.tmp, 'b')
        self.assertEqual(self.uam_study(self.study(), '--out', a, '--jobs', '2').returncode, 0)
        self.assertEqual(self.uam_study(self.study(), '--out', b, '--jobs', '1').returncode, 0)
        ra, rb = (open(os.path.join(d, 'results.csv')).read() for d in (a, b))
        self.assertEqual(ra, rb)
        self.assertEqual(ra.splitlines()[0], 'task,x,seed,makespan_s,late,status')
        self.assertEqual(ra.splitlines()[1:], ['t0000,1,1,1101.0,1,ok', 't0001,1,2,1102.0,0,ok',
                                               't0002,2,1,1201.0,1,ok', 't0003,2,2,1202.0,0,ok'])
        for d in (a, b):
            self.assertEqual(open(os.path.join(d, 'summary.csv')).read(),
                             open(os.path.join(a, 'summary.csv')).read())
            # each task keeps its wall time and command in result.json, its bag is removed
            rec = json.load(open(os.path.join(d, 'tasks', 't0000', 'result.json')))
            self.assertIn('wall_time_s', rec)
            self.assertEqual(rec['exit_code'], 0)
            self.assertFalse(os.path.exists(os.path.join(d, 'tasks', 't0000', 'run', 'run.bag')))


class RealHeadless(Tmp):
    def test_tiny_study_twice(self):
        if BINARY is None:
            self.fail('test_study.py UAM_HEADLESS: the uam_headless binary is required')
        text = """
name: tiny
base_scenario: test_short
grid:
  traffic.count: [1, 2]
seeds: [3]
metrics: [aircraft, landed, diverted, late, makespan_s, mean_delay_s, end_of_discharge]
fixed:
  no_trajopt: true
"""
        a, b = os.path.join(self.tmp, 'a'), os.path.join(self.tmp, 'b')
        for d in (a, b):
            r = self.uam_study(self.study(text), '--out', d, '--jobs', '2', headless=BINARY)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        ra, rb = (open(os.path.join(d, 'results.csv')).read() for d in (a, b))
        self.assertEqual(ra, rb)
        rows = read_csv(os.path.join(a, 'results.csv'))
        self.assertEqual([r['traffic.count'] for r in rows], ['1', '2'])
        for row, count in zip(rows, (1, 2)):
            self.assertEqual(row['status'], 'ok')
            self.assertEqual(int(row['aircraft']), 2 * count)  # two airways
            self.assertEqual(int(row['landed']) + int(row['diverted']), 2 * count)
            self.assertGreater(float(row['makespan_s']), 0.0)


if __name__ == '__main__':
    if len(sys.argv) > 1 and not sys.argv[1].startswith('--'):
        BINARY = sys.argv.pop(1)
    import rosunit
    rosunit.unitrun(PKG, 'study', '__main__', sysargs=sys.argv)
