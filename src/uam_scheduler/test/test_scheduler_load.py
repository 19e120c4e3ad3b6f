#!/usr/bin/env python3
"""rostest: load on the uam_scheduler node. 2000 ETA requests of distinct aircraft published as fast
as possible, then 500 updates of seeded random aircraft at 10 Hz. Asserted: every request answered
exactly once (per aircraft the sum of requests_answered equals the requests sent, and the last answer's
request_stamp is the last request's stamp); the last /uam/rta of every aircraft equals its entry in the
final /uam/schedule (rta, pad, status, revision); revisions seen on /uam/rta never skip (0 gaps); no
separation violation in the final schedule (expanded ops, 4 pads: 45 s at MF1 on any pads, the leader's
descent time on one pad: wingless 173 s, winged 151 s; tolerance 1 ms)."""
import random
import threading
import time
import unittest

import rospy
import rostest
from uam_msgs.msg import EtaRequest, RtaAssignment, Schedule

DESCENT = {"ehang184": 173.0, "vahana": 151.0}
MF1_SEPARATION = 45.0
TOL = 1e-3
INITIAL, UPDATES, UPDATE_RATE_HZ = 2000, 500, 10.0


class SchedulerLoadTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_scheduler_load")
        self.lock = threading.Lock()
        self.rtas = {}          # aircraft -> [RtaAssignment] in arrival order
        self.schedule = None
        rospy.Subscriber("/uam/rta", RtaAssignment, self.on_rta, queue_size=100000)
        rospy.Subscriber("/uam/schedule", Schedule, self.on_schedule, queue_size=10)
        self.pub = rospy.Publisher("/uam/eta_requests", EtaRequest, queue_size=20000)
        deadline = time.time() + 30.0
        while self.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(1.5)  # the scheduler's startup collection

    def on_rta(self, msg):
        with self.lock:
            self.rtas.setdefault(msg.aircraft_id, []).append(msg)

    def on_schedule(self, msg):
        with self.lock:
            self.schedule = msg

    def request(self, aircraft_id, vehicle, eta):
        msg = EtaRequest()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = "vertiport"
        msg.aircraft_id = aircraft_id
        msg.vehicle_type = vehicle
        msg.vehicle_class = EtaRequest.CLASS_WINGED if vehicle == "vahana" else EtaRequest.CLASS_WINGLESS
        msg.action = EtaRequest.ACTION_UPDATE
        msg.eta = eta
        msg.state.state_of_charge = 0.8
        return msg

    def test_load(self):
        rng = random.Random(2024)
        start = rospy.Time.now()
        vehicle = {}
        sent = {}        # aircraft -> number of requests
        last_stamp = {}  # aircraft -> stamp of its last request
        eta = {}

        def send(msg):
            sent[msg.aircraft_id] = sent.get(msg.aircraft_id, 0) + 1
            last_stamp[msg.aircraft_id] = msg.header.stamp
            self.pub.publish(msg)

        wall0 = time.time()
        for i in range(INITIAL):
            aircraft_id = "load%04d" % i
            vehicle[aircraft_id] = "vahana" if i % 2 else "ehang184"
            eta[aircraft_id] = start + rospy.Duration(600.0 + rng.uniform(0.0, 80000.0))
            send(self.request(aircraft_id, vehicle[aircraft_id], eta[aircraft_id]))
        rospy.loginfo("published %d requests in %.2f s", INITIAL, time.time() - wall0)
        period = 1.0 / UPDATE_RATE_HZ
        next_time = time.time()
        for _ in range(UPDATES):
            aircraft_id = "load%04d" % rng.randrange(INITIAL)
            eta[aircraft_id] = eta[aircraft_id] + rospy.Duration(rng.uniform(-60.0, 120.0))
            send(self.request(aircraft_id, vehicle[aircraft_id], eta[aircraft_id]))
            next_time += period
            time.sleep(max(0.0, next_time - time.time()))

        def answered(aircraft_id):
            answers = self.rtas.get(aircraft_id, [])
            return sum(a.requests_answered for a in answers) >= sent[aircraft_id]

        deadline = time.time() + 40.0
        while time.time() < deadline:
            with self.lock:
                if all(answered(a) for a in sent):
                    break
            time.sleep(0.2)
        time.sleep(1.0)  # the schedule of the last step
        with self.lock:
            rtas = {k: list(v) for k, v in self.rtas.items()}
            schedule = self.schedule
        rospy.loginfo("all answered %.1f s after the first request", time.time() - wall0)

        for aircraft_id, count in sent.items():
            answers = rtas.get(aircraft_id, [])
            self.assertEqual(sum(a.requests_answered for a in answers), count, aircraft_id)
            last_answer = [a for a in answers if a.requests_answered > 0][-1]
            self.assertEqual(last_answer.request_stamp, last_stamp[aircraft_id], aircraft_id)
            self.assertIn(last_answer.status, (RtaAssignment.STATUS_SCHEDULED, RtaAssignment.STATUS_LATE),
                          last_answer.message)
        gaps = 0
        for aircraft_id, answers in rtas.items():
            for before, after in zip(answers, answers[1:]):
                if after.revision not in (before.revision, before.revision + 1):
                    gaps += 1
        self.assertEqual(gaps, 0, "revision gaps on /uam/rta")

        self.assertIsNotNone(schedule)
        entries = {a.aircraft_id: a for a in schedule.assignments}
        self.assertEqual(len(entries), INITIAL)
        for aircraft_id, answers in rtas.items():
            last = answers[-1]
            entry = entries[aircraft_id]
            self.assertEqual((last.rta, last.pad, last.status, last.revision),
                             (entry.rta, entry.pad, entry.status, entry.revision), aircraft_id)

        ordered = sorted(schedule.assignments, key=lambda a: a.rta.to_sec())
        violations = 0
        for i, leader in enumerate(ordered):
            for trailer in ordered[i + 1:]:
                gap = trailer.rta.to_sec() - leader.rta.to_sec()
                if gap >= max(DESCENT.values()):
                    break
                need = DESCENT[leader.vehicle_type] if leader.pad == trailer.pad else MF1_SEPARATION
                if gap < need - TOL:
                    violations += 1
        self.assertEqual(violations, 0, "separation violations in the final schedule")


if __name__ == "__main__":
    rostest.rosrun("uam_scheduler", "scheduler_load", SchedulerLoadTest)
