#!/usr/bin/env python3
"""rostest: two trajectory workers share the RTAs by rendezvous hashing; when one is SIGKILLed, the
survivor plans every aircraft's latest revision within worker_timeout_s + the solves; with every
worker dead, a newly started one plans every assignment of the latched schedule."""
import os
import signal
import subprocess
import threading
import time
import unittest

try:
    from xmlrpc.client import ServerProxy
except ImportError:  # Python 2
    from xmlrpclib import ServerProxy

import rosgraph
import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from uam_msgs.msg import RtaAssignment, Schedule, Trajectory4D, WorkerHeartbeat

WORKERS = ["/uam_trajopt", "/uam_trajopt_1"]
VICTIM, SURVIVOR = "/uam_trajopt_1", "/uam_trajopt"
EPOCH = 1765000000000000000  # a fixed scheduler epoch (wall-clock ns)
WORKER_TIMEOUT_S = 2.0  # config/solver/trajopt.yaml
HEARTBEAT_PERIOD_S = 0.5
MAX_SOLVE_S = 20.0  # max_cpu_time_s: no solve runs longer
PLANNING_THREADS = 2  # num_threads
MASK = (1 << 64) - 1


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for c in bytearray(data):
        h ^= c
        h = (h * 0x100000001B3) & MASK
    return h


def rendezvous_weight(worker, aircraft):
    """uam_trajopt::rendezvousWeight: FNV-1a 64 of worker, NUL, aircraft, then splitmix64's finalizer."""
    z = (fnv1a64(worker.encode() + b"\0" + aircraft.encode()) + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def owner(workers, aircraft):
    return max(workers, key=lambda w: rendezvous_weight(w, aircraft))


def pick_aircraft():
    """Three aircraft owned by the survivor and two by the victim (with both workers live)."""
    picked = {SURVIVOR: [], VICTIM: []}
    wanted = {SURVIVOR: 3, VICTIM: 2}
    k = 100
    while any(len(picked[w]) < wanted[w] for w in WORKERS):
        name = "EH%d" % k
        o = owner(WORKERS, name)
        if len(picked[o]) < wanted[o]:
            picked[o].append(name)
        k += 1
    return sorted(picked[SURVIVOR] + picked[VICTIM])


def assignment(aircraft_id, stamp, rta, revision, bearing_index):
    a = RtaAssignment()
    a.header.stamp = stamp
    a.aircraft_id = aircraft_id
    a.vehicle_type = "ehang184"
    a.status = RtaAssignment.STATUS_SCHEDULED
    a.rta = rta
    a.revision = revision
    a.scheduler_epoch = EPOCH
    a.state.header.stamp = stamp
    a.state.header.frame_id = "vertiport"
    a.state.vehicle_type = "ehang184"
    a.state.distance_to_go = 15000.0
    a.state.altitude = 500.0
    a.state.ground_speed = 27.78
    a.state.approach_bearing = 0.5 * bearing_index
    return a


class TrajoptWorkersTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_trajopt_workers")
        self.lock = threading.Lock()
        self.trajectories = []  # (aircraft_id, rta_revision, planner, wall time)
        self.live_workers = {}  # worker id -> "live workers" of its diagnostics
        self.heartbeats = set()
        rospy.Subscriber("/uam/trajectories", Trajectory4D, self.on_trajectory, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=20)
        rospy.Subscriber("/uam/trajopt_workers", WorkerHeartbeat, self.on_heartbeat, queue_size=20)
        self.rta_pub = rospy.Publisher("/uam/rta", RtaAssignment, queue_size=100)
        self.schedule_pub = rospy.Publisher("/uam/schedule", Schedule, queue_size=1, latch=True)

    def on_trajectory(self, msg):
        with self.lock:
            self.trajectories.append((msg.aircraft_id, msg.rta_revision, msg.planner, time.time()))

    def on_diagnostics(self, msg):
        for status in msg.status:
            for kv in status.values:
                if kv.key == "live workers":
                    with self.lock:
                        self.live_workers[status.hardware_id] = int(kv.value)

    def on_heartbeat(self, msg):
        with self.lock:
            self.heartbeats.add(msg.worker_id)

    def wait_for(self, predicate, timeout_s):
        deadline = time.time() + timeout_s
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return True
            time.sleep(0.05)
        with self.lock:
            return predicate()

    def publish(self, aircraft, revision, rta_offset_s):
        now = rospy.Time.now()
        schedule = Schedule()
        schedule.header.stamp = now
        schedule.scheduler_epoch = EPOCH
        schedule.sequence = revision
        for i, aircraft_id in enumerate(aircraft):
            a = assignment(aircraft_id, now, now + rospy.Duration(rta_offset_s + 20.0 * i), revision, i)
            schedule.assignments.append(a)
        self.schedule_pub.publish(schedule)
        for a in schedule.assignments:
            self.rta_pub.publish(a)

    def planners(self, aircraft_id, revision):
        return [t[2] for t in self.trajectories if t[0] == aircraft_id and t[1] == revision]

    def test_each_aircraft_has_one_worker_and_the_survivor_takes_over(self):
        aircraft = pick_aircraft()
        # both workers beat and each counts two live workers
        self.assertTrue(self.wait_for(lambda: self.heartbeats >= set(WORKERS), 60.0), self.heartbeats)
        self.assertTrue(
            self.wait_for(lambda: all(self.live_workers.get(w) == 2 for w in WORKERS), 30.0), self.live_workers)
        deadline = time.time() + 10.0
        while (self.rta_pub.get_num_connections() < 2 or self.schedule_pub.get_num_connections() < 2) \
                and time.time() < deadline:
            time.sleep(0.05)

        # revision 1: every aircraft planned by exactly one worker, its rendezvous owner
        self.publish(aircraft, 1, 1200.0)
        self.assertTrue(self.wait_for(lambda: all(self.planners(a, 1) for a in aircraft), 120.0),
                        "no revision-1 trajectory for some aircraft: %s" % self.trajectories)
        time.sleep(2.0)  # a second worker's duplicate would arrive meanwhile
        with self.lock:
            for a in aircraft:
                self.assertEqual(self.planners(a, 1), [owner(WORKERS, a)], a)

        # SIGKILL the victim, then revision 2 for every aircraft
        self.kill(VICTIM)
        killed_at = time.time()
        self.publish(aircraft, 2, 1230.0)
        # stated takeover time: the timeout, one heartbeat tick, and every solve of the survivor
        # (all aircraft, num_threads at a time, each bounded by max_cpu_time_s)
        solves_in_series = (len(aircraft) + PLANNING_THREADS - 1) // PLANNING_THREADS
        takeover_s = WORKER_TIMEOUT_S + HEARTBEAT_PERIOD_S + solves_in_series * MAX_SOLVE_S
        self.assertTrue(self.wait_for(lambda: all(self.planners(a, 2) for a in aircraft), takeover_s),
                        "no revision-2 trajectory within %.1f s: %s" % (takeover_s, self.trajectories))
        with self.lock:
            for a in aircraft:
                self.assertEqual(self.planners(a, 2), [SURVIVOR], a)
            last = max(t[3] for t in self.trajectories if t[1] == 2)
        rospy.loginfo("takeover: last revision-2 trajectory %.2f s after the kill (bound %.1f s)",
                      last - killed_at, takeover_s)
        self.assertLess(last - killed_at, takeover_s)
        self.assertTrue(self.wait_for(lambda: self.live_workers.get(SURVIVOR) == 1, 5.0), self.live_workers)

        # every worker dead; revision 3 only on the latched schedule; a started worker plans it all
        self.kill(SURVIVOR)
        now = rospy.Time.now()
        schedule = Schedule()
        schedule.header.stamp = now
        schedule.scheduler_epoch = EPOCH
        schedule.sequence = 3
        for i, aircraft_id in enumerate(aircraft):
            schedule.assignments.append(
                assignment(aircraft_id, now, now + rospy.Duration(1260.0 + 20.0 * i), 3, i))
        self.schedule_pub.publish(schedule)
        restarted = subprocess.Popen(["rosrun", "uam_trajopt", "uam_trajopt_node", "__name:=uam_trajopt_restarted"])
        try:
            self.assertTrue(self.wait_for(lambda: all(self.planners(a, 3) for a in aircraft), 60.0),
                            "the started worker planned not every aircraft from the latched schedule")
            with self.lock:
                for a in aircraft:
                    self.assertEqual(self.planners(a, 3), ["/uam_trajopt_restarted"], a)
        finally:
            restarted.terminate()
            restarted.wait()

    def kill(self, node_name):
        """SIGKILL a node: its pid from its XML-RPC API (getPid)."""
        master = rosgraph.Master("/test_trajopt_workers")
        code, _, pid = ServerProxy(rosnode.get_api_uri(master, node_name)).getPid("/test_trajopt_workers")
        self.assertEqual(code, 1)
        os.kill(pid, signal.SIGKILL)


if __name__ == "__main__":
    rostest.rosrun("uam_trajopt", "trajopt_workers", TrajoptWorkersTest)
