#!/usr/bin/env python3
"""The sim's side of restarts and lost messages, against a scripted scheduler (run by sim_recovery.test).

This node plays the scheduler for config/scenarios/test_short.yaml (4 aircraft): it publishes a latched
epoch, answers each aircraft's first ETA request in its own way, then publishes a second epoch and
answers the re-announcement with assignments of that epoch. Aircraft in order of their first request:
  0: frozen assignment on /uam/rta             -> re-announced as ACTION_COMMIT with that slot
  1: assignment only on the latched /uam/schedule (its /uam/rta message "lost") -> recovered from it
  2: revisions 1 and 3 on /uam/rta (a gap), then revision 2 (stale) -> flies revision 3
  3: first a message with a NaN delay (invalid, ignored), then a valid one
Asserted: every aircraft landed at the landing time of the assignment it had to fly (1 s); the
re-announcement holds each flying aircraft once, the frozen one as a commit of its slot, the others as
updates, each with the revision it holds; the summary counts 2 epochs, 1 re-announcement, 1 revision
gap, >= 1 recovery from /uam/schedule, >= 1 stale and 1 invalid message, 0 callback errors, and the
sim's /diagnostics status (hardware id uam_sim) reports the same gap, epochs, invalid message and recovery.
"""
import json
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import String
from uam_msgs.msg import EtaRequest, RtaAssignment, Schedule, SchedulerEpoch, VehicleState

TOL_S = 1.0
LANDING_AFTER_RTA_S = 200.0  # > every vehicle's descent time: the landing time is the one scheduled


class ScriptedScheduler(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.order = []          # aircraft ids in order of their first request
        self.current = {}        # id -> RtaAssignment (the one each aircraft must fly)
        self.requests = []
        self.landings = {}
        self.summary = None
        self.epoch = time.time_ns()
        self.second_epoch_sent_at = None  # ROS time
        self.rta_pub = rospy.Publisher('/uam/rta', RtaAssignment, queue_size=1000)
        self.schedule_pub = rospy.Publisher('/uam/schedule', Schedule, queue_size=10, latch=True)
        self.epoch_pub = rospy.Publisher('/uam/scheduler_epoch', SchedulerEpoch, queue_size=1, latch=True)
        rospy.Subscriber('/uam/eta_requests', EtaRequest, self.on_request, queue_size=1000)
        rospy.Subscriber('/uam/landings', VehicleState, self.on_landing, queue_size=100)
        rospy.Subscriber('/uam/sim_summary', String, self.on_summary, queue_size=1)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diagnostics, queue_size=100)
        self.diagnostics = None  # the sim's last status: {key: value}
        self.publish_epoch()

    def publish_epoch(self):
        m = SchedulerEpoch()
        m.header.stamp = rospy.Time.now()
        m.epoch = self.epoch
        m.node = rospy.get_name()
        self.epoch_pub.publish(m)

    def assignment(self, req, rta, revision, frozen=False):
        m = RtaAssignment()
        m.header.stamp = req.header.stamp
        m.aircraft_id = req.aircraft_id
        m.vehicle_type = req.vehicle_type
        m.status = RtaAssignment.STATUS_SCHEDULED
        m.eta = req.eta
        m.rta = rospy.Time.from_sec(rta)
        m.landing_time = rospy.Time.from_sec(rta + LANDING_AFTER_RTA_S)
        m.pad = 0
        m.frozen = frozen
        m.revision = revision
        m.scheduler_epoch = self.epoch
        m.request_stamp = req.header.stamp
        m.requests_answered = 1
        m.state = req.state
        return m

    def publish_schedule(self):
        s = Schedule()
        s.header.stamp = rospy.Time.now()
        s.num_pads = 1
        s.scheduler_epoch = self.epoch
        s.assignments = list(self.current.values())
        self.schedule_pub.publish(s)

    def on_request(self, req):
        with self.lock:
            self.requests.append(req)
            if self.second_epoch_sent_at is not None:
                self.answer_reannouncement(req)
            elif req.aircraft_id not in self.order and req.action == EtaRequest.ACTION_UPDATE:
                self.answer_first(req)

    def answer_first(self, req):
        k = len(self.order)
        self.order.append(req.aircraft_id)
        rta = req.eta.to_sec() + 400.0 + 60.0 * k  # everyone still flies when the second epoch comes
        if k == 0:
            self.current[req.aircraft_id] = self.assignment(req, rta, 1, frozen=True)
            self.rta_pub.publish(self.current[req.aircraft_id])
        elif k == 1:
            self.current[req.aircraft_id] = self.assignment(req, rta, 1)  # only in /uam/schedule
        elif k == 2:
            self.rta_pub.publish(self.assignment(req, rta, 1))
            self.current[req.aircraft_id] = self.assignment(req, rta + 20.0, 3)
            self.rta_pub.publish(self.current[req.aircraft_id])
            self.rta_pub.publish(self.assignment(req, rta + 40.0, 2))  # stale
        else:
            bad = self.assignment(req, rta - 30.0, 1)
            bad.delay = float('nan')
            self.rta_pub.publish(bad)
            self.current[req.aircraft_id] = self.assignment(req, rta, 1)
            self.rta_pub.publish(self.current[req.aircraft_id])
        self.publish_schedule()

    def answer_reannouncement(self, req):
        if req.header.stamp.to_sec() < self.second_epoch_sent_at - 1e-6 or req.action == EtaRequest.ACTION_WITHDRAW:
            return
        held = self.current[req.aircraft_id]
        rta = req.slot_rta.to_sec() if req.action == EtaRequest.ACTION_COMMIT else held.rta.to_sec()
        m = self.assignment(req, rta, req.last_revision + 1, frozen=held.frozen)
        self.current[req.aircraft_id] = m
        self.rta_pub.publish(m)
        self.publish_schedule()

    def restart(self):
        with self.lock:
            self.epoch = time.time_ns()
            self.second_epoch_sent_at = rospy.get_time()
            self.publish_epoch()

    def on_landing(self, m):
        self.landings[m.aircraft_id] = m

    def on_summary(self, msg):
        self.summary = json.loads(msg.data)

    def on_diagnostics(self, msg):
        for status in msg.status:
            if status.hardware_id == 'uam_sim':
                self.diagnostics = {kv.key: kv.value for kv in status.values}


class SimRecoveryTest(unittest.TestCase):
    def test_recovery(self):
        sched = ScriptedScheduler()
        deadline = time.time() + 100.0
        while len(sched.order) < 4 and time.time() < deadline:
            time.sleep(0.05)
        self.assertEqual(len(sched.order), 4, 'not every aircraft announced itself')
        time.sleep(0.5)
        self.assertEqual(sched.landings, {}, 'an aircraft landed before the restart')
        expected = {a: sched.current[a] for a in sched.order}  # what each one must fly
        sched.restart()
        while sched.summary is None and time.time() < deadline:
            time.sleep(0.1)
        s = sched.summary
        self.assertIsNotNone(s, 'no summary')
        self.assertEqual(s['landed'], 4, s)
        self.assertEqual(s['diverted'], 0, s)
        for a, m in expected.items():
            self.assertLessEqual(abs(sched.landings[a].header.stamp.to_sec() - m.landing_time.to_sec()), TOL_S,
                                 '%s landed %.1f s off the assignment it had to fly' %
                                 (a, sched.landings[a].header.stamp.to_sec() - m.landing_time.to_sec()))
        re = [r for r in sched.requests if r.header.stamp.to_sec() >= sched.second_epoch_sent_at - 1e-6 and
              r.action != EtaRequest.ACTION_WITHDRAW]
        first = {}
        for r in re:
            first.setdefault(r.aircraft_id, r)
        self.assertEqual(sorted(first), sorted(sched.order))
        for k, a in enumerate(sched.order):
            r = first[a]
            self.assertEqual(r.last_revision, expected[a].revision, a)
            if k == 0:
                self.assertEqual(r.action, EtaRequest.ACTION_COMMIT, a)
                self.assertAlmostEqual(r.slot_rta.to_sec(), expected[a].rta.to_sec(), delta=1e-3)
                self.assertEqual(r.slot_pad, 0)
            else:
                self.assertEqual(r.action, EtaRequest.ACTION_UPDATE, a)
                self.assertTrue(math.isfinite(r.eta.to_sec()) and r.eta.to_sec() > 0, a)
        self.assertEqual(s['scheduler_epochs_seen'], 2, s)
        self.assertEqual(s['reannouncements'], 1, s)
        self.assertEqual(s['reannounced'], 4, s)
        self.assertEqual(s['revision_gaps'], 1, s)
        self.assertGreaterEqual(s['recovered_from_schedule'], 1, s)
        self.assertGreaterEqual(s['received']['stale_assignments'], 1, s)
        self.assertEqual(s['received']['invalid_messages'], 1, s)
        self.assertEqual(s['callback_errors'], 0, s)
        d = sched.diagnostics  # published once per wall second: the last one may precede the final counts
        self.assertIsNotNone(d, 'no /diagnostics status with hardware id uam_sim')
        self.assertEqual(d['revision gaps'], '1')
        self.assertEqual(d['scheduler epochs seen'], '2')
        self.assertEqual(d['invalid messages'], '1')
        self.assertGreaterEqual(int(d['recovered from schedule']), 1)


if __name__ == '__main__':
    rospy.init_node('uam_scripted_scheduler')
    rostest.rosrun('uam_sim', 'sim_recovery', SimRecoveryTest, sys.argv)
