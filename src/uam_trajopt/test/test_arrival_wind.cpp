// Multirotor arrival in an along-track wind (docs/conops.md "Wind"): the airspeed V_x - W(h) drives drag, rotor inflow
// and power; the nominal cruise is flown at the nominal airspeed. EHang 184, default geometry (20 km, start east of
// the vertiport at approach bearing 0, flying west): a wind from 90 deg is a tailwind, from 270 a headwind.
#include <gtest/gtest.h>

#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/wind_config.h>

#include "ehang_request.h"

#include <cmath>
#include <memory>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;
using uam_trajopt_test::ehang;

const TrajectoryPlanner& planner() { return uam_trajopt_test::defaultPlanner(); }

TrajectoryRequest inWind(TrajectoryRequest r, const std::string& uniform)
{
  r.wind = um::windFromOptions("", uniform);
  return r;
}

/// OPTIMAL, and the RK4 re-integration in the wind within the limits (1 % of the 20 km, 2 m of altitude).
void expectOptimalAndReintegrated(const TrajectoryResult& r)
{
  ASSERT_EQ(r.status, PlanStatus::Optimal) << r.message;
  EXPECT_LT(r.reintegration_error_distance_m, 0.01 * 20000.0);
  EXPECT_LT(r.reintegration_error_altitude_m, 2.0);
}

// A calm field is calm air: the same plan to the last digit of the energy.
TEST(ArrivalWind, CalmFieldIsTheCalmPlan)
{
  for (int conop : { 1, 4 })
  {
    TrajectoryRequest calm_field = ehang(conop, 1500);
    calm_field.wind = std::make_shared<um::CalmWind>();
    const TrajectoryResult a = planner().plan(ehang(conop, 1500)), b = planner().plan(calm_field);
    ASSERT_EQ(a.status, PlanStatus::Optimal) << a.message;
    ASSERT_EQ(b.status, PlanStatus::Optimal) << b.message;
    EXPECT_NEAR(b.energy_J, a.energy_J, 1e-9 * a.energy_J) << "CONOP " << conop;
  }
}

// CONOP 4 cruises at the nominal airspeed 27.78 m/s within the 27.78 m/s ground-speed bound: against a 5 m/s headwind
// at 22.78 m/s over the ground, with a 5 m/s tailwind at 27.78 m/s over the ground (22.78 m/s airspeed). Its cruise
// power is the level trim at that airspeed and its hover over the vertiport the trim at 5 m/s of airspeed (0.1 %,
// less than the calm hover: translational lift); the RK4 re-integration in the wind lands within the limits (1 % of
// the distance, 2 m). CONOP 1 (the delay in the descent) costs less with the tailwind and more against the headwind.
// (CONOP 4 at a late RTA costs less against the headwind too: the longer cruise replaces hover.)
TEST(ArrivalWind, SteadyCruiseFliesTheTrimOfItsAirspeed)
{
  const um::MultirotorModel& model = uam_trajopt_test::ehangModelFromConfig();
  const TrajectoryResult calm = planner().plan(ehang(4, 1500));
  const TrajectoryResult tail = planner().plan(inWind(ehang(4, 1500), "5,90"));
  const TrajectoryResult head = planner().plan(inWind(ehang(4, 1500), "5,270"));
  for (const TrajectoryResult* r : { &calm, &tail, &head })
    expectOptimalAndReintegrated(*r);
  if (HasFatalFailure())
    return;
  const auto cruisePower = [](const TrajectoryResult& r) {
    return r.phaseEnergy(FlightPhase::Cruise) / r.phaseDuration(FlightPhase::Cruise);
  };
  EXPECT_NEAR(cruisePower(calm), model.levelTrim(27.78, 500.0).power_W, 1e-3 * cruisePower(calm));
  EXPECT_NEAR(cruisePower(tail), model.levelTrim(22.78, 500.0).power_W, 1e-3 * cruisePower(tail));
  EXPECT_NEAR(cruisePower(head), model.levelTrim(27.78, 500.0).power_W, 1e-3 * cruisePower(head));
  const auto hoverPower = [](const TrajectoryResult& r) {
    return r.phaseEnergy(FlightPhase::Hover) / r.phaseDuration(FlightPhase::Hover);
  };
  EXPECT_NEAR(hoverPower(calm), model.hoverPower(500.0), 1e-3 * hoverPower(calm));
  EXPECT_NEAR(hoverPower(head), model.levelTrim(5.0, 500.0).power_W, 1e-3 * hoverPower(head));
  EXPECT_LT(hoverPower(head), hoverPower(calm));
  // against the headwind the cruise takes D_cruise / 22.78 instead of D_cruise / 27.78 (2 %)
  EXPECT_NEAR(head.phaseDuration(FlightPhase::Cruise) / calm.phaseDuration(FlightPhase::Cruise), 27.78 / 22.78, 0.02);
  const TrajectoryResult c1 = planner().plan(ehang(1, 1500));
  const TrajectoryResult c1_tail = planner().plan(inWind(ehang(1, 1500), "5,90"));
  const TrajectoryResult c1_head = planner().plan(inWind(ehang(1, 1500), "5,270"));
  for (const TrajectoryResult* r : { &c1, &c1_tail, &c1_head })
    expectOptimalAndReintegrated(*r);
  if (HasFatalFailure())
    return;
  EXPECT_LT(c1_tail.energy_J, c1.energy_J);
  EXPECT_GT(c1_head.energy_J, c1.energy_J);
}

// Fixed pitch (+-6 deg): the nominal airspeed is 0.99 x the 14.17 m/s the pitch bound allows in level flight, so the
// earliest arrival is about D / (V_nom + W): a 3 m/s tailwind brings it forward, a headwind pushes it back, each
// within 2 % of that hand calculation's change.
TEST(ArrivalWind, EarliestArrivalFollowsTheGroundSpeed)
{
  TrajectoryRequest r = ehang(1, 1000);
  r.fixed_pitch = true;
  const TrajectoryResult calm = planner().plan(r);
  const TrajectoryResult tail = planner().plan(inWind(r, "3,90"));
  const TrajectoryResult head = planner().plan(inWind(r, "3,270"));
  for (const TrajectoryResult* res : { &calm, &tail, &head })
    ASSERT_EQ(res->status, PlanStatus::InfeasibleRta) << res->message;
  const double v_nom = calm.cruise_speed_mps;  // the calm nominal speed (airspeed = ground speed)
  ASSERT_GT(v_nom, 13.0);
  const double transients_s = calm.earliest_feasible_arrival_s - 20000.0 / v_nom;
  EXPECT_NEAR(tail.earliest_feasible_arrival_s - transients_s, 20000.0 / (v_nom + 3.0), 0.02 * 20000.0 / (v_nom + 3.0));
  EXPECT_NEAR(head.earliest_feasible_arrival_s - transients_s, 20000.0 / (v_nom - 3.0), 0.02 * 20000.0 / (v_nom - 3.0));
  EXPECT_LT(tail.earliest_feasible_arrival_s, calm.earliest_feasible_arrival_s);
  EXPECT_GT(head.earliest_feasible_arrival_s, calm.earliest_feasible_arrival_s);
}

// The Vahana arrival flies a wind (test_tiltwing_wind.cpp); a problem that does not model wind refuses one (the
// Phantom mission).
TEST(ArrivalWind, ProblemsWithoutWindRefuseIt)
{
  TrajectoryRequest vahana;
  vahana.vehicle_type = "vahana";
  vahana.time_to_arrival_s = 1500;
  const TrajectoryResult r = planner().plan(inWind(vahana, "5,90"));
  EXPECT_EQ(r.status, PlanStatus::Optimal) << r.message;
  TrajectoryRequest mission;
  mission.vehicle_type = "phantom4";
  mission.fixed_duration_mission = true;
  mission.time_to_arrival_s = 1200;
  EXPECT_EQ(planner().plan(inWind(mission, "5,90")).status, PlanStatus::BadRequest);
}
}  // namespace
