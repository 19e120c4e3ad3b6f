#!/usr/bin/env python3
"""analyze_bag's answers to files it cannot analyse, run by rostest with analyze_bag_errors.test.

Each error case runs the script as a user would and asserts exit code 2, nothing on stdout and exactly
one line on stderr that names the file (and, for an unindexed bag, the `rosbag reindex FILE` command).
AnalyzeBagBattery analyses a small hand-written bag and checks the battery columns, counts and the SoC
trace against the numbers written into it. AnalyzeBagEstimation does the same for the onboard SoC estimate
against the sim's true SoC (sensor_msgs/BatteryState on /uam/sim/battery_truth), and checks that a bag
without the true SoC gives neither the estimation block nor its files. AnalyzeBagWind checks the arrival
error and energy columns and the route-over-wind plot of a bag with wind markers and a trajectory.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy
import rosbag
import rospy
import rostest
from sensor_msgs.msg import BatteryState
from std_msgs.msg import String
from geometry_msgs.msg import Point
from uam_msgs.msg import EtaRequest, RtaAssignment, Trajectory4D, Trajectory4DPoint, VehicleState

import genmsg
import genmsg.msg_loader
import genpy.dynamic

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pipeline_checks import load_analysis  # noqa: E402

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'scripts', 'analyze_bag')


def run(path):
    p = subprocess.run([sys.executable, SCRIPT, path, '--no-plots'], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=60)
    return p.returncode, p.stdout.decode('utf-8', 'replace'), p.stderr.decode('utf-8', 'replace')


class AnalyzeBagErrors(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='analyze_bag_test_')

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def assert_one_line_error(self, path, *needles):
        code, out, err = run(path)
        self.assertEqual(code, 2, err)
        self.assertEqual(out, '')
        self.assertEqual(err.count('\n'), 1, err)
        self.assertTrue(err.startswith('analyze_bag: error: '), err)
        self.assertNotIn('Traceback', err)
        for needle in (path,) + needles:
            self.assertIn(needle, err)

    def test_non_utf8_file_is_not_a_bag(self):
        path = os.path.join(self.dir, 'binary.bag')
        with open(path, 'wb') as f:
            f.write(b'\xff\xfe\x00\x80 not a bag \xc3\x28')
        self.assert_one_line_error(path, 'is not a ROS bag')

    def test_text_file_is_not_a_bag(self):
        path = os.path.join(self.dir, 'notes.bag')
        with open(path, 'w') as f:
            f.write('id,class\n')
        self.assert_one_line_error(path, 'is not a ROS bag')

    def test_directory_and_missing_file(self):
        self.assert_one_line_error(self.dir, 'is a directory')
        self.assert_one_line_error(os.path.join(self.dir, 'missing.bag'), 'no such bag')

    def test_unindexed_bag_says_to_reindex(self):
        # A copy taken while the recorder still has the bag open has no index, like a killed rosbag record.
        open_path = os.path.join(self.dir, 'recording.bag')
        path = os.path.join(self.dir, 'unindexed.bag')
        bag = rosbag.Bag(open_path, 'w')
        bag.write('/uam/sim_summary', String(data='{}'))
        bag.flush()
        shutil.copy(open_path, path)
        bag.close()
        self.assert_one_line_error(path, 'not indexed', 'run `rosbag reindex %s`' % path)


def state(aircraft_id, vehicle_type, t, soc, voltage, phase=VehicleState.PHASE_CRUISE, soc_std=0.0):
    m = VehicleState()
    m.header.stamp = rospy.Time.from_sec(t)
    m.aircraft_id = aircraft_id
    m.vehicle_type = vehicle_type
    m.phase = phase
    m.state_of_charge = soc
    m.state_of_charge_std = soc_std
    m.battery_voltage = voltage
    return m


def battery_state(aircraft_id, t, percentage, voltage):
    m = BatteryState()
    m.header.stamp = rospy.Time.from_sec(t)
    m.header.frame_id = m.serial_number = aircraft_id
    m.location = 'ehang184'
    m.voltage, m.current, m.temperature = voltage, -120.0, 30.0
    m.percentage = percentage
    m.charge = float('nan')
    m.capacity = m.design_capacity = 100.0
    m.cell_voltage = [voltage / 4.0] * 4
    return m


NAN = float('nan')
# Onboard estimates (t [s], soc_est, soc_std) per aircraft; the first three of A carry no estimate
# (std 0, NaN estimate, NaN std) and give no row.
ESTIMATES = {'A': [(1108.0, 0.79, 0.0), (1112.0, NAN, 0.01), (1114.0, 0.78, NAN),
                   (1095.0, 0.81, 0.02), (1105.0, 0.80, 0.01), (1117.5, 0.70, 0.02), (1125.0, 0.75, 0.005),
                   (1130.0, 0.745, 0.004), (1140.0, 0.73, 0.01)],
             'B': [(1150.0, 0.83, 0.01), (1180.0, 0.74, 0.02), (1190.0, 0.735, 0.03)]}
# True SoC samples (t [s], percentage); B's NaN sample is skipped.
TRUTH = {'A': [(1100.0, 0.80), (1110.0, 0.78), (1120.0, 0.75), (1130.0, 0.74)],
         'B': [(1100.0, 0.90), (1150.0, NAN), (1200.0, 0.70)]}
LANDINGS = {'A': (1130.0, 0.74), 'B': (1200.0, 0.70)}  # landing time [s], true SoC


def f32(x):
    """x as BatteryState.percentage (float32) holds it."""
    return float(numpy.float32(x))


def lerp(t, t1, v1, t2, v2):
    """The true SoC at t between the samples (t1, v1), (t2, v2) of TRUTH as the bag holds them."""
    return f32(v1) + (f32(v2) - f32(v1)) * (t - t1) / (t2 - t1)


# The rows of <stem>_soc_estimate.csv: (t_s after the start, id, true SoC by hand, estimate, std); aircraft
# in row order, then time; NaN true SoC outside the truth's time range.
EXPECTED_ROWS = [(95.0, 'A', NAN, 0.81, 0.02), (105.0, 'A', lerp(1105.0, 1100.0, 0.80, 1110.0, 0.78), 0.80, 0.01),
                 (117.5, 'A', lerp(1117.5, 1110.0, 0.78, 1120.0, 0.75), 0.70, 0.02),
                 (125.0, 'A', lerp(1125.0, 1120.0, 0.75, 1130.0, 0.74), 0.75, 0.005),
                 (130.0, 'A', f32(0.74), 0.745, 0.004), (140.0, 'A', NAN, 0.73, 0.01),
                 (150.0, 'B', lerp(1150.0, 1100.0, 0.90, 1200.0, 0.70), 0.83, 0.01),
                 (180.0, 'B', lerp(1180.0, 1100.0, 0.90, 1200.0, 0.70), 0.74, 0.02),
                 (190.0, 'B', lerp(1190.0, 1100.0, 0.90, 1200.0, 0.70), 0.735, 0.03)]


def write_estimation_bag(path, with_truth):
    """Two ehang184 aircraft from t0 = 1000 s with the states of ESTIMATES. with_truth: also the true SoC
    (TRUTH) and 3 + 2 telemetry messages; without it, a bag of a sim without an onboard filter (std 0)."""
    with rosbag.Bag(path, 'w') as bag:
        for k, aid in enumerate(('A', 'B')):
            eta = EtaRequest()
            eta.header.stamp = rospy.Time.from_sec(1000.0 + k)
            eta.aircraft_id, eta.vehicle_type = aid, 'ehang184'
            eta.action = EtaRequest.ACTION_UPDATE
            eta.eta = rospy.Time.from_sec(LANDINGS[aid][0] - 60.0)
            eta.state = state(aid, 'ehang184', 1000.0 + k, 0.9, 700.0)
            bag.write('/uam/eta_requests', eta, eta.header.stamp)
            for t, est, std in ESTIMATES[aid]:
                m = state(aid, 'ehang184', t, est, 700.0, soc_std=std if with_truth else 0.0)
                bag.write('/uam/vehicle_states', m, m.header.stamp)
            t_land, soc = LANDINGS[aid]
            m = state(aid, 'ehang184', t_land, soc, 690.0, VehicleState.PHASE_LANDED)
            bag.write('/uam/landings', m, m.header.stamp)
            if with_truth:
                for t, pct in TRUTH[aid]:
                    m = battery_state(aid, t, pct, 700.0)
                    bag.write('/uam/sim/battery_truth', m, m.header.stamp)
                for j in range(3 - k):
                    m = battery_state(aid, 1100.0 + 10.0 * j, 0.8, 701.0)
                    bag.write('/uam/battery_states', m, m.header.stamp)
        summary = {'start_time': 1000.0, 'battery_reserve_soc': {'ehang184': 0.2}}
        bag.write('/uam/sim_summary', String(data=json.dumps(summary)), rospy.Time.from_sec(1300.0))


class AnalyzeBagBattery(unittest.TestCase):
    """Three aircraft from t0 = 1000 s: A (ehang184, pack, reserve 0.2) lands at SoC 0.15 with priority,
    B (ehang184) lands at 0.6, C (vahana without a pack: NaN voltage, no reserve) lands at 0.5."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='analyze_bag_battery_')
        self.bag = os.path.join(self.dir, 'run.bag')
        landings = {'A': ('ehang184', 1400.0, 0.15, 640.0, True), 'B': ('ehang184', 1500.0, 0.6, 700.0, False),
                    'C': ('vahana', 1600.0, 0.5, float('nan'), False)}
        with rosbag.Bag(self.bag, 'w') as bag:
            for k, (aid, (vt, t_land, soc, volt, prio)) in enumerate(sorted(landings.items())):
                eta = EtaRequest()
                eta.header.stamp = rospy.Time.from_sec(1000.0 + k)
                eta.aircraft_id, eta.vehicle_type = aid, vt
                eta.action = EtaRequest.ACTION_UPDATE
                eta.eta = rospy.Time.from_sec(t_land - 160.0)
                eta.state = state(aid, vt, 1000.0 + k, 0.9, volt)
                bag.write('/uam/eta_requests', eta, eta.header.stamp)
                for revision, priority in ((1, not prio), (2, prio)):  # the last assignment decides
                    r = RtaAssignment()
                    r.header.stamp = rospy.Time.from_sec(1001.0 + k + revision)
                    r.aircraft_id, r.vehicle_type = aid, vt
                    r.status = RtaAssignment.STATUS_SCHEDULED
                    r.rta = rospy.Time.from_sec(t_land - 160.0)
                    r.landing_time = rospy.Time.from_sec(t_land)
                    r.pad = k
                    r.revision = revision
                    r.priority = priority
                    bag.write('/uam/rta', r, r.header.stamp)
                for t, s_ in ((1100.0, 0.8), (1200.0, (0.8 + soc) / 2)):
                    m = state(aid, vt, t, s_, volt)
                    bag.write('/uam/vehicle_states', m, m.header.stamp)
                m = state(aid, vt, t_land, soc, volt, VehicleState.PHASE_LANDED)
                bag.write('/uam/landings', m, m.header.stamp)
            summary = {'start_time': 1000.0, 'battery_reserve_soc': {'ehang184': 0.2, 'vahana': None},
                       'end_of_discharge': 1, 'end_of_discharge_ids': ['A']}
            bag.write('/uam/sim_summary', String(data=json.dumps(summary)), rospy.Time.from_sec(1700.0))

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_battery_columns_counts_and_soc_trace(self):
        s, files = load_analysis().analyze(self.bag, plots=True)
        self.assertEqual(s['landed'], 3)
        self.assertEqual(s['landings_below_reserve'], 1)
        self.assertEqual(s['below_reserve_ids'], ['A'])
        self.assertEqual(s['priority_landings'], 1)
        self.assertEqual(s['priority_ids'], ['A'])
        self.assertEqual(s['min_soc_landing'], 0.15)
        self.assertEqual(s['end_of_discharge'], 1)
        self.assertEqual(s['diverted'], 0)
        rows = {r['id']: r for r in csv.DictReader(open(files[0]))}
        self.assertEqual(list(rows['A'])[-4:], ['soc_landing', 'voltage_landing_V', 'below_reserve', 'priority'])
        self.assertEqual((rows['A']['soc_landing'], rows['A']['voltage_landing_V']), ('0.15', '640.0'))
        self.assertEqual((rows['A']['below_reserve'], rows['A']['priority']), ('true', 'true'))
        self.assertEqual((rows['B']['below_reserve'], rows['B']['priority']), ('false', 'false'))
        self.assertEqual(rows['C']['voltage_landing_V'], 'nan')  # no pack: energy-counting SoC
        self.assertEqual(rows['C']['below_reserve'], '')          # no reserve known
        trace = [f for f in files if f.endswith('_soc_trace.csv')]
        self.assertEqual(len(trace), 1)
        points = list(csv.DictReader(open(trace[0])))
        self.assertEqual(list(points[0]), ['t_s', 'aircraft_id', 'soc', 'voltage_V'])
        self.assertEqual(len(points), 9)  # 2 states + the landing per aircraft
        a = [p for p in points if p['aircraft_id'] == 'A']
        self.assertEqual([float(p['t_s']) for p in a], [100.0, 200.0, 400.0])  # after the scenario start
        self.assertEqual(float(a[-1]['soc']), 0.15)
        self.assertTrue(math.isnan(float([p for p in points if p['aircraft_id'] == 'C'][0]['voltage_V'])))
        png = [f for f in files if f.endswith('_soc.png')]
        self.assertEqual(len(png), 1)
        self.assertGreater(os.path.getsize(png[0]), 0)
        with open(files[1]) as f:
            self.assertEqual(json.load(f)['landings_below_reserve'], 1)


class AnalyzeBagEstimation(unittest.TestCase):
    """The onboard estimate against the true SoC on the bag of write_estimation_bag."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='analyze_bag_estimation_')
        self.bag = os.path.join(self.dir, 'est.bag')
        self.old_bag = os.path.join(self.dir, 'old.bag')
        write_estimation_bag(self.bag, with_truth=True)
        write_estimation_bag(self.old_bag, with_truth=False)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_estimate_rows_against_interpolated_truth(self):
        s, files = load_analysis().analyze(self.bag, plots=False)
        est = [f for f in files if f.endswith('_soc_estimate.csv')]
        self.assertEqual(est, [os.path.join(self.dir, 'est_soc_estimate.csv')])
        rows = list(csv.DictReader(open(est[0])))
        self.assertEqual(list(rows[0]), ['t_s', 'aircraft_id', 'soc_true', 'soc_est', 'soc_std', 'error'])
        expected = EXPECTED_ROWS
        self.assertEqual([(float(r['t_s']), r['aircraft_id']) for r in rows], [e[:2] for e in expected])
        for r, (t, aid, true, soc_est, std) in zip(rows, expected):
            what = '%s at %s s' % (aid, t)
            self.assertEqual((float(r['soc_est']), float(r['soc_std'])), (soc_est, std), what)
            if math.isnan(true):
                self.assertTrue(math.isnan(float(r['soc_true'])), what)  # outside the truth's time range
                self.assertTrue(math.isnan(float(r['error'])), what)
            else:
                self.assertAlmostEqual(float(r['soc_true']), true, delta=1e-9, msg=what)
                self.assertAlmostEqual(float(r['error']), soc_est - true, delta=1e-9, msg=what)

    def test_landing_estimate_columns_and_estimation_block(self):
        s, files = load_analysis().analyze(self.bag, plots=True)
        table = list(csv.DictReader(open(files[0])))
        columns = list(table[0])
        k = columns.index('soc_landing')
        self.assertEqual(columns[k - 2:k + 1], ['soc_landing_est', 'soc_landing_std', 'soc_landing'])
        rows = {r['id']: r for r in table}
        # the last estimate at or before the landing: A's at 1130 s (not 1140 s), B's at 1190 s
        self.assertEqual((rows['A']['soc_landing_est'], rows['A']['soc_landing_std'], rows['A']['soc_landing']),
                         ('0.745', '0.004', '0.74'))
        self.assertEqual((rows['B']['soc_landing_est'], rows['B']['soc_landing_std'], rows['B']['soc_landing']),
                         ('0.735', '0.03', '0.7'))
        # the 7 rows with a true SoC: errors about 0.01, -0.0575, 0.005, 0.005 (A), 0.03, 0, 0.015 (B), each
        # within 1e-7 (float32 truth), against 2 std 0.02, 0.04, 0.01, 0.008, 0.02, 0.04, 0.06: all but
        # -0.0575 and 0.03 within
        errors = [soc_est - true for _, _, true, soc_est, _ in EXPECTED_ROWS if not math.isnan(true)]
        for got, approx in zip(errors, [0.01, -0.0575, 0.005, 0.005, 0.03, 0.0, 0.015]):
            self.assertAlmostEqual(got, approx, delta=1e-7)
        e = s['estimation']
        self.assertEqual(e['samples'], 7)
        self.assertAlmostEqual(e['max_abs_error'], -errors[1], delta=1e-12)
        self.assertAlmostEqual(e['rms_error'], math.sqrt(sum(x * x for x in errors) / 7), delta=1e-12)
        self.assertAlmostEqual(e['within_2sigma'], 5.0 / 7.0, delta=1e-12)
        self.assertAlmostEqual(e['mean_std'], (0.01 + 0.02 + 0.005 + 0.004 + 0.01 + 0.02 + 0.03) / 7, delta=1e-12)
        self.assertEqual(e['telemetry_messages'], 5)
        with open(files[1]) as f:
            self.assertEqual(json.load(f)['estimation'], e)
        png = [f for f in files if f.endswith('_soc_estimate.png')]
        self.assertEqual(len(png), 1)
        self.assertGreater(os.path.getsize(png[0]), 0)
        code, out, err = run(self.bag)
        self.assertEqual(code, 0, err)
        self.assertIn('estimation: 7 samples, max |error| 0.0575, rms error %.4f, within 2 sigma 0.714, '
                      'mean std 0.0141' % e['rms_error'], out)
        self.assertIn('telemetry messages 5', out)

    def test_bag_without_truth_analyses_as_before(self):
        mod = load_analysis()
        s, files = mod.analyze(self.old_bag, plots=True)
        self.assertNotIn('estimation', s)
        stem = os.path.join(self.dir, 'old')
        self.assertEqual(files, [stem + suffix for suffix in (
            '_aircraft.csv', '_summary.json', '_traffic.csv', '_soc_trace.csv', '_altitude_speed.png',
            '_landing_timeline.png', '_energy.png', '_soc.png')])
        self.assertFalse(os.path.exists(stem + '_soc_estimate.csv'))
        self.assertFalse(os.path.exists(stem + '_soc_estimate.png'))
        for r in csv.DictReader(open(files[0])):
            self.assertEqual((r['soc_landing_est'], r['soc_landing_std']), ('', ''), r['id'])  # std 0: no estimate
        code, out, err = run(self.old_bag)
        self.assertEqual(code, 0, err)
        self.assertNotIn('estimation:', out)  # no estimation line
        self.assertNotIn('_soc_estimate.', out)
        # the true SoC and the estimates add the estimation block and change nothing else in the summary
        new, _ = mod.analyze(self.bag, plots=False)
        skip = ('estimation', 'bag_message_counts', 'bag', 'files')
        self.assertEqual({k: v for k, v in new.items() if k not in skip},
                         {k: v for k, v in s.items() if k not in skip})

    def test_panels_keep_the_largest_errors_beyond_16_aircraft(self):
        mod = load_analysis()
        # 18 aircraft a00..a17, a00 with no true SoC, a_k's error k * 0.001: the 16 kept are a02..a17
        ids = ['a%02d' % k for k in range(18)]
        est_rows = [(10.0, a, NAN if k == 0 else 0.5, 0.5 + 0.001 * k, 0.01, NAN if k == 0 else 0.001 * k)
                    for k, a in enumerate(ids)]
        self.assertEqual(mod.estimate_panels(est_rows), ids[2:])
        self.assertEqual(mod.estimate_panels(est_rows[:16]), ids[:16])
        path = os.path.join(self.dir, 'many.png')
        data = {'truth': {a: ([1000.0, 1020.0], [0.5, 0.5]) for a in ids[1:]}}
        mod.plot_soc_estimate(path, data, [{'id': a, 'vehicle_type': 'ehang184'} for a in ids], est_rows, 1000.0)
        self.assertGreater(os.path.getsize(path), 0)


def marker_classes():
    """visualization_msgs/MarkerArray and Marker generated from their .msg files (Debian installs the C++
    headers and the definitions, not the Python module; rosbag reads such messages the same way)."""
    ctx = genmsg.MsgContext.create_default()
    search = {p: ['/usr/share/%s/msg' % p] for p in ('visualization_msgs', 'std_msgs', 'geometry_msgs')}
    spec = genmsg.msg_loader.load_msg_by_type(ctx, 'visualization_msgs/MarkerArray', search)
    genmsg.msg_loader.load_depends(ctx, spec, search)
    classes = genpy.dynamic.generate_dynamic('visualization_msgs/MarkerArray', genmsg.compute_full_text(ctx, spec))
    return classes['visualization_msgs/MarkerArray'], classes['visualization_msgs/Marker']


class AnalyzeBagWind(unittest.TestCase):
    """Two aircraft from t0 = 1000 s; the sim's summary gives A an arrival error of -12.5 s and 31.0 / 30.0 MJ
    planned / flown, B +4.5 s and 20.0 / 20.5 MJ; the bag holds 4 forecast wind arrows and A's trajectory."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='analyze_bag_wind_')
        self.bag = os.path.join(self.dir, 'windy.bag')
        MarkerArray, Marker = marker_classes()
        with rosbag.Bag(self.bag, 'w') as bag:
            for k, aid in enumerate(('A', 'B')):
                eta = EtaRequest()
                eta.header.stamp = rospy.Time.from_sec(1000.0 + k)
                eta.aircraft_id, eta.vehicle_type = aid, 'ehang184'
                eta.action = EtaRequest.ACTION_UPDATE
                eta.eta = rospy.Time.from_sec(1500.0)
                eta.state = state(aid, 'ehang184', 1000.0 + k, 0.9, 700.0)
                bag.write('/uam/eta_requests', eta, eta.header.stamp)
                m = state(aid, 'ehang184', 1600.0 + k, 0.7, 690.0, VehicleState.PHASE_LANDED)
                bag.write('/uam/landings', m, m.header.stamp)
            arrows = MarkerArray(markers=[Marker(action=Marker.DELETEALL)])
            for k, (x, y) in enumerate(((-1000.0, 0.0), (1000.0, 0.0), (0.0, -1000.0), (0.0, 1000.0))):
                arrows.markers.append(Marker(type=Marker.ARROW, id=k, points=[Point(x, y, 500.0),
                                                                              Point(x + 400.0, y, 500.0)]))
            bag.write('/uam/wind_markers', arrows, rospy.Time.from_sec(1000.0))
            t = Trajectory4D()
            t.header.stamp = rospy.Time.from_sec(1010.0)
            t.aircraft_id = 'A'
            for k in range(3):
                p = Trajectory4DPoint()
                p.position = Point(4000.0 - 2000.0 * k, 500.0 * k * (2 - k), 500.0)
                p.time_from_start = rospy.Duration(100.0 * k)
                t.points.append(p)
            bag.write('/uam/trajectories', t, t.header.stamp)
            summary = {'start_time': 1000.0,
                       'aircraft_results': {
                           'A': {'mf1_arrival_error_s': -12.5, 'energy_planned_J': 31.0e6, 'energy_flown_J': 30.0e6},
                           'B': {'mf1_arrival_error_s': 4.5, 'energy_planned_J': 20.0e6, 'energy_flown_J': 20.5e6}}}
            bag.write('/uam/sim_summary', String(data=json.dumps(summary)), rospy.Time.from_sec(1700.0))

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_arrival_error_and_energy_columns_and_routes_plot(self):
        s, files = load_analysis().analyze(self.bag, plots=True)
        rows = {r['id']: r for r in csv.DictReader(open(files[0]))}
        self.assertEqual(float(rows['A']['mf1_arrival_error_s']), -12.5)
        self.assertEqual(float(rows['A']['energy_planned_J']), 31.0e6)
        self.assertEqual(float(rows['A']['energy_flown_J']), 30.0e6)
        self.assertEqual(float(rows['B']['mf1_arrival_error_s']), 4.5)
        self.assertAlmostEqual(s['mean_abs_mf1_arrival_error_s'], (12.5 + 4.5) / 2, places=12)
        self.assertEqual(s['max_abs_mf1_arrival_error_s'], 12.5)
        self.assertAlmostEqual(s['mean_abs_energy_error_J'], (1.0e6 + 0.5e6) / 2, places=3)
        self.assertAlmostEqual(s['max_abs_energy_error_J'], 1.0e6, places=3)
        png = [f for f in files if f.endswith('_routes_wind.png')]
        self.assertEqual(len(png), 1)
        self.assertGreater(os.path.getsize(png[0]), 0)
        code, out, err = run(self.bag)
        self.assertEqual(code, 0, err)
        self.assertIn('wind: mean |MF1 arrival error| 8.5 s (max 12.5 s), mean |energy flown - planned| 0.750 MJ '
                      '(max 1.000 MJ)', out)


if __name__ == '__main__':
    # every TestCase of this file (AnalyzeBagErrors, AnalyzeBagBattery, AnalyzeBagEstimation, AnalyzeBagWind) in
    # one result file
    rostest.rosrun('uam_sim', 'analyze_bag_errors', '__main__', sys.argv)
