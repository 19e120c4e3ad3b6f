// Message conversion of the scheduler node (scheduler_node.h): no conversion throws, every bad field is named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "uam_scheduler/scheduler_node.h"

using namespace uam_scheduler;

TEST(NodeConversions, ToRosTimeNeverThrowsAndRejectsOutOfRange)
{
  ros::Time t;
  EXPECT_TRUE(toRosTime(0.0, &t));
  EXPECT_EQ(t, ros::Time(0, 0));
  EXPECT_TRUE(toRosTime(4294967295.0, &t));
  EXPECT_EQ(t.sec, 4294967295u);
  EXPECT_TRUE(toRosTime(1.5, &t));
  EXPECT_EQ(t, ros::Time(1, 500000000));
  t = ros::Time(7, 0);
  for (double bad : { -1e-3, 4294967296.0, 4294967295.0 + 1e-3, std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::infinity() })
  {
    EXPECT_FALSE(toRosTime(bad, &t)) << bad;
    EXPECT_EQ(t, ros::Time(7, 0)) << "untouched";
  }
}

TEST(NodeConversions, RequestProblemsAreNamed)
{
  uam_msgs::EtaRequest msg;
  msg.aircraft_id = "a";
  msg.vehicle_type = "ehang184";
  msg.header.stamp = ros::Time(1700000000, 0);
  msg.eta = ros::Time(1700000600, 0);
  EXPECT_EQ(toArrivalRequest(msg).boundary_error, "");
  EXPECT_TRUE(std::isnan(toArrivalRequest(msg).earliest_s));  // zero = compute

  msg.state.state_of_charge = std::numeric_limits<double>::quiet_NaN();  // unknown: allowed
  EXPECT_EQ(toArrivalRequest(msg).boundary_error, "");
  msg.state.velocity.y = std::numeric_limits<double>::infinity();
  EXPECT_NE(toArrivalRequest(msg).boundary_error.find("state.velocity.y"), std::string::npos);
  msg.state.velocity.y = 0.0;
  msg.state.state_of_charge = std::numeric_limits<double>::infinity();
  EXPECT_NE(toArrivalRequest(msg).boundary_error.find("state.state_of_charge"), std::string::npos);
  msg.state.state_of_charge = 0.5;

  msg.action = 9;
  EXPECT_EQ(toArrivalRequest(msg).boundary_error, "unknown action 9");
  msg.action = uam_msgs::EtaRequest::ACTION_UPDATE;
  msg.eta = ros::Time(0, 0);
  EXPECT_EQ(toArrivalRequest(msg).boundary_error, "eta is zero (required)");
  msg.eta.sec = 1700000600;
  msg.eta.nsec = 1500000000u;  // not normalised
  EXPECT_NE(toArrivalRequest(msg).boundary_error.find("eta.nsecs"), std::string::npos);

  msg.eta = ros::Time(0, 0);
  msg.action = uam_msgs::EtaRequest::ACTION_COMMIT;  // a commit without ETA uses its slot
  msg.slot_rta = ros::Time(1700000300, 0);
  msg.slot_pad = 2;
  const ArrivalRequest c = toArrivalRequest(msg);
  EXPECT_EQ(c.boundary_error, "");
  EXPECT_EQ(c.action, RequestAction::Commit);
  EXPECT_TRUE(std::isnan(c.eta_s));
  EXPECT_DOUBLE_EQ(c.slot_rta_s, 1700000300.0);
  EXPECT_EQ(c.slot_pad, 2u);
}

TEST(NodeConversions, OutputTimesOutsideTheRangeBecomeZero)
{
  AssignmentOutput out;
  out.aircraft_id = "z";
  out.rta_s = 5e9;
  out.eta_s = std::numeric_limits<double>::quiet_NaN();
  out.landing_time_s = 1700000173.25;
  const uam_msgs::RtaAssignment m = toRtaAssignment(out, ros::Time(1, 0), uam_msgs::VehicleState());
  EXPECT_TRUE(m.rta.isZero());
  EXPECT_TRUE(m.eta.isZero());
  EXPECT_EQ(m.landing_time, ros::Time(1700000173, 250000000));
}

TEST(NodeConversions, AssessRequestFromTheRequestState)
{
  uam_msgs::EtaRequest msg;
  msg.aircraft_id = "b1";
  msg.vehicle_type = "ehang184";
  msg.header.stamp = ros::Time(1700000000, 0);
  msg.state.distance_to_go = 15000.0;
  msg.state.altitude = 300.0;
  msg.state.ground_speed = 30.0;
  msg.state.approach_bearing = 3.0;
  msg.state.state_of_charge = 0.7;
  msg.state.state_of_charge_std = std::numeric_limits<double>::quiet_NaN();
  uam_msgs::AssessArrival::Request q = toAssessRequest(msg, uam_msgs::AssessArrival::Request::_conop_type(1));
  EXPECT_EQ(q.vehicle_type, "ehang184");
  EXPECT_EQ(q.aircraft_id, "b1");
  EXPECT_EQ(q.conop, 1u);
  EXPECT_EQ(q.distance_to_go, 15000.0);
  EXPECT_EQ(q.approach_bearing, 3.0);  // the track the optimizer routes in the forecast wind
  EXPECT_EQ(q.initial_altitude, 300.0);
  EXPECT_EQ(q.initial_speed, 30.0);
  EXPECT_EQ(q.state_of_charge, 0.7);
  EXPECT_EQ(q.state_of_charge_std, 0.0) << "NaN std: the pack's default (0)";
  EXPECT_EQ(q.start_time, msg.header.stamp) << "state stamp zero: the request's";
  msg.state.header.stamp = ros::Time(1699999990, 500000000);
  msg.state.state_of_charge_std = 0.02;
  q = toAssessRequest(msg, 3);
  EXPECT_EQ(q.start_time, msg.state.header.stamp);
  EXPECT_EQ(q.state_of_charge_std, 0.02);
  EXPECT_EQ(q.conop, 3u);
  EXPECT_TRUE(q.cell_state.empty());
  EXPECT_TRUE(q.cell_state_covariance.empty());
  // the onboard estimate's cell state and covariance go to the Monte Carlo as they are
  msg.state.battery_cell_state = { 1, 2, 3, 4, 5, 6, 7, 290 };
  msg.state.battery_cell_state_covariance.assign(64, 0.0);
  msg.state.battery_cell_state_covariance[9] = 0.5;
  q = toAssessRequest(msg, 3);
  EXPECT_EQ(q.cell_state, msg.state.battery_cell_state);
  EXPECT_EQ(q.cell_state_covariance, msg.state.battery_cell_state_covariance);
}

TEST(NodeConversions, AssessResponseStatuses)
{
  const double now_s = 1700000100.0;
  uam_msgs::AssessArrival::Response r;
  r.status = uam_msgs::AssessArrival::Response::OK;
  r.latest_arrival = ros::Time(1700001800, 0);
  r.margin = 640.0;
  std::string problem;
  std::optional<BatteryAssessment> a = fromAssessResponse(r, now_s, 173.0, &problem);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->latest_arrival_s, 1700001800.0 - 173.0);  // the trajectory's end (landing) less the descent
  EXPECT_EQ(a->margin_s, 640.0);
  EXPECT_TRUE(a->feasible);

  r.latest_arrival = ros::Time(0, 0);  // OK without a latest arrival: not usable
  EXPECT_FALSE(fromAssessResponse(r, now_s, 173.0, &problem));
  EXPECT_NE(problem.find("without a latest arrival"), std::string::npos) << problem;

  r.status = uam_msgs::AssessArrival::Response::NO_FEASIBLE_ARRIVAL;  // latest = now: LATE at once
  r.margin = std::numeric_limits<double>::quiet_NaN();
  a = fromAssessResponse(r, now_s, 173.0, &problem);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->latest_arrival_s, now_s);
  EXPECT_EQ(a->margin_s, 0.0);
  EXPECT_FALSE(a->feasible);

  for (uint8_t status : { uam_msgs::AssessArrival::Response::SOLVER_FAILED, uam_msgs::AssessArrival::Response::BAD_REQUEST,
                          uam_msgs::AssessArrival::Response::UNKNOWN_VEHICLE, uam_msgs::AssessArrival::Response::NO_PACK })
  {
    r.status = status;
    r.message = "detail";
    problem.clear();
    EXPECT_FALSE(fromAssessResponse(r, now_s, 173.0, &problem)) << int(status);
    EXPECT_NE(problem.find("status " + std::to_string(status)), std::string::npos) << problem;
    EXPECT_NE(problem.find("detail"), std::string::npos) << problem;
  }
}

TEST(NodeConversions, AssignmentCarriesLatestSourcePriorityAndMargin)
{
  AssignmentOutput out;
  out.aircraft_id = "b1";
  out.latest_source = LatestSource::Battery;
  out.priority = true;
  out.battery_margin_s = 42.5;
  uam_msgs::RtaAssignment m = toRtaAssignment(out, ros::Time(1, 0), uam_msgs::VehicleState());
  EXPECT_EQ(m.latest_source, uam_msgs::RtaAssignment::LATEST_BATTERY);
  EXPECT_TRUE(m.priority);
  EXPECT_EQ(m.battery_margin, 42.5);
  out.latest_source = LatestSource::Nominal;
  out.battery_margin_s = std::numeric_limits<double>::quiet_NaN();
  m = toRtaAssignment(out, ros::Time(1, 0), uam_msgs::VehicleState());
  EXPECT_EQ(m.latest_source, uam_msgs::RtaAssignment::LATEST_NOMINAL);
  EXPECT_TRUE(std::isnan(m.battery_margin));
  out.latest_source = LatestSource::Given;
  EXPECT_EQ(toRtaAssignment(out, ros::Time(1, 0), uam_msgs::VehicleState()).latest_source,
            uam_msgs::RtaAssignment::LATEST_GIVEN);
}

TEST(NodeConversions, StateOfChargeBoundary)
{
  uam_msgs::EtaRequest msg;
  msg.aircraft_id = "a";
  msg.vehicle_type = "ehang184";
  msg.header.stamp = ros::Time(1700000000, 0);
  msg.eta = ros::Time(1700000600, 0);
  msg.state.state_of_charge = 0.6;
  msg.state.state_of_charge_std = 0.01;
  ArrivalRequest r = toArrivalRequest(msg);
  EXPECT_EQ(r.boundary_error, "");
  EXPECT_EQ(r.state_of_charge, 0.6);
  EXPECT_EQ(r.state_of_charge_std, 0.01);
  msg.state.state_of_charge_std = std::numeric_limits<double>::quiet_NaN();  // not given: allowed
  EXPECT_EQ(toArrivalRequest(msg).boundary_error, "");
  for (double bad : { -0.01, std::numeric_limits<double>::infinity() })
  {
    msg.state.state_of_charge_std = bad;
    EXPECT_NE(toArrivalRequest(msg).boundary_error.find("state.state_of_charge_std"), std::string::npos) << bad;
  }
}

TEST(NodeConversions, VehicleStateCellEstimateIsValidated)
{
  uam_msgs::VehicleState s;
  EXPECT_EQ(validateVehicleState(s), "");
  s.battery_cell_state.assign(8, 1.0);
  s.battery_cell_state_covariance.assign(64, 0.0);
  EXPECT_EQ(validateVehicleState(s), "");
  s.battery_cell_state_covariance.pop_back();
  EXPECT_NE(validateVehicleState(s).find("battery_cell_state needs 8 entries"), std::string::npos)
      << validateVehicleState(s);
  s.battery_cell_state_covariance.push_back(std::numeric_limits<double>::infinity());
  EXPECT_NE(validateVehicleState(s).find("battery_cell_state_covariance has a non-finite entry"), std::string::npos);
  s.battery_cell_state_covariance.back() = 0.0;
  s.battery_cell_state[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validateVehicleState(s).find("battery_cell_state has a non-finite entry"), std::string::npos);
}
