// Monte Carlo feasibility (docs/battery.md "Feasibility", after Taye & Wei): vectorized over the samples,
// with a one-sample-at-a-time reference through simulateCell().
#include <uam_vehicle_models/feasibility.h>
#include <uam_vehicle_models/battery_estimator.h>

#include <algorithm>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "model_util.h"

namespace uam_vehicle_models {

using Eigen::ArrayXd;
using Mask = CellMask;
static_assert(kInitialCellStateSize == kEstimatedCellStates, "the Monte Carlo starts from what the filter estimates");

void validateInitialCellDistribution(const InitialCellDistribution& initial) {
  constexpr int n = kInitialCellStateSize;
  if (initial.empty()) {
    if (!initial.covariance.empty()) throw std::invalid_argument("initial cell state: a covariance without a mean");
    return;
  }
  if (initial.mean.size() != n || initial.covariance.size() != n * n)
    throw std::invalid_argument("initial cell state: the mean needs " + std::to_string(n) + " entries and the covariance " +
                                std::to_string(n * n) + " (got " + std::to_string(initial.mean.size()) + " and " +
                                std::to_string(initial.covariance.size()) + ")");
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(initial.mean[i])) throw std::invalid_argument("initial cell state: mean entry " + std::to_string(i) + " is not finite");
  for (int i = 0; i < 4; ++i)
    if (initial.mean[i] < 0.0) throw std::invalid_argument("initial cell state: a negative charge (entry " + std::to_string(i) + ")");
  if (!(initial.mean[7] > 0.0)) throw std::invalid_argument("initial cell state: the temperature (entry 7) must be > 0 K");
  const Eigen::Map<const Eigen::Matrix<double, n, n, Eigen::RowMajor>> c(initial.covariance.data());
  if (!c.allFinite()) throw std::invalid_argument("initial cell state: the covariance is not finite");
  const double scale = std::max(1e-300, c.diagonal().cwiseAbs().maxCoeff());
  if (!((c - c.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale))
    throw std::invalid_argument("initial cell state: the covariance is not symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, n, n>> eig(c);
  if (eig.eigenvalues().minCoeff() < -1e-9 * scale)
    throw std::invalid_argument("initial cell state: the covariance has a negative eigenvalue");
}

FeasibilitySamples drawFeasibilitySamples(const FeasibilityParams& params, std::uint64_t seed,
                                          const InitialCellDistribution& initial) {
  validateFeasibilityParams(params);
  validateInitialCellDistribution(initial);
  const int n = params.monte_carlo_samples;
  FeasibilitySamples s{ArrayXd(n), ArrayXd(n), ArrayXd(n), ArrayXd(n), Eigen::ArrayXXd()};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    s.initial_charge[k] = std::clamp(params.initial_charge_mean + params.initial_charge_std * unit(rng), 0.0, 1.0);
    s.capacity_scale[k] = std::max(0.01, 1.0 + params.capacity_std_fraction * unit(rng));
    s.resistance_scale[k] = std::max(0.0, 1.0 + params.resistance_std_fraction * unit(rng));
    s.power_scale[k] = std::max(0.0, 1.0 + params.power_error_std * unit(rng));
  }
  if (initial.empty()) return s;
  constexpr int m = kInitialCellStateSize;
  using Matrix = Eigen::Matrix<double, m, m>;
  using Vector = Eigen::Matrix<double, m, 1>;
  const Matrix c = Eigen::Map<const Eigen::Matrix<double, m, m, Eigen::RowMajor>>(initial.covariance.data());
  const Vector mean = Eigen::Map<const Vector>(initial.mean.data());
  Matrix root;
  const Eigen::LLT<Matrix> llt(c);
  if (llt.info() == Eigen::Success) {
    root = llt.matrixL();
  } else {  // semi-definite (e.g. a state the estimate pins exactly): V sqrt(max(lambda, 0))
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(c);
    root = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  s.initial_state.resize(m, n);
  for (int k = 0; k < n; ++k) {
    Vector z;
    for (int i = 0; i < m; ++i) z[i] = unit(rng);
    Vector x = mean + root * z;
    for (int i = 0; i < 4; ++i) x[i] = std::max(0.0, x[i]);
    x[7] = std::max(1.0, x[7]);
    s.initial_state.col(k) = x.array();
  }
  return s;
}

CellState initialCellState(const CellModel& cell, const FeasibilitySamples& samples, int k) {
  CellState state = cell.restState(samples.initial_charge[k], samples.capacity_scale[k], samples.resistance_scale[k]);
  if (samples.initial_state.size() == 0) return state;
  if (cell.kind() != "electrochem")
    throw std::invalid_argument("initial cell states need the electrochemistry cell (this pack's is " + cell.kind() + ")");
  for (int i = 0; i < kInitialCellStateSize; ++i)
    state[i] = samples.initial_state(i, k) * (i < 4 ? samples.capacity_scale[k] : 1.0);
  return state;
}

CellStateBatch initialCellStates(const CellModel& cell, const FeasibilitySamples& samples) {
  CellStateBatch states = cell.restStates(samples.initial_charge, samples.capacity_scale, samples.resistance_scale);
  if (samples.initial_state.size() == 0) return states;
  if (cell.kind() != "electrochem")
    throw std::invalid_argument("initial cell states need the electrochemistry cell (this pack's is " + cell.kind() + ")");
  for (int i = 0; i < kInitialCellStateSize; ++i)
    states[i] = samples.initial_state.row(i).transpose() * (i < 4 ? samples.capacity_scale : ArrayXd::Ones(samples.capacity_scale.size()));
  return states;
}

namespace {

/// What both assessments need, checked once.
struct Setup {
  FeasibilitySamples samples;
  LoadProfile cell_power;      // cell power profile [W]
  double hover_cell_power_W;   // cell power of the margin hover [W]
  double end_s;
  double v_eod;
};

Setup prepare(const BatteryPack& pack, const LoadProfile& power_profile, const FeasibilityParams& params,
              std::uint64_t seed, const FeasibilityOptions& options) {
  validateLoadProfile(power_profile);
  if (power_profile.kind != LoadKind::Power) throw std::invalid_argument("feasibility: the profile must be a power profile");
  validateTimeStep(options.dt_s);
  detail::requireNonNegative("max_margin_s", options.max_margin_s);
  const double hover_W = std::isnan(options.hover_power_W) ? power_profile.value.back() : options.hover_power_W;
  detail::requireFinite("hover_power_W", hover_W);
  return {drawFeasibilitySamples(params, seed, options.initial_cell), pack.cellLoad(power_profile), pack.cellPower_W(hover_W),
          power_profile.end_s(), pack.cell().endOfDischargeVoltage_V()};
}

double nextTime(double t, double h, double end) { return t + h >= end - 1e-9 * h ? end : t + h; }

/// Summary of the per-sample outcomes. survive_s: longest extra hover each sample survives (-1: fails the profile).
FeasibilityResult summarize(const Mask& success, const ArrayXd& soc_end, std::vector<double> survive_s,
                            const FeasibilityParams& params, const FeasibilityOptions& options) {
  FeasibilityResult r;
  r.samples = static_cast<int>(success.size());
  r.p_success = success.count() / static_cast<double>(r.samples);
  r.go = r.p_success >= params.required_probability;
  r.soc_mean = soc_end.mean();
  std::vector<double> sorted(soc_end.data(), soc_end.data() + soc_end.size());
  std::sort(sorted.begin(), sorted.end());
  const auto rank = [&](double p) {  // nearest rank: the ceil(p n)-th smallest (1-based)
    return std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(p * r.samples - 1e-9)), 1, r.samples) - 1;
  };
  r.soc_p05 = sorted[rank(0.05)];
  if (!options.compute_margin) {
    r.margin_s = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  // Largest d with #{survive >= d} >= required n: the ceil(required n)-th largest.
  std::sort(survive_s.begin(), survive_s.end(), std::greater<double>());
  const double d = survive_s[rank(params.required_probability)];
  r.margin_s = r.go ? std::clamp(d, 0.0, options.max_margin_s) : 0.0;
  return r;
}

}  // namespace

FeasibilityResult assessFeasibility(const BatteryPack& pack, const LoadProfile& power_profile,
                                    const FeasibilityParams& params, std::uint64_t seed,
                                    const FeasibilityOptions& options) {
  const Setup setup = prepare(pack, power_profile, params, seed, options);
  const CellModel& cell = pack.cell();
  const FeasibilitySamples& samples = setup.samples;
  CellStateBatch states = initialCellStates(cell, samples);
  ArrayXd v = cell.voltages_V(states);
  Mask alive = v >= setup.v_eod;  // v >= V_EOD all the way so far
  std::vector<PowerStep> schedule;
  for (double t = 0.0; t < setup.end_s;) {
    const double h = stepLength_s(t, options.dt_s, setup.end_s);
    schedule.push_back({h, setup.cell_power.at(t + 0.5 * h)});
    t = nextTime(t, h, setup.end_s);
  }
  cell.dischargeBatchAtPower(states, schedule, samples.power_scale, setup.v_eod, v, alive);
  ArrayXd current(v.size());
  const ArrayXd soc_end = alive.select(cell.statesOfCharge(states, v), 0.0);
  Mask ok = alive && (soc_end >= params.reserve_soc);
  const Mask success = ok;

  ArrayXd survive = success.select(ArrayXd::Zero(v.size()), -1.0);
  if (options.compute_margin) {
    for (double t = 0.0; t < options.max_margin_s && ok.any();) {
      const double h = stepLength_s(t, options.dt_s, options.max_margin_s);
      current = (setup.hover_cell_power_W * samples.power_scale) / v;
      current = ok.select(current, 0.0);
      cell.stepBatchWithVoltages(states, current, h, v);
      t = nextTime(t, h, options.max_margin_s);
      ok = ok && (v >= setup.v_eod) && (cell.statesOfCharge(states, v) >= params.reserve_soc);
      survive = ok.select(t, survive);
    }
  }
  return summarize(success, soc_end, std::vector<double>(survive.data(), survive.data() + survive.size()), params,
                   options);
}

FeasibilityResult assessFeasibilityPerSample(const BatteryPack& pack, const LoadProfile& power_profile,
                                             const FeasibilityParams& params, std::uint64_t seed,
                                             const FeasibilityOptions& options) {
  const Setup setup = prepare(pack, power_profile, params, seed, options);
  const CellModel& cell = pack.cell();
  const FeasibilitySamples& samples = setup.samples;
  const int n = params.monte_carlo_samples;
  Mask success(n);
  ArrayXd soc_end(n);
  std::vector<double> survive(n, -1.0);
  for (int k = 0; k < n; ++k) {
    const CellState initial = initialCellState(cell, samples, k);
    SimulationOptions flight;
    flight.dt_s = options.dt_s;
    flight.end_time_s = setup.end_s;
    const SimulationResult r = simulateCell(cell, initial, setup.cell_power.scaled(samples.power_scale[k]), flight);
    soc_end[k] = r.below_eod ? 0.0 : r.soc_end;
    success[k] = !r.below_eod && soc_end[k] >= params.reserve_soc;
    if (!success[k] || !options.compute_margin) continue;
    survive[k] = 0.0;
    SimulationOptions hover = flight;
    hover.end_time_s = options.max_margin_s;
    const auto track = [&](const SimulationPoint& point) {
      if (point.t_s == 0.0) return true;
      if (!(point.voltage_V >= setup.v_eod && point.soc >= params.reserve_soc)) return false;
      survive[k] = point.t_s;
      return true;
    };
    simulateCell(cell, r.final_state,
                 LoadProfile::constant(LoadKind::Power, setup.hover_cell_power_W * samples.power_scale[k]), hover,
                 track, r.v_end_V);
  }
  return summarize(success, soc_end, survive, params, options);
}

}  // namespace uam_vehicle_models
