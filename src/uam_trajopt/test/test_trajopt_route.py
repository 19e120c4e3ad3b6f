#!/usr/bin/env python3
"""rostest: the node's route parameters. A worker with route_planner mdp, wind_uniform (a 5 m/s easterly, a
tailwind westbound) and no_fly_file plans each /uam/rta-driven trajectory on the route around the zones from the
start distance_to_go out along the bearing; a node started with a bad route parameter stops at once naming it."""
import math
import os
import subprocess
import threading
import unittest

import rospy
import rostest
import yaml
from uam_msgs.msg import RtaAssignment, Trajectory4D

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "config")


def outside_zones(x, y, zones):
    """True if (x, y) [m] lies outside every circle and axis-aligned box of the airspace file's zones."""
    for z in zones:
        if "circle" in z:
            cx, cy = z["circle"]["center_m"]
            if math.hypot(x - cx, y - cy) <= z["circle"]["radius_m"]:
                return False
        else:
            xs = [p[0] for p in z["polygon_m"]]
            ys = [p[1] for p in z["polygon_m"]]
            if min(xs) <= x <= max(xs) and min(ys) <= y <= max(ys):
                return False
    return True


class TrajoptRouteTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_trajopt_route")

    def test_rta_trajectory_flies_the_route_around_the_zones(self):
        with open(os.path.join(CONFIG, "airspace", "no_fly_downtown.yaml")) as f:
            zones = yaml.safe_load(f)["no_fly"]
        self.assertTrue(all("circle" in z or len(z["polygon_m"]) == 4 for z in zones))  # circles and boxes
        received = []
        got = threading.Event()

        def on_trajectory(msg):
            if msg.aircraft_id == "ROUTE1":
                received.append(msg)
                got.set()

        sub = rospy.Subscriber("/uam/trajectories", Trajectory4D, on_trajectory)
        pub = rospy.Publisher("/uam/rta", RtaAssignment, queue_size=10)
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while (pub.get_num_connections() == 0 or sub.get_num_connections() == 0) and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        rospy.sleep(2.5)  # the worker knows its membership after worker_timeout_s
        stamp = rospy.Time.now()
        a = RtaAssignment()
        a.aircraft_id = "ROUTE1"
        a.vehicle_type = "ehang184"
        a.status = RtaAssignment.STATUS_SCHEDULED
        a.header.stamp = stamp
        a.state.header.stamp = stamp
        a.state.header.frame_id = "vertiport"
        a.state.distance_to_go = 20000.0
        a.state.altitude = 500.0
        a.state.ground_speed = 27.78  # the nominal ground speed (the ground-speed bound) in the 5 m/s tailwind
        a.state.approach_bearing = 0.0
        a.rta = stamp + rospy.Duration(1500.0)
        pub.publish(a)
        self.assertTrue(got.wait(120.0), "no Trajectory4D for the RTA")
        t = received[0]
        first, last = t.points[0], t.points[-1]
        self.assertAlmostEqual(first.position.x, 20000.0, delta=1e-3)
        self.assertAlmostEqual(first.position.y, 0.0, delta=1e-3)
        self.assertLess(math.hypot(last.position.x, last.position.y), 1.0)
        self.assertGreater(last.along_track, 20100.0)  # the detour around the zones on the straight line
        self.assertGreater(max(abs(p.position.y) for p in t.points), 500.0)
        for p in t.points:
            self.assertTrue(outside_zones(p.position.x, p.position.y, zones), (p.position.x, p.position.y))
        sub.unregister()
        pub.unregister()

    def test_bad_route_parameters_stop_the_node_naming_them(self):
        for name, value in (("route_planner", "dijkstra"), ("no_fly_file", "/nonexistent/no_fly.yaml"),
                            ("wind_file", "/nonexistent/wind.yaml")):
            node = "uam_trajopt_bad_" + name
            proc = subprocess.Popen(["rosrun", "uam_trajopt", "uam_trajopt_node", "__name:=" + node,
                                     "_%s:=%s" % (name, value)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            try:
                out, _ = proc.communicate(timeout=30.0)
            except subprocess.TimeoutExpired:
                proc.kill()
                self.fail("%s:=%s did not stop the node" % (name, value))
            self.assertEqual(proc.returncode, 1, out)
            self.assertIn(name, out.decode(errors="replace"))


if __name__ == "__main__":
    rostest.rosrun("uam_trajopt", "trajopt_route", TrajoptRouteTest)
