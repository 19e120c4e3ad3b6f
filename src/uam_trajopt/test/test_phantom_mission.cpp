// DJI Phantom 4 validation mission (docs/vehicle_models.md, docs/conops.md "Phantom 4 mission"): 1200 s, 5 m -> 5 m,
// 0.1 m/s at both ends, climb to the configured cruise altitude, level cruise at one ground speed, descent.
#include <gtest/gtest.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/vehicle.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;

constexpr double kDuration_s = 1200.0;
constexpr double kEndAltitude_m = 5.0;
constexpr double kEndSpeed_mps = 0.1;

const TrajectoryPlanner& planner()
{
  static const TrajectoryPlanner p{PlannerOptions()};
  return p;
}

const um::VehicleConfig& phantom()
{
  static const um::VehicleConfig cfg = um::loadVehicleConfig("phantom4");
  return cfg;
}

/// The mission at `speed_mps`; cruise altitude 0 = the configured one.
TrajectoryRequest mission(double speed_mps, double cruise_altitude_m = 0.0)
{
  TrajectoryRequest r;
  r.vehicle_type = "phantom4";
  r.time_to_arrival_s = kDuration_s;
  r.fixed_duration_mission = true;
  r.cruise_speed_mps = speed_mps;
  r.mission_cruise_altitude_m = cruise_altitude_m;
  return r;
}

/// Solved missions, one per (speed, cruise altitude): the tests share the solves.
const TrajectoryResult& solved(double speed_mps, double cruise_altitude_m = 0.0)
{
  static std::map<std::pair<double, double>, TrajectoryResult> cache;
  const auto key = std::make_pair(speed_mps, cruise_altitude_m);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, planner().plan(mission(speed_mps, cruise_altitude_m))).first;
  return it->second;
}

double trapezoid(const std::vector<ProfilePoint>& profile, double ProfilePoint::*quantity)
{
  double sum = 0.0;
  for (size_t i = 1; i < profile.size(); ++i)
    sum += 0.5 * (profile[i].*quantity + profile[i - 1].*quantity) * (profile[i].t - profile[i - 1].t);
  return sum;
}

TEST(PhantomMission, CruiseAltitudeIsConfigured)
{
  ASSERT_TRUE(phantom().mission_cruise_altitude_m.has_value());
  EXPECT_DOUBLE_EQ(*phantom().mission_cruise_altitude_m, 100.0);
}

// climb 5 m -> the configured altitude, level cruise there, descent to 5 m and 0.1 m/s, 1200 s in all
TEST(PhantomMission, ClimbsToTheConfiguredAltitudeAndDescendsToTheEndAltitude)
{
  const double cruise_altitude_m = *phantom().mission_cruise_altitude_m;
  const TrajectoryResult& res = solved(10.0);
  ASSERT_EQ(res.status, PlanStatus::Optimal) << res.message;
  ASSERT_EQ(res.phases.size(), 3u);
  EXPECT_EQ(res.phases[0].phase, FlightPhase::Transition);  // the climb
  EXPECT_EQ(res.phases[1].phase, FlightPhase::Cruise);
  EXPECT_EQ(res.phases[2].phase, FlightPhase::Descent);
  double duration_s = 0.0;
  for (const PhaseSummary& p : res.phases)
    duration_s += p.duration_s;
  EXPECT_NEAR(duration_s, kDuration_s, 1e-6);
  ASSERT_FALSE(res.profile.empty());
  EXPECT_NEAR(res.profile.front().t, 0.0, 1e-9);
  EXPECT_NEAR(res.profile.back().t, kDuration_s, 1e-6);
  EXPECT_NEAR(res.profile.front().h, kEndAltitude_m, 1e-6);
  EXPECT_NEAR(res.profile.back().h, kEndAltitude_m, 1e-6);
  EXPECT_NEAR(res.profile.front().vx, kEndSpeed_mps, 1e-6);
  EXPECT_NEAR(res.profile.back().vx, kEndSpeed_mps, 1e-6);
  double h_max = 0.0;
  for (const ProfilePoint& pt : res.profile)
  {
    h_max = std::max(h_max, pt.h);
    if (pt.phase == FlightPhase::Cruise)
    {
      EXPECT_NEAR(pt.h, cruise_altitude_m, 1e-6) << "t " << pt.t;
      EXPECT_NEAR(pt.vx, 10.0, 1e-6) << "t " << pt.t;
    }
  }
  EXPECT_NEAR(h_max, cruise_altitude_m, 1e-3);
  // the climb takes at least (100 - 5) m / 6 m/s, the descent (100 - 5) m / 4 m/s
  EXPECT_GE(res.phases[0].duration_s, (cruise_altitude_m - kEndAltitude_m) / 6.0 - 1e-6);
  EXPECT_GE(res.phases[2].duration_s, (cruise_altitude_m - kEndAltitude_m) / 4.0 - 1e-6);
}

// every sample within the climb rate (6 m/s), descent rate (4 m/s), altitude (5 m .. 121.92 m) and speed (<= the
// cruise speed) bounds; at the collocation points of the descent the VRS ratio within [vrs_ratio_min, 0]
TEST(PhantomMission, EverySampleWithinTheRateAltitudeSpeedAndVrsBounds)
{
  const um::MultirotorParams& p = phantom().multirotor();
  const um::MultirotorModel model(p);
  for (const auto& c : {std::make_pair(10.0, 0.0), std::make_pair(16.0, 121.92), std::make_pair(4.0, 30.0)})
  {
    const TrajectoryResult& res = solved(c.first, c.second);
    ASSERT_EQ(res.status, PlanStatus::Optimal) << res.message;
    int descent_points = 0;
    for (const ProfilePoint& pt : res.profile)
    {
      const std::string at = "V " + std::to_string(c.first) + " t " + std::to_string(pt.t);
      EXPECT_LE(pt.vh, 6.0 + 1e-6) << at;
      EXPECT_GE(pt.vh, -4.0 - 1e-6) << at;
      EXPECT_LE(pt.h, 121.92 + 1e-6) << at;
      EXPECT_GE(pt.h, kEndAltitude_m - 1e-6) << at;  // no lower than the ends
      EXPECT_GE(pt.vx, -1e-6) << at;
      EXPECT_LE(pt.vx, c.first + 1e-6) << at;
      EXPECT_LE(pt.power, p.max_power_W + 1e-6) << at;
      if (pt.collocation && pt.phase == FlightPhase::Descent)
      {
        ++descent_points;
        const double vrs = model.vrsRatio(pt.thrust, pt.vx, pt.vh, pt.pitch, pt.h).value;
        EXPECT_GE(vrs, p.vrs_ratio_min - 1e-6) << at;
        EXPECT_LE(vrs, 1e-6) << at;
      }
    }
    EXPECT_GT(descent_points, 0);
  }
}

// the reported range is the distance flown: the integral of the ground speed over the samples (trapezoid on a
// 1 s step plus the collocation points: within 0.1 %)
TEST(PhantomMission, RangeIsTheIntegralOfTheGroundSpeed)
{
  for (double speed : {6.0, 10.0, 14.0})
  {
    const TrajectoryResult& res = solved(speed);
    ASSERT_EQ(res.status, PlanStatus::Optimal) << res.message;
    EXPECT_NEAR(res.distance_m, trapezoid(res.profile, &ProfilePoint::vx), 1e-3 * res.distance_m) << speed;
    EXPECT_NEAR(res.distance_m, res.profile.back().x, 1e-6 * res.distance_m) << speed;
  }
}

// climbing and descending cost range: less than the level mission at 10 m/s, more than the cruise alone covers
TEST(PhantomMission, ClimbAndDescentCostRangeAtTenMetersPerSecond)
{
  const TrajectoryResult& climbing = solved(10.0);
  const TrajectoryResult& level = solved(10.0, kEndAltitude_m);
  ASSERT_EQ(climbing.status, PlanStatus::Optimal) << climbing.message;
  ASSERT_EQ(level.status, PlanStatus::Optimal) << level.message;
  ASSERT_EQ(level.phases.size(), 3u);
  for (const ProfilePoint& pt : level.profile)
    EXPECT_NEAR(pt.h, kEndAltitude_m, 1e-6);  // the level mission stays at 5 m
  EXPECT_LT(climbing.distance_m, level.distance_m);
  const double cruise_only_m = 10.0 * climbing.phases[1].duration_s;
  EXPECT_GT(climbing.distance_m, cruise_only_m);
  // at 10 m/s the climb and descent also cost energy (the descent recovers most of the climb's m g dh = 1.31 kJ:
  // measured +0.33 kJ), and the range the transients lose is at most their duration at the cruise speed
  EXPECT_GT(climbing.energy_J, level.energy_J);
  EXPECT_LT(level.distance_m - climbing.distance_m, 10.0 * (climbing.phases[0].duration_s + climbing.phases[2].duration_s));
}

// energy per cruise speed: decreasing down to the cheapest speed of the sweep, increasing after it, that speed
// strictly inside (8, 16) m/s; the NLopt optimum between 8 and 16 m/s and no dearer than the sweep's best
TEST(PhantomMission, EnergyPerCruiseSpeedIsConvexShapedAroundTheOptimum)
{
  const std::vector<double> speeds = {4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0};
  std::vector<double> energy;
  for (double v : speeds)
  {
    const TrajectoryResult& res = solved(v);
    ASSERT_EQ(res.status, PlanStatus::Optimal) << v << ": " << res.message;
    energy.push_back(res.energy_J);
  }
  const size_t best = std::min_element(energy.begin(), energy.end()) - energy.begin();
  EXPECT_GT(speeds[best], 8.0);
  EXPECT_LT(speeds[best], 16.0);
  for (size_t i = 1; i < speeds.size(); ++i)
    if (i <= best)
      EXPECT_LT(energy[i], energy[i - 1]) << speeds[i];
    else
      EXPECT_GT(energy[i], energy[i - 1]) << speeds[i];
  for (size_t i = 1; i + 1 < speeds.size(); ++i)  // second differences on the uniform 2 m/s grid
    EXPECT_GT(energy[i + 1] - 2.0 * energy[i] + energy[i - 1], 0.0) << speeds[i];
  double speed = 0.0;
  const TrajectoryResult opt = planner().optimalMissionSpeed(mission(0.0), speed);
  ASSERT_EQ(opt.status, PlanStatus::Optimal) << opt.message;
  EXPECT_GT(speed, 8.0);
  EXPECT_LT(speed, 16.0);
  EXPECT_LE(opt.energy_J, energy[best] * (1.0 + 1e-6));
}

// the cruise altitude per request: a value below the end altitude or above 121.92 m is a BAD_REQUEST naming it
TEST(PhantomMission, RequestCruiseAltitudeOutsideTheBoundsIsABadRequest)
{
  for (double h : {3.0, 130.0})
  {
    const TrajectoryResult res = planner().plan(mission(10.0, h));
    EXPECT_EQ(res.status, PlanStatus::BadRequest) << h;
    EXPECT_NE(res.message.find("mission_cruise_altitude"), std::string::npos) << res.message;
  }
  TrajectoryRequest r = mission(10.0, std::nan(""));
  const TrajectoryResult res = planner().plan(r);
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_NE(res.message.find("mission_cruise_altitude"), std::string::npos) << res.message;
}

// the config key: a finite number above default_cruise_altitude_m (5 m), at most altitude_max_m (121.92 m), for
// multirotors only; a bad value fails the load naming the key
TEST(PhantomMission, ConfigCruiseAltitudeIsValidated)
{
  YAML::Node node = YAML::LoadFile(um::defaultConfigDir() + "/vehicles/phantom4.yaml");
  for (const char* bad : {"5.0", "130.0", "-1", ".nan", "high"})
  {
    node["mission_cruise_altitude_m"] = YAML::Load(bad);
    try
    {
      um::vehicleConfigFromYaml(node, "phantom4 test");
      ADD_FAILURE() << bad << " accepted";
    }
    catch (const um::VehicleConfigError& e)
    {
      EXPECT_NE(std::string(e.what()).find("mission_cruise_altitude_m"), std::string::npos) << e.what();
    }
  }
  node["mission_cruise_altitude_m"] = 121.92;
  EXPECT_DOUBLE_EQ(*um::vehicleConfigFromYaml(node, "phantom4 test").mission_cruise_altitude_m, 121.92);
  node.remove("mission_cruise_altitude_m");
  EXPECT_FALSE(um::vehicleConfigFromYaml(node, "phantom4 test").mission_cruise_altitude_m.has_value());
  YAML::Node vahana = YAML::LoadFile(um::defaultConfigDir() + "/vehicles/vahana.yaml");
  vahana["mission_cruise_altitude_m"] = 100.0;
  EXPECT_THROW(um::vehicleConfigFromYaml(vahana, "vahana test"), um::VehicleConfigError);
}
}  // namespace
