// Monte Carlo feasibility (docs/battery.md "Feasibility").
#include <gtest/gtest.h>

#include <cmath>

#include <uam_vehicle_models/battery_estimator.h>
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

// ---- Monte Carlo from an onboard estimate (InitialCellDistribution) ----

namespace {
/// The filter's distribution after @p seconds at 2 A from rest at 0.8, driven by the true current and
/// updated with the true voltage (zero measurement noise apart from the filter's own assumption).
uvm::CellStateEstimator estimateAfter(double seconds, double guess, double guess_std) {
  const uvm::ElectrochemCellParams cell_params;
  uvm::CellStateEstimator filter(cell_params);
  filter.initialize(guess, guess_std);
  const uvm::BatteryPack pack{uvm::PackParams{}};
  uvm::CellState truth = pack.cell().restState(0.8);
  for (int k = 0; k < static_cast<int>(seconds); ++k) {
    pack.cell().step(truth, 2.0, 1.0);
    filter.predict(2.0, 1.0);
    filter.update(pack.cell().voltage_V(truth), pack.cell().temperature_K(truth));
  }
  return filter;
}

}  // namespace

TEST(FeasibilityFromEstimate, SamplesFollowTheFilterDistributionAndBothAssessmentsAgree) {
  const uvm::BatteryPack pack{uvm::PackParams{}};
  const uvm::CellStateEstimator filter = estimateAfter(300.0, 0.7, 0.1);
  uvm::FeasibilityOptions options;
  options.initial_cell = filter.distribution();
  uvm::FeasibilityParams p = params(0.2, 4000);
  p.capacity_std_fraction = 0.0;  // the states as drawn
  const uvm::FeasibilitySamples s = uvm::drawFeasibilitySamples(p, 7, options.initial_cell);
  ASSERT_EQ(s.initial_state.rows(), uvm::kInitialCellStateSize);
  ASSERT_EQ(s.initial_state.cols(), 4000);
  // sample mean and covariance of the drawn states against the filter's (4000 samples: 5 standard errors)
  const Eigen::VectorXd mean = s.initial_state.rowwise().mean().matrix();
  const Eigen::MatrixXd centred = (s.initial_state.matrix().colwise() - mean);
  const Eigen::MatrixXd cov = centred * centred.transpose() / 3999.0;
  for (int i = 0; i < uvm::kInitialCellStateSize; ++i) {
    const double sd = std::sqrt(filter.covariance()(i, i));
    EXPECT_NEAR(mean[i], filter.mean()[i], 5.0 * sd / std::sqrt(4000.0) + 1e-12) << "entry " << i;
    EXPECT_NEAR(std::sqrt(cov(i, i)), sd, 0.1 * sd + 1e-12) << "entry " << i;
  }
  // the states start the cells: the SoC of the start states is the filter's SoC distribution
  const uvm::CellStateBatch start = uvm::initialCellStates(pack.cell(), s);
  const Eigen::ArrayXd soc = pack.cell().statesOfCharge(start, pack.cell().voltages_V(start));
  const uvm::SocEstimate est = filter.stateOfCharge();
  EXPECT_NEAR(soc.mean(), est.mean, 5.0 * est.std / std::sqrt(4000.0) + 1e-4);
  EXPECT_NEAR(std::sqrt((soc - soc.mean()).square().mean()), est.std, 0.15 * est.std + 1e-4);
  // vectorized = per-sample reference from the same drawn states (with the capacity spread back on)
  uvm::FeasibilityParams spread = params(0.2, 200);
  expectSameResult(uvm::assessFeasibility(pack, kTwoSegments, spread, 3, options),
                   uvm::assessFeasibilityPerSample(pack, kTwoSegments, spread, 3, options), "from estimate");
}

TEST(FeasibilityFromEstimate, AnUncertainEstimateLowersTheProbabilityNearTheReserve) {
  const uvm::BatteryPack pack{uvm::PackParams{}};
  // the same mean, a confident and an uncertain covariance; a flight that ends near the reserve
  const uvm::CellStateEstimator confident = estimateAfter(600.0, 0.8, 0.01);
  uvm::InitialCellDistribution sure = confident.distribution(), unsure = sure;
  for (double& c : unsure.covariance) c *= 2500.0;  // 50 times the std
  uvm::FeasibilityParams p = params(0.0, 500);
  p.capacity_std_fraction = p.resistance_std_fraction = p.power_error_std = 0.0;
  uvm::FeasibilityOptions a, b;
  a.initial_cell = sure;
  b.initial_cell = unsure;
  a.compute_margin = b.compute_margin = false;
  const uvm::FeasibilityResult r_sure = uvm::assessFeasibility(pack, kTwoSegments, p, 5, a);
  const uvm::FeasibilityResult r_unsure = uvm::assessFeasibility(pack, kTwoSegments, p, 5, b);
  // the landing SoC spreads with the estimate's std; the same mean
  EXPECT_GT(r_unsure.soc_mean - r_unsure.soc_p05, 5.0 * (r_sure.soc_mean - r_sure.soc_p05));
  EXPECT_NEAR(r_unsure.soc_mean, r_sure.soc_mean, 0.01);
  // a reserve 0.03 below the confident landing SoC: go for the confident estimate, not for the uncertain one
  p.reserve_soc = r_sure.soc_p05 - 0.03;
  EXPECT_GT(uvm::assessFeasibility(pack, kTwoSegments, p, 5, a).p_success, 0.99);
  EXPECT_LT(uvm::assessFeasibility(pack, kTwoSegments, p, 5, b).p_success, 0.95);
}

TEST(FeasibilityFromEstimate, BadDistributionsAreErrors) {
  uvm::InitialCellDistribution d = estimateAfter(10.0, 0.8, 0.05).distribution();
  EXPECT_NO_THROW(uvm::validateInitialCellDistribution(d));
  uvm::InitialCellDistribution short_mean = d;
  short_mean.mean.pop_back();
  EXPECT_THROW(uvm::validateInitialCellDistribution(short_mean), std::invalid_argument);
  uvm::InitialCellDistribution nan_cov = d;
  nan_cov.covariance[3] = std::nan("");
  EXPECT_THROW(uvm::validateInitialCellDistribution(nan_cov), std::invalid_argument);
  uvm::InitialCellDistribution skew = d;
  skew.covariance[1] += 1.0;
  EXPECT_THROW(uvm::validateInitialCellDistribution(skew), std::invalid_argument);
  uvm::InitialCellDistribution negative = d;
  negative.covariance[0] = -1.0;
  EXPECT_THROW(uvm::validateInitialCellDistribution(negative), std::invalid_argument);
  uvm::InitialCellDistribution cold = d;
  cold.mean[7] = 0.0;
  EXPECT_THROW(uvm::validateInitialCellDistribution(cold), std::invalid_argument);
  // a semi-definite covariance (one state pinned) is fine and draws exactly that state
  uvm::InitialCellDistribution pinned = d;
  for (int j = 0; j < 8; ++j) pinned.covariance[7 * 8 + j] = pinned.covariance[j * 8 + 7] = 0.0;
  const uvm::FeasibilitySamples s = uvm::drawFeasibilitySamples(params(0.2, 50), 1, pinned);
  EXPECT_LT((s.initial_state.row(7) - pinned.mean[7]).abs().maxCoeff(), 1e-9);
  // the resistance cell has no such state
  uvm::PackParams rp;
  rp.cell_model = "resistance";
  const uvm::BatteryPack resistance(rp);
  uvm::FeasibilityOptions o;
  o.initial_cell = d;
  EXPECT_THROW(uvm::assessFeasibility(resistance, kTwoSegments, params(0.2), 1, o), std::invalid_argument);
}
