// Vahana tilt-wing arrival in an along-track wind (docs/conops.md "Wind"): the level phases fly the airspeed V - W0 of
// the tailwind W0 at cruise altitude, the cruise speed (nominal or constant) is an airspeed. Reference geometry
// (50 km, 500 m -> 5 m, start east of the vertiport at approach bearing 0, flying west): a wind from 90 deg is a
// tailwind, from 270 a headwind.
#include <gtest/gtest.h>

#include <uam_trajopt/tiltwing_ocp.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/vehicle.h>
#include <uam_vehicle_models/wind_config.h>

#include "phase_jacobian_check.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;

constexpr double kDistance_m = 50000.0, kAltitude_m = 500.0, kWind_mps = 5.0;

const um::TiltWingModel& vahanaModel()
{
  static const um::TiltWingModel model(um::loadVehicleConfig("vahana").tiltWing());
  return model;
}

const TrajectoryPlanner& planner()
{
  static const TrajectoryPlanner p{ [] {
    PlannerOptions o;
    o.always_compute_earliest = true;
    return o;
  }() };
  return p;
}

/// The reference request at RTA @p rta_s: constant cruise airspeed @p speed_mps, or free speed for 0.
TrajectoryRequest vahana(double speed_mps, double rta_s)
{
  TrajectoryRequest r;
  r.vehicle_type = "vahana";
  r.time_to_arrival_s = rta_s;
  r.cruise_mode = static_cast<int>(speed_mps > 0 ? CruiseMode::ConstantSpeed : CruiseMode::FreeSpeed);
  r.cruise_speed_mps = speed_mps;
  return r;
}

/// @p r in a uniform wind "SPEED,FROM_DEG"; "" for no wind, "calm" for an explicit calm field.
TrajectoryRequest inWind(TrajectoryRequest r, const std::string& uniform)
{
  if (uniform == "calm")
    r.wind = std::make_shared<um::CalmWind>();
  else if (!uniform.empty())
    r.wind = um::windFromOptions("", uniform);
  return r;
}

/// Each request solved once per test binary, all on one planner (its caches keyed by the wind profile: the earliest
/// arrivals of one geometry differ by wind).
const TrajectoryResult& planned(double speed_mps, double rta_s, const std::string& wind)
{
  static std::map<std::string, TrajectoryResult> results;
  const std::string key = std::to_string(speed_mps) + "|" + std::to_string(rta_s) + "|" + wind;
  auto it = results.find(key);
  if (it == results.end())
    it = results.emplace(key, planner().plan(inWind(vahana(speed_mps, rta_s), wind))).first;
  return it->second;
}

/// OPTIMAL, and the RK4 re-integration in the wind within the planner's limits.
void expectOptimalAndReintegrated(const TrajectoryResult& r, const std::string& what)
{
  const PlannerOptions limits;
  ASSERT_EQ(r.status, PlanStatus::Optimal) << what << ": " << r.message;
  EXPECT_LT(r.reintegration_error_distance_m, limits.reintegration_distance_tolerance * kDistance_m) << what;
  EXPECT_LT(r.reintegration_error_altitude_m, limits.reintegration_altitude_tolerance_m) << what;
  EXPECT_TRUE(std::isfinite(r.earliest_feasible_arrival_s)) << what;
}

/// Hand calculation of the transition over the ground in the tailwind w: drag-only from airspeed v_air - in a
/// headwind until the ground speed is 1 m/s (airspeed 1 - w), in a tailwind until the airspeed is 1 m/s.
void handTransition(double v_air, double w, double& duration_s, double& distance_m)
{
  const double v_end_air = w < 0.0 ? 1.0 - w : 1.0;
  duration_s = vahanaModel().transitionTime_s(v_air, kAltitude_m, v_end_air);
  distance_m = vahanaModel().transitionDistance_m(v_air, kAltitude_m, v_end_air) + w * duration_s;
}

// A level phase in the tailwind W0 is the calm phase at the airspeed V - W0 with x advancing at the ground speed V: the
// cruise outputs at (V, W0) equal the calm outputs at V - W0 but for dx/dt (1e-12 relative), the transition's
// deceleration likewise, and the analytic Jacobians match central differences (1e-6) in the wind.
TEST(TiltWingWind, LevelPhasesFlyTheAirspeed)
{
  const auto model = std::make_shared<const um::TiltWingModel>(um::TiltWingParams());
  const double w0 = -4.0;
  const std::vector<double> cruise = { 1234.0, 48.0, 0.12, 1400.0 }, transition = { 45000.0, 16.0 };
  for (FlightPhase kind : { FlightPhase::Cruise, FlightPhase::Transition })
  {
    const std::vector<double>& w = kind == FlightPhase::Cruise ? cruise : transition;
    const TiltWingPhaseDynamics windy(model, kind, kAltitude_m, kDistance_m, 0.0, w0);
    const TiltWingPhaseDynamics calm(model, kind, kAltitude_m, kDistance_m, 0.0, 0.0);
    std::vector<double> w_air = w;
    w_air[1] = w[1] - w0;
    std::vector<double> out(windy.numOutputs()), out_air(calm.numOutputs());
    windy.evaluate(w.data(), out.data(), nullptr);
    calm.evaluate(w_air.data(), out_air.data(), nullptr);
    EXPECT_DOUBLE_EQ(out[0], w[1]) << "dx/dt is the ground speed";
    for (size_t r = 1; r < out.size(); ++r)
      EXPECT_NEAR(out[r], out_air[r], 1e-12 * std::max(1.0, std::fabs(out_air[r]))) << "output " << r;
    uam_trajopt_test::expectJacobianMatchesCentralDifferences(windy, w);
  }
}

// An explicit calm field is calm air: the same plan to the last digit of the energy and the earliest arrival, in both
// cruise modes.
TEST(TiltWingWind, CalmFieldIsTheCalmPlan)
{
  for (double speed : { 0.0, 50.0 })
  {
    const TrajectoryResult &none = planned(speed, 1500.0, ""), &calm = planned(speed, 1500.0, "calm");
    ASSERT_EQ(none.status, PlanStatus::Optimal) << none.message;
    ASSERT_EQ(calm.status, PlanStatus::Optimal) << calm.message;
    EXPECT_NEAR(calm.energy_J, none.energy_J, 1e-12 * none.energy_J) << speed << " m/s";
    EXPECT_NEAR(calm.earliest_feasible_arrival_s, none.earliest_feasible_arrival_s,
                1e-12 * none.earliest_feasible_arrival_s)
        << speed << " m/s";
  }
}

/// The energy a wind adds at a fixed RTA when the cruise flies the same airspeed @p v_air in every wind and hover absorbs
/// the rest of the delay: the cruise time it replaces by hover (transition and hover both draw the hover power),
/// (P_cruise(v_air) - P_hover) (t_cruise(wind) - t_cruise(calm)); expected within 2 %.
void expectHoverReplacesCruise(const TrajectoryResult& wind, const TrajectoryResult& calm, double v_air)
{
  const um::TiltWingModel& model = vahanaModel();
  const double power_gap_W = model.cruiseTrim(v_air, kAltitude_m).power_W - model.hoverPower(kAltitude_m);
  const double delta_J =
      power_gap_W * (wind.phaseDuration(FlightPhase::Cruise) - calm.phaseDuration(FlightPhase::Cruise));
  EXPECT_NEAR(wind.energy_J - calm.energy_J, delta_J, 0.02 * std::fabs(delta_J)) << v_air << " m/s";
}

/// Hand calculation of the steady cruise at the airspeed @p v_air in the tailwind @p w: (D - transition) / (v_air + w).
double handCruise_s(double v_air, double w)
{
  double tr_s, tr_m;
  handTransition(v_air, w, tr_s, tr_m);
  return (kDistance_m - tr_m) / (v_air + w);
}

// Constant cruise airspeed 50 m/s, RTA 1500 s. Over the ground the cruise flies 50 + W: its duration is the hand
// calculation of steady cruise (D - transition distance) / (50 + W) within 2 %, and the earliest arrival is that
// cruise plus the hand-calculated transition plus the (wind-free) descent, within 2 %: earlier with the tailwind, later
// against the headwind (by 2 s only: the headwind ends the transition 115 s sooner, handTransition). The airspeed,
// hence the cruise power, is the same in every wind, so the energy changes by the cruise time hover replaces
// (expectHoverReplacesCruise): the tailwind, arriving sooner and hovering longer, costs more; the headwind less.
TEST(TiltWingWind, ConstantAirspeedCruiseFliesTheGroundSpeed)
{
  const double v_air = 50.0;
  const TrajectoryResult& calm = planned(v_air, 1500.0, "");
  const TrajectoryResult& tail = planned(v_air, 1500.0, "5,90");
  const TrajectoryResult& head = planned(v_air, 1500.0, "5,270");
  expectOptimalAndReintegrated(calm, "calm");
  expectOptimalAndReintegrated(tail, "tailwind");
  expectOptimalAndReintegrated(head, "headwind");
  if (HasFatalFailure())
    return;
  EXPECT_NEAR(tail.profile.front().vx, v_air + kWind_mps, 1e-6);
  EXPECT_NEAR(head.profile.front().vx, v_air - kWind_mps, 1e-6);
  double calm_tr_s, calm_tr_m;
  handTransition(v_air, 0.0, calm_tr_s, calm_tr_m);
  const double descent_s = calm.earliest_feasible_arrival_s - handCruise_s(v_air, 0.0) - calm_tr_s;
  for (double w : { kWind_mps, -kWind_mps })
  {
    const TrajectoryResult& r = w > 0 ? tail : head;
    double tr_s, tr_m;
    handTransition(v_air, w, tr_s, tr_m);
    const double cruise_s = handCruise_s(v_air, w);
    EXPECT_NEAR(r.phaseDuration(FlightPhase::Cruise), cruise_s, 0.02 * cruise_s) << "W " << w;
    const double earliest_s = cruise_s + tr_s + descent_s;
    EXPECT_NEAR(r.earliest_feasible_arrival_s, earliest_s, 0.02 * earliest_s) << "W " << w;
    expectHoverReplacesCruise(r, calm, v_air);
  }
  EXPECT_LT(tail.earliest_feasible_arrival_s, calm.earliest_feasible_arrival_s);
  EXPECT_GT(head.earliest_feasible_arrival_s, calm.earliest_feasible_arrival_s);
  EXPECT_GT(tail.energy_J, calm.energy_J);
  EXPECT_LT(head.energy_J, calm.energy_J);
}

// Free cruise speed. The earliest arrival flies the top airspeed 80 m/s, over the ground 80 + W; its change with the
// wind is the hand-calculated change of cruise and transition within 2 %: 44 s earlier with the tailwind, and 70 s
// earlier against the headwind too, whose transition ends 116 s sooner (the ground speed is 1 m/s at the airspeed
// 6 m/s: the slow end of the drag-only deceleration is skipped) while its cruise takes 46 s longer. At RTA 1500 s the
// cheapest cruise is the slowest airspeed (45.5 m/s, the stall margin) in every wind and hover absorbs the rest of the
// delay: as at constant airspeed the energy changes by the cruise time hover replaces (the cruise lasts the hand
// calculation within 2 %); the tailwind costs more, the headwind less. At RTA 1100 s the cruise absorbs the delay
// (no hover) and flies faster than its slowest speed: the tailwind lowers the energy (a slower airspeed covers the
// distance in the time), and so does the headwind (the 116 s its transition saves let the cruise fly slower).
TEST(TiltWingWind, FreeSpeedEarliestArrivalAndEnergyFollowTheWind)
{
  const TrajectoryResult& calm = planned(0.0, 1500.0, "");
  const TrajectoryResult& tail = planned(0.0, 1500.0, "5,90");
  const TrajectoryResult& head = planned(0.0, 1500.0, "5,270");
  expectOptimalAndReintegrated(calm, "calm");
  expectOptimalAndReintegrated(tail, "tailwind");
  expectOptimalAndReintegrated(head, "headwind");
  if (HasFatalFailure())
    return;
  const double v_top = 80.0, v_slow = 45.5;
  double calm_tr_s, calm_tr_m;
  handTransition(v_top, 0.0, calm_tr_s, calm_tr_m);
  const double calm_fast_s = handCruise_s(v_top, 0.0) + calm_tr_s;
  for (double w : { kWind_mps, -kWind_mps })
  {
    const TrajectoryResult& r = w > 0 ? tail : head;
    double tr_s, tr_m;
    handTransition(v_top, w, tr_s, tr_m);
    const double change_s = handCruise_s(v_top, w) + tr_s - calm_fast_s;
    EXPECT_NEAR(r.earliest_feasible_arrival_s - calm.earliest_feasible_arrival_s, change_s, 0.02 * std::fabs(change_s))
        << "W " << w;
    EXPECT_LT(r.earliest_feasible_arrival_s, calm.earliest_feasible_arrival_s) << "W " << w;
    EXPECT_NEAR(r.phaseDuration(FlightPhase::Cruise), handCruise_s(v_slow, w), 0.02 * handCruise_s(v_slow, w));
    expectHoverReplacesCruise(r, calm, v_slow);
  }
  EXPECT_GT(tail.energy_J, calm.energy_J);
  EXPECT_LT(head.energy_J, calm.energy_J);

  const TrajectoryResult& calm_tight = planned(0.0, 1100.0, "");
  const TrajectoryResult& tail_tight = planned(0.0, 1100.0, "5,90");
  const TrajectoryResult& head_tight = planned(0.0, 1100.0, "5,270");
  expectOptimalAndReintegrated(calm_tight, "calm, 1100 s");
  expectOptimalAndReintegrated(tail_tight, "tailwind, 1100 s");
  expectOptimalAndReintegrated(head_tight, "headwind, 1100 s");
  if (HasFatalFailure())
    return;
  for (const TrajectoryResult* r : { &calm_tight, &tail_tight, &head_tight })
    EXPECT_LT(r->phaseDuration(FlightPhase::Hover), 1.0) << "the cruise absorbs the delay";
  EXPECT_LT(tail_tight.energy_J, calm_tight.energy_J);
  EXPECT_LT(head_tight.energy_J, calm_tight.energy_J);
}

// The transition ends at the ground speed 1 m/s + max(0, W): drag alone cannot slow the aircraft below a tailwind; a
// calm transition is the model's (bit-identical), and the durations follow 1/V_a = 1/V_a0 + k t (1e-12 relative).
TEST(TiltWingWind, TransitionEndsWhereDragAloneCanStop)
{
  const um::TiltWingModel& model = vahanaModel();
  const TiltWingTransition calm = tiltWingTransition(model, 50.0, kAltitude_m, 0.0);
  EXPECT_EQ(calm.duration_s, model.transitionTime_s(50.0, kAltitude_m));
  EXPECT_EQ(calm.distance_m, model.transitionDistance_m(50.0, kAltitude_m));
  EXPECT_EQ(calm.end_ground_speed_mps, model.params().transition_end_speed_mps);
  const TiltWingTransition tail = tiltWingTransition(model, 55.0, kAltitude_m, 5.0);
  EXPECT_NEAR(tail.start_airspeed_mps, 50.0, 1e-12);
  EXPECT_NEAR(tail.end_ground_speed_mps, 6.0, 1e-12);
  EXPECT_NEAR(tail.end_airspeed_mps, 1.0, 1e-12);
  const TiltWingTransition head = tiltWingTransition(model, 45.0, kAltitude_m, -5.0);
  EXPECT_NEAR(head.end_ground_speed_mps, 1.0, 1e-12);
  EXPECT_NEAR(head.end_airspeed_mps, 6.0, 1e-12);
  // the same airspeed decay 1/V_a = 1/V_a0 + k t in all three: the headwind stops it at 6 m/s instead of 1 m/s
  EXPECT_NEAR(head.duration_s / calm.duration_s, (1.0 / 6.0 - 1.0 / 50.0) / (1.0 - 1.0 / 50.0), 1e-12);
  EXPECT_NEAR(tail.duration_s, calm.duration_s, 1e-9);
  EXPECT_NEAR(tail.air_distance_m, model.transitionDistance_m(50.0, kAltitude_m, 1.0), 1e-9);
  EXPECT_NEAR(tail.distance_m, tail.air_distance_m + 5.0 * tail.duration_s, 1e-9);
}

// A headwind at least as fast as the cruise airspeed leaves no ground speed: BAD_REQUEST naming it (no solve). The
// speed bounds are airspeed bounds: 45.5 m/s against a 5 m/s headwind (40.5 m/s over the ground) is accepted.
TEST(TiltWingWind, HeadwindFasterThanTheAirspeedIsBadRequest)
{
  const TrajectoryResult r = planner().plan(inWind(vahana(0.0, 1500.0), "50,270"));
  EXPECT_EQ(r.status, PlanStatus::BadRequest);
  EXPECT_NE(r.message.find("headwind"), std::string::npos) << r.message;
  const TrajectoryResult& slow = planned(0.0, 1500.0, "5,270");
  ASSERT_EQ(slow.status, PlanStatus::Optimal) << slow.message;
  EXPECT_NEAR(slow.cruise_speed_mps, 45.5 - kWind_mps, 1e-9);
}

// The measured table of docs/conops.md "Wind" (energies and earliest arrivals, calm / tail / head).
TEST(TiltWingWind, PrintsTheWindTable)
{
  std::printf("%-22s %-5s %12s %12s\n", "mode", "wind", "energy_MJ", "earliest_s");
  for (double rta : { 1500.0, 1100.0 })
    for (double speed : { 0.0, 50.0 })
    {
      if (rta == 1100.0 && speed > 0.0)
        continue;
      for (const char* wind : { "", "5,90", "5,270" })
      {
        const TrajectoryResult& r = planned(speed, rta, wind);
        char mode[32];
        std::snprintf(mode, sizeof mode, "%s RTA %.0f", speed > 0 ? "const 50" : "free", rta);
        std::printf("%-22s %-5s %12.3f %12.1f\n", mode, *wind ? (wind[2] == '9' ? "tail" : "head") : "calm",
                    r.energy_J * 1e-6, r.earliest_feasible_arrival_s);
      }
    }
}
}  // namespace
