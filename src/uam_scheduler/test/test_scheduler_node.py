#!/usr/bin/env python3
"""rostest for the uam_scheduler node: publishes ETA requests (including malformed ones) and checks
the RTAs: separations respected (every pair on a pad, emergent t_v of the leader: wingless 173 s,
winged 151 s, tolerance 1 ms), windows respected or LATE reported with its lateness (tolerance 1 ms),
every request answered exactly once per change, withdraw and frozen horizon honoured; dynamic operation:
FCFS key = earliest announced ETA, ACTION_COMMIT fixes the slot, no RTA before now; bad messages (an ETA
at the end of ROS time, in 1970, empty / unknown vehicle type, NaN in the state) are answered REJECTED
naming the problem and the node stays up (same epoch) and schedules the next valid request."""
import math
import threading
import unittest

import rospy
import rostest
from uam_msgs.msg import EtaRequest, RtaAssignment, Schedule

DESCENT = {"ehang184": 173.0, "vahana": 151.0}
TOL = 1e-3


class SchedulerNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_scheduler_node")
        cls.lock = threading.Lock()
        cls.answers = []
        cls.schedule = None
        rospy.Subscriber("/uam/rta", RtaAssignment, cls.on_rta, queue_size=10000)
        rospy.Subscriber("/uam/schedule", Schedule, cls.on_schedule, queue_size=10)
        cls.pub = rospy.Publisher("/uam/eta_requests", EtaRequest, queue_size=10000)
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        while cls.pub.get_num_connections() == 0 and rospy.Time.now() < deadline:
            rospy.sleep(0.1)
        cls.t0 = rospy.Time.now()

    @classmethod
    def on_rta(cls, msg):
        with cls.lock:
            cls.answers.append(msg)

    @classmethod
    def on_schedule(cls, msg):
        with cls.lock:
            cls.schedule = msg

    def request(self, aircraft_id, eta_s, vehicle="ehang184", earliest_s=None, latest_s=None,
                action=EtaRequest.ACTION_UPDATE, vehicle_class=None, priority=0, slot_rta=None, slot_pad=0):
        msg = EtaRequest()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = "vertiport"
        msg.aircraft_id = aircraft_id
        msg.vehicle_type = vehicle
        msg.vehicle_class = (EtaRequest.CLASS_WINGED if vehicle == "vahana" else EtaRequest.CLASS_WINGLESS) \
            if vehicle_class is None else vehicle_class
        msg.action = action
        msg.priority = priority
        msg.eta = self.t0 + rospy.Duration(eta_s) if eta_s is not None else rospy.Time(0)
        msg.earliest = self.t0 + rospy.Duration(earliest_s) if earliest_s is not None else rospy.Time(0)
        msg.latest = self.t0 + rospy.Duration(latest_s) if latest_s is not None else rospy.Time(0)
        if slot_rta is not None:
            msg.slot_rta = slot_rta
            msg.slot_pad = slot_pad
        return msg

    def send_and_collect(self, msg, settle_s=0.4):
        """Publish one request; return the answers received until it is answered and things settle."""
        with self.lock:
            start = len(self.answers)
        self.pub.publish(msg)
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while rospy.Time.now() < deadline:
            with self.lock:
                if any(a.aircraft_id == msg.aircraft_id for a in self.answers[start:]):
                    break
            rospy.sleep(0.02)
        rospy.sleep(settle_s)
        with self.lock:
            return self.answers[start:]

    def answered_once(self, msg, expected_status=None):
        got = self.send_and_collect(msg)
        mine = [a for a in got if a.aircraft_id == msg.aircraft_id]
        self.assertEqual(len(mine), 1, "request %r answered %d times" % (msg.aircraft_id, len(mine)))
        if expected_status is not None:
            self.assertEqual(mine[0].status, expected_status, mine[0].message)
        return mine[0], got

    def check_schedule(self, sched):
        by_pad = {}
        for a in sched.assignments:
            self.assertIn(a.status, (RtaAssignment.STATUS_SCHEDULED, RtaAssignment.STATUS_LATE))
            rta, e, l = a.rta.to_sec(), a.earliest.to_sec(), a.latest.to_sec()
            if not a.frozen:
                self.assertGreaterEqual(rta, e - TOL, a.aircraft_id)
            if a.status == RtaAssignment.STATUS_SCHEDULED:
                self.assertLessEqual(rta, l + TOL, a.aircraft_id)
                self.assertAlmostEqual(a.lateness, 0.0, delta=TOL)
            else:
                self.assertGreater(rta, l, a.aircraft_id)
                self.assertAlmostEqual(a.lateness, rta - l, delta=TOL)
            by_pad.setdefault(a.pad, []).append(a)
        for pad, lst in by_pad.items():
            lst.sort(key=lambda a: a.rta.to_sec())
            for i in range(len(lst)):
                for j in range(i + 1, len(lst)):  # every pair, not only neighbours
                    gap = lst[j].rta.to_sec() - lst[i].rta.to_sec()
                    self.assertGreaterEqual(gap, DESCENT[lst[i].vehicle_type] - TOL,
                                            "%s -> %s on pad %d: %.3f s" % (lst[i].aircraft_id, lst[j].aircraft_id,
                                                                          pad, gap))

    def latest_schedule(self):
        rospy.sleep(0.2)
        with self.lock:
            self.assertIsNotNone(self.schedule)
            return self.schedule

    def test_requests(self):
        # Six valid arrivals 40 s apart (separations of 151/173 s force delays), mixed classes.
        vehicles = ["ehang184", "vahana", "ehang184", "vahana", "ehang184", "vahana"]
        for i, v in enumerate(vehicles):
            kwargs = {}
            if i % 2 == 0:  # some with explicit windows, some computed by the scheduler
                kwargs = dict(earliest_s=600 + 40 * i - 60, latest_s=600 + 40 * i + 1500)
            a, _ = self.answered_once(self.request("v%d" % i, 600 + 40 * i, v, **kwargs))
            self.assertIn(a.status, (RtaAssignment.STATUS_SCHEDULED, RtaAssignment.STATUS_LATE))
        # Two with the same 6 s window: at most one can land in it (separation >= 151 s), so LATE is reported.
        self.answered_once(self.request("tight1", 700, "ehang184", earliest_s=699, latest_s=705))
        self.answered_once(self.request("tight2", 700, "vahana", earliest_s=699, latest_s=705))
        sched = self.latest_schedule()
        self.check_schedule(sched)
        tight = [a for a in sched.assignments if a.aircraft_id.startswith("tight")]
        self.assertIn(RtaAssignment.STATUS_LATE, [a.status for a in tight])
        self.assertGreater(max(a.lateness for a in tight), 0.0)
        self.assertEqual(sched.num_late, sum(a.status == RtaAssignment.STATUS_LATE for a in sched.assignments))
        self.assertEqual(len(sched.assignments), 8)  # never dropped

        # Malformed requests: REJECTED exactly once each, schedule unchanged.
        bad = [self.request("", 800),
               self.request("badclass", 800, vehicle_class=7),
               self.request("inverted", 800, earliest_s=900, latest_s=850),
               self.request("noeta", None),
               self.request("ghost", 800, action=EtaRequest.ACTION_WITHDRAW)]
        for msg in bad:
            a, _ = self.answered_once(msg, RtaAssignment.STATUS_REJECTED)
            self.assertTrue(a.message)
        self.assertEqual(len(self.latest_schedule().assignments), 8)

        # Update: a later ETA for v1 is answered once and used.
        a, _ = self.answered_once(self.request("v1", 2000, "vahana"))
        self.assertGreaterEqual(a.rta.to_sec(), a.earliest.to_sec() - TOL)
        self.assertAlmostEqual(a.eta.to_sec(), (self.t0 + rospy.Duration(2000)).to_sec(), delta=TOL)
        self.check_schedule(self.latest_schedule())

        # Withdraw: answered WITHDRAWN once, gone from the schedule.
        self.answered_once(self.request("v3", 720, "vahana", action=EtaRequest.ACTION_WITHDRAW),
                           RtaAssignment.STATUS_WITHDRAWN)
        sched = self.latest_schedule()
        self.assertNotIn("v3", [a.aircraft_id for a in sched.assignments])
        self.assertEqual(len(sched.assignments), 7)
        self.check_schedule(sched)

        # Frozen horizon: f1 is assigned an RTA within 120 s; a priority arrival does not move it.
        f1, _ = self.answered_once(self.request("f1", 30, "ehang184", earliest_s=25, latest_s=1000))
        p1, got = self.answered_once(self.request("p1", 31, "vahana", earliest_s=26, latest_s=1000, priority=1))
        sched = self.latest_schedule()
        f1_now = [a for a in sched.assignments if a.aircraft_id == "f1"][0]
        self.assertTrue(f1_now.frozen)
        self.assertAlmostEqual(f1_now.rta.to_sec(), f1.rta.to_sec(), delta=TOL)
        self.assertEqual(f1_now.pad, f1.pad)
        self.check_schedule(sched)

    def assignments(self):
        return {a.aircraft_id: a for a in self.latest_schedule().assignments}

    def test_stability(self):
        """Dynamic operation: the FCFS key is the earliest announced ETA, ACTION_COMMIT fixes the
        slot, and no RTA lies before now. Far from test_requests' aircraft (20000 s on); withdrawn at the end."""
        # b0 first, then s1 and s2 (same class, so their order only follows the FCFS key: 173 s apart).
        self.answered_once(self.request("b0", 20000, earliest_s=20000, latest_s=23000))
        self.answered_once(self.request("s1", 20050, earliest_s=20040, latest_s=23000))
        self.answered_once(self.request("s2", 20060, earliest_s=20050, latest_s=23000))
        before = self.assignments()
        self.assertLess(before["s1"].rta, before["s2"].rta)
        # s1 announces a later ETA (it flies slower while absorbing its delay), still able to make its
        # slot: it keeps its place ahead of s2 (with the latest ETA as key the two would swap, 173 s each).
        a, _ = self.answered_once(self.request("s1", 20070, earliest_s=20045, latest_s=23000))
        self.assertAlmostEqual(a.eta.to_sec(), (self.t0 + rospy.Duration(20070)).to_sec(), delta=TOL)  # as requested
        after = self.assignments()
        for i in ("s1", "s2"):
            self.assertAlmostEqual(after[i].rta.to_sec(), before[i].rta.to_sec(), delta=TOL, msg=i)
            self.assertEqual(after[i].pad, before[i].pad, i)
        self.check_schedule(self.latest_schedule())

        # s2 commits to its slot (ACTION_COMMIT with its RTA and pad): frozen there, and a priority
        # arrival that would like that time goes around it.
        slot = (after["s2"].rta - self.t0).to_sec()
        a, _ = self.answered_once(self.request("s2", slot, action=EtaRequest.ACTION_COMMIT,
                                               slot_rta=after["s2"].rta, slot_pad=after["s2"].pad))
        self.assertTrue(a.frozen)
        self.assertAlmostEqual(a.rta.to_sec(), after["s2"].rta.to_sec(), delta=TOL)
        self.assertEqual(a.pad, after["s2"].pad)
        self.answered_once(self.request("p2", slot - 100, "vahana", earliest_s=slot - 100, latest_s=slot + 3000,
                                        priority=1))
        now_s2 = self.assignments()["s2"]
        self.assertAlmostEqual(now_s2.rta.to_sec(), after["s2"].rta.to_sec(), delta=TOL)
        self.check_schedule(self.latest_schedule())

        # An earliest time that already lies in the past: the RTA is not before now.
        now = (rospy.Time.now() - self.t0).to_sec()
        sent = rospy.Time.now()
        a, _ = self.answered_once(self.request("stale", now + 50, earliest_s=now - 300, latest_s=now + 3000))
        self.assertGreaterEqual(a.rta.to_sec(), sent.to_sec() - TOL)
        self.check_schedule(self.latest_schedule())

        for i in ("b0", "s1", "s2", "p2", "stale"):
            self.answered_once(self.request(i, 20000, action=EtaRequest.ACTION_WITHDRAW), RtaAssignment.STATUS_WITHDRAWN)

    def test_bad_messages(self):
        """Each malformed request is answered REJECTED with a message naming the problem; the node
        stays up (same scheduler epoch) and schedules the valid request sent after them."""
        end_of_time = self.request("bad_end", 0)
        end_of_time.eta = rospy.Time(4294967295, 0)
        nineteen_seventy = self.request("bad_1970", 0)
        nineteen_seventy.eta = rospy.Time(1, 0)
        nan_state = self.request("bad_nan", 900)
        nan_state.state.altitude = float("nan")
        inf_state = self.request("bad_inf", 900)
        inf_state.state.ground_speed = float("inf")
        cases = [(end_of_time, "eta"), (nineteen_seventy, "eta"), (self.request("bad_empty", 900, vehicle=""), "vehicle_type"),
                 (self.request("bad_type", 900, vehicle="zeppelin"), "unknown vehicle_type"),
                 (nan_state, "state.altitude"), (inf_state, "state.ground_speed")]
        epochs = set()
        for msg, named in cases:
            a, _ = self.answered_once(msg, RtaAssignment.STATUS_REJECTED)
            self.assertIn(named, a.message)
            self.assertEqual(a.requests_answered, 1)
            epochs.add(a.scheduler_epoch)
        unknown_soc = self.request("good_after_bad", 30000)
        unknown_soc.state.state_of_charge = float("nan")  # NaN = unknown: allowed
        a, _ = self.answered_once(unknown_soc, RtaAssignment.STATUS_SCHEDULED)
        self.assertTrue(math.isnan(a.state.state_of_charge))
        epochs.add(a.scheduler_epoch)
        self.assertEqual(len(epochs), 1, "the scheduler restarted")
        self.answered_once(self.request("good_after_bad", 30000, action=EtaRequest.ACTION_WITHDRAW),
                           RtaAssignment.STATUS_WITHDRAWN)


if __name__ == "__main__":
    rostest.rosrun("uam_scheduler", "scheduler_node", SchedulerNodeTest)
