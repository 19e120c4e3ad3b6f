// SIMD batch kernels of the electrochemistry cell (src/electrochem_kernel.h): every instruction set this
// CPU runs (SSE2 always, AVX2 + FMA when present) agrees with the one-cell equations (std::log, std::sqrt).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <uam_vehicle_models/cell_model.h>

#include "../src/electrochem_kernel.h"

namespace uvm = uam_vehicle_models;
using uvm::detail::SimdPath;

namespace {

std::vector<SimdPath> supportedPaths() {
  std::vector<SimdPath> paths{SimdPath::Baseline};
  if (uvm::detail::simdPathSupported(SimdPath::Avx2Fma)) paths.push_back(SimdPath::Avx2Fma);
  return paths;
}

const char* pathName(SimdPath path) { return path == SimdPath::Baseline ? "baseline" : "avx2+fma"; }

/// Pointers to the arrays of a batch (kernel layout: states[j][k] = state j of cell k).
template <class Pointer, class Batch>
std::vector<Pointer> pointers(Batch& batch) {
  std::vector<Pointer> out;
  for (auto& a : batch) out.push_back(a.data());
  return out;
}

/// 37 cells (no multiple of 2 or 4: the last lanes are padding) stepped 300 s by the kernel of @p path and
/// one at a time by CellModel::step; charge fractions 0.5 to 1, currents from -2 A (charge) to 4 A, fixed seed
/// (every cell stays within its charge and voltage range).
void expectKernelEqualsScalar(const uvm::ElectrochemCellParams& params, SimdPath path, const std::string& what) {
  const auto cell = uvm::makeElectrochemCell(params);
  const uvm::detail::ElectrochemConstants constants = uvm::detail::electrochemConstants(params);
  const int n = 37;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> charge(0.5, 1.0), scale(0.8, 1.2), amps(-2.0, 4.0);
  Eigen::ArrayXd charge_fraction(n), capacity(n), resistance(n), current(n);
  for (int k = 0; k < n; ++k) {
    charge_fraction[k] = charge(rng);
    capacity[k] = scale(rng);
    resistance[k] = scale(rng);
    current[k] = amps(rng);
  }
  uvm::CellStateBatch batch = cell->restStates(charge_fraction, capacity, resistance);
  std::vector<uvm::CellState> single;
  for (int k = 0; k < n; ++k) single.push_back(cell->restState(charge_fraction[k], capacity[k], resistance[k]));
  std::vector<double> v_fused(n);  // voltages after the step from the same pass (every other step)
  for (int step = 0; step < 300; ++step) {
    uvm::detail::electrochemStepBatch(constants, pointers<double*>(batch).data(), current.data(), 1.0, n, path,
                                      step % 2 == 1 ? v_fused.data() : nullptr);
    for (int k = 0; k < n; ++k) cell->step(single[k], current[k], 1.0);
  }
  std::vector<double> v(n);
  uvm::detail::electrochemVoltageBatch(constants, pointers<const double*>(batch).data(), v.data(), n, path);
  for (int k = 0; k < n; ++k) {
    // One rounding of log, sqrt or a fused multiply-add per operation apart: 1e-12 V after 300 steps.
    ASSERT_TRUE(std::isfinite(cell->voltage_V(single[k]))) << what << " cell " << k;
    EXPECT_GT(cell->voltage_V(single[k]), 3.0) << what << " cell " << k;
    EXPECT_NEAR(v[k], cell->voltage_V(single[k]), 1e-12) << what << " cell " << k;
    EXPECT_EQ(v_fused[k], v[k]) << what << " cell " << k;  // same lanes, same arithmetic
    for (std::size_t j = 0; j < batch.size(); ++j) {
      EXPECT_NEAR(batch[j][k], single[k][j], 1e-9 * (1.0 + std::fabs(single[k][j])))
          << what << " cell " << k << " " << cell->stateNames()[j];
    }
  }
}

}  // namespace

TEST(ElectrochemKernel, EverySimdPathEqualsTheScalarStep) {
  uvm::ElectrochemCellParams aging;
  aging.aging = true;
  uvm::ElectrochemCellParams alpha;  // exchange current (x (1 - x))^alpha through pow, not sqrt
  alpha.alpha = 0.3;
  for (SimdPath path : supportedPaths()) {
    expectKernelEqualsScalar({}, path, std::string(pathName(path)) + " default");
    expectKernelEqualsScalar(aging, path, std::string(pathName(path)) + " ageing");
    expectKernelEqualsScalar(alpha, path, std::string(pathName(path)) + " alpha 0.3");
  }
}

// The kernels' logarithm over the Nernst term's range: charge fractions from 1 down to 1e-20, and 0 and below
// 1e-16 (x_p rounds to 1: the logarithm's argument is 0 or 0 / 0) the same infinity or NaN as with std::log.
TEST(ElectrochemKernel, VoltageOverTheWholeChargeRange) {
  const uvm::ElectrochemCellParams params;
  const auto cell = uvm::makeElectrochemCell(params);
  const uvm::detail::ElectrochemConstants constants = uvm::detail::electrochemConstants(params);
  std::vector<double> fractions{0.0, 1e-320, 1e-300, 1e-100, 1e-20, 1e-12, 1e-8, 1e-4};
  for (int k = 1; k <= 200; ++k) fractions.push_back(k / 200.0);
  const Eigen::ArrayXd charge = Eigen::Map<const Eigen::ArrayXd>(fractions.data(), fractions.size());
  const Eigen::ArrayXd ones = Eigen::ArrayXd::Ones(charge.size());
  const uvm::CellStateBatch batch = cell->restStates(charge, ones, ones);
  for (SimdPath path : supportedPaths()) {
    std::vector<double> v(fractions.size());
    uvm::detail::electrochemVoltageBatch(constants, pointers<const double*>(batch).data(), v.data(), v.size(), path);
    for (std::size_t k = 0; k < fractions.size(); ++k) {
      const double expected = cell->voltage_V(cell->restState(fractions[k]));
      if (std::isfinite(expected)) {
        EXPECT_NEAR(v[k], expected, 1e-12 * (1.0 + std::fabs(expected))) << pathName(path) << " " << fractions[k];
      } else if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(v[k])) << pathName(path) << " " << fractions[k];
      } else {
        EXPECT_EQ(v[k], expected) << pathName(path) << " " << fractions[k];
      }
    }
    EXPECT_EQ(v[0], cell->voltage_V(cell->restState(0.0))) << pathName(path);
    EXPECT_NEAR(v.back(), 4.191350, 5e-7) << pathName(path);  // full cell: the reference value
  }
}

TEST(ElectrochemKernel, BatchOfMismatchedArraysIsRefused) {
  const auto cell = uvm::makeElectrochemCell();
  uvm::CellStateBatch batch = cell->restStates(Eigen::ArrayXd::Ones(5), Eigen::ArrayXd::Ones(5), Eigen::ArrayXd::Ones(5));
  batch[3].resize(4);
  EXPECT_THROW(cell->stepBatch(batch, Eigen::ArrayXd::Ones(5), 1.0), std::invalid_argument);
  EXPECT_THROW(cell->voltages_V(batch), std::invalid_argument);
}

namespace {

/// 37 cells at 6 to 14 W (power scale 0.75 to 1.75 of 8 W) from charge fractions 0.15 to 1: some reach the
/// 3.2 V cutoff inside the 600 steps of 1 s and a last one of 0.25 s, fixed seed.
struct DischargeCase {
  static constexpr int kCells = 37;
  std::vector<uvm::PowerStep> steps;
  Eigen::ArrayXd charge{kCells}, scale{kCells}, ones{Eigen::ArrayXd::Ones(kCells)};
  double cutoff_V = 3.2;
  DischargeCase() {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> fraction(0.15, 1.0), power_scale(0.75, 1.75);
    for (int k = 0; k < kCells; ++k) {
      charge[k] = fraction(rng);
      scale[k] = power_scale(rng);
    }
    for (int m = 0; m < 600; ++m) steps.push_back({1.0, m < 300 ? 8.0 : 6.0});
    steps.push_back({0.25, 8.0});
  }
};

}  // namespace

// The blocked discharge kernel of every SIMD path against CellModel::step one cell at a time with
// current (P scale) / v while v >= cutoff after every step: flags equal, voltages within 1e-12 V.
TEST(ElectrochemKernel, DischargeAtPowerEqualsTheScalarStep) {
  const DischargeCase d;
  uvm::ElectrochemCellParams aging;
  aging.aging = true;
  for (const uvm::ElectrochemCellParams& params : {uvm::ElectrochemCellParams{}, aging}) {
    const auto cell = uvm::makeElectrochemCell(params);
    const uvm::detail::ElectrochemConstants constants = uvm::detail::electrochemConstants(params);
    std::vector<double> v_single(d.kCells);
    std::vector<bool> drawing_single(d.kCells);
    std::vector<uvm::CellState> single;
    int stopped = 0;
    for (int k = 0; k < d.kCells; ++k) {
      single.push_back(cell->restState(d.charge[k]));
      v_single[k] = cell->voltage_V(single[k]);
      drawing_single[k] = v_single[k] >= d.cutoff_V;
      for (const uvm::PowerStep& step : d.steps) {
        const double current = drawing_single[k] ? (step.power_W * d.scale[k]) / v_single[k] : 0.0;
        cell->step(single[k], current, step.dt_s);
        v_single[k] = cell->voltage_V(single[k]);
        drawing_single[k] = drawing_single[k] && v_single[k] >= d.cutoff_V;
      }
      stopped += drawing_single[k] ? 0 : 1;
    }
    ASSERT_GT(stopped, 0);  // the case covers cells that reach the cutoff ...
    ASSERT_LT(stopped, d.kCells);  // ... and cells that do not
    for (SimdPath path : supportedPaths()) {
      uvm::CellStateBatch batch = cell->restStates(d.charge, d.ones, d.ones);
      Eigen::ArrayXd v = cell->voltages_V(batch);
      uvm::CellMask drawing = v >= d.cutoff_V;
      std::vector<double> dt, power;
      for (const uvm::PowerStep& step : d.steps) {
        dt.push_back(step.dt_s);
        power.push_back(step.power_W);
      }
      uvm::detail::electrochemDischargeBatch(constants, pointers<double*>(batch).data(), d.kCells, dt.data(),
                                             power.data(), dt.size(), d.scale.data(), d.cutoff_V, v.data(),
                                             drawing.data(), path);
      for (int k = 0; k < d.kCells; ++k) {
        const std::string what = std::string(pathName(path)) + (params.aging ? " ageing" : "") + " cell " +
                                 std::to_string(k);
        EXPECT_EQ(drawing[k], drawing_single[k]) << what;
        EXPECT_NEAR(v[k], v_single[k], 1e-12) << what;
        for (std::size_t j = 0; j < batch.size(); ++j) {
          EXPECT_NEAR(batch[j][k], single[k][j], 1e-9 * (1.0 + std::fabs(single[k][j])))
              << what << " " << cell->stateNames()[j];
        }
      }
    }
  }
}

// CellModel::dischargeBatchAtPower of the electrochemistry cell (blocked kernel) against the base implementation
// (stepBatchWithVoltages step by step): the same operations per lane, so the same flags and numbers up to the
// compiler's choice of fused multiply-adds (1e-12 V, 1e-9 relative on the states, as above).
TEST(ElectrochemKernel, DischargeAtPowerEqualsStepByStepBatch) {
  const DischargeCase d;
  const auto cell = uvm::makeElectrochemCell();
  uvm::CellStateBatch blocked = cell->restStates(d.charge, d.ones, d.ones), stepped = blocked;
  Eigen::ArrayXd v_blocked = cell->voltages_V(blocked), v_stepped = v_blocked;
  uvm::CellMask drawing_blocked = v_blocked >= d.cutoff_V, drawing_stepped = drawing_blocked;
  cell->dischargeBatchAtPower(blocked, d.steps, d.scale, d.cutoff_V, v_blocked, drawing_blocked);
  cell->uvm::CellModel::dischargeBatchAtPower(stepped, d.steps, d.scale, d.cutoff_V, v_stepped, drawing_stepped);
  EXPECT_GT(drawing_blocked.count(), 0);
  EXPECT_LT(drawing_blocked.count(), d.kCells);
  for (int k = 0; k < d.kCells; ++k) {
    EXPECT_EQ(drawing_blocked[k], drawing_stepped[k]) << k;
    EXPECT_NEAR(v_blocked[k], v_stepped[k], 1e-12) << k;
    for (std::size_t j = 0; j < blocked.size(); ++j) {
      EXPECT_NEAR(blocked[j][k], stepped[j][k], 1e-9 * (1.0 + std::fabs(stepped[j][k]))) << k << " " << j;
    }
  }
}

TEST(ElectrochemKernel, DischargeOfMismatchedArraysIsRefused) {
  const DischargeCase d;
  for (const auto& cell : {uvm::makeElectrochemCell(), uvm::makeResistanceCell()}) {
    uvm::CellStateBatch batch = cell->restStates(d.charge, d.ones, d.ones);
    Eigen::ArrayXd v = cell->voltages_V(batch);
    uvm::CellMask drawing = uvm::CellMask::Constant(d.kCells, true);
    Eigen::ArrayXd short_scale = d.scale.head(d.kCells - 1);
    EXPECT_THROW(cell->dischargeBatchAtPower(batch, d.steps, short_scale, d.cutoff_V, v, drawing),
                 std::invalid_argument)
        << cell->kind();
    uvm::CellMask short_drawing = drawing.head(d.kCells - 1);
    EXPECT_THROW(cell->dischargeBatchAtPower(batch, d.steps, d.scale, d.cutoff_V, v, short_drawing),
                 std::invalid_argument)
        << cell->kind();
  }
}
