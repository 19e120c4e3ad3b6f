// Monte Carlo feasibility (docs/battery.md "Feasibility").
#include <gtest/gtest.h>

#include <cmath>

#include <uam_vehicle_models/feasibility.h>
#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/vehicle.h>

#include "test_helpers.h"

namespace uvm = uam_vehicle_models;

namespace {

/// One cell (1s1p, efficiency 1): 8 W (about 2 A) for 900 s, then 6 W until 1200 s.
const uvm::LoadProfile kTwoSegments{uvm::LoadKind::Power, {0.0, 900.0, 1200.0}, {8.0, 6.0, 6.0}};

uvm::FeasibilityParams params(double reserve, int samples = 200) {
  uvm::FeasibilityParams p;
  p.reserve_soc = reserve;
  p.monte_carlo_samples = samples;
  return p;
}

/// kTwoSegments with @p extra_s more of its last (hover) power at the end.
uvm::LoadProfile withHover(const uvm::LoadProfile& profile, double extra_s) {
  uvm::LoadProfile out = profile;
  out.time_s.back() += extra_s;
  return out;
}

void expectSameResult(const uvm::FeasibilityResult& a, const uvm::FeasibilityResult& b, const std::string& what) {
  EXPECT_DOUBLE_EQ(a.p_success, b.p_success) << what;
  EXPECT_EQ(a.go, b.go) << what;
  EXPECT_NEAR(a.soc_mean, b.soc_mean, 1e-12) << what;
  EXPECT_NEAR(a.soc_p05, b.soc_p05, 1e-12) << what;
  EXPECT_DOUBLE_EQ(a.margin_s, b.margin_s) << what;
  EXPECT_EQ(a.samples, b.samples) << what;
}

}  // namespace

// Same seeds -> same samples -> the vectorized assessment equals the one-sample-at-a-time reference,
// for both cell models, with reserve failures and with end-of-discharge failures.
TEST(Feasibility, VectorizedEqualsPerSampleReference) {
  for (const char* model : {"electrochem", "resistance"}) {
    uvm::PackParams pack_params;
    pack_params.cell_model = model;
    const uvm::BatteryPack pack(pack_params);
    for (double reserve : {0.5, 0.65, 0.7}) {
      const auto p = params(reserve);
      const uvm::FeasibilityResult vec = uvm::assessFeasibility(pack, kTwoSegments, p, 3);
      expectSameResult(vec, uvm::assessFeasibilityPerSample(pack, kTwoSegments, p, 3),
                       std::string(model) + " reserve " + std::to_string(reserve));
    }
    // 16 W for 1100 s: the end of discharge (1149 s for the nominal full cell) falls inside the spread.
    const uvm::LoadProfile heavy = uvm::LoadProfile::constant(uvm::LoadKind::Power, 16.0, 1100.0);
    const auto p = params(0.0);
    const uvm::FeasibilityResult vec = uvm::assessFeasibility(pack, heavy, p, 5);
    expectSameResult(vec, uvm::assessFeasibilityPerSample(pack, heavy, p, 5), std::string(model) + " heavy");
    if (std::string(model) == "electrochem") {
      EXPECT_GT(vec.p_success, 0.0);
      EXPECT_LT(vec.p_success, 1.0);  // some samples reach V_EOD
      EXPECT_DOUBLE_EQ(vec.soc_p05, 0.0);
    }
  }
}

TEST(Feasibility, SeededDeterminism) {
  const uvm::BatteryPack pack{uvm::PackParams{}};
  const auto p = params(0.65);
  const uvm::FeasibilityResult a = uvm::assessFeasibility(pack, kTwoSegments, p, 11);
  const uvm::FeasibilityResult b = uvm::assessFeasibility(pack, kTwoSegments, p, 11);
  expectSameResult(a, b, "seed 11 twice");
  const uvm::FeasibilitySamples s1 = uvm::drawFeasibilitySamples(p, 11), s2 = uvm::drawFeasibilitySamples(p, 12);
  EXPECT_TRUE((s1.initial_charge == uvm::drawFeasibilitySamples(p, 11).initial_charge).all());
  EXPECT_FALSE((s1.initial_charge == s2.initial_charge).all());
  // The samples follow the stated spreads: means within 4 standard errors (200 samples).
  const double se = 1.0 / std::sqrt(200.0);
  EXPECT_NEAR(s1.capacity_scale.mean(), 1.0, 4.0 * p.capacity_std_fraction * se);
  EXPECT_NEAR(s1.resistance_scale.mean(), 1.0, 4.0 * p.resistance_std_fraction * se);
  EXPECT_NEAR(s1.power_scale.mean(), 1.0, 4.0 * p.power_error_std * se);
  EXPECT_LE(s1.initial_charge.maxCoeff(), 1.0);
}

TEST(Feasibility, MoreHoverNeverRaisesTheProbability) {
  const uvm::BatteryPack pack{uvm::PackParams{}};
  const auto p = params(0.5);
  double previous = 1.0;
  bool fractional = false;
  for (double extra = 0.0; extra <= 1800.0; extra += 120.0) {
    uvm::FeasibilityOptions options;
    options.compute_margin = false;
    const double probability = uvm::assessFeasibility(pack, withHover(kTwoSegments, extra), p, 3, options).p_success;
    EXPECT_LE(probability, previous) << extra;
    fractional = fractional || (probability > 0.0 && probability < 1.0);
    previous = probability;
  }
  EXPECT_TRUE(fractional);
  EXPECT_DOUBLE_EQ(previous, 0.0);
}

// The margin is the go / hold boundary of the profile with extra hover (1 s steps).
TEST(Feasibility, MarginIsTheGoHoldBoundary) {
  const uvm::BatteryPack pack{uvm::PackParams{}};
  const auto p = params(0.5);
  const uvm::FeasibilityResult base = uvm::assessFeasibility(pack, kTwoSegments, p, 3);
  ASSERT_TRUE(base.go);
  ASSERT_GT(base.margin_s, 0.0);
  EXPECT_TRUE(uvm::assessFeasibility(pack, withHover(kTwoSegments, base.margin_s), p, 3).go);
  EXPECT_FALSE(uvm::assessFeasibility(pack, withHover(kTwoSegments, base.margin_s + 1.0), p, 3).go);
  // A hold leaves no margin; the search stops at max_margin_s.
  EXPECT_DOUBLE_EQ(uvm::assessFeasibility(pack, kTwoSegments, params(0.7), 3).margin_s, 0.0);
  uvm::FeasibilityOptions short_search;
  short_search.max_margin_s = 100.0;
  EXPECT_DOUBLE_EQ(uvm::assessFeasibility(pack, kTwoSegments, p, 3, short_search).margin_s, 100.0);
}

TEST(Feasibility, ClearGoAndClearHold) {
  const uvm::BatteryPack pack{uvm::PackParams{}};
  const auto p = params(0.3);
  const uvm::FeasibilityResult short_flight =
      uvm::assessFeasibility(pack, uvm::LoadProfile::constant(uvm::LoadKind::Power, 8.0, 300.0), p, 1);
  EXPECT_DOUBLE_EQ(short_flight.p_success, 1.0);
  EXPECT_TRUE(short_flight.go);
  EXPECT_GT(short_flight.soc_p05, 0.3);
  const uvm::FeasibilityResult far_too_long =
      uvm::assessFeasibility(pack, uvm::LoadProfile::constant(uvm::LoadKind::Power, 8.0, 3000.0), p, 1);
  EXPECT_DOUBLE_EQ(far_too_long.p_success, 0.0);
  EXPECT_FALSE(far_too_long.go);
  EXPECT_DOUBLE_EQ(far_too_long.margin_s, 0.0);
  EXPECT_LT(far_too_long.soc_mean, 0.3);
  // Bad inputs are rejected.
  EXPECT_THROW(uvm::assessFeasibility(pack, uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0, 10.0), p, 1),
               std::invalid_argument);
  uvm::FeasibilityOptions bad_step;
  bad_step.dt_s = 5.0;
  EXPECT_THROW(uvm::assessFeasibility(pack, kTwoSegments, p, 1, bad_step), std::invalid_argument);
}

// The EHang 184 default mission (20 km cruise at 27.78 m/s, then the 500 -> 5 m descent at hover power) on its
// 97s19p power-cell pack (docs/battery.md "Power-cell packs"): the decision and the SoC at landing are
// consistent with the single nominal-pack run. The nominal pack stays above V_EOD and lands just above the
// 20 % reserve; its SoC drop is the mission's battery energy over the nominal energy within 0.05 (the cell
// voltage is not the nominal 3.7 V throughout); with the spread of the initial charge, capacity, resistance
// and power fewer than 95 % of the samples keep the reserve, so the mission is a hold.
TEST(Feasibility, EhangDefaultMission) {
  const uvm::VehicleConfig config = uvm_test::loadTestVehicle("ehang184");
  ASSERT_TRUE(config.pack.has_value());
  const uvm::MultirotorModel vehicle(config.multirotor());
  const uvm::BatteryPack pack(*config.pack);
  const double cruise_s = 20000.0 / 27.78, descent_s = vehicle.fastestVerticalDescentTime(500.0, 5.0);
  const uvm::LoadProfile mission{uvm::LoadKind::Power,
                                 {0.0, cruise_s, cruise_s + descent_s},
                                 {vehicle.levelTrim(27.78, 500.0).power_W, vehicle.hoverPower(0.0),
                                  vehicle.hoverPower(0.0)}};
  const uvm::FeasibilityResult r = uvm::assessFeasibility(pack, mission, config.pack->feasibility, 1);
  const uvm::SimulationResult nominal =
      uvm::simulateCell(pack.cell(), pack.cell().restState(config.pack->feasibility.initial_charge_mean),
                        pack.cellLoad(mission), [&] {
                          uvm::SimulationOptions o;
                          o.end_time_s = mission.end_s();
                          return o;
                        }());
  EXPECT_EQ(r.samples, 500);
  EXPECT_NEAR(r.soc_mean, nominal.soc_end, 0.02);
  EXPECT_LE(r.soc_p05, r.soc_mean);
  EXPECT_EQ(r.go, r.p_success >= 0.95);
  EXPECT_FALSE(r.go);
  EXPECT_FALSE(nominal.below_eod);
  EXPECT_GT(nominal.soc_end, config.pack->feasibility.reserve_soc);
  const double battery_energy_J =
      (mission.value[0] * cruise_s + mission.value[1] * descent_s) / config.pack->drivetrain_efficiency;
  EXPECT_NEAR(nominal.soc_end, config.pack->feasibility.initial_charge_mean - battery_energy_J / pack.nominalEnergy_J(),
              0.05);
}
