#!/usr/bin/env python3
"""rostest for the latest time from the battery (docs/scheduling.md "Latest time from the battery"), against
the fake AssessArrival service of fake_assess_arrival.py (latest = start + 3000 s * (SoC - 0.2), margin =
1000 s * (SoC - 0.2), NO_FEASIBLE_ARRIVAL below SoC 0.25):
- battery-aware: a known SoC gives LATEST_BATTERY with the fake's latest (1 ms) and margin; a little-changed
  state (SoC within 0.002, distance within 200 m) reuses the assessment (no new call), a changed one asks
  again; NaN SoC gives LATEST_NOMINAL; a small margin is a priority arrival; NO_FEASIBLE_ARRIVAL is LATE at
  once with ADVISORY_HOLD_OR_DIVERT and a message naming the battery;
- service absent (a scheduler whose ~assess_service does not exist) and battery-blind: LATEST_NOMINAL,
  battery_margin NaN, no call;
- a call longer than ~assess_timeout_s (0.5 s; the fake answers SoC > 0.98 after 2 s): the request is answered
  LATEST_NOMINAL and another aircraft's request sent after it is answered first (the scheduler does not wait
  for the service); once the slow call has ended the battery is asked again."""
import math
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from uam_msgs.msg import EtaRequest, RtaAssignment

TOL = 1e-3
FAKE = "/uam_trajopt"
SERVICE = FAKE + "/assess_arrival"


# The service's latest arrival is at the final fix above the pad; the scheduler's latest RTA at MF1 is the
# class's MF1 -> pad time earlier (config/scheduler/emergent.yaml descent_time_wingless_s).
WINGLESS_DESCENT_S = 173.0


def fake_latest_s(soc):
    return 3000.0 * (soc - 0.2)


def fake_margin_s(soc):
    return 1000.0 * (soc - 0.2)


class SchedulerBatteryTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_scheduler_battery")
        cls.lock = threading.Lock()
        cls.answers = {"/uam": [], "/absent": [], "/blind": [], "/slow": []}
        cls.diagnostics = {}
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics, queue_size=100)
        cls.pubs = {}
        for ns in cls.answers:
            rospy.Subscriber(ns + "/rta", RtaAssignment, cls.on_rta, callback_args=ns, queue_size=1000)
            cls.pubs[ns] = rospy.Publisher(ns + "/eta_requests", EtaRequest, queue_size=100)
        rospy.wait_for_service(SERVICE, timeout=20.0)
        deadline = time.time() + 20.0
        while any(p.get_num_connections() == 0 for p in cls.pubs.values()) and time.time() < deadline:
            rospy.sleep(0.1)
        rospy.sleep(1.5)  # the schedulers' startup_collect_s (1 s)
        cls.t0 = rospy.Time.now()

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for status in msg.status:
                cls.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}

    @classmethod
    def on_rta(cls, msg, ns):
        with cls.lock:
            cls.answers[ns].append(msg)

    def request(self, aircraft_id, eta_s, soc, distance_m=15000.0):
        msg = EtaRequest()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = "vertiport"
        msg.aircraft_id = aircraft_id
        msg.vehicle_type = "ehang184"
        msg.vehicle_class = EtaRequest.CLASS_WINGLESS
        msg.action = EtaRequest.ACTION_UPDATE
        msg.eta = self.t0 + rospy.Duration(eta_s)
        msg.state.aircraft_id = aircraft_id
        msg.state.vehicle_type = "ehang184"
        msg.state.distance_to_go = distance_m
        msg.state.altitude = 300.0
        msg.state.ground_speed = 30.0
        msg.state.state_of_charge = soc
        msg.state.state_of_charge_std = 0.01
        return msg

    def answer(self, msg, ns="/uam"):
        """Publish one request; return its answer (the first RtaAssignment answering its stamp) and the wall
        time it took [s]."""
        with self.lock:
            start = len(self.answers[ns])
        sent = time.time()
        self.pubs[ns].publish(msg)
        deadline = sent + 15.0
        while time.time() < deadline:
            with self.lock:
                for a in self.answers[ns][start:]:
                    if a.aircraft_id == msg.aircraft_id and a.requests_answered > 0 and \
                            a.request_stamp == msg.header.stamp:
                        return a, time.time() - sent
            rospy.sleep(0.01)
        self.fail("request %r on %s not answered" % (msg.aircraft_id, ns))

    def calls(self):
        return rospy.get_param(FAKE + "/calls")

    def test_battery_latest_and_cache(self):
        calls = self.calls()
        msg = self.request("full", 600.0, 0.8)
        a, cold_s = self.answer(msg)
        self.assertEqual(a.latest_source, RtaAssignment.LATEST_BATTERY, a.message)
        self.assertAlmostEqual(a.latest.to_sec(), msg.header.stamp.to_sec() + fake_latest_s(0.8) - WINGLESS_DESCENT_S, delta=TOL)
        self.assertAlmostEqual(a.battery_margin, fake_margin_s(0.8), delta=TOL)
        self.assertFalse(a.priority)
        self.assertEqual(a.status, RtaAssignment.STATUS_SCHEDULED, a.message)
        self.assertEqual(self.calls(), calls + 1)
        # A burst of little-changed states: the first assessment answers them (its latest, no call).
        for k in range(5):
            again = self.request("full", 600.0 + k, 0.8 - 0.0003 * k, 15000.0 - 30.0 * k)
            b, cached_s = self.answer(again)
            self.assertEqual(b.latest_source, RtaAssignment.LATEST_BATTERY)
            self.assertAlmostEqual(b.latest.to_sec(), a.latest.to_sec(), delta=TOL)
        self.assertEqual(self.calls(), calls + 1)
        # A changed state of charge is answered at once with the newest assessment and asks again in the
        # background (assess_refresh_s = 0 here); the next request of that state gets the new assessment.
        changed = self.request("full", 700.0, 0.7, 12000.0)
        c, _ = self.answer(changed)
        self.assertEqual(c.latest_source, RtaAssignment.LATEST_BATTERY)
        self.assertAlmostEqual(c.latest.to_sec(), a.latest.to_sec(), delta=TOL)
        deadline = time.time() + 10.0
        while time.time() < deadline and self.calls() < calls + 2:
            rospy.sleep(0.05)
        self.assertEqual(self.calls(), calls + 2)
        rospy.sleep(0.5)  # the refreshed assessment is stored after the call returns
        refreshed = self.request("full", 701.0, 0.7, 12000.0)
        e, _ = self.answer(refreshed)
        self.assertAlmostEqual(e.latest.to_sec(), changed.header.stamp.to_sec() + fake_latest_s(0.7) - WINGLESS_DESCENT_S, delta=TOL)
        self.assertEqual(self.calls(), calls + 2)
        deadline = time.time() + 10.0  # diagnostics come about once per wall second
        while time.time() < deadline:
            with self.lock:
                d = self.diagnostics.get("uam_scheduler: arrival manager", {})
            if d.get("battery assessments from cache") == "7":
                break
            rospy.sleep(0.2)
        rospy.loginfo("answer with a service call %.3f s, from the cache %.3f s (wall); diagnostics: calls %s, "
                      "from cache %s, largest call %s s", cold_s, cached_s, d.get("battery assessments called"),
                      d.get("battery assessments from cache"), d.get("largest battery assessment call [s]"))
        self.assertEqual(d.get("battery assessments from cache"), "7")  # the burst of 5, then c and e

    def test_onboard_cell_estimate_reaches_the_assessment(self):
        """An ETA request whose state carries the onboard filter's cell state and covariance: the assessment
        request carries both as they are; a malformed estimate is rejected at the boundary, naming the field."""
        calls = self.calls()
        msg = self.request("estimated", 650.0, 0.75)
        msg.state.battery_cell_state = [4000.0, 450.0, 7300.0, 800.0, 0.01, 0.002, 0.003, 293.0]
        msg.state.battery_cell_state_covariance = [0.0] * 64
        for i in range(8):
            msg.state.battery_cell_state_covariance[9 * i] = 1.0
        a, _ = self.answer(msg)
        self.assertEqual(a.latest_source, RtaAssignment.LATEST_BATTERY, a.message)
        self.assertEqual(self.calls(), calls + 1)
        self.assertEqual(rospy.get_param(FAKE + "/last_cell_state"), list(msg.state.battery_cell_state))
        self.assertEqual(rospy.get_param(FAKE + "/last_cell_state_covariance_size"), 64)
        bad = self.request("estimated_bad", 650.0, 0.75)
        bad.state.battery_cell_state = [1.0] * 7
        with self.lock:
            start = len(self.answers["/uam"])
        self.pubs["/uam"].publish(bad)
        deadline, rejected = time.time() + 10.0, []
        while time.time() < deadline and not rejected:
            with self.lock:
                rejected = [m for m in self.answers["/uam"][start:] if m.aircraft_id == "estimated_bad"]
            rospy.sleep(0.02)
        self.assertTrue(rejected, "the malformed estimate was not answered")
        self.assertEqual(rejected[0].status, RtaAssignment.STATUS_REJECTED, rejected[0].message)
        self.assertIn("battery_cell_state", rejected[0].message)
        self.assertEqual(self.calls(), calls + 1)  # no assessment for it

    def test_first_request_waits_at_most_assess_max_wait_s(self):
        # Behind a 2 s call, another aircraft's first request waits longer than assess_max_wait_s (1 s): it is
        # answered without an assessment (nominal), which is then asked in the background for its next request.
        self.pubs["/uam"].publish(self.request("slowpoke2", 900.0, 0.99))
        rospy.sleep(0.2)
        first, waited_s = self.answer(self.request("queued2", 1200.0, 0.8))
        self.assertEqual(first.latest_source, RtaAssignment.LATEST_NOMINAL, first.message)
        self.assertLess(waited_s, 4.0)
        rospy.sleep(1.0)  # the background assessment of queued2
        later, _ = self.answer(self.request("queued2", 1201.0, 0.8))
        self.assertEqual(later.latest_source, RtaAssignment.LATEST_BATTERY, later.message)

    def test_withdrawal_does_not_wait_for_a_first_assessment(self):
        # The first assessment of this aircraft is slow (2 s); its withdrawal, sent right after, is answered at
        # once, after the waiting update (answered once, nominal).
        with self.lock:
            start = len(self.answers["/uam"])
        update = self.request("leaver", 900.0, 0.99)
        self.pubs["/uam"].publish(update)
        rospy.sleep(0.2)
        withdraw = self.request("leaver", 900.0, 0.99)
        withdraw.action = EtaRequest.ACTION_WITHDRAW
        sent = time.time()
        w, _ = self.answer(withdraw)
        self.assertLess(time.time() - sent, 1.5)  # well before the 2 s call ends
        self.assertEqual(w.status, RtaAssignment.STATUS_WITHDRAWN, w.message)
        rospy.sleep(2.5)  # the slow call ends: nothing more is answered for the update
        with self.lock:
            mine = [m for m in self.answers["/uam"][start:] if m.aircraft_id == "leaver" and m.requests_answered > 0]
        # each request answered exactly once (one message may answer both when they share a batch), the
        # withdrawal last
        self.assertEqual(sum(m.requests_answered for m in mine), 2, [(m.status, m.requests_answered) for m in mine])
        self.assertEqual(mine[-1].status, RtaAssignment.STATUS_WITHDRAWN)
        self.assertEqual(mine[-1].request_stamp, withdraw.header.stamp)

    def test_unknown_soc_is_nominal(self):
        calls = self.calls()
        a, _ = self.answer(self.request("unknown", 3000.0, float("nan")))
        self.assertEqual(a.latest_source, RtaAssignment.LATEST_NOMINAL)
        self.assertTrue(math.isnan(a.battery_margin))
        self.assertEqual(self.calls(), calls)

    def test_low_soc_is_late_with_hold_or_divert(self):
        a, _ = self.answer(self.request("empty", 6000.0, 0.22))  # NO_FEASIBLE_ARRIVAL
        self.assertEqual(a.status, RtaAssignment.STATUS_LATE, a.message)
        self.assertEqual(a.advisory, RtaAssignment.ADVISORY_HOLD_OR_DIVERT)
        self.assertEqual(a.latest_source, RtaAssignment.LATEST_BATTERY)
        self.assertTrue(a.priority)
        self.assertIn("battery", a.message)
        self.assertAlmostEqual(a.lateness, a.rta.to_sec() - a.latest.to_sec(), delta=TOL)
        self.assertGreater(a.lateness, 0.0)
        # A small margin (1000 s * 0.05 = 50 s < 120 s): a priority arrival.
        low = self.request("low", 9000.0, 0.25 + 0.0001)
        b, _ = self.answer(low)
        self.assertTrue(b.priority, b.message)
        self.assertEqual(b.latest_source, RtaAssignment.LATEST_BATTERY)
        self.assertAlmostEqual(b.battery_margin, fake_margin_s(0.2501), delta=TOL)
        self.assertIn("priority", b.message)

    def test_slow_service_times_out_to_nominal(self):
        with self.lock:
            start = len(self.answers["/slow"])
        slow = self.request("slowpoke", 600.0, 0.99)
        self.pubs["/slow"].publish(slow)
        other, _ = self.answer(self.request("other", 3000.0, float("nan")), ns="/slow")
        a, _ = self.answer(slow, ns="/slow")
        with self.lock:
            order = [m.aircraft_id for m in self.answers["/slow"][start:] if m.requests_answered > 0]
        self.assertLess(order.index("other"), order.index("slowpoke"), order)
        self.assertEqual(a.latest_source, RtaAssignment.LATEST_NOMINAL, a.message)
        rospy.sleep(2.5)  # the slow call ends
        b, _ = self.answer(self.request("after", 6000.0, 0.8), ns="/slow")
        self.assertEqual(b.latest_source, RtaAssignment.LATEST_BATTERY, b.message)

    def test_service_absent_is_nominal(self):
        calls = self.calls()
        a, _ = self.answer(self.request("absent", 600.0, 0.8), ns="/absent")
        self.assertEqual(a.latest_source, RtaAssignment.LATEST_NOMINAL, a.message)
        self.assertTrue(math.isnan(a.battery_margin))
        self.assertEqual(a.status, RtaAssignment.STATUS_SCHEDULED)
        self.assertEqual(self.calls(), calls)

    def test_battery_blind_is_nominal(self):
        calls = self.calls()
        a, _ = self.answer(self.request("blind", 600.0, 0.22), ns="/blind")  # would be NO_FEASIBLE_ARRIVAL
        self.assertEqual(a.latest_source, RtaAssignment.LATEST_NOMINAL, a.message)
        self.assertEqual(a.status, RtaAssignment.STATUS_SCHEDULED, a.message)
        self.assertFalse(a.priority)
        self.assertTrue(math.isnan(a.battery_margin))
        self.assertEqual(self.calls(), calls)


if __name__ == "__main__":
    rostest.rosrun("uam_scheduler", "scheduler_battery", SchedulerBatteryTest)
