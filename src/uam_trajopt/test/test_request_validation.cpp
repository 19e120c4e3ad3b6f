// validateRequest at the boundary: NaN/Inf in every float field, the distance and clock limits,
// and the planner's answers to the requests that used to give OPTIMAL with NaN, INFEASIBLE_RTA
// with earliest 0, or SOLVER_FAILED.
#include "ehang_request.h"

#include <uam_trajopt/trajectory_planner.h>

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

using uam_trajopt::PlannerOptions;
using uam_trajopt::PlanStatus;
using uam_trajopt::TrajectoryPlanner;
using uam_trajopt::TrajectoryRequest;
using uam_trajopt::validateRequest;
using uam_trajopt_test::ehang;

namespace
{
bool mentions(const std::string& text, const std::string& word)
{
  return text.find(word) != std::string::npos;
}

struct FloatField
{
  const char* name;
  std::function<double&(TrajectoryRequest&)> field;
};

const std::vector<FloatField>& floatFields()
{
  static const std::vector<FloatField> fields = {
      {"distance_to_go", [](TrajectoryRequest& r) -> double& { return r.distance_m; }},
      {"initial_altitude", [](TrajectoryRequest& r) -> double& { return r.initial_altitude_m; }},
      {"initial_speed", [](TrajectoryRequest& r) -> double& { return r.initial_speed_mps; }},
      {"final_altitude", [](TrajectoryRequest& r) -> double& { return r.final_altitude_m; }},
      {"time_to_arrival", [](TrajectoryRequest& r) -> double& { return r.time_to_arrival_s; }},
      {"cruise_speed", [](TrajectoryRequest& r) -> double& { return r.cruise_speed_mps; }},
      {"approach_bearing", [](TrajectoryRequest& r) -> double& { return r.approach_bearing_rad; }},
      {"start_time", [](TrajectoryRequest& r) -> double& { return r.start_time_s; }},
  };
  return fields;
}
}  // namespace

TEST(RequestValidation, TheDefaultRequestIsFine)
{
  TrajectoryRequest r = ehang(1, 1500.0);
  r.approach_bearing_rad = -2.0;  // any finite bearing
  r.start_time_s = 1.7e9;
  EXPECT_EQ(validateRequest(r), "");
}

TEST(RequestValidation, NanAndInfInEveryFloatFieldAreNamed)
{
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const FloatField& f : floatFields())
    for (double value : bad)
    {
      TrajectoryRequest r = ehang(1, 1500.0);
      f.field(r) = value;
      const std::string message = validateRequest(r);
      EXPECT_TRUE(mentions(message, f.name)) << f.name << " = " << value << ": '" << message << "'";
    }
}

TEST(RequestValidation, NanBearingIsABadRequestNotAnOptimalTrajectory)
{
  TrajectoryPlanner planner;
  TrajectoryRequest r = ehang(1, 1500.0);
  r.approach_bearing_rad = std::numeric_limits<double>::quiet_NaN();
  const auto res = planner.plan(r);
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_TRUE(mentions(res.message, "approach_bearing")) << res.message;
}

TEST(RequestValidation, DistanceBeyondTheStatedMaximumIsABadRequest)
{
  TrajectoryPlanner planner;
  TrajectoryRequest r = ehang(1, 1500.0);
  r.distance_m = 1e12;
  const auto res = planner.plan(r);
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_TRUE(mentions(res.message, "distance_to_go")) << res.message;
  EXPECT_TRUE(mentions(res.message, "max_distance_to_go_m")) << res.message;
  // the limit is the option: just inside it the request passes validation
  PlannerOptions o;
  r.distance_m = o.max_distance_to_go_m;
  EXPECT_EQ(validateRequest(r, o), "");
  o.max_distance_to_go_m = 30000.0;
  r.distance_m = 30001.0;
  EXPECT_TRUE(mentions(validateRequest(r, o), "max_distance_to_go_m"));
}

TEST(RequestValidation, DistanceTooShortIsABadRequestNotASolverFailure)
{
  TrajectoryPlanner planner;
  TrajectoryRequest r = ehang(1, 300.0);
  r.distance_m = 1.0;
  const auto res = planner.plan(r);
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_TRUE(mentions(res.message, "distance_to_go")) << res.message;
  EXPECT_TRUE(mentions(res.message, "min_distance_to_go_m")) << res.message;
}

TEST(RequestValidation, MultirotorDistanceBelowItsStoppingDistanceIsABadRequest)
{
  // EHang 184 at 27.78 m/s with the 25 deg collective bound: v^2 / (2 g tan 25 deg) = 84.38 m
  PlannerOptions o;
  o.min_distance_to_go_m = 10.0;
  TrajectoryPlanner planner(o);
  TrajectoryRequest r = ehang(1, 300.0);
  r.distance_m = 50.0;
  const auto res = planner.plan(r);
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_TRUE(mentions(res.message, "stop")) << res.message;
  EXPECT_TRUE(mentions(res.message, "84.38")) << res.message;
  EXPECT_EQ(res.iterations, 0);  // answered before any solve
}

TEST(RequestValidation, ArrivalBeyondTheLargestRosTimeNamesStartTime)
{
  TrajectoryPlanner planner;
  TrajectoryRequest r = ehang(1, 1500.0);
  r.start_time_s = uam_trajopt::kMaxClockTime_s - 100.0;
  const auto res = planner.plan(r);
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_TRUE(mentions(res.message, "start_time")) << res.message;
  r.start_time_s = uam_trajopt::kMaxClockTime_s - 1500.0;  // arrives exactly at the last second
  EXPECT_EQ(validateRequest(r), "");
}
