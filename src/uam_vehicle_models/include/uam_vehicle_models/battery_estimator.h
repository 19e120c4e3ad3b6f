/// @file battery_estimator.h
/// State estimation of one representative cell of a pack (identical cells): an unscented Kalman filter on the
/// lumped electrochemistry cell (cell_model.h, Daigle & Kulkarni 2013), driven by the measured current and
/// updated with the measured terminal voltage and temperature, as in Taye & Wei's battery-state estimation
/// ahead of the Monte Carlo end-of-flight prediction. docs/battery_estimation.md describes the filter.
///
/// For a pack of N_s x N_p cells with capacity scale s (battery_pack.h) the representative cell carries
/// I_pack / (N_p s) and shows V_pack / N_s; BatteryPack::cellCurrent_A() converts the current.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

#include <uam_vehicle_models/battery_pack.h>
#include <uam_vehicle_models/cell_model.h>
#include <uam_vehicle_models/feasibility.h>

namespace uam_vehicle_models {

/// Number of estimated states: q_nB, q_nS, q_pB, q_pS [C], V_o, V_sn, V_sp [V], t_b [K] (the first eight
/// entries of the electrochemistry CellState). The ageing states are carried along, not estimated.
constexpr int kEstimatedCellStates = 8;

/// Tuning of CellStateEstimator. Noise values are standard deviations; process noise is a random walk per
/// state, its variance growing with dt (std per sqrt(s)). Defaults: docs/battery_estimation.md "Tuning".
struct CellEstimatorParams {
  /// Process noise per estimated state [state unit / sqrt(s)], order q_nB, q_nS, q_pB, q_pS [C],
  /// V_o, V_sn, V_sp [V], t_b [K].
  std::array<double, kEstimatedCellStates> process_noise_std = {1e-4, 1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-6, 1e-4};
  double voltage_noise_std_V = 0.01;      ///< terminal-voltage measurement noise [V]
  double current_noise_std_A = 0.05;      ///< current measurement noise [A]; enters through the process input
  double temperature_noise_std_K = 0.1;   ///< temperature measurement noise [K]
  double initial_charge_std_C = 0.1;      ///< independent initial std of each charge, besides the SoC std [C]
  double initial_overpotential_std_V = 0.005;  ///< initial std of V_o, V_sn, V_sp [V]
  double initial_temperature_std_K = 0.5;      ///< initial std of t_b [K]
  double alpha = 1.0;                     ///< sigma-point spread, (0, 1] [-]
  double beta = 2.0;                      ///< prior-distribution term (2: Gaussian), >= 0 [-]
  double kappa = 0.0;                     ///< secondary spread, >= 0 [-]
};

/// Throws std::invalid_argument naming the first bad field ("estimator_<field>").
void validateCellEstimatorParams(const CellEstimatorParams& params);

/// SoC (the cell's end-of-discharge event state, CellModel::stateOfCharge) of the estimate: mean and standard
/// deviation of the sigma points of the state distribution mapped through stateOfCharge(x, voltage_V(x)).
struct SocEstimate {
  double mean = 0.0;
  double std = 0.0;
};

/// Counters of the robustness measures since the last initialize() (docs/battery_estimation.md "Robustness").
struct EstimatorHealth {
  std::uint64_t predictions = 0;            ///< predict() calls
  std::uint64_t updates = 0;                ///< update() calls
  std::uint64_t clamped_sigma_points = 0;   ///< sigma points moved back into the physical range
  std::uint64_t clamped_means = 0;          ///< state means moved back into the physical range
  std::uint64_t covariance_repairs = 0;     ///< covariances that needed jitter or an eigenvalue floor
};

/// Unscented Kalman filter over one electrochemistry cell. States are scaled for conditioning: charges as
/// mole fractions (q over its maximum), overpotentials in units of 0.1 V, temperature in K; mean() and
/// covariance() are in physical units. Process model: CellModel::step at the measured current (the
/// reference convention of simulateCell), the current noise as an augmented sigma-point dimension.
/// Measurement model: voltage_V(x) and t_b. Update in Joseph form with the statistically linearized
/// measurement matrix; covariances symmetrized and kept positive definite.
class CellStateEstimator {
 public:
  using Vector = Eigen::Matrix<double, kEstimatedCellStates, 1>;
  using Covariance = Eigen::Matrix<double, kEstimatedCellStates, kEstimatedCellStates>;

  /// @throws std::invalid_argument for bad @p cell (validateElectrochemCellParams) or @p params.
  explicit CellStateEstimator(const ElectrochemCellParams& cell = {}, const CellEstimatorParams& params = {});

  /// Starts from the rest state at charge fraction @p soc_guess in [0, 1] with SoC std @p soc_std >= 0 on the
  /// charges (fully correlated along the rest-state line), plus the independent initial stds of the params.
  /// @throws std::invalid_argument naming the argument when out of range.
  void initialize(double soc_guess, double soc_std);
  /// Starts from a full CellState @p mean and the covariance of its first eight entries [physical units].
  /// @throws std::invalid_argument for a wrong size, non-finite entries or a non-symmetric covariance.
  void initialize(const CellState& mean, const Covariance& covariance);

  /// Propagates over @p dt_s in (0, 1] s at the measured current @p current_A [A] (> 0 discharging).
  /// @throws std::invalid_argument for a non-finite current or a bad dt.
  void predict(double current_A, double dt_s);
  /// Corrects with the measured terminal voltage [V] and, when finite, the measured temperature [K]
  /// (NaN: voltage only). @throws std::invalid_argument for a non-finite or non-positive voltage, or a
  /// temperature that is neither NaN nor positive and finite.
  void update(double voltage_V, double temperature_K = std::numeric_limits<double>::quiet_NaN());

  /// Mean as a full CellState (ageing states included).
  const CellState& state() const { return state_; }
  /// Mean of the estimated states [physical units].
  Vector mean() const;
  /// Covariance of the estimated states [physical units].
  Covariance covariance() const;
  /// Mean and (symmetrized) covariance as the feasibility Monte Carlo's start-state distribution.
  InitialCellDistribution distribution() const;
  /// SoC mean and std from the sigma points of the current distribution (2n + 1 = 17 points).
  SocEstimate stateOfCharge() const;
  /// Terminal voltage of the mean [V].
  double voltage_V() const;
  const EstimatorHealth& health() const { return health_; }
  const CellEstimatorParams& params() const { return params_; }
  const CellModel& cell() const { return *cell_; }

 private:
  using ScaledVector = Vector;
  using ScaledCovariance = Covariance;

  /// Lower Cholesky factor of @p covariance (symmetrized in place), repaired by jitter or an eigenvalue floor.
  Covariance robustFactor(ScaledCovariance& covariance);
  /// Moves a scaled state into the physical range; true if it moved.
  bool clampScaled(ScaledVector& z) const;
  void writeScaled(const ScaledVector& z, CellState& state) const;
  ScaledVector readScaled(const CellState& state) const;

  CellEstimatorParams params_;
  ElectrochemCellParams cell_params_;
  std::unique_ptr<CellModel> cell_;
  ScaledVector scale_;                 // physical = scale * scaled
  ScaledVector lower_, upper_;         // physical range, scaled
  CellState state_;                    // mean, full state
  ScaledVector z_;                     // mean, scaled
  ScaledCovariance p_;                 // covariance, scaled
  EstimatorHealth health_;
  CellState work_;                     // scratch state of one sigma point
};

/// Measurement noise of an estimation run (seeded normal noise, std; 0 = exact).
struct MeasurementNoise {
  double voltage_std_V = 0.01;
  double current_std_A = 0.05;
  double temperature_std_K = 0.1;
  bool measure_temperature = true;  ///< false: the filter gets no temperature
};

/// Setup of runEstimation().
struct EstimationRunOptions {
  double initial_soc_guess = 0.8;  ///< filter start (charge fraction)
  double initial_soc_std = 0.2;    ///< filter start SoC std
  double settle_s = 300.0;         ///< errors and NEES count from this time on [s]
  std::uint64_t seed = 1;          ///< measurement-noise seed
  MeasurementNoise noise;
};

/// Outcome of runEstimation().
struct EstimationRunResult {
  SimulationResult truth;            ///< the true cell's simulation
  double soc_true_end = 0.0;
  double soc_est_end = 0.0;
  double soc_std_end = 0.0;
  double max_abs_error_after_settle = 0.0;  ///< max |SoC estimate - truth| at t >= settle_s
  double nees_mean = 0.0;          ///< mean of (estimate - truth)^2 / std^2 at t >= settle_s (std > 0); NaN if none
  std::size_t nees_points = 0;     ///< points in nees_mean
  EstimatorHealth health;          ///< the filter's counters over this run
};

/// Called after every filter step with the true point and the filter (after its update).
using EstimationObserver = std::function<void(const SimulationPoint& truth, const CellStateEstimator& filter)>;

/// Simulates @p truth_cell from @p initial under @p load with simulateCell (@p sim), measures its current, voltage
/// and temperature after every step with seeded normal noise, and runs @p filter (re-initialized from the
/// guess of @p options) on those measurements: predict at the measured current over the step, update with
/// the measured voltage (and temperature). @throws std::invalid_argument for bad options.
EstimationRunResult runEstimation(CellStateEstimator& filter, const CellModel& truth_cell, const CellState& initial,
                                  const LoadProfile& load,
                                  const SimulationOptions& sim, const EstimationRunOptions& options,
                                  const EstimationObserver& observer = {});

}  // namespace uam_vehicle_models
