// Unscented Kalman filter on the electrochemistry cell (docs/battery_estimation.md).
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's tridiagonalization of the 8 x 8 eigen solver
// (instantiated in this file).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <uam_vehicle_models/battery_estimator.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "model_util.h"

namespace uam_vehicle_models {

using detail::require;
using detail::requireNonNegative;

namespace {

constexpr int kN = kEstimatedCellStates;
enum Index { qnB, qnS, qpB, qpS, Vo, Vsn, Vsp, tb };
constexpr int kFullStates = 11;            // electrochemistry CellState size (ageing states included)
constexpr double kVoltageScale_V = 0.1;    // overpotentials in units of 0.1 V
constexpr double kSurfaceMargin = 1e-9;    // surface mole fractions stay in [margin, 1 - margin] (log terms)
constexpr double kMinTemperature_K = 1.0;  // t_b > 0
constexpr double kMaxOverpotential_V = 10.0;
constexpr double kRelativeEigenFloor = 1e-12;  // eigenvalue floor relative to the largest eigenvalue
constexpr double kAbsoluteEigenFloor = 1e-30;  // scaled units

const char* const kStateNames[kN] = {"q_nB_C", "q_nS_C", "q_pB_C", "q_pS_C", "V_o_V", "V_sn_V", "V_sp_V", "t_b_K"};

/// Scaled-unscented-transform weights for dimension L.
struct Weights {
  double mean0, cov0, other, gamma;
  Weights(int dimension, double alpha, double beta, double kappa) {
    const double lambda = alpha * alpha * (dimension + kappa) - dimension;
    mean0 = lambda / (dimension + lambda);
    cov0 = mean0 + 1.0 - alpha * alpha + beta;
    other = 0.5 / (dimension + lambda);
    gamma = std::sqrt(dimension + lambda);
  }
};

void requireFiniteArgument(const char* name, double value) {
  if (!std::isfinite(value)) throw std::invalid_argument(std::string(name) + " must be finite (got " + detail::formatValue(value) + ")");
}

}  // namespace

void validateCellEstimatorParams(const CellEstimatorParams& p) {
  for (int k = 0; k < kN; ++k) {
    requireNonNegative(std::string("estimator_process_noise_std[") + kStateNames[k] + "]", p.process_noise_std[k]);
  }
  detail::requirePositive("estimator_voltage_noise_std_V", p.voltage_noise_std_V);
  requireNonNegative("estimator_current_noise_std_A", p.current_noise_std_A);
  detail::requirePositive("estimator_temperature_noise_std_K", p.temperature_noise_std_K);
  requireNonNegative("estimator_initial_charge_std_C", p.initial_charge_std_C);
  requireNonNegative("estimator_initial_overpotential_std_V", p.initial_overpotential_std_V);
  requireNonNegative("estimator_initial_temperature_std_K", p.initial_temperature_std_K);
  require(std::isfinite(p.alpha) && p.alpha > 0.0 && p.alpha <= 1.0, "estimator_alpha", "in (0, 1]", p.alpha);
  requireNonNegative("estimator_beta", p.beta);
  requireNonNegative("estimator_kappa", p.kappa);
}

CellStateEstimator::CellStateEstimator(const ElectrochemCellParams& cell, const CellEstimatorParams& params)
    : params_(params), cell_params_(cell) {
  validateCellEstimatorParams(params_);
  cell_ = makeElectrochemCell(cell_params_);
  const double q_max = cell_params_.q_Mobile_C / (cell_params_.x_nMax - cell_params_.x_nMin);
  const double q_surface_max = q_max * cell_params_.VolS_fraction;
  const double q_bulk_max = q_max - q_surface_max;
  scale_ << q_bulk_max, q_surface_max, q_bulk_max, q_surface_max, kVoltageScale_V, kVoltageScale_V, kVoltageScale_V, 1.0;
  const double v_bound = kMaxOverpotential_V / kVoltageScale_V;
  lower_ << 0.0, kSurfaceMargin, 0.0, kSurfaceMargin, -v_bound, -v_bound, -v_bound, kMinTemperature_K;
  upper_ << 1.0, 1.0 - kSurfaceMargin, 1.0, 1.0 - kSurfaceMargin, v_bound, v_bound, v_bound,
      std::numeric_limits<double>::infinity();
  initialize(1.0, 0.0);
}

void CellStateEstimator::initialize(double soc_guess, double soc_std) {
  require(std::isfinite(soc_guess) && soc_guess >= 0.0 && soc_guess <= 1.0, "soc_guess", "in [0, 1]", soc_guess);
  require(std::isfinite(soc_std) && soc_std >= 0.0 && soc_std <= 1.0, "soc_std", "in [0, 1]", soc_std);
  const CellState rest = cell_->restState(soc_guess);
  // Scaled charges are mole fractions, linear in the charge fraction c along the rest-state line.
  Vector along_charge = Vector::Zero();
  const double dx_n = cell_params_.x_nMax - cell_params_.x_nMin, dx_p = cell_params_.x_pMax - cell_params_.x_pMin;
  along_charge << dx_n, dx_n, -dx_p, -dx_p, 0, 0, 0, 0;
  Covariance p = soc_std * soc_std * along_charge * along_charge.transpose();
  for (int k = 0; k < kN; ++k) {
    const double std_k = k <= qpS ? params_.initial_charge_std_C : k <= Vsp ? params_.initial_overpotential_std_V
                                                                             : params_.initial_temperature_std_K;
    p(k, k) += std::pow(std_k / scale_[k], 2);
  }
  // back to physical units for the common entry point
  const Covariance physical = scale_.asDiagonal() * p * scale_.asDiagonal();
  initialize(rest, physical);
}

void CellStateEstimator::initialize(const CellState& mean, const Covariance& covariance) {
  if (mean.size() != static_cast<std::size_t>(kFullStates)) {
    throw std::invalid_argument("estimator initial state: " + std::to_string(kFullStates) + " variables needed (got " +
                                std::to_string(mean.size()) + ")");
  }
  for (double x : mean) requireFiniteArgument("estimator initial state", x);
  if (!covariance.allFinite()) throw std::invalid_argument("estimator initial covariance must be finite");
  if (!covariance.isApprox(covariance.transpose(), 1e-9)) {
    throw std::invalid_argument("estimator initial covariance must be symmetric");
  }
  health_ = EstimatorHealth{};
  state_ = mean;
  work_ = mean;
  z_ = readScaled(state_);
  if (clampScaled(z_)) ++health_.clamped_means;
  writeScaled(z_, state_);
  const Vector inv_scale = scale_.cwiseInverse();
  p_ = inv_scale.asDiagonal() * covariance * inv_scale.asDiagonal();
  robustFactor(p_);
}

CellStateEstimator::ScaledVector CellStateEstimator::readScaled(const CellState& state) const {
  ScaledVector z;
  for (int k = 0; k < kN; ++k) z[k] = state[k] / scale_[k];
  return z;
}

void CellStateEstimator::writeScaled(const ScaledVector& z, CellState& state) const {
  for (int k = 0; k < kN; ++k) state[k] = z[k] * scale_[k];
}

bool CellStateEstimator::clampScaled(ScaledVector& z) const {
  const ScaledVector clamped = z.cwiseMax(lower_).cwiseMin(upper_);
  const bool moved = (clamped.array() != z.array()).any();
  z = clamped;
  return moved;
}

CellStateEstimator::Covariance CellStateEstimator::robustFactor(ScaledCovariance& covariance) {
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
  Eigen::LLT<Covariance> llt(covariance);
  if (llt.info() == Eigen::Success && (llt.matrixL().toDenseMatrix().diagonal().array() > 0.0).all()) {
    return llt.matrixL();
  }
  ++health_.covariance_repairs;
  const double jitter0 = std::max(kRelativeEigenFloor * covariance.diagonal().cwiseAbs().maxCoeff(), kAbsoluteEigenFloor);
  for (double jitter = jitter0; jitter <= 1e4 * jitter0; jitter *= 100.0) {
    const Covariance jittered = covariance + jitter * Covariance::Identity();
    llt.compute(jittered);
    if (llt.info() == Eigen::Success) {
      covariance = jittered;
      return llt.matrixL();
    }
  }
  Eigen::SelfAdjointEigenSolver<Covariance> eigen(covariance);
  const double floor = std::max(kRelativeEigenFloor * eigen.eigenvalues().cwiseAbs().maxCoeff(), kAbsoluteEigenFloor);
  const Vector floored = eigen.eigenvalues().cwiseMax(floor);
  covariance = eigen.eigenvectors() * floored.asDiagonal() * eigen.eigenvectors().transpose();
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
  return eigen.eigenvectors() * floored.cwiseSqrt().asDiagonal();  // a square root (not triangular)
}

void CellStateEstimator::predict(double current_A, double dt_s) {
  requireFiniteArgument("current_A", current_A);
  validateTimeStep(dt_s);
  constexpr int kAugmented = kN + 1;  // the current noise
  const Weights w(kAugmented, params_.alpha, params_.beta, params_.kappa);
  const Covariance root = robustFactor(p_);
  const double current_spread = w.gamma * params_.current_noise_std_A;

  std::array<ScaledVector, 2 * kAugmented + 1> propagated;
  CellState ageing_from_mean;
  auto propagate = [&](ScaledVector z, double current) {
    if (clampScaled(z)) ++health_.clamped_sigma_points;
    work_ = state_;
    writeScaled(z, work_);
    cell_->step(work_, current, dt_s);
    ScaledVector out = readScaled(work_);
    if (clampScaled(out)) ++health_.clamped_sigma_points;
    return out;
  };
  propagated[0] = propagate(z_, current_A);
  ageing_from_mean = work_;
  for (int j = 0; j < kN; ++j) {
    propagated[1 + j] = propagate(z_ + w.gamma * root.col(j), current_A);
    propagated[1 + kAugmented + j] = propagate(z_ - w.gamma * root.col(j), current_A);
  }
  propagated[1 + kN] = propagate(z_, current_A + current_spread);
  propagated[1 + kAugmented + kN] = propagate(z_, current_A - current_spread);

  ScaledVector mean = w.mean0 * propagated[0];
  for (std::size_t k = 1; k < propagated.size(); ++k) mean += w.other * propagated[k];
  ScaledCovariance p = ScaledCovariance::Zero();
  {
    const ScaledVector d = propagated[0] - mean;
    p.noalias() += w.cov0 * d * d.transpose();
  }
  for (std::size_t k = 1; k < propagated.size(); ++k) {
    const ScaledVector d = propagated[k] - mean;
    p.noalias() += w.other * d * d.transpose();
  }
  for (int k = 0; k < kN; ++k) p(k, k) += std::pow(params_.process_noise_std[k] / scale_[k], 2) * dt_s;

  z_ = mean;
  if (clampScaled(z_)) ++health_.clamped_means;
  state_ = ageing_from_mean;  // ageing states follow the mean's current
  writeScaled(z_, state_);
  p_ = p;
  ++health_.predictions;
}

void CellStateEstimator::update(double voltage_V, double temperature_K) {
  require(std::isfinite(voltage_V) && voltage_V > 0.0, "voltage_V", "finite and > 0", voltage_V);
  const bool with_temperature = !std::isnan(temperature_K);
  if (with_temperature) {
    require(std::isfinite(temperature_K) && temperature_K > 0.0, "temperature_K", "NaN or finite and > 0", temperature_K);
  }
  using Measurement = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2, 1>;
  using MeasurementCov = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;
  using Gain = Eigen::Matrix<double, kN, Eigen::Dynamic, 0, kN, 2>;
  const int m = with_temperature ? 2 : 1;

  const Weights w(kN, params_.alpha, params_.beta, params_.kappa);
  const Covariance root = robustFactor(p_);
  std::array<ScaledVector, 2 * kN + 1> points;
  std::array<Measurement, 2 * kN + 1> predicted;
  points[0] = z_;
  for (int j = 0; j < kN; ++j) {
    points[1 + j] = z_ + w.gamma * root.col(j);
    points[1 + kN + j] = z_ - w.gamma * root.col(j);
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (k > 0 && clampScaled(points[k])) ++health_.clamped_sigma_points;
    work_ = state_;
    writeScaled(points[k], work_);
    predicted[k].resize(m);
    predicted[k][0] = cell_->voltage_V(work_);
    if (with_temperature) predicted[k][1] = work_[tb];
  }
  Measurement y_mean = w.mean0 * predicted[0];
  for (std::size_t k = 1; k < points.size(); ++k) y_mean += w.other * predicted[k];
  MeasurementCov s = MeasurementCov::Zero(m, m);
  Gain cross = Gain::Zero(kN, m);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double weight = k == 0 ? w.cov0 : w.other;
    const Measurement dy = predicted[k] - y_mean;
    s.noalias() += weight * dy * dy.transpose();
    cross.noalias() += weight * (points[k] - z_) * dy.transpose();
  }
  MeasurementCov r = MeasurementCov::Zero(m, m);
  r(0, 0) = params_.voltage_noise_std_V * params_.voltage_noise_std_V;
  if (with_temperature) r(1, 1) = params_.temperature_noise_std_K * params_.temperature_noise_std_K;
  s += r;

  Measurement y(m);
  y[0] = voltage_V;
  if (with_temperature) y[1] = temperature_K;
  const Gain gain = s.llt().solve(cross.transpose()).transpose();
  // Statistically linearized measurement matrix H = cross^T P^-1, then the Joseph form
  // (I - K H) P (I - K H)^T + K R K^T, positive semidefinite for any gain.
  const Gain p_inv_cross = p_.ldlt().solve(cross);
  const Covariance a = Covariance::Identity() - gain * p_inv_cross.transpose();
  p_ = a * p_ * a.transpose() + gain * r * gain.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
  z_ += gain * (y - y_mean);
  if (clampScaled(z_)) ++health_.clamped_means;
  writeScaled(z_, state_);
  ++health_.updates;
}

CellStateEstimator::Vector CellStateEstimator::mean() const { return z_.cwiseProduct(scale_); }

CellStateEstimator::Covariance CellStateEstimator::covariance() const {
  return scale_.asDiagonal() * p_ * scale_.asDiagonal();
}

InitialCellDistribution CellStateEstimator::distribution() const {
  InitialCellDistribution d;
  const Vector m = mean();
  const Covariance c = covariance();
  d.mean.assign(m.data(), m.data() + m.size());
  d.covariance.reserve(static_cast<std::size_t>(c.size()));
  for (int i = 0; i < c.rows(); ++i)
    for (int j = 0; j < c.cols(); ++j) d.covariance.push_back(0.5 * (c(i, j) + c(j, i)));
  return d;
}

double CellStateEstimator::voltage_V() const { return cell_->voltage_V(state_); }

SocEstimate CellStateEstimator::stateOfCharge() const {
  const Weights w(kN, params_.alpha, params_.beta, params_.kappa);
  Covariance root;
  Eigen::LLT<Covariance> llt(p_);
  if (llt.info() == Eigen::Success) {
    root = llt.matrixL();
  } else {
    Eigen::SelfAdjointEigenSolver<Covariance> eigen(p_);
    root = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  CellState s = state_;
  auto socAt = [&](ScaledVector z) {
    clampScaled(z);
    writeScaled(z, s);
    return cell_->stateOfCharge(s, cell_->voltage_V(s));
  };
  std::array<double, 2 * kN + 1> soc;
  soc[0] = socAt(z_);
  for (int j = 0; j < kN; ++j) {
    soc[1 + j] = socAt(z_ + w.gamma * root.col(j));
    soc[1 + kN + j] = socAt(z_ - w.gamma * root.col(j));
  }
  double mean = w.mean0 * soc[0];
  for (std::size_t k = 1; k < soc.size(); ++k) mean += w.other * soc[k];
  double variance = w.cov0 * (soc[0] - mean) * (soc[0] - mean);
  for (std::size_t k = 1; k < soc.size(); ++k) variance += w.other * (soc[k] - mean) * (soc[k] - mean);
  return {mean, std::sqrt(std::max(variance, 0.0))};
}

EstimationRunResult runEstimation(CellStateEstimator& filter, const CellModel& truth_cell, const CellState& initial,
                                  const LoadProfile& load, const SimulationOptions& sim,
                                  const EstimationRunOptions& options, const EstimationObserver& observer) {
  const MeasurementNoise& noise = options.noise;
  requireNonNegative("noise_voltage_std_V", noise.voltage_std_V);
  requireNonNegative("noise_current_std_A", noise.current_std_A);
  requireNonNegative("noise_temperature_std_K", noise.temperature_std_K);
  requireNonNegative("settle_s", options.settle_s);
  filter.initialize(options.initial_soc_guess, options.initial_soc_std);

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  EstimationRunResult result;
  double nees_sum = 0.0;
  bool started = false;
  double previous_t = 0.0;
  result.truth = simulateCell(truth_cell, initial, load, sim, [&](const SimulationPoint& point) {
    if (started) {
      const double dt = point.t_s - previous_t;
      const double measured_current = point.current_A + noise.current_std_A * unit_normal(rng);
      if (dt > 0.0) filter.predict(measured_current, dt);
    }
    started = true;
    previous_t = point.t_s;
    const double measured_voltage = point.voltage_V + noise.voltage_std_V * unit_normal(rng);
    double measured_temperature = std::numeric_limits<double>::quiet_NaN();
    if (noise.measure_temperature) {
      measured_temperature = truth_cell.temperature_K(*point.state) + noise.temperature_std_K * unit_normal(rng);
    }
    // a noise draw below 0 V (only with a noise std of volts) reads as the smallest positive voltage
    filter.update(std::max(measured_voltage, 1e-6), measured_temperature);
    const SocEstimate soc = filter.stateOfCharge();
    result.soc_true_end = point.soc;
    result.soc_est_end = soc.mean;
    result.soc_std_end = soc.std;
    if (point.t_s >= options.settle_s) {
      const double error = soc.mean - point.soc;
      result.max_abs_error_after_settle = std::max(result.max_abs_error_after_settle, std::fabs(error));
      if (soc.std > 0.0) {
        nees_sum += error * error / (soc.std * soc.std);
        ++result.nees_points;
      }
    }
    if (observer) observer(point, filter);
    return true;
  });
  result.nees_mean = result.nees_points > 0 ? nees_sum / result.nees_points : std::numeric_limits<double>::quiet_NaN();
  result.health = filter.health();
  return result;
}

}  // namespace uam_vehicle_models
