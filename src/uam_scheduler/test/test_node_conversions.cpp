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
