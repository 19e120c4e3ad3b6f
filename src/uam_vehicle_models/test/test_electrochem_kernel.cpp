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
