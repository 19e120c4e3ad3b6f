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

// The assessment request carries the approach bearing too: its route and forecast wind depend on it.
TEST(RosConversions, AssessRequestCarriesTheBearing)
{
  uam_msgs::AssessArrival::Request req;
  req.vehicle_type = "ehang184";
  req.distance_to_go = 15000.0;
  req.approach_bearing = 3.0;
  req.state_of_charge = 0.8;
  const uam_trajopt::AssessmentRequest a = uam_trajopt::requestFromService(req, ros::Time(1765000000u, 0));
  EXPECT_EQ(a.trajectory.approach_bearing_rad, 3.0);
  EXPECT_EQ(a.trajectory.distance_m, 15000.0);
  EXPECT_EQ(a.state_of_charge, 0.8);
}

namespace
{
/// A hand-made three-sample profile: along-track 0, 1000 and 5500 m at 20 m/s over the ground, descending at 1 m/s.
uam_trajopt::TrajectoryResult threeSampleResult(double distance_m)
{
  uam_trajopt::TrajectoryResult res;
  res.status = uam_trajopt::PlanStatus::Optimal;
  res.distance_m = distance_m;
  for (double x : { 0.0, 1000.0, 5500.0 })
  {
    uam_trajopt::ProfilePoint p;
    p.t = x / 20.0;
    p.x = x;
    p.h = 500.0 - p.t;
    p.vx = 20.0;
    p.vh = -1.0;
    res.profile.push_back(p);
  }
  return res;
}
}  // namespace

// Without a route the profile lies on the straight line along the approach bearing, position (D - x)(cos b, sin b)
// and velocity -V_x (cos b, sin b) exactly; with a route each sample sits at its along-track arc length on the
// polyline and flies its segment's direction at the ground speed.
TEST(RosConversions, Trajectory4DIsPlacedOnTheRouteOrTheStraightTrack)
{
  uam_trajopt::TrajectoryRequest straight;
  straight.approach_bearing_rad = 0.4;
  straight.time_to_arrival_s = 1000.0;
  const auto t = uam_trajopt::toTrajectory4D(threeSampleResult(7000.0), straight, ros::Time(100, 0), "A1", "vertiport");
  ASSERT_EQ(t.points.size(), 3u);
  for (const auto& q : t.points)
  {
    EXPECT_EQ(q.position.x, (7000.0 - q.along_track) * std::cos(0.4));
    EXPECT_EQ(q.position.y, (7000.0 - q.along_track) * std::sin(0.4));
    EXPECT_EQ(q.velocity.x, -20.0 * std::cos(0.4));
    EXPECT_EQ(q.velocity.y, -20.0 * std::sin(0.4));
    EXPECT_EQ(q.velocity.z, -1.0);
  }
  uam_trajopt::TrajectoryRequest routed = straight;
  routed.route_m = { { 3000.0, 4000.0 }, { 3000.0, 0.0 }, { 0.0, 0.0 } };  // 4000 m south, then 3000 m west
  const auto r = uam_trajopt::toTrajectory4D(threeSampleResult(7000.0), routed, ros::Time(100, 0), "A1", "vertiport");
  ASSERT_EQ(r.points.size(), 3u);
  const double expected[3][4] = { { 3000.0, 4000.0, 0.0, -20.0 },
                                  { 3000.0, 3000.0, 0.0, -20.0 },
                                  { 1500.0, 0.0, -20.0, 0.0 } };
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(r.points[k].position.x, expected[k][0], 1e-9) << k;
    EXPECT_NEAR(r.points[k].position.y, expected[k][1], 1e-9) << k;
    EXPECT_NEAR(r.points[k].velocity.x, expected[k][2], 1e-9) << k;
    EXPECT_NEAR(r.points[k].velocity.y, expected[k][3], 1e-9) << k;
    EXPECT_DOUBLE_EQ(r.points[k].position.z, r.points[k].altitude);
  }
}

// The service's route fields: the defaults are today's request (straight, calm, no zones); an unknown planner, a NaN
// wind, both winds and an unreadable airspace file are errors naming the field, never exceptions.
TEST(RosConversions, ServiceRouteFieldsAreCheckedAtTheBoundary)
{
  uam_msgs::OptimizeTrajectory::Request req;
  std::string error = "unset";
  uam_trajopt::ArrivalRouteInputs in = uam_trajopt::routeInputsFromService(req, "", error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(in.planner, "straight");
  EXPECT_FALSE(in.wind);
  EXPECT_TRUE(in.zones.circles.empty() && in.zones.polygons.empty());
  req.route_planner = uam_msgs::OptimizeTrajectory::Request::ROUTE_MDP;
  req.wind_speed = 5.0;
  req.wind_from_deg = 90.0;
  in = uam_trajopt::routeInputsFromService(req, "", error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(in.planner, "mdp");
  ASSERT_TRUE(in.wind);
  const auto expectError = [](const uam_msgs::OptimizeTrajectory::Request& bad, const std::string& needle) {
    std::string e;
    ASSERT_NO_THROW(uam_trajopt::routeInputsFromService(bad, "", e));
    EXPECT_NE(e.find(needle), std::string::npos) << e;
  };
  auto bad = req;
  bad.route_planner = 7;
  expectError(bad, "route_planner");
  bad = req;
  bad.wind_speed = std::numeric_limits<double>::quiet_NaN();
  expectError(bad, "wind_speed");
  bad = req;
  bad.wind_file = "uniform_west_10";
  expectError(bad, "both");
  bad = req;
  bad.no_fly_file = "/nonexistent/no_fly.yaml";
  expectError(bad, "no_fly_file");

  uam_trajopt::RouteArrivalResult route;
  route.route_m = { { 3000.0, 4000.0 }, { 0.0, 0.0 } };
  route.length_m = 5000.0;
  route.altitude_m = 450.0;
  uam_msgs::OptimizeTrajectory::Response res;
  uam_trajopt::fillRouteResponse(route, res);
  ASSERT_EQ(res.route.size(), 2u);
  EXPECT_EQ(res.route[0].x, 3000.0);
  EXPECT_EQ(res.route[0].y, 4000.0);
  EXPECT_EQ(res.route[1].z, 450.0);
  EXPECT_EQ(res.route_length, 5000.0);
}
