#!/usr/bin/env python3
"""rostest: /uam_trajopt/assess_arrival (battery feasibility against the time to arrival) and
/uam_trajopt/optimize_trajectory with a state_of_charge (INFEASIBLE_RTA beyond the battery)."""
import math
import unittest

import rospy
import rostest
from uam_msgs.srv import (AssessArrival, AssessArrivalRequest, AssessArrivalResponse, OptimizeTrajectory,
                          OptimizeTrajectoryRequest, OptimizeTrajectoryResponse)


class TrajoptBatteryTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_trajopt_battery")
        rospy.wait_for_service("/uam_trajopt/assess_arrival", timeout=60.0)
        rospy.wait_for_service("/uam_trajopt/optimize_trajectory", timeout=60.0)
        cls.assess = rospy.ServiceProxy("/uam_trajopt/assess_arrival", AssessArrival)
        cls.optimize = rospy.ServiceProxy("/uam_trajopt/optimize_trajectory", OptimizeTrajectory)
        cls.full = cls.assess(cls.assess_request())  # EHang CONOP 1, full pack (cold: plans the grid)

    @staticmethod
    def assess_request(**fields):
        r = AssessArrivalRequest()
        r.vehicle_type = "ehang184"
        r.conop = 1
        r.state_of_charge = 0.95
        r.seed = 0  # the node's default seed, the one optimize_trajectory's battery check uses
        r.aircraft_id = "B1"
        for k, v in fields.items():
            setattr(r, k, v)
        return r

    @staticmethod
    def optimize_request(**fields):
        r = OptimizeTrajectoryRequest()
        r.vehicle_type = "ehang184"
        r.conop = 1
        for k, v in fields.items():
            setattr(r, k, v)
        return r

    def test_full_pack_assessment(self):
        a = self.full
        self.assertEqual(a.status, AssessArrivalResponse.OK, a.message)
        self.assertTrue(a.go)
        self.assertGreaterEqual(a.p_success, a.required_probability)
        self.assertAlmostEqual(a.required_probability, 0.95)
        self.assertAlmostEqual(a.reserve_soc, 0.2)
        n = len(a.time_to_arrival_grid)
        self.assertGreaterEqual(n, 3)
        self.assertEqual(len(a.energy_grid), n)
        self.assertEqual(len(a.p_success_grid), n)
        self.assertAlmostEqual(a.time_to_arrival_grid[0], a.earliest_feasible_arrival, delta=1.0)
        for k in range(1, n):
            self.assertGreater(a.time_to_arrival_grid[k], a.time_to_arrival_grid[k - 1])
            self.assertLessEqual(a.p_success_grid[k], a.p_success_grid[k - 1])
        self.assertTrue(math.isfinite(a.latest_battery_arrival))
        self.assertGreaterEqual(a.latest_battery_arrival, a.earliest_feasible_arrival)
        self.assertLess(a.latest_battery_arrival, a.latest_feasible_arrival)
        # latest_arrival = start_time (now at the call) + latest_battery_arrival
        self.assertGreater(a.latest_arrival.to_sec(), a.latest_battery_arrival)
        self.assertGreater(a.margin, 0.0)
        self.assertGreater(a.soc_landing_p05, a.reserve_soc)

    def test_second_aircraft_from_the_same_entry_point_uses_the_cache(self):
        again = self.assess(self.assess_request(aircraft_id="B2"))
        self.assertEqual(again.status, AssessArrivalResponse.OK, again.message)
        self.assertTrue(again.cached_profiles)
        self.assertEqual(list(again.p_success_grid), list(self.full.p_success_grid))
        self.assertEqual(again.latest_battery_arrival, self.full.latest_battery_arrival)
        self.assertLess(again.solve_time, 10.0)

    def test_optimize_beyond_the_battery_is_infeasible_rta(self):
        latest = self.full.latest_battery_arrival
        res = self.optimize(self.optimize_request(time_to_arrival=round(latest) + 120.0, state_of_charge=0.95))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.INFEASIBLE_RTA, res.message)
        self.assertIn("P_success", res.message)
        self.assertIn("reserve", res.message)
        self.assertAlmostEqual(res.latest_feasible_arrival, latest, delta=1e-6)
        self.assertLess(res.p_success, 0.95)
        self.assertTrue(math.isfinite(res.soc_landing_mean))
        self.assertEqual(len(res.trajectory.points), 0)  # nothing to fly

    def test_optimize_at_the_earliest_with_a_full_pack_is_optimal(self):
        t = self.full.time_to_arrival_grid[0]
        res = self.optimize(self.optimize_request(time_to_arrival=t, state_of_charge=0.95))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.OPTIMAL, res.message)
        self.assertGreaterEqual(res.p_success, 0.95)
        self.assertGreater(res.soc_landing_mean, 0.2)
        self.assertAlmostEqual(res.latest_feasible_arrival, self.full.latest_battery_arrival, delta=1e-6)

    def test_optimize_without_state_of_charge_is_not_checked(self):
        t = self.full.time_to_arrival_grid[0]
        res = self.optimize(self.optimize_request(time_to_arrival=t))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.OPTIMAL, res.message)
        self.assertTrue(math.isnan(res.p_success))
        self.assertTrue(math.isnan(res.soc_landing_mean))

    def test_bad_optimize_battery_input(self):
        res = self.optimize(self.optimize_request(time_to_arrival=1500.0, state_of_charge=1.5))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST, res.message)
        self.assertIn("state_of_charge", res.message)
        res = self.optimize(self.optimize_request(time_to_arrival=1500.0, state_of_charge=0.9,
                                                  state_of_charge_std=float("nan")))
        self.assertEqual(res.status, OptimizeTrajectoryResponse.BAD_REQUEST, res.message)
        self.assertIn("state_of_charge_std", res.message)

    def test_low_charge_at_a_long_rta_is_hold(self):
        a = self.assess(self.assess_request(state_of_charge=0.3, time_to_arrival=1800.0))
        self.assertEqual(a.status, AssessArrivalResponse.NO_FEASIBLE_ARRIVAL, a.message)
        self.assertFalse(a.go)
        self.assertTrue(math.isnan(a.latest_battery_arrival))
        self.assertTrue(a.latest_arrival.is_zero())

    def test_bad_assess_requests(self):
        cases = [
            (dict(state_of_charge=0.0), AssessArrivalResponse.BAD_REQUEST, "state_of_charge"),
            (dict(state_of_charge=1.2), AssessArrivalResponse.BAD_REQUEST, "state_of_charge"),
            (dict(state_of_charge=float("nan")), AssessArrivalResponse.BAD_REQUEST, "state_of_charge"),
            (dict(reserve_soc=1.0), AssessArrivalResponse.BAD_REQUEST, "reserve_soc"),
            (dict(required_probability=float("inf")), AssessArrivalResponse.BAD_REQUEST, "required_probability"),
            (dict(distance_to_go=float("nan")), AssessArrivalResponse.BAD_REQUEST, "distance_to_go"),
            (dict(time_to_arrival=-1.0), AssessArrivalResponse.BAD_REQUEST, "time_to_arrival"),
            (dict(conop=42), AssessArrivalResponse.BAD_REQUEST, "conop"),
            (dict(vehicle_type="no_such_vehicle"), AssessArrivalResponse.UNKNOWN_VEHICLE, "no_such_vehicle"),
            (dict(start_time=rospy.Time(4294967295), time_to_arrival=1000.0), AssessArrivalResponse.BAD_REQUEST,
             "ROS time"),
        ]
        for fields, status, needle in cases:
            a = self.assess(self.assess_request(**fields))
            self.assertEqual(a.status, status, (fields, a.message))
            self.assertIn(needle, a.message, fields)


if __name__ == "__main__":
    rostest.rosrun("uam_trajopt", "trajopt_battery", TrajoptBatteryTest)
