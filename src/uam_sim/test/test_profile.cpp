// Profile interpolation, ETA (docs/scheduling.md) and the kinematic fallback.
#include <gtest/gtest.h>

#include <cmath>

#include "uam_sim/profile.h"

using namespace uam_sim;

namespace {
VehiclePerformance ehang() {
  VehiclePerformance v;
  v.vehicle_type = "ehang184";
  v.cruise_speed_mps = 27.78;
  v.vmo_mps = 33.33;
  v.min_speed_mps = 13.89;
  v.descent_time_s = 161.7;
  v.hover_power_W = 36.4e3;
  v.cruise_power_W = [](double) { return 39.3e3; };
  return v;
}
constexpr double kTimeTol = 1e-6;  // [s] exact kinematics up to rounding
}  // namespace

TEST(Profile, InterpolatesLinearlyAndClamps) {
  std::vector<ProfileSample> s(2);
  s[0].time_s = 10.0;
  s[1].time_s = 20.0;
  s[1].x_m = 100.0;
  s[1].z_m = -50.0;
  s[1].power_W = 1000.0;
  s[1].phase = Phase::Descent;
  const FlightProfile p(s, "test");
  EXPECT_DOUBLE_EQ(p.sample(12.5).x_m, 25.0);
  EXPECT_DOUBLE_EQ(p.sample(12.5).z_m, -12.5);
  EXPECT_DOUBLE_EQ(p.sample(12.5).power_W, 250.0);
  EXPECT_EQ(p.sample(12.5).phase, Phase::Cruise);
  EXPECT_DOUBLE_EQ(p.sample(5.0).x_m, 0.0);
  EXPECT_DOUBLE_EQ(p.sample(25.0).x_m, 100.0);
  s[1].time_s = 10.0;
  EXPECT_THROW(FlightProfile(s, "dup"), ScenarioError);
  s[1].time_s = NAN;
  EXPECT_THROW(FlightProfile(s, "nan"), ScenarioError);
  EXPECT_THROW(FlightProfile({}, "empty"), ScenarioError);
}

TEST(Eta, EmergentAndExpanded) {
  VertiportConfig v;  // metering gate 400 m, transition 30 s
  EXPECT_NEAR(timeToMf1_s(20000.0, 27.78, Operations::Emergent, v), 20000.0 / 27.78, 1e-9);
  EXPECT_NEAR(timeToMf1_s(20000.0, 27.78, Operations::Expanded, v), 19600.0 / 27.78 + 30.0, 1e-9);
  EXPECT_NEAR(timeToMf1_s(200.0, 27.78, Operations::Expanded, v), 15.0, 1e-9);  // inside the gate: pro rata
  EXPECT_DOUBLE_EQ(timeToMf1_s(-5.0, 27.78, Operations::Emergent, v), 0.0);
}

TEST(Fallback, MeetsRtaAndLandsAfterDescent) {
  const VehiclePerformance v = ehang();
  const FallbackStart start{100.0, 20000.0, 0.0, 500.0};
  const double rta = 100.0 + 20000.0 / 25.0;  // needs 25 m/s: inside [13.89, 33.33]
  const FallbackPlan plan = buildFallbackProfile(start, 0.0, 0.0, rta, 0.0, 5.0, v);
  EXPECT_NEAR(plan.mf1_time_s, rta, kTimeTol);
  EXPECT_NEAR(plan.cruise_speed_mps, 25.0, 1e-9);
  EXPECT_NEAR(plan.landing_time_s, rta + 161.7, kTimeTol);
  EXPECT_DOUBLE_EQ(plan.hold_s, 0.0);
  EXPECT_NEAR(std::hypot(plan.profile.sample(100.0).vx_mps, plan.profile.sample(100.0).vy_mps), 25.0, 1e-9);
  const ProfileSample mid = plan.profile.sample(100.0 + 400.0);
  EXPECT_NEAR(mid.x_m, 10000.0, 1e-3);
  EXPECT_NEAR(std::hypot(mid.vx_mps, mid.vy_mps), 25.0, 1e-9);
  EXPECT_EQ(mid.phase, Phase::Cruise);
  const ProfileSample desc = plan.profile.sample(rta + 80.0);
  EXPECT_EQ(desc.phase, Phase::Descent);
  EXPECT_NEAR(desc.vz_mps, -495.0 / 161.7, 1e-9);
  const ProfileSample end = plan.profile.sample(plan.landing_time_s);
  EXPECT_NEAR(end.z_m, 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(end.vz_mps, 0.0);
}

TEST(Fallback, HoldsWhenEvenMinSpeedIsTooFastAndUsesScheduledLanding) {
  const VehiclePerformance v = ehang();
  const FallbackStart start{0.0, 0.0, 10000.0, 500.0};
  const double rta = 2000.0;  // 10 km at 13.89 m/s takes 720 s: hold 1280 s first
  const FallbackPlan plan = buildFallbackProfile(start, 30.0, 0.0, rta, rta + 200.0, 5.0, v);
  const double d = std::hypot(30.0, 10000.0);
  EXPECT_NEAR(plan.hold_s, rta - d / 13.89, kTimeTol);
  EXPECT_NEAR(plan.mf1_time_s, rta, kTimeTol);
  EXPECT_NEAR(plan.landing_time_s, rta + 200.0, kTimeTol);  // scheduled landing later than the fastest descent
  EXPECT_EQ(plan.profile.sample(500.0).phase, Phase::Hover);
  EXPECT_NEAR(plan.profile.sample(500.0).y_m, 10000.0, 1e-9);
  EXPECT_NEAR(plan.profile.sample(plan.landing_time_s).x_m, 30.0, 1e-9);  // lands on the assigned pad
}

TEST(Fallback, ArrivesLateAtVmoWhenRtaUnreachable) {
  const VehiclePerformance v = ehang();
  const FallbackStart start{0.0, 10000.0, 0.0, 500.0};
  const FallbackPlan plan = buildFallbackProfile(start, 0.0, 0.0, 100.0, 0.0, 5.0, v);
  EXPECT_NEAR(plan.cruise_speed_mps, 33.33, 1e-12);
  EXPECT_NEAR(plan.mf1_time_s, 10000.0 / 33.33, kTimeTol);
}

TEST(Nominal, CruisesAtNominalThenHolds) {
  const VehiclePerformance v = ehang();
  const FallbackStart start{0.0, -5000.0, 0.0, 400.0};
  const FlightProfile p = buildNominalProfile(start, 0.0, 0.0, 1000.0, v);
  EXPECT_NEAR(p.sample(100.0).x_m, -5000.0 + 2778.0, 1e-6);
  EXPECT_EQ(p.sample(500.0).phase, Phase::Hover);
  EXPECT_NEAR(p.endTime(), 1000.0, kTimeTol);
  EXPECT_NEAR(p.sample(999.0).z_m, 400.0, 1e-12);
}
