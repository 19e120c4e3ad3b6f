// ArrivalAssessor: energy and P_success over the time-to-arrival grid of the EHang's default arrival, the
// latest battery arrival, go / hold, the profile cache, the OptimizeTrajectory battery check and bad inputs.
#include <uam_trajopt/arrival_assessment.h>
#include <uam_trajopt/route_arrival.h>

#include <uam_vehicle_models/feasibility.h>
#include <uam_vehicle_models/vehicle.h>
#include <uam_vehicle_models/wind_config.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>

#include "ehang_request.h"

namespace ut = uam_trajopt;

namespace
{
/// One planner and assessor for the whole suite (their caches make the later tests cheap). Coarse grid:
/// 120 s steps.
struct Shared
{
  ut::TrajectoryPlanner planner;
  std::unique_ptr<ut::ArrivalAssessor> assessor;
  Shared()
  {
    ut::ArrivalAssessorParams p;
    p.grid_step_s = 120.0;
    assessor = std::make_unique<ut::ArrivalAssessor>(planner, p);
  }
};

Shared& shared()
{
  static Shared s;
  return s;
}

/// EHang CONOP 1 from the default start (20 km, 500 m, cruise speed), SoC soc, seed 7.
ut::AssessmentRequest ehangRequest(double soc, double time_to_arrival_s = 0.0)
{
  ut::AssessmentRequest r;
  r.trajectory = uam_trajopt_test::ehang(1, time_to_arrival_s);
  r.state_of_charge = soc;
  r.seed = 7;
  return r;
}

/// The full-pack assessment of the default request (computed once).
const ut::ArrivalAssessment& fullPack()
{
  static const ut::ArrivalAssessment a = shared().assessor->assess(ehangRequest(0.95));
  return a;
}

TEST(ArrivalAssessment, FullPackAtTheEarliestIsGo)
{
  const ut::ArrivalAssessment& a = fullPack();
  ASSERT_EQ(a.status, ut::AssessmentStatus::Ok) << a.message;
  ASSERT_GE(a.time_to_arrival_grid_s.size(), 3u);
  EXPECT_DOUBLE_EQ(a.evaluated_time_to_arrival_s, a.time_to_arrival_grid_s.front());
  EXPECT_NEAR(a.time_to_arrival_grid_s.front(), a.earliest_feasible_arrival_s, 1.0);  // on a 1 s multiple
  EXPECT_TRUE(a.go);
  EXPECT_GE(a.p_success, a.required_probability);
  EXPECT_DOUBLE_EQ(a.required_probability, 0.95);  // the EHang's pack_required_probability
  EXPECT_DOUBLE_EQ(a.reserve_soc, 0.2);            // and pack_reserve_soc
  EXPECT_GT(a.soc_landing_p05, a.reserve_soc);     // P >= 0.95: the 5th percentile lands above the reserve
  EXPECT_GE(a.soc_landing_mean, a.soc_landing_p05);
  EXPECT_GT(a.margin_s, 0.0);
}

TEST(ArrivalAssessment, PSuccessDoesNotRiseWithDelay)
{
  const ut::ArrivalAssessment& a = fullPack();
  ASSERT_EQ(a.status, ut::AssessmentStatus::Ok) << a.message;
  const auto& t = a.time_to_arrival_grid_s;
  ASSERT_EQ(a.p_success_grid.size(), t.size());
  ASSERT_EQ(a.energy_grid_J.size(), t.size());
  for (std::size_t k = 1; k < t.size(); ++k)
  {
    EXPECT_GT(t[k], t[k - 1]);
    EXPECT_LE(t[k] - t[k - 1], 120.0 + 1e-9);  // grid step (the last interval may be shorter)
    // CONOP 1: more delay costs more energy (1e-6 relative), so the same samples cannot do better
    EXPECT_GT(a.energy_grid_J[k], a.energy_grid_J[k - 1] * (1.0 - 1e-6)) << t[k];
    EXPECT_LE(a.p_success_grid[k], a.p_success_grid[k - 1]) << t[k];
  }
  // the delay exhausts the pack inside the window: the grid ends at its first point without a survivor
  EXPECT_LT(t.back(), a.latest_feasible_arrival_s);
  EXPECT_EQ(a.p_success_grid.back(), 0.0);
}

TEST(ArrivalAssessment, LatestBatteryArrivalLiesBetweenTheLastGoAndTheFirstHold)
{
  const ut::ArrivalAssessment& a = fullPack();
  ASSERT_EQ(a.status, ut::AssessmentStatus::Ok) << a.message;
  const double required = a.required_probability;
  std::size_t first_hold = a.p_success_grid.size();  // the first hold after the last go
  while (first_hold > 0 && a.p_success_grid[first_hold - 1] < required)
    --first_hold;
  ASSERT_GT(first_hold, 0u);
  ASSERT_LT(first_hold, a.p_success_grid.size());
  const double last_go = a.time_to_arrival_grid_s[first_hold - 1], hold = a.time_to_arrival_grid_s[first_hold];
  ASSERT_TRUE(std::isfinite(a.latest_battery_arrival_s));
  EXPECT_GE(a.latest_battery_arrival_s, last_go);
  EXPECT_LT(a.latest_battery_arrival_s, hold);
  // P at the latest battery arrival (same seed, same samples) is at least the required one: go there
  const ut::ArrivalAssessment at = shared().assessor->assess([&] {
    auto r = ehangRequest(0.95, a.latest_battery_arrival_s);
    return r;
  }());
  ASSERT_EQ(at.status, ut::AssessmentStatus::Ok) << at.message;
  EXPECT_GE(at.p_success, required);
  EXPECT_TRUE(at.go);
  EXPECT_DOUBLE_EQ(at.latest_battery_arrival_s, a.latest_battery_arrival_s);
  // and 2 tolerances later it is a hold (the bisection bracket is <= 5 s)
  const ut::ArrivalAssessment later =
      shared().assessor->assess(ehangRequest(0.95, a.latest_battery_arrival_s + 2.0 * 5.0 + 1.0));
  EXPECT_LT(later.p_success, required);
  EXPECT_FALSE(later.go);
}

TEST(ArrivalAssessment, CacheHitGivesIdenticalNumbersWithoutTheOptimizer)
{
  const ut::ArrivalAssessment& cold = fullPack();
  const ut::ArrivalAssessment warm = shared().assessor->assess(ehangRequest(0.95));
  EXPECT_TRUE(warm.cached_profiles);
  EXPECT_EQ(warm.optimizer_calls, 0);
  EXPECT_EQ(warm.time_to_arrival_grid_s, cold.time_to_arrival_grid_s);
  EXPECT_EQ(warm.energy_grid_J, cold.energy_grid_J);
  EXPECT_EQ(warm.p_success_grid, cold.p_success_grid);
  EXPECT_EQ(warm.latest_battery_arrival_s, cold.latest_battery_arrival_s);
  EXPECT_EQ(warm.p_success, cold.p_success);
  EXPECT_EQ(warm.soc_landing_mean, cold.soc_landing_mean);
  EXPECT_EQ(warm.margin_s, cold.margin_s);
  // a second aircraft 4 m further out rounds to the same start state (10 m): still no optimizer call
  ut::AssessmentRequest nearby = ehangRequest(0.95);
  nearby.trajectory.distance_m = 20004.0;
  nearby.trajectory.approach_bearing_rad = 1.0;
  const ut::ArrivalAssessment other = shared().assessor->assess(nearby);
  EXPECT_EQ(other.optimizer_calls, 0);
  EXPECT_EQ(other.p_success_grid, cold.p_success_grid);
}

// CONOP 3 (cruise absorbs the delay): its earliest arrival cruises faster than nominal and costs more energy,
// so P_success rises up to the energy minimum and does not rise after it; a hold at the earliest is no
// NO_FEASIBLE_ARRIVAL when a later time is a go.
TEST(ArrivalAssessment, Conop3RisesToTheEnergyMinimumThenFalls)
{
  ut::AssessmentRequest r = ehangRequest(0.95);
  r.trajectory.conop = 3;
  const ut::ArrivalAssessment a = shared().assessor->assess(r);
  ASSERT_EQ(a.status, ut::AssessmentStatus::Ok) << a.message;
  const auto& e = a.energy_grid_J;
  const auto& p = a.p_success_grid;
  ASSERT_GE(e.size(), 4u);
  const std::size_t minimum = std::min_element(e.begin(), e.end()) - e.begin();
  ASSERT_GT(minimum, 0u);  // the energy falls from the earliest first
  EXPECT_LT(p.front(), a.required_probability);
  EXPECT_FALSE(a.go);  // evaluated at the earliest
  EXPECT_GE(p[minimum], a.required_probability);
  for (std::size_t k = minimum + 1; k < p.size(); ++k)
  {
    EXPECT_GT(e[k], e[k - 1]);
    EXPECT_LE(p[k], p[k - 1]) << a.time_to_arrival_grid_s[k];
  }
  EXPECT_GE(a.latest_battery_arrival_s, a.time_to_arrival_grid_s[minimum]);
  EXPECT_NE(a.message.find("hold before"), std::string::npos) << a.message;
}

TEST(ArrivalAssessment, TwoThreadsGiveTheSameAnswer)
{
  ut::ArrivalAssessorParams p = shared().assessor->params();
  p.threads = 2;
  const ut::ArrivalAssessor parallel(shared().planner, p);
  const ut::ArrivalAssessment& one = fullPack();
  const ut::ArrivalAssessment two = parallel.assess(ehangRequest(0.95));
  ASSERT_EQ(two.status, ut::AssessmentStatus::Ok) << two.message;
  EXPECT_EQ(two.time_to_arrival_grid_s, one.time_to_arrival_grid_s);
  EXPECT_EQ(two.energy_grid_J, one.energy_grid_J);
  EXPECT_EQ(two.p_success_grid, one.p_success_grid);
  EXPECT_EQ(two.latest_battery_arrival_s, one.latest_battery_arrival_s);
  EXPECT_EQ(two.p_success, one.p_success);
}

TEST(ArrivalAssessment, LowChargeAtALongRtaIsHold)
{
  const ut::ArrivalAssessment a = shared().assessor->assess(ehangRequest(0.3, 1800.0));
  EXPECT_EQ(a.status, ut::AssessmentStatus::NoFeasibleArrival) << a.message;
  EXPECT_FALSE(a.go);
  EXPECT_LT(a.p_success, a.required_probability);
  EXPECT_TRUE(std::isnan(a.latest_battery_arrival_s));
  EXPECT_DOUBLE_EQ(a.evaluated_time_to_arrival_s, 1800.0);
}

TEST(ArrivalAssessment, BatteryCheckOfAPlannedTrajectory)
{
  Shared& s = shared();
  const ut::ArrivalAssessment& a = fullPack();
  ASSERT_TRUE(std::isfinite(a.latest_battery_arrival_s));
  // an RTA 120 s beyond the battery's latest: optimal for the trajectory, INFEASIBLE_RTA with the battery
  ut::AssessmentRequest r = ehangRequest(0.95, std::round(a.latest_battery_arrival_s) + 120.0);
  ut::TrajectoryResult planned = s.planner.plan(r.trajectory);
  ASSERT_EQ(planned.status, ut::PlanStatus::Optimal) << planned.message;
  const ut::BatteryCheck check = s.assessor->checkPlanned(r, planned);
  ASSERT_TRUE(check.checked);
  EXPECT_LT(check.p_success, check.required_probability);
  EXPECT_DOUBLE_EQ(check.latest_battery_arrival_s, a.latest_battery_arrival_s);
  ut::ArrivalAssessor::applyBatteryCheck(check, planned);
  EXPECT_EQ(planned.status, ut::PlanStatus::InfeasibleRta);
  EXPECT_NE(planned.message.find("P_success"), std::string::npos) << planned.message;
  EXPECT_NE(planned.message.find("reserve"), std::string::npos) << planned.message;
  EXPECT_DOUBLE_EQ(planned.latest_feasible_arrival_s, a.latest_battery_arrival_s);

  // at the earliest: optimal stays optimal, the latest feasible arrival becomes the battery's
  ut::AssessmentRequest early = ehangRequest(0.95, a.time_to_arrival_grid_s.front());
  ut::TrajectoryResult ok = s.planner.plan(early.trajectory);
  ASSERT_EQ(ok.status, ut::PlanStatus::Optimal) << ok.message;
  const ut::BatteryCheck go = s.assessor->checkPlanned(early, ok);
  EXPECT_GE(go.p_success, go.required_probability);
  ut::ArrivalAssessor::applyBatteryCheck(go, ok);
  EXPECT_EQ(ok.status, ut::PlanStatus::Optimal);
  EXPECT_DOUBLE_EQ(ok.latest_feasible_arrival_s, a.latest_battery_arrival_s);

  // without a state of charge: unchecked, the result untouched
  ut::AssessmentRequest none = early;
  none.state_of_charge = 0.0;
  const ut::BatteryCheck unchecked = s.assessor->checkPlanned(none, ok);
  EXPECT_FALSE(unchecked.checked);
  EXPECT_TRUE(std::isnan(unchecked.p_success));
}

TEST(ArrivalAssessment, PowerProfileKeepsTheTrapezoidalEnergy)
{
  std::vector<ut::ProfilePoint> points(4);
  const double t[] = {0.0, 1.0, 1.0, 3.0}, p[] = {100.0, 300.0, 300.0, 500.0};
  for (int k = 0; k < 4; ++k)
  {
    points[k].t = t[k];
    points[k].power = p[k];
  }
  const auto load = ut::ArrivalAssessor::powerProfile(points);
  ASSERT_EQ(load.time_s.size(), 3u);  // the repeated time is dropped
  EXPECT_EQ(load.kind, uam_vehicle_models::LoadKind::Power);
  EXPECT_DOUBLE_EQ(load.end_s(), 3.0);
  double energy = 0.0;
  for (std::size_t k = 0; k + 1 < load.time_s.size(); ++k)
    energy += load.value[k] * (load.time_s[k + 1] - load.time_s[k]);
  EXPECT_DOUBLE_EQ(energy, 0.5 * (100 + 300) * 1.0 + 0.5 * (300 + 500) * 2.0);  // 1000 J
}

/// The assessment of @p r must be BAD_REQUEST (or @p status) with @p field in the message.
void expectRejected(const ut::AssessmentRequest& r, const std::string& field,
                    ut::AssessmentStatus status = ut::AssessmentStatus::BadRequest)
{
  const ut::ArrivalAssessment a = shared().assessor->assess(r);
  EXPECT_EQ(a.status, status) << field << ": " << a.message;
  EXPECT_NE(a.message.find(field), std::string::npos) << a.message;
  EXPECT_TRUE(a.time_to_arrival_grid_s.empty());
}

TEST(ArrivalAssessment, BadInputsAreRejectedNamingTheField)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double soc : {0.0, -0.1, 1.5, nan})
    expectRejected(ehangRequest(soc), "state_of_charge");
  auto r = ehangRequest(0.9);
  r.state_of_charge_std = -0.01;
  expectRejected(r, "state_of_charge_std");
  r = ehangRequest(0.9);
  r.reserve_soc = 1.0;
  expectRejected(r, "reserve_soc");
  r = ehangRequest(0.9);
  r.required_probability = 1.5;
  expectRejected(r, "required_probability");
  r = ehangRequest(0.9, -5.0);
  expectRejected(r, "time_to_arrival");
  r = ehangRequest(0.9);
  r.trajectory.distance_m = nan;
  expectRejected(r, "distance_to_go");
  r = ehangRequest(0.9);
  r.trajectory.conop = 42;
  expectRejected(r, "conop");
  r = ehangRequest(0.9);
  r.trajectory.vehicle_type = "no_such_vehicle";
  expectRejected(r, "no_such_vehicle", ut::AssessmentStatus::UnknownVehicle);
  r = ehangRequest(0.9);
  r.trajectory.fixed_duration_mission = true;
  expectRejected(r, "fixed_duration_mission");
  // the OptimizeTrajectory check throws for a bad SoC
  ut::TrajectoryResult optimal;
  optimal.status = ut::PlanStatus::Optimal;
  EXPECT_THROW(shared().assessor->checkPlanned(ehangRequest(1.2), optimal), std::invalid_argument);
}

namespace
{
/// The EHang pack's cell at rest at charge @p soc as an onboard estimate with per-entry std @p charge_std_C on
/// the four charges (fully correlated: the SoC direction), small on the rest.
uam_vehicle_models::InitialCellDistribution ehangCellEstimate(double soc, double charge_std_C)
{
  const uam_vehicle_models::VehicleConfig config = uam_vehicle_models::loadVehicleConfig("ehang184");
  const uam_vehicle_models::BatteryPack pack(*config.pack);
  const uam_vehicle_models::CellState rest = pack.cell().restState(soc);
  uam_vehicle_models::InitialCellDistribution d;
  d.mean.assign(rest.begin(), rest.begin() + uam_vehicle_models::kInitialCellStateSize);
  d.covariance.assign(64, 0.0);
  const double sd[8] = { charge_std_C, charge_std_C, charge_std_C, charge_std_C, 1e-4, 1e-4, 1e-4, 0.1 };
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      d.covariance[i * 8 + j] = (i < 4 && j < 4) || i == j ? sd[i] * sd[j] : 0.0;
  return d;
}
}  // namespace

TEST(ArrivalAssessment, AnOnboardCellEstimateStartsTheMonteCarlo)
{
  // at rest at 0.9 with a tight estimate: the same answer as the SoC 0.9 with a tiny std, within the grid step
  ut::AssessmentRequest tight = ehangRequest(0.9);
  tight.initial_cell = ehangCellEstimate(0.9, 1.0);
  const ut::ArrivalAssessment a = shared().assessor->assess(tight);
  ASSERT_EQ(a.status, ut::AssessmentStatus::Ok) << a.message;
  ut::AssessmentRequest marginal = ehangRequest(0.9);
  marginal.state_of_charge_std = 1e-4;
  const ut::ArrivalAssessment b = shared().assessor->assess(marginal);
  ASSERT_EQ(b.status, ut::AssessmentStatus::Ok) << b.message;
  ASSERT_TRUE(std::isfinite(a.latest_battery_arrival_s) && std::isfinite(b.latest_battery_arrival_s));
  EXPECT_NEAR(a.latest_battery_arrival_s, b.latest_battery_arrival_s, 10.0);
  EXPECT_NEAR(a.soc_landing_mean, b.soc_landing_mean, 0.005);
  // an uncertain estimate (charge std 200 C: about 0.05 of the SoC): the latest battery arrival moves earlier
  ut::AssessmentRequest wide = ehangRequest(0.9);
  wide.initial_cell = ehangCellEstimate(0.9, 200.0);
  const ut::ArrivalAssessment w = shared().assessor->assess(wide);
  ASSERT_EQ(w.status, ut::AssessmentStatus::Ok) << w.message;
  EXPECT_LT(w.latest_battery_arrival_s, a.latest_battery_arrival_s - 20.0);
  EXPECT_LT(w.soc_landing_p05, a.soc_landing_p05);
  // a malformed estimate is a bad request naming cell_state
  ut::AssessmentRequest bad = ehangRequest(0.9);
  bad.initial_cell = ehangCellEstimate(0.9, 1.0);
  bad.initial_cell.covariance.resize(10);
  expectRejected(bad, "cell_state");
}

TEST(ArrivalAssessment, AVehicleWithoutAPackIsNoPack)
{
  // a config directory whose EHang file has neither the pack_ nor the cell_ keys
  const std::string dir = ::testing::TempDir() + "/uam_no_pack_config";
  std::filesystem::create_directories(dir + "/vehicles");
  {
    std::ifstream in(uam_vehicle_models::defaultConfigDir() + "/vehicles/ehang184.yaml");
    std::ofstream out(dir + "/vehicles/ehang184.yaml");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("pack_", 0) != 0 && line.rfind("cell_", 0) != 0)
        out << line << '\n';
  }
  ut::PlannerOptions options;
  options.config_dir = dir;
  const ut::TrajectoryPlanner planner(options);
  const ut::ArrivalAssessor assessor(planner);
  const ut::ArrivalAssessment a = assessor.assess(ehangRequest(0.9));
  EXPECT_EQ(a.status, ut::AssessmentStatus::NoPack) << a.message;
  EXPECT_NE(a.message.find("pack_"), std::string::npos) << a.message;
  EXPECT_EQ(a.optimizer_calls, 0);
  ut::TrajectoryResult optimal;
  optimal.status = ut::PlanStatus::Optimal;
  EXPECT_THROW(assessor.checkPlanned(ehangRequest(0.9), optimal), std::invalid_argument);
}

TEST(ArrivalAssessment, ParametersAreValidatedNamingTheField)
{
  const ut::TrajectoryPlanner& planner = shared().planner;
  auto expectBad = [&](ut::ArrivalAssessorParams p, const std::string& field) {
    try
    {
      ut::ArrivalAssessor a(planner, p);
      ADD_FAILURE() << "accepted bad " << field;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ut::ArrivalAssessorParams p;
  p.grid_step_s = 0.0;
  expectBad(p, "grid_step_s");
  p = {};
  p.latest_tolerance_s = std::nan("");
  expectBad(p, "latest_tolerance_s");
  p = {};
  p.max_grid_points = 1;
  expectBad(p, "max_grid_points");
  p = {};
  p.monte_carlo_dt_s = 2.0;
  expectBad(p, "monte_carlo_dt_s");
  p = {};
  p.distance_rounding_m = -1.0;
  expectBad(p, "distance_rounding_m");
  p = {};
  p.max_cached_trajectories = 0;
  expectBad(p, "max_cached_trajectories");
  p = {};
  p.threads = 0;
  expectBad(p, "threads");
}

}  // namespace

// assessRoutedArrival: the battery window in the forecast wind. Calm air on the straight route is the plain
// assessment exactly; the default arrival from the east into a 2 m/s westerly (a headwind) arrives later, draws
// more energy at its earliest time than the calm arrival at that time and has an earlier latest battery arrival
// (at 5 m/s no arrival keeps P_success); a route the
// planner refuses is answered with its reason.
TEST(ArrivalAssessment, RoutedAssessmentFliesTheForecastWind)
{
  const ut::ArrivalAssessment& calm = fullPack();
  ASSERT_EQ(calm.status, ut::AssessmentStatus::Ok) << calm.message;
  const ut::ArrivalAssessment calm_routed =
      ut::assessRoutedArrival(*shared().assessor, ehangRequest(0.95), ut::ArrivalRouteInputs());
  ASSERT_EQ(calm_routed.status, ut::AssessmentStatus::Ok) << calm_routed.message;
  EXPECT_EQ(calm_routed.time_to_arrival_grid_s, calm.time_to_arrival_grid_s);
  EXPECT_EQ(calm_routed.energy_grid_J, calm.energy_grid_J);
  EXPECT_EQ(calm_routed.latest_battery_arrival_s, calm.latest_battery_arrival_s);

  ut::ArrivalRouteInputs headwind;
  headwind.wind = uam_vehicle_models::windFromOptions("", "2,270");  // from the west: a headwind flying west
  const ut::ArrivalAssessment a = ut::assessRoutedArrival(*shared().assessor, ehangRequest(0.95), headwind);
  ASSERT_EQ(a.status, ut::AssessmentStatus::Ok) << a.message << " p_success " << a.p_success << " soc p05 "
                                              << a.soc_landing_p05 << " earliest " << a.earliest_feasible_arrival_s;
  EXPECT_GT(a.earliest_feasible_arrival_s, calm.earliest_feasible_arrival_s);
  ASSERT_GE(calm.time_to_arrival_grid_s.size(), 2u);
  const auto& t = calm.time_to_arrival_grid_s;
  const double t0 = a.time_to_arrival_grid_s.front();
  ASSERT_LE(t0, t.back());
  const std::size_t k = std::upper_bound(t.begin(), t.end(), t0) - t.begin();
  ASSERT_GT(k, 0u);
  const double f = (t0 - t[k - 1]) / (t[k] - t[k - 1]);
  const double calm_energy_at_t0 = calm.energy_grid_J[k - 1] + f * (calm.energy_grid_J[k] - calm.energy_grid_J[k - 1]);
  EXPECT_GT(a.energy_grid_J.front(), calm_energy_at_t0);
  ASSERT_TRUE(std::isfinite(calm.latest_battery_arrival_s));
  ASSERT_TRUE(std::isfinite(a.latest_battery_arrival_s));
  EXPECT_LT(a.latest_battery_arrival_s, calm.latest_battery_arrival_s);
  headwind.wind = uam_vehicle_models::windFromOptions("", "5,270");  // 5 m/s: even the full pack cannot make it
  EXPECT_EQ(ut::assessRoutedArrival(*shared().assessor, ehangRequest(0.95), headwind).status,
            ut::AssessmentStatus::NoFeasibleArrival);

  ut::AssessmentRequest vahana = ehangRequest(0.95);
  vahana.trajectory.vehicle_type = "vahana";
  ut::ArrivalRouteInputs mdp;
  mdp.planner = "mdp";
  const ut::ArrivalAssessment refused = ut::assessRoutedArrival(*shared().assessor, vahana, mdp);
  EXPECT_EQ(refused.status, ut::AssessmentStatus::BadRequest);
  EXPECT_NE(refused.message.find("route: "), std::string::npos) << refused.message;
}
