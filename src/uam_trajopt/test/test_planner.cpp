// TrajectoryPlanner on the EHang 184 (docs/vehicle_models.md, docs/conops.md): statuses, CONOP ordering, bookkeeping.
#include <gtest/gtest.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/vehicle.h>

#include "ehang_request.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace
{
using namespace uam_trajopt;

using uam_trajopt_test::ehang;

const TrajectoryPlanner& planner()
{
  static const TrajectoryPlanner p{PlannerOptions()};
  return p;
}

/// The planner on the EHang with sea-level density, as the published and re-computed reference energies are.
const TrajectoryPlanner& seaLevelPlanner()
{
  static const TrajectoryPlanner p{[] {
    PlannerOptions o;
    o.config_dir = uam_trajopt_test::seaLevelConfigDir();
    return o;
  }()};
  return p;
}

TEST(Planner, RejectsNonsenseRequests)
{
  TrajectoryRequest r = ehang(0, 1500);
  r.distance_m = -1.0;
  EXPECT_EQ(planner().plan(r).status, PlanStatus::BadRequest);
  r = ehang(0, std::numeric_limits<double>::quiet_NaN());
  TrajectoryResult res = planner().plan(r);
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_NE(res.message.find("time_to_arrival"), std::string::npos) << res.message;
  EXPECT_EQ(planner().plan(ehang(6, 1500)).status, PlanStatus::BadRequest);
  r = ehang(0, 1500);
  r.final_altitude_m = 800.0;  // above the 500 m start: not an arrival
  EXPECT_EQ(planner().plan(r).status, PlanStatus::BadRequest);
  r = ehang(2, 1500);
  r.distance_m = 5000.0;  // shorter than the 9445 m of the 3 deg TOD
  EXPECT_EQ(planner().plan(r).status, PlanStatus::BadRequest);
  r = ehang(0, 1500);
  r.vehicle_type = "no_such_aircraft";
  EXPECT_EQ(planner().plan(r).status, PlanStatus::UnknownVehicle);
}

// 20 km at <= 27.78 m/s takes >= 720 s: an RTA of 600 s is infeasible, and the earliest
// feasible arrival is reported (min-time solve), later than the pure cruise bound.
TEST(Planner, TooEarlyRtaIsInfeasibleWithEarliestArrival)
{
  const TrajectoryResult res = planner().plan(ehang(0, 600));
  ASSERT_EQ(res.status, PlanStatus::InfeasibleRta) << res.message;
  EXPECT_GT(res.earliest_feasible_arrival_s, 720.0);
  EXPECT_LT(res.earliest_feasible_arrival_s, 1000.0);
  // and an RTA just after the earliest one solves
  const TrajectoryResult ok = planner().plan(ehang(0, res.earliest_feasible_arrival_s + 30.0));
  EXPECT_EQ(ok.status, PlanStatus::Optimal) << ok.message;
}

// The fixed-TOD CONOPs' earliest arrival does not depend on the mesh it was found on (within 1 %
// of a twice-finer mesh's), and an RTA 30 s after the earliest solves.
TEST(Planner, FixedTodEarliestArrivalIsMeshConsistent)
{
  PlannerOptions fine_options;
  fine_options.mesh_factor = 2.0;
  const TrajectoryPlanner fine_planner(fine_options);
  for (int conop : {2, 5})
  {
    const TrajectoryResult coarse = planner().plan(ehang(conop, 1000));
    const TrajectoryResult fine = fine_planner.plan(ehang(conop, 1000));
    ASSERT_EQ(coarse.status, PlanStatus::InfeasibleRta) << coarse.message;
    ASSERT_EQ(fine.status, PlanStatus::InfeasibleRta) << fine.message;
    EXPECT_NEAR(coarse.earliest_feasible_arrival_s, fine.earliest_feasible_arrival_s,
                0.01 * fine.earliest_feasible_arrival_s)
        << "CONOP " << conop;
    EXPECT_EQ(planner().plan(ehang(conop, coarse.earliest_feasible_arrival_s + 30.0)).status, PlanStatus::Optimal)
        << "CONOP " << conop;
  }
}

// CONOP 5 splits the delay beyond its nominal time equally between cruise and descent, the nominal descent
// being the fastest feasible one from the 3 deg TOD (docs/conops.md "Nominal time and delay"): at 21 min it
// is infeasible with its earliest arrival about 22 min (nominal cruise 380 s + fastest descent about 940 s);
// at 23-30 min it solves, between CONOP 3 and CONOP 1 in energy. Reference: an outside re-computation of the
// same formulation at sea-level density, 38.40 / 39.62 / 43.07 / 46.06 MJ at 23 / 25 / 28 / 30 min (0.5 % tolerance).
TEST(Planner, Conop5SplitsTheDelayBeyondItsFastestFeasibleFlight)
{
  const TrajectoryResult early = seaLevelPlanner().plan(ehang(5, 1260));
  ASSERT_EQ(early.status, PlanStatus::InfeasibleRta) << early.message;
  EXPECT_GT(early.earliest_feasible_arrival_s, 1290.0);
  EXPECT_LT(early.earliest_feasible_arrival_s, 1350.0);
  const std::pair<double, double> reference[] = {{1380, 38.40e6}, {1500, 39.62e6}, {1680, 43.07e6}, {1800, 46.06e6}};
  for (const auto& [rta, energy] : reference)
  {
    const TrajectoryResult c5 = seaLevelPlanner().plan(ehang(5, rta));
    ASSERT_EQ(c5.status, PlanStatus::Optimal) << rta << " s: " << c5.message;
    EXPECT_NEAR(c5.energy_J, energy, 0.005 * energy) << rta << " s";
    const TrajectoryResult c3 = seaLevelPlanner().plan(ehang(3, rta)), c1 = seaLevelPlanner().plan(ehang(1, rta));
    EXPECT_GT(c5.energy_J, c3.energy_J) << rta << " s";
    EXPECT_LT(c5.energy_J, c1.energy_J) << rta << " s";
    // equal split: the cruise beyond 380 s (10555 m at 27.78 m/s) equals the descent and hold beyond the fastest
    const double cruise = c5.phaseDuration(FlightPhase::Cruise);
    const double descent = rta - cruise;
    EXPECT_NEAR(cruise - 10555.0 / 27.78, descent - (early.earliest_feasible_arrival_s - 10555.0 / 27.78), 15.0)
        << rta << " s";
  }
}

// CONOPs 2 and 5 (a fixed top of descent) compute their earliest arrival before the RTA solve only for an RTA below
// 1.02 times the nominal-time estimate (nominal cruise to the TOD + the fastest descent from it): an RTA just above
// the earliest arrival is judged against it first, a later one is solved at once (no earliest arrival reported),
// and both solve to the same energy as on a planner that computes the earliest arrival for every request.
TEST(Planner, FixedTodConopsComputeTheEarliestArrivalOnlyNearIt)
{
  static const TrajectoryPlanner always{[] {
    PlannerOptions o;
    o.always_compute_earliest = true;
    return o;
  }()};
  for (int conop : {2, 5})
  {
    const TrajectoryResult early = planner().plan(ehang(conop, 1200));
    ASSERT_EQ(early.status, PlanStatus::InfeasibleRta) << conop << ": " << early.message;
    const double earliest = early.earliest_feasible_arrival_s;
    ASSERT_TRUE(std::isfinite(earliest)) << conop;
    const TrajectoryResult near = planner().plan(ehang(conop, earliest + 10.0));
    ASSERT_EQ(near.status, PlanStatus::Optimal) << conop << ": " << near.message;
    EXPECT_NEAR(near.earliest_feasible_arrival_s, earliest, 1e-6) << conop;
    const TrajectoryResult later = planner().plan(ehang(conop, 1500));
    ASSERT_EQ(later.status, PlanStatus::Optimal) << conop << ": " << later.message;
    EXPECT_TRUE(std::isnan(later.earliest_feasible_arrival_s)) << conop << ": " << later.earliest_feasible_arrival_s;
    const TrajectoryResult checked = always.plan(ehang(conop, 1500));
    ASSERT_EQ(checked.status, PlanStatus::Optimal) << conop << ": " << checked.message;
    EXPECT_NEAR(checked.earliest_feasible_arrival_s, earliest, 0.01 * earliest) << conop;
    EXPECT_NEAR(later.energy_J, checked.energy_J, 1e-6 * checked.energy_J) << conop;
  }
}

TEST(Planner, TooLateRtaIsInfeasibleWithLatestArrival)
{
  const TrajectoryResult res = planner().plan(ehang(0, 1e5));
  EXPECT_EQ(res.status, PlanStatus::InfeasibleRta);
  EXPECT_DOUBLE_EQ(res.latest_feasible_arrival_s, PlannerOptions().max_time_to_arrival_s);
}

// CONOP 0 relaxes CONOP 1 and 4, so its energy is lower; bookkeeping is consistent; the
// re-integration check lands near the fix.
TEST(Planner, Conop0IsALowerBoundAndBookkeepingIsConsistent)
{
  const TrajectoryResult c0 = planner().plan(ehang(0, 1500));
  const TrajectoryResult c1 = planner().plan(ehang(1, 1500));
  const TrajectoryResult c4 = planner().plan(ehang(4, 1500));
  ASSERT_EQ(c0.status, PlanStatus::Optimal) << c0.message;
  ASSERT_EQ(c1.status, PlanStatus::Optimal) << c1.message;
  ASSERT_EQ(c4.status, PlanStatus::Optimal) << c4.message;
  EXPECT_LT(c0.energy_J, c1.energy_J);
  EXPECT_LT(c0.energy_J, c4.energy_J);
  for (const TrajectoryResult* r : {&c0, &c1, &c4})
  {
    double sum = 0.0, duration = 0.0;
    for (const auto& p : r->phases)
    {
      sum += p.energy_J;
      duration += p.duration_s;
    }
    EXPECT_NEAR(sum, r->energy_J, 1e-6 * r->energy_J);
    EXPECT_NEAR(duration, 1500.0, 1e-6);
    ASSERT_FALSE(r->profile.empty());
    EXPECT_NEAR(r->profile.back().t, 1500.0, 1e-6);
    EXPECT_NEAR(r->profile.back().x, 20000.0, 1e-3);
    EXPECT_NEAR(r->profile.back().h, 5.0, 1e-3);
    EXPECT_NEAR(r->profile.back().energy, r->energy_J, 1e-6 * r->energy_J);
    EXPECT_LT(r->max_defect, 1e-6);
    // RK4 re-integration from the optimal controls: within 1 % of the distance
    EXPECT_LT(r->reintegration_error_distance_m, 0.01 * 20000.0);
  }
  // CONOP 4 (level cruise, hover, vertical descent) re-integrates within 2 m of the fix altitude
  EXPECT_LT(c4.reintegration_error_altitude_m, 2.0);
  EXPECT_NEAR(c4.tod_x_m, 20000.0, 1e-3);  // hover and vertical descent above the vertiport
  EXPECT_GT(c4.phaseDuration(FlightPhase::Hover), 300.0);  // the delay is hovered away
}

// The trajectory's power column is the vehicle model's power at each sample's own altitude in the ISA
// (config/vehicles/ehang184.yaml): P = T v_i k + T (V_x sin theta + V_h cos theta), v_i the momentum-theory root
// at (T, V_x, V_h, theta, h) (docs/vehicle_models.md). At collocation points the NLP holds v_i's residual, so
// the match is tight (1e-6 relative). The 1 s samples between them interpolate the states, controls and v_i,
// which departs from the model's root in the short transients (top of descent, flare: up to ~7 %): 95 % of them
// within 1 %, and the time integral of |P - P_model| over them within 0.5 % of the energy. The same
// points with sea-level density are off by more than 1 % at cruise altitude: the density is the ISA's.
TEST(Planner, PowerColumnIsTheModelAtEachSamplesAltitude)
{
  namespace um = uam_vehicle_models;
  const um::MultirotorModel isa(um::loadVehicleConfig("ehang184").multirotor());
  ASSERT_FALSE(isa.params().sea_level_density);
  um::MultirotorParams sea_params = isa.params();
  sea_params.sea_level_density = true;
  const um::MultirotorModel sea(sea_params);
  const TrajectoryResult r = planner().plan(ehang(1, 1500));
  ASSERT_EQ(r.status, PlanStatus::Optimal) << r.message;
  const auto modelPower = [](const um::MultirotorModel& m, const ProfilePoint& p) {
    const double vi = m.inducedVelocity(p.thrust, p.vx, p.vh, p.pitch, p.h).value;
    return m.power(p.thrust, vi, p.vx, p.vh, p.pitch).value;
  };
  int collocation = 0, samples = 0, samples_within_1pct = 0;
  double sample_deviation_J = 0.0, worst_sea_at_cruise = 0.0;
  for (const ProfilePoint& p : r.profile)
  {
    const double model_W = modelPower(isa, p);
    if (p.collocation)
    {
      ++collocation;
      EXPECT_NEAR(p.power, model_W, 1e-6 * model_W + 1.0) << "t = " << p.t << " s, h = " << p.h << " m";
      if (p.h > 400.0)
        worst_sea_at_cruise = std::max(worst_sea_at_cruise, std::fabs(modelPower(sea, p) - p.power) / p.power);
    }
    else
    {
      ++samples;
      samples_within_1pct += std::fabs(p.power - model_W) <= 0.01 * model_W ? 1 : 0;
      sample_deviation_J += std::fabs(p.power - model_W) * 1.0;  // 1 s output step
    }
  }
  EXPECT_GT(collocation, 50);
  EXPECT_GT(samples, 1000);
  EXPECT_GE(samples_within_1pct, 0.95 * samples);
  EXPECT_LT(sample_deviation_J, 0.005 * r.energy_J);
  EXPECT_GT(worst_sea_at_cruise, 0.01);
}

// Output samples between collocation points come from the collocation interpolant, which can cross a bound
// the points keep (CONOP 0 at 21 and 23 min: by about 0.004 and 0.001 in the bound's unit). The samples are
// clamped to the phase's bounds; the excursion is reported. Over the grid (every CONOP, 21-30 min).
TEST(Planner, EveryOutputSampleKeepsThePathBounds)
{
  bool crossed = false;
  for (int conop = 0; conop <= 5; ++conop)
    for (double rta_s : {1260.0, 1380.0, 1500.0, 1680.0, 1800.0})
    {
      const TrajectoryResult r = planner().plan(ehang(conop, rta_s));
      if (r.status != PlanStatus::Optimal)
        continue;
      for (const ProfilePoint& p : r.profile)
      {
        EXPECT_GE(p.vx, 0.0) << "CONOP " << conop << " at " << rta_s << " s, t = " << p.t;
        EXPECT_GE(p.h, 0.0) << "CONOP " << conop << " at " << rta_s << " s, t = " << p.t;
        EXPECT_GE(p.thrust, 0.0) << "CONOP " << conop << " at " << rta_s << " s, t = " << p.t;
      }
      EXPECT_LT(r.max_interpolant_bound_excursion, 0.05) << "CONOP " << conop << " at " << rta_s << " s";
      crossed = crossed || r.max_interpolant_bound_excursion > 1e-6;
    }
  EXPECT_TRUE(crossed) << "no interpolant crosses a bound on the grid: the clamping this test covers is not exercised";
}

// CONOP 2 at 25 min on a mesh twice as coarse as the default (30 s intervals): the 10 m/s glide and
// its flare to the fix leave the RK4 re-integration (docs/transcription.md: within 2 m of the fix altitude and 1 % of
// the distance) off by about 28 m on the uniform mesh; mesh refinement brings it within both, at the
// same energy (0.1 %), and a warm re-solve after a 10 s RTA change keeps the refined mesh (direct
// primal-dual warm start). (On the default mesh this case lands within 1 m without refinement.)
TEST(Planner, MeshRefinementBringsTheReintegrationWithinTheSpecTolerance)
{
  PlannerOptions coarse_options;
  coarse_options.mesh_factor = 0.5;
  PlannerOptions uniform_options = coarse_options;
  uniform_options.max_mesh_refinements = 0;
  const TrajectoryPlanner uniform_planner(uniform_options), coarse_planner(coarse_options);
  const TrajectoryResult uniform = uniform_planner.plan(ehang(2, 1500));
  ASSERT_EQ(uniform.status, PlanStatus::Optimal) << uniform.message;
  EXPECT_EQ(uniform.mesh_refinements, 0);
  EXPECT_GT(uniform.reintegration_error_altitude_m, 2.0);

  const TrajectoryResult refined = coarse_planner.plan(ehang(2, 1500));
  ASSERT_EQ(refined.status, PlanStatus::Optimal) << refined.message;
  EXPECT_GE(refined.mesh_refinements, 1);
  EXPECT_LE(refined.reintegration_error_altitude_m, 2.0);
  EXPECT_LE(refined.reintegration_error_distance_m, 0.01 * 20000.0);
  EXPECT_NEAR(refined.energy_J, uniform.energy_J, 1e-3 * uniform.energy_J);

  // warm from the refined solution: on its mesh, and the optimum a cold solve finds (the iterations
  // it saves are measured by benchmarks/trajopt_warmstart.sh)
  const TrajectoryResult warm = coarse_planner.plan(ehang(2, 1510), &refined);
  ASSERT_EQ(warm.status, PlanStatus::Optimal) << warm.message;
  ASSERT_TRUE(warm.solution && refined.solution);
  EXPECT_EQ(warm.solution->phases.back().node_tau.size(), refined.solution->phases.back().node_tau.size());
  const TrajectoryResult cold = coarse_planner.plan(ehang(2, 1510));
  ASSERT_EQ(cold.status, PlanStatus::Optimal) << cold.message;
  EXPECT_NEAR(warm.energy_J, cold.energy_J, 1e-3 * cold.energy_J);
  EXPECT_LE(warm.reintegration_error_altitude_m, 2.0);
  EXPECT_LE(warm.reintegration_error_distance_m, 0.01 * 20000.0);
}

// CONOP 2 (fixed TOD): the descent cannot climb and its fastest steady glide over the 9445 m takes
// about 940 s, so a later RTA holds the rest at cruise altitude before the TOD (docs/conops.md "Where the
// delay waits"), not over the fix. That hold is its own phase: at 25 and 30 min the glide is the same
// (within 1 s and 0.1 % of its energy) and the hold 300 s longer. The fix altitude check is the
// descent's own re-integrated end (its flare, the last phase).
TEST(Planner, FixedTodDescentHoldsTheRemainingDelayAtCruiseAltitude)
{
  const TrajectoryResult early = planner().plan(ehang(2, 1500));
  const TrajectoryResult late = planner().plan(ehang(2, 1800));
  for (const TrajectoryResult* r : {&early, &late})
  {
    ASSERT_EQ(r->status, PlanStatus::Optimal) << r->message;
    ASSERT_EQ(r->phases.size(), 6u);  // cruise, deceleration, hold, resumed cruise, glide, flare
    EXPECT_EQ(r->phases[2].phase, FlightPhase::Hover);
    EXPECT_EQ(r->phases[4].phase, FlightPhase::Descent);
    EXPECT_EQ(r->phases[5].phase, FlightPhase::Descent);
    for (const ProfilePoint& p : r->profile)
      if (p.phase == FlightPhase::Hover)
        EXPECT_NEAR(p.h, 500.0, 1e-9) << "t = " << p.t;
    ASSERT_TRUE(r->solution);
    const double descent_end_h_m = r->solution->phases[5].reintegrated_final_state(1);  // [x, h, ...]
    EXPECT_NEAR(r->reintegration_error_altitude_m, std::fabs(descent_end_h_m - 5.0), 1e-9);
    EXPECT_GT(r->reintegration_error_altitude_m, 0.0);
    EXPECT_LE(r->reintegration_error_altitude_m, 2.0);
  }
  EXPECT_NEAR(late.phases[4].duration_s, early.phases[4].duration_s, 1.0);
  EXPECT_NEAR(late.phases[4].energy_J, early.phases[4].energy_J, 1e-3 * early.phases[4].energy_J);
  EXPECT_NEAR(late.phases[2].duration_s - early.phases[2].duration_s, 300.0, 1.0);
  EXPECT_GT(early.phases[2].duration_s, 100.0);
}

// CONOP 0 at 25, 28 and 30 min refine their mesh; carrying the multipliers to the refined mesh (the
// default) reaches the same arrival accuracy and energy as starting from the primal values alone (in
// fewer Ipopt iterations in all, which benchmarks/trajopt_warmstart.sh measures).
TEST(Planner, RefinementCarriesTheMultipliers)
{
  PlannerOptions primal_options;
  primal_options.solver.coarser_mesh_start = CoarserMeshStart::Primal;
  const TrajectoryPlanner primal_planner(primal_options);
  int refinements = 0;
  for (double rta_s : {1500.0, 1680.0, 1800.0})
  {
    const TrajectoryResult primal = primal_planner.plan(ehang(0, rta_s));
    const TrajectoryResult dual = planner().plan(ehang(0, rta_s));
    ASSERT_EQ(primal.status, PlanStatus::Optimal) << primal.message;
    ASSERT_EQ(dual.status, PlanStatus::Optimal) << dual.message;
    EXPECT_GE(dual.mesh_refinements, 1) << rta_s;
    EXPECT_LE(dual.reintegration_error_altitude_m, 2.0) << rta_s;
    EXPECT_LE(primal.reintegration_error_altitude_m, 2.0) << rta_s;
    EXPECT_NEAR(dual.energy_J, primal.energy_J, 5e-3 * primal.energy_J) << rta_s;
    refinements += dual.mesh_refinements;
  }
  EXPECT_GE(refinements, 3);
}

// A warm start after an RTA change reaches the cold solve's optimum on the mesh it started from (the
// iterations it saves are measured by benchmarks/trajopt_warmstart.sh).
TEST(Planner, WarmStartAfterRtaChangeReachesTheColdOptimum)
{
  const TrajectoryResult cold = planner().plan(ehang(1, 1500));
  ASSERT_EQ(cold.status, PlanStatus::Optimal);
  const TrajectoryResult warm = planner().plan(ehang(1, 1510), &cold);
  ASSERT_EQ(warm.status, PlanStatus::Optimal);
  const TrajectoryResult cold2 = planner().plan(ehang(1, 1510));
  ASSERT_EQ(cold2.status, PlanStatus::Optimal);
  EXPECT_NEAR(warm.energy_J, cold2.energy_J, 1e-3 * cold2.energy_J);
  // the same trajectory: phase durations within 1 s, TOD within 10 m (measured 0.03 s and 0.9 m)
  ASSERT_EQ(warm.phases.size(), cold2.phases.size());
  for (size_t i = 0; i < warm.phases.size(); ++i)
    EXPECT_NEAR(warm.phases[i].duration_s, cold2.phases[i].duration_s, 1.0) << i;
  EXPECT_NEAR(warm.tod_x_m, cold2.tod_x_m, 10.0);
  // same mesh as the solution it started from: Ipopt's primal-dual warm start, not an interpolation
  ASSERT_TRUE(warm.solution && cold.solution);
  EXPECT_EQ(warm.solution->structure, cold.solution->structure);
}
}  // namespace

namespace
{
using namespace uam_trajopt;

// Phantom mission (docs/vehicle_models.md): 1200 s at a constant cruise ground speed; range = speed x cruise time.
// The level mission (cruise altitude = the 5 m end altitude); climb, cruise, descent: test_phantom_mission.cpp.
TEST(Phantom, FixedDurationMissionFliesTheCruiseSpeed)
{
  const TrajectoryPlanner planner{PlannerOptions()};
  TrajectoryRequest r;
  r.vehicle_type = "phantom4";
  r.time_to_arrival_s = 1200.0;
  r.fixed_duration_mission = true;
  r.mission_cruise_altitude_m = 5.0;
  r.cruise_speed_mps = 6.0;
  const TrajectoryResult res = planner.plan(r);
  ASSERT_EQ(res.status, PlanStatus::Optimal) << res.message;
  ASSERT_EQ(res.phases.size(), 3u);
  const double cruise_time = res.phases[1].duration_s;
  EXPECT_GT(cruise_time, 1140.0);  // the transients last at most 30 s each
  EXPECT_NEAR(res.distance_m, 6.0 * cruise_time, 0.01 * 6.0 * cruise_time + 200.0);
  EXPECT_NEAR(res.profile.back().vx, 0.1, 1e-6);
  EXPECT_NEAR(res.profile.back().t, 1200.0, 1e-6);
}
}  // namespace
