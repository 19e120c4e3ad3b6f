// Unscented Kalman filter on the electrochemistry cell (docs/battery_estimation.md) and uam_battery --estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <uam_vehicle_models/battery_estimator.h>

#include "run_command.h"
#include "test_helpers.h"

namespace uvm = uam_vehicle_models;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The 2 A discharge from full, measured with 10 mV, 0.02 A and 0.1 K noise, the filter started 0.2 low.
uvm::EstimationRunOptions twoAmpereRun(std::uint64_t seed) {
  uvm::EstimationRunOptions run;
  run.initial_soc_guess = 0.8;
  run.initial_soc_std = 0.2;
  run.seed = seed;
  run.noise.voltage_std_V = 0.01;
  run.noise.current_std_A = 0.02;
  run.noise.temperature_std_K = 0.1;
  return run;
}

/// Filter tuning matching the measurement noise of @p run.
uvm::CellEstimatorParams matchedParams(const uvm::EstimationRunOptions& run) {
  uvm::CellEstimatorParams params;
  params.voltage_noise_std_V = run.noise.voltage_std_V;
  params.current_noise_std_A = run.noise.current_std_A;
  params.temperature_noise_std_K = run.noise.temperature_std_K;
  return params;
}

uvm::SimulationOptions untilEodOr(double end_time_s) {
  uvm::SimulationOptions sim;
  sim.end_time_s = end_time_s;
  return sim;
}

/// Smallest eigenvalue of the correlation matrix of @p covariance (scale-free positive definiteness).
double smallestCorrelationEigenvalue(const uvm::CellStateEstimator::Covariance& covariance) {
  const uvm::CellStateEstimator::Vector inv_std = covariance.diagonal().cwiseSqrt().cwiseInverse();
  const uvm::CellStateEstimator::Covariance correlation = inv_std.asDiagonal() * covariance * inv_std.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<uvm::CellStateEstimator::Covariance>(correlation).eigenvalues().minCoeff();
}

uam_test::RunResult runBattery(const std::string& args) {
  return uam_test::runCommand(UAM_BATTERY_EXE, args + " --config-dir " + uvm_test::configDir(),
                              ::testing::TempDir() + "/uvm_estimator_err.txt");
}

}  // namespace

TEST(CellStateEstimator, ConvergesFromAGuessTwoTenthsOffAndStaysWithinThreeSigma) {
  // Tolerances: |error| <= 3 std at every step from 300 s to the end of discharge (3572 s), and
  // |error| <= 0.02 from 300 s on except the last 10 s, where the voltage term of the SoC takes over and
  // drops the true SoC from 0.06 to 0 within three steps.
  const uvm::EstimationRunOptions run = twoAmpereRun(11);
  uvm::CellStateEstimator filter({}, matchedParams(run));
  const auto truth = uvm::makeElectrochemCell();
  double worst_error = 0.0, worst_error_before_eod = 0.0, worst_sigmas = 0.0;
  int checked = 0;
  const uvm::EstimationRunResult r = uvm::runEstimation(
      filter, *truth, truth->restState(1.0), uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0), untilEodOr(3600.0),
      run, [&](const uvm::SimulationPoint& p, const uvm::CellStateEstimator& f) {
        if (p.t_s < 300.0) return;
        const uvm::SocEstimate soc = f.stateOfCharge();
        const double error = std::fabs(soc.mean - p.soc);
        worst_error = std::max(worst_error, error);
        if (p.t_s < 3562.0) worst_error_before_eod = std::max(worst_error_before_eod, error);
        worst_sigmas = std::max(worst_sigmas, error / std::max(soc.std, 1e-300));
        ++checked;
      });
  EXPECT_EQ(r.truth.reason, uvm::StopReason::EndOfDischarge);
  EXPECT_EQ(r.truth.t_end_s, 3572.0);
  EXPECT_EQ(checked, 3572 - 300 + 1);
  EXPECT_LE(worst_error_before_eod, 0.02);
  EXPECT_LE(worst_sigmas, 3.0);
  EXPECT_DOUBLE_EQ(r.max_abs_error_after_settle, worst_error);
  RecordProperty("worst_error", testing::PrintToString(worst_error));
  RecordProperty("worst_error_before_eod", testing::PrintToString(worst_error_before_eod));
  RecordProperty("worst_sigmas", testing::PrintToString(worst_sigmas));
}

TEST(CellStateEstimator, SocNeesOverFiftyRunsIsInsideTheChiSquareInterval) {
  // One NEES sample per run at t = 1800 s: the mean of 50 independent 1-dof samples lies in
  // [chi2_0.025(50) / 50, chi2_0.975(50) / 50] = [0.648, 1.43] for a consistent filter (95 %).
  constexpr int kRuns = 50;
  const auto truth = uvm::makeElectrochemCell();
  double nees_sum = 0.0;
  for (int seed = 1; seed <= kRuns; ++seed) {
    const uvm::EstimationRunOptions run = twoAmpereRun(static_cast<std::uint64_t>(seed));
    uvm::CellStateEstimator filter({}, matchedParams(run));
    const uvm::EstimationRunResult r =
        uvm::runEstimation(filter, *truth, truth->restState(1.0), uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0),
                           untilEodOr(1800.0), run);
    ASSERT_EQ(r.truth.t_end_s, 1800.0);
    ASSERT_GT(r.soc_std_end, 0.0);
    nees_sum += std::pow((r.soc_est_end - r.soc_true_end) / r.soc_std_end, 2);
  }
  const double nees_mean = nees_sum / kRuns;
  RecordProperty("nees_mean", testing::PrintToString(nees_mean));
  EXPECT_GE(nees_mean, 0.648);
  EXPECT_LE(nees_mean, 1.43);
}

TEST(CellStateEstimator, CovarianceStaysPositiveDefiniteThroughChargeSwitchesAndNearEndOfDischarge) {
  // Cycling 2 A between SoC 0.2 and 0.9 (two switches to charging), then 4 A to the end of discharge:
  // at every step the covariance has a Cholesky factor, its correlation matrix an eigenvalue > 1e-12,
  // the SoC estimate is finite and within 0.05 of the truth after 300 s.
  const uvm::EstimationRunOptions run = twoAmpereRun(5);
  const auto truth = uvm::makeElectrochemCell();
  for (const double current : {2.0, 4.0}) {
    uvm::SimulationOptions sim = untilEodOr(current == 2.0 ? 9000.0 : 3600.0);
    if (current == 2.0) {
      sim.cycle_low = 0.2;
      sim.cycle_high = 0.9;
      sim.until = uvm::StopAt::End;
    }
    uvm::CellStateEstimator filter({}, matchedParams(run));
    int charging_steps = 0, failures = 0;
    double smallest = 1.0, worst_error = 0.0;
    const uvm::EstimationRunResult r = uvm::runEstimation(
        filter, *truth, truth->restState(1.0), uvm::LoadProfile::constant(uvm::LoadKind::Current, current), sim, run,
        [&](const uvm::SimulationPoint& p, const uvm::CellStateEstimator& f) {
          if (p.current_A < 0.0) ++charging_steps;
          const uvm::CellStateEstimator::Covariance covariance = f.covariance();
          if (Eigen::LLT<uvm::CellStateEstimator::Covariance>(covariance).info() != Eigen::Success) ++failures;
          smallest = std::min(smallest, smallestCorrelationEigenvalue(covariance));
          const uvm::SocEstimate soc = f.stateOfCharge();
          if (!std::isfinite(soc.mean) || !std::isfinite(soc.std)) ++failures;
          if (p.t_s >= 300.0) worst_error = std::max(worst_error, std::fabs(soc.mean - p.soc));
        });
    SCOPED_TRACE("current " + std::to_string(current) + " A");
    RecordProperty("smallest_correlation_eigenvalue_" + std::to_string(static_cast<int>(current)) + "A",
                   testing::PrintToString(smallest));
    RecordProperty("worst_error_" + std::to_string(static_cast<int>(current)) + "A", testing::PrintToString(worst_error));
    RecordProperty("repairs_" + std::to_string(static_cast<int>(current)) + "A",
                   testing::PrintToString(r.health.covariance_repairs));
    EXPECT_EQ(failures, 0);
    EXPECT_GT(smallest, 1e-12);
    EXPECT_LE(worst_error, 0.05);
    if (current == 2.0) {
      EXPECT_GT(charging_steps, 2000);
      EXPECT_EQ(r.truth.t_end_s, 9000.0);
    } else {
      EXPECT_EQ(r.truth.reason, uvm::StopReason::EndOfDischarge);
    }
  }
}

TEST(CellStateEstimator, NoiselessFilterStartedAtTheTruthTracksItToOneMicro) {
  // Exact measurements, no process or current noise, tiny initial spread: |SoC estimate - truth| <= 1e-6
  // at every step of the 2 A discharge to the end of discharge.
  uvm::CellEstimatorParams params;
  params.process_noise_std.fill(0.0);
  params.current_noise_std_A = 0.0;
  params.voltage_noise_std_V = 1e-6;
  params.temperature_noise_std_K = 1e-6;
  params.initial_charge_std_C = 1e-6;
  params.initial_overpotential_std_V = 1e-9;
  params.initial_temperature_std_K = 1e-6;
  uvm::EstimationRunOptions run;
  run.initial_soc_guess = 1.0;
  run.initial_soc_std = 1e-9;
  run.noise.voltage_std_V = 0.0;
  run.noise.current_std_A = 0.0;
  run.noise.temperature_std_K = 0.0;
  run.settle_s = 0.0;
  uvm::CellStateEstimator filter({}, params);
  const auto truth = uvm::makeElectrochemCell();
  const uvm::EstimationRunResult r = uvm::runEstimation(filter, *truth, truth->restState(1.0),
                                                        uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0),
                                                        untilEodOr(4000.0), run);
  EXPECT_EQ(r.truth.t_end_s, 3572.0);
  EXPECT_LE(r.max_abs_error_after_settle, 1e-6);
  RecordProperty("max_abs_error", testing::PrintToString(r.max_abs_error_after_settle));
}

TEST(CellStateEstimator, InitializationPutsTheSocStdOnTheCharges) {
  // restState(0.7), SoC std 0.05: the negative-electrode charge (q_nB + q_nS) has std 0.05 q_nMax
  // (plus the independent 0.1 C per charge), and the SoC sigma points give mean 0.7, std 0.05 (to 1e-3).
  uvm::CellStateEstimator filter;
  filter.initialize(0.7, 0.05);
  const uvm::ElectrochemCellParams cell;
  const double q_n_max = cell.q_Mobile_C / (cell.x_nMax - cell.x_nMin) * cell.x_nMax;
  const uvm::CellStateEstimator::Covariance p = filter.covariance();
  const double var_qn = p(0, 0) + p(1, 1) + 2.0 * p(0, 1);
  EXPECT_NEAR(std::sqrt(var_qn), std::sqrt(std::pow(0.05 * q_n_max, 2) + 2.0 * 0.01), 1e-6 * q_n_max);
  EXPECT_NEAR(filter.mean()[0] + filter.mean()[1], 0.7 * q_n_max, 1e-9 * q_n_max);
  const uvm::SocEstimate soc = filter.stateOfCharge();
  EXPECT_NEAR(soc.mean, 0.7, 1e-3);
  EXPECT_NEAR(soc.std, 0.05, 1e-3);
}

TEST(CellStateEstimator, SigmaPointsOutsideThePhysicalRangeAreClampedAndCounted) {
  // A nearly empty cell (charge fraction 0.05) with SoC std 0.2: the sigma points 3 std below the mean have
  // negative charges and are clamped; the updated mean stays in range (charges in [0, q_Max], t_b > 0).
  uvm::CellStateEstimator filter;
  filter.initialize(0.05, 0.2);
  filter.predict(2.0, 1.0);
  EXPECT_GT(filter.health().clamped_sigma_points, 0u);
  filter.update(3.2, 292.1);
  const uvm::CellStateEstimator::Vector mean = filter.mean();
  const uvm::ElectrochemCellParams cell;
  const double q_max = cell.q_Mobile_C / (cell.x_nMax - cell.x_nMin);
  for (int k = 0; k < 4; ++k) {
    EXPECT_GE(mean[k], 0.0);
    EXPECT_LE(mean[k], q_max);
  }
  EXPECT_GT(mean[7], 0.0);
}

TEST(CellStateEstimator, AnIndefiniteCovarianceIsRepairedToPositiveDefinite) {
  // A symmetric covariance with a negative eigenvalue (q_nB and q_nS perfectly anti-correlated beyond
  // correlation 1): initialize() repairs it once (jitter, then an eigenvalue floor), the result has a
  // Cholesky factor, and a predict / update cycle works on it with a finite SoC.
  uvm::CellStateEstimator filter;
  uvm::CellStateEstimator::Covariance p = uvm::CellStateEstimator::Covariance::Identity() * 1e-4;
  p(0, 0) = 1.0;
  p(1, 1) = 1.0;
  p(0, 1) = p(1, 0) = 2.0;  // eigenvalues 3 and -1 in this block
  filter.initialize(filter.cell().restState(0.6), p);
  EXPECT_EQ(filter.health().covariance_repairs, 1u);
  EXPECT_EQ(Eigen::LLT<uvm::CellStateEstimator::Covariance>(filter.covariance()).info(), Eigen::Success);
  EXPECT_GT(smallestCorrelationEigenvalue(filter.covariance()), 0.0);
  filter.predict(2.0, 1.0);
  filter.update(3.8, 292.5);
  EXPECT_TRUE(std::isfinite(filter.stateOfCharge().mean));
  EXPECT_EQ(Eigen::LLT<uvm::CellStateEstimator::Covariance>(filter.covariance()).info(), Eigen::Success);
}

TEST(CellStateEstimator, BadParametersAndInputsAreRejectedNamingTheField) {
  auto expectRejected = [](const std::function<void(uvm::CellEstimatorParams&)>& spoil, const std::string& field) {
    uvm::CellEstimatorParams params;
    spoil(params);
    try {
      uvm::validateCellEstimatorParams(params);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
    EXPECT_THROW(uvm::CellStateEstimator({}, params), std::invalid_argument) << field;
  };
  expectRejected([](auto& p) { p.process_noise_std[1] = -1.0; }, "estimator_process_noise_std[q_nS_C]");
  expectRejected([](auto& p) { p.process_noise_std[7] = kNaN; }, "estimator_process_noise_std[t_b_K]");
  expectRejected([](auto& p) { p.voltage_noise_std_V = 0.0; }, "estimator_voltage_noise_std_V");
  expectRejected([](auto& p) { p.current_noise_std_A = -0.1; }, "estimator_current_noise_std_A");
  expectRejected([](auto& p) { p.temperature_noise_std_K = kNaN; }, "estimator_temperature_noise_std_K");
  expectRejected([](auto& p) { p.initial_charge_std_C = -1.0; }, "estimator_initial_charge_std_C");
  expectRejected([](auto& p) { p.initial_overpotential_std_V = kNaN; }, "estimator_initial_overpotential_std_V");
  expectRejected([](auto& p) { p.initial_temperature_std_K = -1.0; }, "estimator_initial_temperature_std_K");
  expectRejected([](auto& p) { p.alpha = 0.0; }, "estimator_alpha");
  expectRejected([](auto& p) { p.alpha = 1.5; }, "estimator_alpha");
  expectRejected([](auto& p) { p.beta = -1.0; }, "estimator_beta");
  expectRejected([](auto& p) { p.kappa = kNaN; }, "estimator_kappa");

  uvm::CellStateEstimator filter;
  EXPECT_THROW(filter.initialize(1.2, 0.1), std::invalid_argument);
  EXPECT_THROW(filter.initialize(0.5, kNaN), std::invalid_argument);
  EXPECT_THROW(filter.predict(kNaN, 1.0), std::invalid_argument);
  EXPECT_THROW(filter.predict(2.0, 2.0), std::invalid_argument);
  EXPECT_THROW(filter.update(kNaN), std::invalid_argument);
  EXPECT_THROW(filter.update(3.9, -5.0), std::invalid_argument);
  EXPECT_THROW(filter.initialize(uvm::CellState(3, 0.0), uvm::CellStateEstimator::Covariance::Identity()),
               std::invalid_argument);
  EXPECT_NO_THROW(filter.update(3.9));  // NaN temperature: voltage only
}

TEST(BatteryCliEstimate, ReportsTheFilterAgainstTheTruthAndTracesIt) {
  // 2 A from full, filter from 0.8: the true run is the reference one (EOD at 3572 s); the estimate ends
  // within 0.05 of the truth, max |error| after the default 300 s settle is below 0.05 (the end of
  // discharge, where the voltage term takes over, dominates it), NEES finite; the same seed prints the same line.
  const std::string trace = ::testing::TempDir() + "/uvm_estimator_trace.csv";
  const std::string args = "--cell electrochem --current 2 --estimate --initial-soc-guess 0.8 --noise-v 0.01 "
                           "--noise-i 0.02 --noise-t 0.1 --seed 3 --trace " + trace;
  const uam_test::RunResult r = runBattery(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(uam_test::lastLine(r.out));
  EXPECT_DOUBLE_EQ(j.at("t_end_s").get<double>(), 3572.0);
  EXPECT_DOUBLE_EQ(j.at("soc_true_end").get<double>(), 0.0);
  EXPECT_NEAR(j.at("soc_est_end").get<double>(), 0.0, 0.05);
  EXPECT_GT(j.at("soc_std_end").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j.at("settle_s").get<double>(), 300.0);
  EXPECT_LT(j.at("max_abs_error_after_s").get<double>(), 0.05);
  EXPECT_GT(j.at("nees_mean").get<double>(), 0.0);
  EXPECT_LT(j.at("nees_mean").get<double>(), 5.0);
  EXPECT_EQ(j.at("nees_points").get<int>(), 3572 - 300 + 1);
  EXPECT_EQ(j.at("seed").get<int>(), 3);
  std::ifstream in(trace);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,current_A,voltage_V,soc,temperature_K,soc_est,soc_std");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 6) << line;
  }
  EXPECT_EQ(rows, 3573);
  const uam_test::RunResult again = runBattery(args);
  EXPECT_EQ(uam_test::lastLine(again.out), uam_test::lastLine(r.out));
}

TEST(BatteryCliEstimate, VehiclePackNoiseIsConvertedToTheCell) {
  // Phantom 4 (4s pack) at 80 W for 600 s: pack-level noise 40 mV (10 mV per cell); estimate within 0.02.
  const uam_test::RunResult r = runBattery("--vehicle phantom4 --power 80 --duration 600 --estimate "
                                           "--initial-soc-guess 0.8 --noise-v 0.04 --noise-i 0.05 --seed 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(uam_test::lastLine(r.out));
  EXPECT_NEAR(j.at("soc_est_end").get<double>(), j.at("soc_true_end").get<double>(), 0.02);
  EXPECT_LT(j.at("max_abs_error_after_s").get<double>(), 0.02);
}

TEST(BatteryCliEstimate, BadUsageIsOneLineAndExitTwo) {
  for (const char* args : {"--cell electrochem --current 2 --noise-v 0.01",
                           "--cell electrochem --current 2 --estimate --noise-v 0.01 --noise-i 0.02",
                           "--cell electrochem --current 2 --estimate --initial-soc-guess 1.5 --noise-v 0.01 --noise-i 0",
                           "--cell electrochem --current 2 --estimate --initial-soc-guess 0.8 --noise-v 0 --noise-i 0",
                           "--cell resistance --current 2 --estimate --initial-soc-guess 0.8 --noise-v 0.01 --noise-i 0"}) {
    const uam_test::RunResult r = runBattery(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}
