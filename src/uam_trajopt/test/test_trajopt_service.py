#!/usr/bin/env python3
"""rostest: /uam_trajopt/optimize_trajectory with good and bad requests, and /uam/rta -> /uam/trajectories."""
import math
import os
import threading
import unittest

import rospy
import rostest
from uam_msgs.msg import RtaAssignment, Trajectory4D
from uam_msgs.srv import OptimizeTrajectory, OptimizeTrajectoryRequest, OptimizeTrajectoryResponse


NO_FLY_DOWNTOWN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "config", "airspace",
                               "no_fly_downtown.yaml")


def rta_assignment(aircraft_id, stamp, rta, distance_m=15000.0, bearing_rad=0.0):
    """A scheduled RTA for an EHang 500 m up at nominal cruise speed, distance_m from the vertiport."""
    a = RtaAssignment()
    a.aircraft_id = aircraft_id
    a.vehicle_type = "ehang184"
    a.status = RtaAssignment.STATUS_SCHEDULED
    a.header.stamp = stamp
    a.state.header.stamp = stamp
    a.state.header.frame_id = "vertiport"
    a.state.distance_to_go = distance_m
    a.state.altitude = 500.0
    a.state.ground_speed = 27.78
    a.state.approach_bearing = bearing_rad
    a.rta = rta
    return a


def wait_for_connections(pub, sub, timeout_s=5.0):
    """Waits (at most timeout_s) until the node subscribes to pub and publishes to sub."""
    deadline = rospy.Time.now() + rospy.Duration(timeout_s)
    while (pub.get_num_connections() == 0 or sub.get_num_connections() == 0) and rospy.Time.now() < deadline:
        rospy.sleep(0.05)


def rta_link(aircraft_id):
    """A /uam/rta publisher and a /uam/trajectories subscriber keeping the trajectories of one aircraft:
    (received list, event set on each one, subscriber, publisher), connected."""
    received = []
    got = threading.Event()

    def on_trajectory(msg):
        if msg.aircraft_id == aircraft_id:
            received.append(msg)
            got.set()

    sub = rospy.Subscriber("/uam/trajectories", Trajectory4D, on_trajectory)
    pub = rospy.Publisher("/uam/rta", RtaAssignment, queue_size=10)
    wait_for_connections(pub, sub)
    return received, got, sub, pub


class TrajoptServiceTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_trajopt_service")
        rospy.wait_for_service("/uam_trajopt/optimize_trajectory", timeout=60.0)
        cls.call = rospy.ServiceProxy("/uam_trajopt/optimize_trajectory", OptimizeTrajectory)

    def request(self, **fields):
        r = OptimizeTrajectoryRequest()
        r.vehicle_type = "ehang184"
        r.conop = 0
        r.time_to_arrival = 1500.0
        for k, v in fields.items():
            setattr(r, k, v)
        return r

    def test_good_request_is_optimal_and_placed_on_the_bearing(self):
        bearing = math.radians(30.0)
        res = self.call(self.request(aircraft_id="T1", approach_bearing=bearing))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.OPTIMAL, res.message)
        self.assertGreater(res.energy, 1e6)  # tens of MJ for 20 km
        self.assertEqual(len(res.phase_names), len(res.phase_energy))
        self.assertAlmostEqual(sum(res.phase_energy), res.energy, delta=1e-6 * res.energy)
        t = res.trajectory
        self.assertEqual(t.header.frame_id, "vertiport")
        self.assertGreater(len(t.points), 1000)  # 1 s samples over 1500 s plus collocation points
        first, last = t.points[0], t.points[-1]
        # start 20 km out along the bearing at 500 m, end above the pad at 5 m
        self.assertAlmostEqual(first.position.x, 20000.0 * math.cos(bearing), delta=1.0)
        self.assertAlmostEqual(first.position.y, 20000.0 * math.sin(bearing), delta=1.0)
        self.assertAlmostEqual(first.position.z, 500.0, delta=0.5)
        self.assertLess(math.hypot(last.position.x, last.position.y), 1.0)
        self.assertAlmostEqual(last.position.z, 5.0, delta=0.5)
        self.assertAlmostEqual(last.time_from_start.to_sec(), 1500.0, delta=1e-3)
        times = [p.time_from_start.to_sec() for p in t.points]
        self.assertEqual(times, sorted(times))
        self.assertLess(res.reintegration_error_altitude, 20.0)

    def test_negative_distance_is_bad_request(self):
        res = self.call(self.request(distance_to_go=-5.0))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST)
        self.assertIn("distance_to_go", res.message)

    def test_nan_time_is_bad_request(self):
        res = self.call(self.request(time_to_arrival=float("nan")))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST)
        self.assertIn("time_to_arrival", res.message)

    def test_unknown_conop_is_bad_request(self):
        res = self.call(self.request(conop=9))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST)

    def test_unknown_vehicle(self):
        res = self.call(self.request(vehicle_type="no_such_aircraft"))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.UNKNOWN_VEHICLE)

    def test_nan_and_inf_bearing_are_bad_requests(self):
        for bearing in (float("nan"), float("inf"), float("-inf")):
            res = self.call(self.request(approach_bearing=bearing))
            self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST, (bearing, res.message))
            self.assertIn("approach_bearing", res.message)
            self.assertEqual(len(res.trajectory.points), 0)

    def test_distance_beyond_the_maximum_is_bad_request(self):
        res = self.call(self.request(distance_to_go=1e12))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST, res.message)
        self.assertIn("distance_to_go", res.message)
        self.assertIn("max_distance_to_go_m", res.message)

    def test_distance_too_short_is_bad_request_not_solver_failed(self):
        res = self.call(self.request(conop=1, distance_to_go=1.0, time_to_arrival=300.0))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST, res.message)
        self.assertIn("distance_to_go", res.message)
        self.assertIn("min_distance_to_go_m", res.message)

    def test_arrival_beyond_the_end_of_ros_time_is_bad_request(self):
        res = self.call(self.request(start_time=rospy.Time(4294967295 - 100), time_to_arrival=1500.0))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST, res.message)
        self.assertIn("start_time", res.message)

    def test_rta_with_nan_bearing_publishes_no_trajectory(self):
        """An RTA whose state has a NaN bearing is answered by no trajectory (the node logs it); the
        next good RTA of the same aircraft is planned."""
        received, got, sub, pub = rta_link("RTA4")
        base = rospy.Time.now()
        pub.publish(rta_assignment("RTA4", base, base + rospy.Duration(1200.0), bearing_rad=float("nan")))
        pub.publish(rta_assignment("RTA4", base, base + rospy.Duration(1250.0), bearing_rad=float("inf")))
        self.assertFalse(got.wait(3.0), "a trajectory for a NaN / Inf bearing")
        pub.publish(rta_assignment("RTA4", base, base + rospy.Duration(1300.0), bearing_rad=1.0))
        self.assertTrue(got.wait(120.0), "no Trajectory4D for the good RTA")
        self.assertEqual(len(received), 1)
        self.assertEqual(received[0].rta, base + rospy.Duration(1300.0))
        self.assertTrue(all(math.isfinite(p.position.x) and math.isfinite(p.position.y) for p in received[0].points))
        self.assertEqual(received[0].planner, "/uam_trajopt")
        sub.unregister()
        pub.unregister()

    def test_routed_request_in_uniform_wind_flies_the_mdp_route(self):
        """A 5 m/s easterly (a tailwind on the westbound track) and the MDP planner around the downtown zones: OPTIMAL,
        the route starts at the start 20 km east and ends above the vertiport, and the trajectory flies it."""
        res = self.call(self.request(aircraft_id="R1", conop=1, wind_speed=5.0, wind_from_deg=90.0,
                                     route_planner=OptimizeTrajectoryRequest.ROUTE_MDP,
                                     no_fly_file=NO_FLY_DOWNTOWN))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.OPTIMAL, res.message)
        self.assertGreater(len(res.route), 2)
        first, last = res.route[0], res.route[-1]
        self.assertAlmostEqual(first.x, 20000.0, delta=1e-6)
        self.assertAlmostEqual(first.y, 0.0, delta=1e-6)
        self.assertLess(math.hypot(last.x, last.y), 1e-6)
        self.assertAlmostEqual(first.z, 500.0, delta=1e-9)
        length = sum(math.hypot(b.x - a.x, b.y - a.y) for a, b in zip(res.route, res.route[1:]))
        self.assertAlmostEqual(res.route_length, length, delta=1e-6 * length)
        self.assertGreater(res.route_length, 20100.0)  # around the zones on the straight line
        t = res.trajectory
        self.assertAlmostEqual(t.points[0].position.x, 20000.0, delta=1.0)
        self.assertLess(math.hypot(t.points[-1].position.x, t.points[-1].position.y), 0.01 * res.route_length)
        self.assertGreater(max(abs(p.position.y) for p in t.points), 500.0)  # off the straight line

    def test_bad_route_fields_are_bad_requests(self):
        for fields, needle in (({"route_planner": 7}, "route_planner"),
                               ({"wind_speed": float("nan")}, "wind_speed"),
                               ({"wind_speed": 5.0, "wind_from_deg": float("inf")}, "wind_from_deg"),
                               ({"wind_speed": 5.0, "wind_file": "uniform_west_10"}, "both"),
                               ({"wind_file": "/nonexistent/wind.yaml"}, "wind_file"),
                               ({"no_fly_file": "/nonexistent/no_fly.yaml"}, "no_fly_file"),
                               ({"no_fly_file": NO_FLY_DOWNTOWN}, "no-fly")):  # the straight line crosses them
            res = self.call(self.request(**fields))
            self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST, (fields, res.message))
            self.assertIn(needle, res.message)
            self.assertEqual(len(res.trajectory.points), 0)
            self.assertEqual(len(res.route), 0)

    def test_too_early_rta_is_infeasible_with_earliest_time(self):
        res = self.call(self.request(time_to_arrival=300.0))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.INFEASIBLE_RTA, res.message)
        # 20 km at no more than 27.78 m/s plus a 495 m descent: later than 720 s
        self.assertGreater(res.earliest_feasible_arrival, 720.0)

    def test_rta_assignment_produces_a_trajectory(self):
        got = threading.Event()
        received = []

        def on_trajectory(msg):
            if msg.aircraft_id == "RTA1":
                received.append(msg)
                got.set()

        sub = rospy.Subscriber("/uam/trajectories", Trajectory4D, on_trajectory)
        pub = rospy.Publisher("/uam/rta", RtaAssignment, queue_size=1, latch=True)
        now = rospy.Time.now()
        a = rta_assignment("RTA1", now, now + rospy.Duration(1200.0), bearing_rad=math.radians(90.0))
        wait_for_connections(pub, sub)
        pub.publish(a)
        self.assertTrue(got.wait(120.0), "no Trajectory4D for the RTA")
        t = received[0]
        self.assertEqual(t.header.frame_id, "vertiport")
        self.assertAlmostEqual((t.rta - t.header.stamp).to_sec(), 1200.0, delta=1e-3)
        self.assertAlmostEqual(t.points[0].position.y, 15000.0, delta=1.0)  # bearing 90 deg: north
        self.assertAlmostEqual(t.points[0].position.x, 0.0, delta=1.0)
        sub.unregister()

    def test_rtas_replaced_before_their_solve_are_not_solved(self):
        """Five RTAs for one aircraft published back to back: the planner solves the first (already
        started) and then only the latest; at most two trajectories, the last for the latest RTA."""
        received = []
        last = threading.Event()
        base = rospy.Time.now()
        rtas = [base + rospy.Duration(1200.0 + 10.0 * k) for k in range(5)]

        def on_trajectory(msg):
            if msg.aircraft_id == "RTA2":
                received.append(msg)
                if msg.rta == rtas[-1]:
                    last.set()

        sub = rospy.Subscriber("/uam/trajectories", Trajectory4D, on_trajectory)
        pub = rospy.Publisher("/uam/rta", RtaAssignment, queue_size=10)
        wait_for_connections(pub, sub)
        for rta in rtas:
            pub.publish(rta_assignment("RTA2", base, rta))
        self.assertTrue(last.wait(120.0), "no Trajectory4D for the latest RTA")
        rospy.sleep(2.0)  # nothing else may follow
        self.assertLessEqual(len(received), 2, [m.rta.to_sec() - base.to_sec() for m in received])
        self.assertEqual(received[-1].rta, rtas[-1])
        sub.unregister()
        pub.unregister()

    def test_unchanged_arrival_is_not_planned_again(self):
        """The scheduler answers every ETA update, mostly with the same RTA: an RTA whose arrival time
        equals the one already planned (within 0.5 s) gives no new trajectory; a changed one does."""
        received, got, sub, pub = rta_link("RTA3")
        base = rospy.Time.now()
        pub.publish(rta_assignment("RTA3", base, base + rospy.Duration(1200.0)))
        self.assertTrue(got.wait(120.0), "no Trajectory4D for the first RTA")
        got.clear()
        # same arrival (0.2 s off), a later state stamp: nothing new to plan
        later = base + rospy.Duration(5.0)
        pub.publish(rta_assignment("RTA3", later, base + rospy.Duration(1200.2), distance_m=14900.0))
        self.assertFalse(got.wait(3.0), "an unchanged arrival was planned again")
        self.assertEqual(len(received), 1)
        # a changed arrival is planned
        pub.publish(rta_assignment("RTA3", later, base + rospy.Duration(1230.0), distance_m=14900.0))
        self.assertTrue(got.wait(120.0), "no Trajectory4D for the changed RTA")
        self.assertEqual(len(received), 2)
        self.assertEqual(received[-1].rta, base + rospy.Duration(1230.0))
        sub.unregister()
        pub.unregister()


if __name__ == "__main__":
    rostest.rosrun("uam_trajopt", "trajopt_service", TrajoptServiceTest)
