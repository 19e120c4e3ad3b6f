#!/usr/bin/env python3
"""Test-only stand-in for the trajectory optimizer's AssessArrival service (uam_msgs/AssessArrival.srv):
latest_arrival = start_time + 3000 s * (SoC - 0.2), margin = 1000 s * (SoC - 0.2); below SoC 0.25 it answers
NO_FEASIBLE_ARRIVAL; above SoC 0.98 it answers after SLOW_S (a slow optimizer). Every call is counted in the
parameter ~calls; ~last_cell_state and ~last_cell_state_covariance_size hold the last request's onboard cell
estimate (its entries and the covariance's length)."""
import rospy
from uam_msgs.srv import AssessArrival, AssessArrivalResponse

LATEST_PER_SOC_S = 3000.0
MARGIN_PER_SOC_S = 1000.0
SOC_EMPTY = 0.2
SOC_NO_FEASIBLE = 0.25
SOC_SLOW = 0.98
SLOW_S = 2.0


class FakeAssessArrival(object):
    def __init__(self):
        self.calls = 0
        rospy.set_param("~calls", 0)
        self.server = rospy.Service("~assess_arrival", AssessArrival, self.handle)

    def handle(self, req):
        self.calls += 1
        rospy.set_param("~last_cell_state", list(req.cell_state))
        rospy.set_param("~last_cell_state_covariance_size", len(req.cell_state_covariance))
        rospy.set_param("~calls", self.calls)
        if req.state_of_charge > SOC_SLOW:
            rospy.sleep(SLOW_S)
        res = AssessArrivalResponse()
        start = req.start_time if not req.start_time.is_zero() else rospy.Time.now()
        usable = req.state_of_charge - SOC_EMPTY
        if not 0.0 < req.state_of_charge <= 1.0:
            res.status = AssessArrivalResponse.BAD_REQUEST
            res.message = "state_of_charge %g outside (0, 1]" % req.state_of_charge
        elif req.state_of_charge < SOC_NO_FEASIBLE:
            res.status = AssessArrivalResponse.NO_FEASIBLE_ARRIVAL
            res.message = "fake: SoC %.3f below %.2f" % (req.state_of_charge, SOC_NO_FEASIBLE)
            res.latest_battery_arrival = float("nan")
        else:
            res.status = AssessArrivalResponse.OK
            res.latest_battery_arrival = LATEST_PER_SOC_S * usable
            res.latest_arrival = start + rospy.Duration(res.latest_battery_arrival)
            res.margin = MARGIN_PER_SOC_S * usable
            res.go = True
        return res


if __name__ == "__main__":
    rospy.init_node("uam_trajopt")
    FakeAssessArrival()
    rospy.spin()
