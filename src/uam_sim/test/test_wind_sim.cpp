// The simulator in the wind: forecast ETAs, plans flown in the true wind, turbulence, the scenario's wind keys.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "uam_sim/simulator.h"
#include "sim_test_vehicle.h"

using namespace uam_sim;
namespace vm = uam_vehicle_models;

namespace {
const std::string kConfig = UAM_SIM_TEST_CONFIG_DIR;

VehiclePerformance ehang() { return uam_sim_test::simpleEhang(); }

/// A uniform wind of @p speed_mps blowing from @p from_deg (90: from the east, a tailwind for the test aircraft,
/// which fly west from the east).
vm::WindFieldPtr uniform(double speed_mps, double from_deg) {
  vm::PowerLawWindParams p;
  p.speed_mps = speed_mps;
  p.from_deg = from_deg;
  return std::make_shared<vm::PowerLawWind>(p);
}

ScenarioConfig scenario(vm::WindFieldPtr forecast, vm::WindFieldPtr truth,
                        std::optional<vm::TurbulenceParams> turbulence = std::nullopt) {
  ScenarioConfig s;
  s.start_time_s = 1000.0;
  layoutPads(&s.vertiport);
  s.wind.forecast = std::move(forecast);
  s.wind.truth = std::move(truth);
  s.wind.turbulence = turbulence;
  return s;
}

Arrival arrival(const std::string& id, double distance) {
  Arrival a;
  a.id = id;
  a.vehicle_type = "ehang184";
  a.entry_time_s = 0.0;
  a.distance_m = distance;
  a.altitude_m = 500.0;
  a.bearing_rad = 0.0;  // east of the vertiport, flying west
  a.initial_soc = 0.9;
  return a;
}

ProfileSample at(double t, double x, double z, double vx, double vz, Phase phase, double power_W) {
  ProfileSample p;
  p.time_s = t;
  p.x_m = x;
  p.z_m = z;
  p.vx_mps = vx;
  p.vz_mps = vz;
  p.phase = phase;
  p.power_W = power_W;
  return p;
}

constexpr double kRta = 1200.0, kLanding = 1360.0, kPlanStart = 1010.0, kPlanX = 4750.0;
constexpr double kPlanSpeed = 25.0, kCruisePower = 30000.0, kDescentPower = 36000.0;

/// The plan: west at 25 m/s over the ground from (4750, 0, 500) at 1010 s to MF1 above the pad at the RTA
/// 1200 s at 30 kW, then (after a 1 ms step to the descent power) a vertical descent at 36 kW to the meter fix
/// (5 m) at 1360 s.
FlightProfile plan() {
  constexpr double kStep = 1e-3, kSinkRate = 495.0 / 160.0;
  return FlightProfile({at(kPlanStart, kPlanX, 500.0, -kPlanSpeed, 0.0, Phase::Cruise, kCruisePower),
                        at(kRta, 0.0, 500.0, -kPlanSpeed, 0.0, Phase::Cruise, kCruisePower),
                        at(kRta + kStep, 0.0, 500.0 - kSinkRate * kStep, 0.0, -kSinkRate, Phase::Descent, kDescentPower),
                        at(kLanding, 0.0, 5.0, 0.0, 0.0, Phase::Descent, kDescentPower)},
                       "plan");
}

struct Flown {
  double landing_s = 0.0, energy_J = 0.0, mf1_error_s = 0.0, energy_planned_J = 0.0;
  std::vector<ProfileSample> track;  ///< position every 10 s from the plan's start
};

/// Aircraft "a" enters at 1000 s 5 km east, gets RTA 1200 s / landing 1360 s at 1000 s, the plan at 1010 s.
Flown fly(const ScenarioConfig& s) {
  TrafficSimulator sim(s, {arrival("a", 5000.0)}, {{"ehang184", ehang()}}, {});
  sim.advance(1000.0);
  Assignment as;
  as.rta_s = kRta;
  as.landing_time_s = kLanding;
  as.revision = 1;
  std::vector<SimEvent> ev;
  EXPECT_TRUE(sim.assign("a", as, &ev, nullptr));
  sim.advance(kPlanStart);
  std::string why;
  EXPECT_TRUE(sim.setTrajectory("a", plan(), kLanding, &why)) << why;
  Flown out;
  for (double t = kPlanStart + 1.0; t <= 1600.0 && !sim.finished(); t += 1.0) {
    for (const SimEvent& e : sim.advance(t))
      if (e.type == SimEvent::Type::Landed) out.landing_s = e.time_s;
    if (std::fmod(t - kPlanStart, 10.0) == 0.0 && !sim.finished()) out.track.push_back(sim.flyingSnapshots()[0].sample);
  }
  const AircraftRecord* a = sim.find("a");
  out.energy_J = a->energy_J;
  out.mf1_error_s = a->mf1_arrival_error_s;
  out.energy_planned_J = a->energy_planned_J;
  return out;
}

/// Energy before the plan: 10 s of the fallback at the constant 40 kW cruise power [J].
constexpr double kEnergyBeforePlan_J = 40000.0 * (kPlanStart - 1000.0);
}  // namespace

// With the true wind equal to the forecast and no turbulence, the flight in the wind is the plan replayed.
TEST(WindSim, TruthEqualToTheForecastFliesThePlan) {
  const Flown calm = fly(scenario(nullptr, nullptr));
  EXPECT_NEAR(calm.landing_s, kLanding, 1e-9);
  EXPECT_NEAR(calm.mf1_error_s, 0.0, 1e-9);
  const double plan_energy = kEnergyBeforePlan_J + kCruisePower * (kRta - kPlanStart) + kDescentPower * (kLanding - kRta);
  EXPECT_NEAR(calm.energy_J, plan_energy, 1e-6 * plan_energy);
  EXPECT_NEAR(calm.energy_planned_J, plan_energy, 1e-6 * plan_energy);
  for (const vm::WindFieldPtr& w : {uniform(8.0, 90.0), uniform(6.0, 270.0), vm::WindFieldPtr(new vm::CalmWind)}) {
    const Flown same = fly(scenario(w, w));
    EXPECT_NEAR(same.landing_s, calm.landing_s, 1e-6 * calm.landing_s);
    EXPECT_NEAR(same.energy_J, calm.energy_J, 1e-6 * calm.energy_J);
    EXPECT_NEAR(same.energy_planned_J, same.energy_J, 1e-6 * calm.energy_J);
    EXPECT_NEAR(same.mf1_error_s, 0.0, 1e-6);
    ASSERT_EQ(same.track.size(), calm.track.size());
    for (std::size_t i = 0; i < calm.track.size(); ++i) {
      EXPECT_NEAR(same.track[i].x_m, calm.track[i].x_m, 1e-6);
      EXPECT_NEAR(same.track[i].z_m, calm.track[i].z_m, 1e-6);
    }
  }
}

// Forecast tailwind 5 m/s (airspeed 20 m/s): a true tailwind of 10 m/s flies the 4750 m at 30 m/s, calm air
// at 20 m/s. Hand calculation: MF1 at 1010 + 4750 / 30 = 1168.33 s (31.67 s early), 1010 + 4750 / 20 =
// 1247.5 s (47.5 s late); the descent keeps its 160 s; energy 40 kW x 10 s + 30 kW x cruise + 36 kW x 160 s.
TEST(WindSim, TrueTailwindStrongerThanTheForecastArrivesEarlyAHeadwindLate) {
  const vm::WindFieldPtr forecast = uniform(5.0, 90.0);
  for (const auto& [truth, true_tailwind] : {std::pair<vm::WindFieldPtr, double>{uniform(10.0, 90.0), 10.0},
                                             std::pair<vm::WindFieldPtr, double>{nullptr, 0.0}}) {
    const double airspeed = kPlanSpeed - 5.0;
    const double cruise_s = kPlanX / (airspeed + true_tailwind);
    const double expected_error = kPlanStart + cruise_s - kRta;
    const Flown f = fly(scenario(forecast, truth));
    EXPECT_NEAR(f.mf1_error_s, expected_error, 0.02 * std::fabs(expected_error)) << true_tailwind;
    EXPECT_EQ(f.mf1_error_s < 0.0, true_tailwind > 5.0);
    EXPECT_NEAR(f.landing_s, kLanding + expected_error, 0.02 * std::fabs(expected_error));
    const double energy = kEnergyBeforePlan_J + kCruisePower * cruise_s + kDescentPower * (kLanding - kRta);
    EXPECT_NEAR(f.energy_J, energy, 0.02 * std::fabs(energy - f.energy_planned_J));
    const double planned = kEnergyBeforePlan_J + kCruisePower * (kRta - kPlanStart) + kDescentPower * (kLanding - kRta);
    EXPECT_NEAR(f.energy_planned_J, planned, 1e-6 * planned);
  }
}

// The ETA in a forecast tailwind W is D / (V + W) after the entry; the multirotor's earliest time D / min(VMO + W,
// VMO) = D / VMO (its ground speed is bounded by VMO, as in the trajectory optimizer), a winged aircraft's
// D / (VMO + W) (its VMO is an airspeed).
TEST(WindSim, EtaWithAForecastTailwindIsDistanceOverAirspeedPlusTailwind) {
  const double w = 6.0, d = 10000.0;
  TrafficSimulator sim(scenario(uniform(w, 90.0), nullptr), {arrival("a", d)}, {{"ehang184", ehang()}}, {});
  const std::vector<SimEvent> ev = sim.advance(1000.0);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NEAR(ev[0].eta_s, 1000.0 + d / (25.0 + w), 1e-9);
  // the nominal cruise before the RTA flies at the forecast ground speed, so the ETA does not drift
  EXPECT_TRUE(sim.advance(1010.0).empty());
  ASSERT_EQ(sim.flyingSnapshots().size(), 1u);
  EXPECT_NEAR(sim.flyingSnapshots()[0].ground_speed_mps, 25.0 + w, 1e-9);
  const double to_go = d - 10.0 * (25.0 + w);
  EXPECT_NEAR(sim.flyingSnapshots()[0].distance_to_go_m, to_go, 1e-6);
  Assignment as;
  as.rta_s = 1500.0;
  as.latest_s = 1600.0;
  as.revision = 1;
  std::vector<SimEvent> none;
  ASSERT_TRUE(sim.assign("a", as, &none, nullptr));
  const std::vector<SimEvent> re = sim.reannounce(1010.0);
  ASSERT_EQ(re.size(), 1u);
  EXPECT_NEAR(re[0].earliest_s, 1010.0 + to_go / 33.0, 1e-9);
  VehiclePerformance winged = ehang();
  winged.vehicle_type = "vahana";
  winged.vehicle_class = AircraftClass::Winged;
  Arrival a_winged = arrival("w", d);
  a_winged.vehicle_type = "vahana";
  a_winged.vehicle_class = AircraftClass::Winged;
  TrafficSimulator wing(scenario(uniform(w, 90.0), nullptr), {a_winged}, {{"vahana", winged}}, {});
  ASSERT_EQ(wing.advance(1000.0).size(), 1u);
  EXPECT_TRUE(wing.advance(1010.0).empty());
  std::vector<SimEvent> none_w;
  ASSERT_TRUE(wing.assign("w", as, &none_w, nullptr));
  const std::vector<SimEvent> re_w = wing.reannounce(1010.0);
  ASSERT_EQ(re_w.size(), 1u);
  EXPECT_NEAR(re_w[0].earliest_s, 1010.0 + to_go / (33.0 + w), 1e-9);
  // calm: today's numbers exactly
  TrafficSimulator calm(scenario(nullptr, nullptr), {arrival("a", d)}, {{"ehang184", ehang()}}, {});
  EXPECT_EQ(calm.advance(1000.0)[0].eta_s, 1000.0 + d / 25.0);
}

// A tailwind that would carry the multirotor's nominal cruise above VMO: it flies at VMO over the ground (the
// trajectory optimizer refuses a start above its ground-speed bound).
TEST(WindSim, MultirotorCruiseOverTheGroundIsAtMostVmo) {
  const double w = 12.0, d = 10000.0;  // 25 + 12 > 33
  TrafficSimulator sim(scenario(uniform(w, 90.0), nullptr), {arrival("a", d)}, {{"ehang184", ehang()}}, {});
  const std::vector<SimEvent> ev = sim.advance(1000.0);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NEAR(ev[0].eta_s, 1000.0 + d / 33.0, 1e-9);
  EXPECT_TRUE(sim.advance(1010.0).empty());
  ASSERT_EQ(sim.flyingSnapshots().size(), 1u);
  EXPECT_NEAR(sim.flyingSnapshots()[0].ground_speed_mps, 33.0, 1e-9);
}

TEST(WindSim, GroundSpeedAtOrBelowOneMeterPerSecondIsAnErrorNamingTheAircraft) {
  for (double headwind : {24.5, 24.0, 30.0}) {
    try {
      TrafficSimulator sim(scenario(uniform(headwind, 270.0), nullptr), {arrival("UAM007", 5000.0)},
                           {{"ehang184", ehang()}}, {});
      ADD_FAILURE() << "no error for a headwind of " << headwind << " m/s";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("aircraft UAM007"), std::string::npos) << what;
      EXPECT_NE(what.find("ground speed"), std::string::npos) << what;
    }
  }
  EXPECT_NO_THROW(TrafficSimulator(scenario(uniform(23.9, 270.0), nullptr), {arrival("a", 5000.0)},
                                   {{"ehang184", ehang()}}, {}));
}

// Turbulence: the same seed gives the same flight, another seed another one. Bound: a mean along-track gust
// within 3 sigma (6 m/s) of zero over the 4750 m cruise at 25 m/s moves MF1 by less than 4750 / 19 - 190 = 60 s.
TEST(WindSim, TurbulenceIsDeterministicForASeed) {
  vm::TurbulenceParams t;
  t.sigma_mps = Eigen::Vector3d(2.0, 2.0, 0.5);
  t.tau_s = Eigen::Vector3d::Constant(10.0);
  t.seed = 7;
  const vm::WindFieldPtr w = uniform(5.0, 90.0);
  const Flown a = fly(scenario(w, w, t)), b = fly(scenario(w, w, t));
  EXPECT_EQ(a.landing_s, b.landing_s);
  EXPECT_EQ(a.energy_J, b.energy_J);
  EXPECT_EQ(a.mf1_error_s, b.mf1_error_s);
  EXPECT_NE(a.mf1_error_s, 0.0);
  EXPECT_LT(std::fabs(a.mf1_error_s), 60.0);
  t.seed = 8;
  const Flown c = fly(scenario(w, w, t));
  EXPECT_NE(c.mf1_error_s, a.mf1_error_s);
  // the gust at a time does not depend on how it is asked for
  GustSeries g1(t, 3, 1000.0), g2(t, 3, 1000.0);
  const Eigen::Vector3d late = g1.at(1234.5);
  for (double s = 1000.0; s < 1234.5; s += 0.7) g2.at(s);
  EXPECT_EQ(g2.at(1234.5), late);
}

// A transition from 20 m/s to 2 m/s over the ground is flown in the plan's time whatever the wind; the cruise
// before it at 25 m/s is 100 s of 2500 m, flown at 25 - 5 + 10 = 30 m/s in 83.33 s.
TEST(WindSim, TransitionAndHoverAreFlownOverTheGround) {
  const FlightProfile p({at(0.0, 4000.0, 500.0, -25.0, 0.0, Phase::Cruise, 40000.0),
                         at(100.0, 1500.0, 500.0, -20.0, 0.0, Phase::Transition, 90000.0),
                         at(250.0, 0.0, 500.0, -2.0, 0.0, Phase::Hover, 90000.0),
                         at(300.0, 0.0, 500.0, 0.0, 0.0, Phase::Hover, 90000.0)},
                        "winged plan");
  const vm::WindFieldPtr forecast = uniform(5.0, 90.0), truth = uniform(10.0, 90.0);
  const WindFlight f = flyPlanInWind(p, 0.0, 250.0, forecast.get(), truth.get(), nullptr);
  const double cruise_s = 2500.0 / 30.0;
  EXPECT_NEAR(f.mf1_time_s, cruise_s + 150.0, 1e-9);
  EXPECT_NEAR(f.profile.endTime(), cruise_s + 200.0, 1e-9);
  EXPECT_NEAR(f.profile.sample(cruise_s).x_m, 1500.0, 1e-9);
  // the cruise's power ramps 40 -> 90 kW in plan time: flown shorter at a mean of 65 kW
  EXPECT_NEAR(f.profile.energy_J(0.0, f.profile.endTime()), p.energy_J(0.0, 300.0) - 65000.0 * (100.0 - cruise_s),
              1e-6 * p.energy_J(0.0, 300.0));
}

TEST(WindSim, SummaryHasTheArrivalErrorsAndEnergies) {
  const vm::WindFieldPtr forecast = uniform(5.0, 90.0);
  TrafficSimulator sim(scenario(forecast, uniform(10.0, 90.0)), {arrival("a", 5000.0)}, {{"ehang184", ehang()}}, {});
  sim.advance(1000.0);
  Assignment as;
  as.rta_s = kRta;
  as.landing_time_s = kLanding;
  as.revision = 1;
  std::vector<SimEvent> ev;
  sim.assign("a", as, &ev, nullptr);
  sim.advance(kPlanStart);
  ASSERT_TRUE(sim.setTrajectory("a", plan(), kLanding, nullptr));
  for (double t = kPlanStart + 1.0; t <= 1600.0; t += 1.0) sim.advance(t);
  ASSERT_TRUE(sim.finished());
  const SimSummary s = sim.summary();
  ASSERT_EQ(s.results.size(), 1u);
  const AircraftRecord& a = *sim.find("a");
  EXPECT_DOUBLE_EQ(s.max_abs_mf1_arrival_error_s, std::fabs(a.mf1_arrival_error_s));
  EXPECT_DOUBLE_EQ(s.mean_abs_mf1_arrival_error_s, std::fabs(a.mf1_arrival_error_s));
  EXPECT_DOUBLE_EQ(s.max_abs_energy_error_J, std::fabs(a.energy_J - a.energy_planned_J));
  const nlohmann::json j = nlohmann::json::parse(summaryToJson(s).dump());
  EXPECT_DOUBLE_EQ(j["aircraft_results"]["a"]["mf1_arrival_error_s"].get<double>(), a.mf1_arrival_error_s);
  EXPECT_DOUBLE_EQ(j["aircraft_results"]["a"]["energy_flown_J"].get<double>(), a.energy_J);
  EXPECT_DOUBLE_EQ(j["aircraft_results"]["a"]["energy_planned_J"].get<double>(), a.energy_planned_J);
  EXPECT_TRUE(j.contains("mean_abs_energy_error_J"));
}

namespace {
std::string writeScenario(const std::string& name, const std::string& extra) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << "scheduler_profile: emergent\nvertiport: single_pad\n" << extra
                      << "airways:\n  - vehicle_type: ehang184\n    vehicle_class: wingless\n    count: 3\n"
                         "    bearing_deg: 90\n";
  return path;
}

void expectWindError(const std::string& extra, const std::string& needle) {
  try {
    loadScenarioFile(writeScenario("bad_wind.yaml", extra), kConfig);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(ScenarioWind, LoadsTheWindKeysAndNamesBadOnes) {
  const ScenarioConfig calm = loadScenarioFile(writeScenario("calm.yaml", ""), kConfig);
  EXPECT_TRUE(calm.wind.calm());
  EXPECT_EQ(calm.wind.forecast_file, "");
  EXPECT_EQ(calm.route_planner, "straight");
  EXPECT_EQ(calm.no_fly_file, "");

  const ScenarioConfig w = loadScenarioFile(
      writeScenario("wind.yaml", "wind:\n  forecast: uniform_west_10\n  truth: sheared\n  turbulence:\n"
                                 "    seed: 5\n    sigma_mps: [1.0, 1.0, 0.5]\n    tau_s: 12\n    bias_mps: 0.5\n"
                                 "route_planner: mdp\nno_fly: no_fly_downtown\n"),
      kConfig);
  EXPECT_EQ(w.wind.forecast_file, kConfig + "/wind/uniform_west_10.yaml");
  EXPECT_EQ(w.wind.truth_file, kConfig + "/wind/sheared.yaml");
  ASSERT_TRUE(w.wind.forecast && w.wind.truth);
  EXPECT_NEAR(w.wind.forecast->windAt(0.0, 0.0, 500.0, 0.0).x(), 10.0, 1e-12);  // westerly: air moves east
  ASSERT_TRUE(w.wind.turbulence);
  EXPECT_EQ(w.wind.turbulence->seed, 5u);
  EXPECT_EQ(w.wind.turbulence->sigma_mps, Eigen::Vector3d(1.0, 1.0, 0.5));
  EXPECT_EQ(w.wind.turbulence->tau_s, Eigen::Vector3d::Constant(12.0));
  EXPECT_EQ(w.wind.turbulence->bias_mps, Eigen::Vector3d::Constant(0.5));
  EXPECT_EQ(w.route_planner, "mdp");
  EXPECT_EQ(w.no_fly_file, kConfig + "/airspace/no_fly_downtown.yaml");

  // truth defaults to the forecast (the same field), turbulence to the truth file's block
  const ScenarioConfig d = loadScenarioFile(writeScenario("default.yaml", "wind:\n  forecast: turbulent_urban\n"), kConfig);
  EXPECT_EQ(d.wind.truth, d.wind.forecast);
  EXPECT_EQ(d.wind.truth_file, d.wind.forecast_file);
  ASSERT_TRUE(d.wind.turbulence);
  EXPECT_EQ(d.wind.turbulence->seed, 7u);
  // a path instead of a name
  const ScenarioConfig p = loadScenarioFile(writeScenario("path.yaml", "wind:\n  forecast: wind/calm.yaml\n"), kConfig);
  EXPECT_EQ(p.wind.forecast_file, kConfig + "/wind/calm.yaml");
  EXPECT_FALSE(p.wind.calm());

  expectWindError("wind:\n  forecast: hurricane\n", "wind.forecast 'hurricane'");
  expectWindError("wind:\n  forecast: hurricane\n", "available: calm");
  expectWindError("wind:\n  truth: nowhere/x.yaml\n", "wind.truth 'nowhere/x.yaml'");
  expectWindError("wind:\n  forcast: calm\n", "unknown key 'forcast'");
  expectWindError("wind: calm\n", "wind must be a map");
  expectWindError("wind:\n  turbulence:\n    seed: 1\n    sigma_mps: -1\n    tau_s: 10\n", "turbulence.sigma_mps");
  expectWindError("wind:\n  turbulence:\n    seed: 1\n    sigma_mps: 1\n", "tau_s");
  expectWindError("route_planner: astar\n", "route_planner 'astar'");
  expectWindError("no_fly: moon\n", "no_fly 'moon'");
}
