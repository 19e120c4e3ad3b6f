"""Shared pieces of the pipeline rostests (test_pipeline.py, test_pipeline_fault.py).

PipelineListener records every /uam topic the tests check; the check_* functions assert what both
the plain and the fault tests assert: the emergent pair rule on the final assignments, the bag holds
every message the nodes report (per publisher instance: a restarted node numbers header.seq from 0
again under the same name), and the bag analysis finds no separation violation.
"""
import importlib.machinery
import importlib.util
import json
import math
import os
import time

import rosbag
import rosnode
import rospy
from std_msgs.msg import String
from uam_msgs.msg import EtaRequest, RtaAssignment, SchedulerEpoch, Trajectory4D, VehicleState

PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOL_S = 1.0  # [s] tolerance of every timing check
UPSTREAM_TOPICS = ('/uam/rta', '/uam/trajectories')


def load_analysis():
    """scripts/analyze_bag as a module (it has no .py suffix)."""
    path = os.path.join(PKG_DIR, 'scripts', 'analyze_bag')
    loader = importlib.machinery.SourceFileLoader('uam_analyze_bag', path)
    spec = importlib.util.spec_from_loader('uam_analyze_bag', loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


class PipelineListener(object):
    """Subscribes to the /uam topics (large queues) and keeps every message with its wall arrival time."""

    def __init__(self):
        self.eta, self.rta, self.traj, self.landings, self.epochs = [], [], [], [], []
        self.rta_wall, self.traj_wall = [], []
        self.summary = None
        rospy.Subscriber('/uam/eta_requests', EtaRequest, self.eta.append, queue_size=10000)
        rospy.Subscriber('/uam/rta', RtaAssignment, self._on_rta, queue_size=10000)
        rospy.Subscriber('/uam/trajectories', Trajectory4D, self._on_traj, queue_size=10000)
        rospy.Subscriber('/uam/landings', VehicleState, self.landings.append, queue_size=10000)
        rospy.Subscriber('/uam/scheduler_epoch', SchedulerEpoch, self.epochs.append, queue_size=100)
        rospy.Subscriber('/uam/sim_summary', String, self._on_summary, queue_size=1)

    def _on_rta(self, msg):
        self.rta.append(msg)
        self.rta_wall.append(time.time())

    def _on_traj(self, msg):
        self.traj.append(msg)
        self.traj_wall.append(time.time())

    def _on_summary(self, msg):
        self.summary = json.loads(msg.data)

    def wait_summary(self, test, timeout_s):
        deadline = time.time() + timeout_s
        while self.summary is None and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.2)
        test.assertIsNotNone(self.summary, 'no /uam/sim_summary within %.0f s wall' % timeout_s)
        return self.summary

    def final_assignments(self):
        """The newest assignment per aircraft: largest (scheduler_epoch, revision), the later one on a tie."""
        final = {}
        for m in self.rta:
            held = final.get(m.aircraft_id)
            if held is None or (m.scheduler_epoch, m.revision) >= (held.scheduler_epoch, held.revision):
                final[m.aircraft_id] = m
        return final


def stop_recorder(test, bag_path):
    """Stops the recorder (after the sim's shutdown delay) and waits until the bag is closed."""
    time.sleep(1.0)
    rosnode.kill_nodes(['/uam_bag_recorder'])
    deadline = time.time() + 30.0
    while time.time() < deadline and (not os.path.exists(bag_path) or os.path.exists(bag_path + '.active')):
        time.sleep(0.2)
    test.assertTrue(os.path.exists(bag_path) and not os.path.exists(bag_path + '.active'),
                    'bag %s not closed' % bag_path)


def bag_counts(bag_path):
    with rosbag.Bag(bag_path) as bag:
        return {t: i.message_count for t, i in bag.get_type_and_topic_info().topics.items()}


def bag_seq_instances(bag_path):
    """Per upstream topic and publisher name, the header.seq runs of its instances in bag order
    (a new instance begins where seq does not increase)."""
    out = {}
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _, header in bag.read_messages(topics=list(UPSTREAM_TOPICS), return_connection_header=True):
            caller = header.get('callerid', b'?')
            caller = caller.decode() if isinstance(caller, bytes) else caller
            runs = out.setdefault(topic, {}).setdefault(caller, [])
            if not runs or msg.header.seq <= runs[-1][-1]:
                runs.append([])
            runs[-1].append(msg.header.seq)
    return out


def check_pair_rule(test, final):
    """Emergent rule on the final assignments: on one pad, the trailer's MF1 time is not before the
    leader's landing (every pair)."""
    sched = sorted((m for m in final.values()
                    if m.status in (RtaAssignment.STATUS_SCHEDULED, RtaAssignment.STATUS_LATE)),
                   key=lambda m: m.rta.to_sec())
    for i, lead in enumerate(sched):
        for trail in sched[i + 1:]:
            if lead.pad == trail.pad:
                test.assertGreaterEqual(trail.rta.to_sec(), lead.landing_time.to_sec() - 1e-3,
                                        '%s starts its descent before %s landed' % (trail.aircraft_id,
                                                                                   lead.aircraft_id))


def check_bag_holds_sim_counts(test, summary, counts):
    """The bag holds every message the sim published, and every upstream message the sim received."""
    for topic in ('/uam/eta_requests', '/uam/vehicle_states', '/uam/landings', '/uam/markers',
                  '/uam/battery_states', '/uam/sim/battery_truth'):
        test.assertEqual(counts.get(topic, 0), summary['published'][topic], topic)
    for topic in UPSTREAM_TOPICS:
        test.assertEqual(counts.get(topic, 0), summary['received'][topic], topic)
    # the forecast wind once (latched); a route marker for every trajectory flown and a deletion per landing
    markers = summary['markers_published']
    test.assertEqual(markers['/uam/wind_markers'], 1)
    test.assertEqual(counts.get('/uam/wind_markers', 0), 1, '/uam/wind_markers')
    test.assertGreaterEqual(markers['/uam/route_markers'], summary['received']['trajectories_flown'])


def check_upstream_instances(test, summary, bag_path):
    """Per upstream topic, publisher name and instance: the instance's own count (header.seq + 1),
    what the sim received and what the bag holds agree, and the bag holds seq 0 .. n-1 once.
    Returns {topic: {node: number of instances}}."""
    in_bag = bag_seq_instances(bag_path)
    reported = summary['upstream_instances']
    out = {}
    for topic in UPSTREAM_TOPICS:
        nodes = set(reported.get(topic, {})) | set(in_bag.get(topic, {}))
        for node in sorted(nodes):
            sim_runs = reported.get(topic, {}).get(node, [])
            bag_runs = in_bag.get(topic, {}).get(node, [])
            test.assertEqual(len(sim_runs), len(bag_runs), '%s from %s: instances sim %s, bag %d' %
                             (topic, node, sim_runs, len(bag_runs)))
            for k, (c, seqs) in enumerate(zip(sim_runs, bag_runs)):
                what = '%s from %s instance %d' % (topic, node, k)
                test.assertEqual(c['received'], c['published'], what + ': the sim missed messages')
                test.assertEqual(seqs, list(range(c['published'])), what + ': the bag misses messages')
            out.setdefault(topic, {})[node] = len(sim_runs)
        sums = sum(c['received'] for runs in reported.get(topic, {}).values() for c in runs)
        test.assertEqual(sums, summary['received'][topic], topic)
    return out


def check_battery(test, summary, analysis, landings):
    """The battery keys: the analysis of the bag and the sim agree on the landings below reserve and the
    lowest landing SoC; every landing of an aircraft with a pack (known initial SoC) carries a SoC in
    [0, 1] and, unless its pack reached the end of discharge, a positive pack voltage."""
    for key in ('landings_below_reserve', 'end_of_discharge', 'priority_landings', 'min_soc_landing',
                'diverted'):
        test.assertIn(key, summary)
        test.assertIn(key, analysis)
    test.assertEqual(analysis['landings_below_reserve'], summary['landings_below_reserve'])
    test.assertEqual(analysis['end_of_discharge'], summary['end_of_discharge'])
    test.assertEqual(analysis['min_soc_landing'], summary['min_soc_landing'])
    models = summary['battery_model']
    for m in landings:
        if models.get(m.vehicle_type) != 'pack' or math.isnan(m.state_of_charge):
            continue
        test.assertGreaterEqual(m.state_of_charge, 0.0, m.aircraft_id)
        test.assertLessEqual(m.state_of_charge, 1.0, m.aircraft_id)
        test.assertEqual(m.state_of_charge_std, 0.0, m.aircraft_id)
        if m.aircraft_id not in summary['end_of_discharge_ids']:
            test.assertGreater(m.battery_voltage, 0.0, m.aircraft_id)


def check_battery_telemetry(test, summary, analysis, bag_path):
    """The pack telemetry in the bag: /uam/battery_states and /uam/sim/battery_truth are sensor_msgs/BatteryState,
    one of each per sample, from every aircraft with a pack (frame_id = serial_number = aircraft id), at most one
    sample per simulated second per aircraft; measured percentages (the onboard estimate) in [0, 1] and within 0.05
    of the truth at the same stamp, true currents negative (discharging) or zero; the analysis' estimation block counts
    the telemetry and finds the estimate within 2 sigma of the truth for most samples."""
    import rosbag
    measured, truth = {}, {}
    with rosbag.Bag(bag_path) as bag:
        info = bag.get_type_and_topic_info().topics
        for topic in ('/uam/battery_states', '/uam/sim/battery_truth'):
            test.assertIn(topic, info)
            test.assertEqual(info[topic].msg_type, 'sensor_msgs/BatteryState', topic)
        for topic, m, _ in bag.read_messages(topics=['/uam/battery_states', '/uam/sim/battery_truth']):
            test.assertEqual(m.header.frame_id, m.serial_number)
            key = (m.header.frame_id, m.header.stamp.to_nsec())
            (measured if topic == '/uam/battery_states' else truth)[key] = m
    test.assertGreater(len(measured), 0)
    test.assertEqual(sorted(measured), sorted(truth))
    test.assertEqual(len(measured), summary['published']['/uam/battery_states'])
    per_aircraft = {}
    for (a, stamp), m in measured.items():
        per_aircraft.setdefault(a, []).append(stamp)
        test.assertGreater(len(m.cell_voltage), 0, a)
        if not math.isnan(m.percentage):
            test.assertGreaterEqual(m.percentage, 0.0, a)
            test.assertLessEqual(m.percentage, 1.0, a)
            test.assertLess(abs(m.percentage - truth[(a, stamp)].percentage), 0.05, a)
        test.assertLessEqual(truth[(a, stamp)].current, 0.0, a)
    for a, stamps in per_aircraft.items():
        stamps.sort()
        test.assertTrue(all(b - c >= 999999000 for c, b in zip(stamps, stamps[1:])), a)
    est = analysis.get('estimation')
    test.assertIsNotNone(est, 'no estimation block in the analysis')
    test.assertEqual(est['telemetry_messages'], len(measured))
    if est['samples'] >= 20:
        test.assertGreater(est['within_2sigma'], 0.8, est)


def check_no_violations(test, bag_path):
    """analyze_bag on the bag: zero separation violations. Returns its summary."""
    a, _ = load_analysis().analyze(bag_path, plots=False)
    test.assertEqual(a['separation_violations'], 0, a['separation_violation_list'])
    return a
