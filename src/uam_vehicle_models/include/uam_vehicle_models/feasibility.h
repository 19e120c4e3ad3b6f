/// @file feasibility.h
/// Monte Carlo feasibility of a flight for a battery pack (Taye & Wei; docs/battery.md "Feasibility"):
/// sampled initial charge, cell capacity, cell resistance and power-profile error; probability of
/// landing with v >= V_EOD all the way and SoC >= reserve; go / hold; SoC at landing; margin (longest
/// extra hover at the end of the profile that keeps the required probability).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include <uam_vehicle_models/battery_pack.h>

namespace uam_vehicle_models {

/// Number of entries of an estimated initial cell state: the first eight of the electrochemistry CellState,
/// q_nB, q_nS, q_pB, q_pS [C], V_o, V_sn, V_sp [V], t_b [K] (what CellStateEstimator estimates).
constexpr int kInitialCellStateSize = 8;

/// Initial cell-state distribution from an onboard estimate (battery_estimator.h CellStateEstimator::mean()
/// and covariance(), physical units): when given, each Monte Carlo sample starts from a state drawn from
/// N(mean, covariance) instead of the rest state at a drawn charge fraction. Empty: rest states.
struct InitialCellDistribution {
  std::vector<double> mean;        ///< kInitialCellStateSize entries, or none
  std::vector<double> covariance;  ///< kInitialCellStateSize^2 entries, row-major, symmetric positive semi-definite
  bool empty() const { return mean.empty(); }
};

/// Throws std::invalid_argument naming the problem (sizes, non-finite or non-physical mean, a covariance that
/// is not symmetric or has a negative eigenvalue beyond rounding).
void validateInitialCellDistribution(const InitialCellDistribution& initial);

/// The uncertain quantities of every sample (one entry per sample).
struct FeasibilitySamples {
  Eigen::ArrayXd initial_charge;    ///< initial charge fraction [-], in [0, 1]
  Eigen::ArrayXd capacity_scale;    ///< q_Mobile (capacity) multiplier [-], >= 0.01
  Eigen::ArrayXd resistance_scale;  ///< R_o (resistance) multiplier [-], >= 0
  Eigen::ArrayXd power_scale;       ///< power-profile multiplier [-], >= 0
  /// With an InitialCellDistribution: the drawn initial cell states (kInitialCellStateSize rows, one column
  /// per sample; charges clipped to >= 0, t_b to >= 1 K), for the nominal cell: the charges are scaled by the
  /// sample's capacity_scale when the states are built, so its charge fractions stay as drawn. Empty otherwise.
  Eigen::ArrayXXd initial_state;
};

/// Draws params.monte_carlo_samples samples from normal distributions (mt19937_64 seeded with @p seed;
/// per sample in the order charge, capacity, resistance, power), truncated to the ranges above; with a
/// non-empty @p initial, then the initial states mean + L z (L the covariance's Cholesky factor, or its
/// eigen-decomposition's square root when it is only semi-definite; z standard normal, 8 per sample); the
/// drawn charge fractions then only set the rest of the state (the ageing entries), not the charges.
/// @throws std::invalid_argument for bad @p params or @p initial.
FeasibilitySamples drawFeasibilitySamples(const FeasibilityParams& params, std::uint64_t seed,
                                          const InitialCellDistribution& initial = {});

/// Initial cell states of all samples (the assessment's start): rest states at the drawn charge, capacity and
/// resistance scales, with their first entries replaced by the drawn initial states when there are any
/// (charges times the capacity scale). @throws std::invalid_argument for initial states on a cell that is not
/// the electrochemistry model.
CellStateBatch initialCellStates(const CellModel& cell, const FeasibilitySamples& samples);
/// The same for sample @p k alone.
CellState initialCellState(const CellModel& cell, const FeasibilitySamples& samples, int k);

/// Options of a feasibility assessment.
struct FeasibilityOptions {
  double dt_s = 1.0;          ///< Euler step (0, 1] s
  double max_margin_s = 3600.0;  ///< the margin search stops here [s]
  /// Power of the extra hover for the margin (profile side, before the drivetrain) [W]; NaN: the
  /// profile's last value.
  double hover_power_W = std::numeric_limits<double>::quiet_NaN();
  bool compute_margin = true;  ///< false: margin_s is NaN (saves the hover simulation)
  /// Start of every sample from an onboard estimate; empty: rest states at the drawn charge fractions.
  InitialCellDistribution initial_cell;
};

/// Outcome of a feasibility assessment.
struct FeasibilityResult {
  double p_success = 0.0;   ///< share of samples with v >= V_EOD all the way and SoC >= reserve at the end
  bool go = false;          ///< p_success >= required_probability
  double soc_mean = 0.0;    ///< mean SoC at the end of the profile (0 for a sample that reached EOD)
  double soc_p05 = 0.0;     ///< 5th percentile of that SoC (nearest rank)
  double margin_s = 0.0;    ///< longest extra hover keeping p_success >= required (0 on hold), <= max_margin_s
  int samples = 0;
};

/// Vectorized assessment: all samples advance together (one Eigen array per cell state).
/// @p power_profile: pack power profile (LoadKind::Power, rotor / propeller side) [W], from time 0 to its end.
/// @throws std::invalid_argument for a bad profile, options or parameters.
FeasibilityResult assessFeasibility(const BatteryPack& pack, const LoadProfile& power_profile,
                                    const FeasibilityParams& params, std::uint64_t seed,
                                    const FeasibilityOptions& options = {});

/// The same assessment, one sample at a time through simulateCell() (reference for the vectorized one).
FeasibilityResult assessFeasibilityPerSample(const BatteryPack& pack, const LoadProfile& power_profile,
                                             const FeasibilityParams& params, std::uint64_t seed,
                                             const FeasibilityOptions& options = {});

}  // namespace uam_vehicle_models
