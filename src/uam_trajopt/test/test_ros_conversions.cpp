// ros_conversions at the edges of ROS time: no conversion throws, times clamp to the range.
#include <uam_trajopt/ros_conversions.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using uam_trajopt::addSecondsClamped;
using uam_trajopt::kMaxClockTime_s;
using uam_trajopt::rosTimeFromSec;

TEST(RosConversions, RosTimeFromSecClampsInsteadOfThrowing)
{
  EXPECT_EQ(rosTimeFromSec(-5.0), ros::Time(0, 0));
  EXPECT_EQ(rosTimeFromSec(std::numeric_limits<double>::quiet_NaN()), ros::Time(0, 0));
  EXPECT_EQ(rosTimeFromSec(1e12), ros::Time(4294967295u, 0));
  EXPECT_EQ(rosTimeFromSec(12.5), ros::Time(12, 500000000));
  EXPECT_EQ(addSecondsClamped(ros::Time(4294967000u, 0), 1500.0), ros::Time(4294967295u, 0));
  // exact nanoseconds inside the range
  EXPECT_EQ(addSecondsClamped(ros::Time(1765000000u, 123456789u), 1200.0), ros::Time(1765001200u, 123456789u));
}

TEST(RosConversions, RtaFarFromItsStateStampGivesATimeToArrivalNotAnException)
{
  uam_msgs::RtaAssignment a;
  a.vehicle_type = "ehang184";
  a.state.header.stamp = ros::Time(0, 0);
  a.rta = ros::Time(4000000000u, 0);  // ros::Duration(rta - stamp) would overflow int32 seconds
  uam_trajopt::TrajectoryRequest r;
  ASSERT_NO_THROW(r = uam_trajopt::requestFromRta(a, 1, false));
  EXPECT_DOUBLE_EQ(r.time_to_arrival_s, 4.0e9);
  EXPECT_EQ(uam_trajopt::validateRequest(r), "");  // inside ROS time: the planner answers (too late)
  a.state.header.stamp = ros::Time(4294967000u, 0);
  a.rta = ros::Time(100u, 0);  // negative time to arrival
  ASSERT_NO_THROW(r = uam_trajopt::requestFromRta(a, 1, false));
  EXPECT_TRUE(uam_trajopt::validateRequest(r).find("time_to_arrival") != std::string::npos);
}

TEST(RosConversions, ServiceRequestCarriesBearingAndStartTime)
{
  uam_msgs::OptimizeTrajectory::Request req;
  req.vehicle_type = "ehang184";
  req.time_to_arrival = 1500.0;
  req.approach_bearing = std::numeric_limits<double>::infinity();
  const auto now = ros::Time(1765000000u, 0);
  auto r = uam_trajopt::requestFromService(req, now);
  EXPECT_DOUBLE_EQ(r.start_time_s, 1765000000.0);  // zero start_time = now
  EXPECT_TRUE(uam_trajopt::validateRequest(r).find("approach_bearing") != std::string::npos);
  req.approach_bearing = 0.3;
  req.start_time = ros::Time(4294967295u - 100u, 0);
  r = uam_trajopt::requestFromService(req, now);
  EXPECT_TRUE(uam_trajopt::validateRequest(r).find("start_time") != std::string::npos);
}
