#!/usr/bin/env python3
"""analyze_bag's answers to files it cannot analyse, run by rostest with analyze_bag_errors.test.

Each error case runs the script as a user would and asserts exit code 2, nothing on stdout and exactly
one line on stderr that names the file (and, for an unindexed bag, the `rosbag reindex FILE` command).
AnalyzeBagBattery analyses a small hand-written bag and checks the battery columns, counts and the SoC
trace against the numbers written into it.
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

import rosbag
import rospy
import rostest
from std_msgs.msg import String
from uam_msgs.msg import EtaRequest, RtaAssignment, VehicleState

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


def state(aircraft_id, vehicle_type, t, soc, voltage, phase=VehicleState.PHASE_CRUISE):
    m = VehicleState()
    m.header.stamp = rospy.Time.from_sec(t)
    m.aircraft_id = aircraft_id
    m.vehicle_type = vehicle_type
    m.phase = phase
    m.state_of_charge = soc
    m.battery_voltage = voltage
    return m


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


if __name__ == '__main__':
    # every TestCase of this file (AnalyzeBagErrors, AnalyzeBagBattery) in one result file
    rostest.rosrun('uam_sim', 'analyze_bag_errors', '__main__', sys.argv)
