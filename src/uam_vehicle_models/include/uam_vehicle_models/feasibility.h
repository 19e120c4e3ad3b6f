/// @file feasibility.h
/// Monte Carlo feasibility of a flight for a battery pack (Taye & Wei; docs/battery.md "Feasibility"):
/// sampled initial charge, cell capacity, cell resistance and power-profile error; probability of
/// landing with v >= V_EOD all the way and SoC >= reserve; go / hold; SoC at landing; margin (longest
/// extra hover at the end of the profile that keeps the required probability).
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include <uam_vehicle_models/battery_pack.h>

namespace uam_vehicle_models {

/// The uncertain quantities of every sample (one entry per sample).
struct FeasibilitySamples {
  Eigen::ArrayXd initial_charge;    ///< initial charge fraction [-], in [0, 1]
  Eigen::ArrayXd capacity_scale;    ///< q_Mobile (capacity) multiplier [-], >= 0.01
  Eigen::ArrayXd resistance_scale;  ///< R_o (resistance) multiplier [-], >= 0
  Eigen::ArrayXd power_scale;       ///< power-profile multiplier [-], >= 0
};

/// Draws params.monte_carlo_samples samples from normal distributions (mt19937_64 seeded with @p seed;
/// per sample in the order charge, capacity, resistance, power), truncated to the ranges above.
FeasibilitySamples drawFeasibilitySamples(const FeasibilityParams& params, std::uint64_t seed);

/// Options of a feasibility assessment.
struct FeasibilityOptions {
  double dt_s = 1.0;          ///< Euler step (0, 1] s
  double max_margin_s = 3600.0;  ///< the margin search stops here [s]
  /// Power of the extra hover for the margin (profile side, before the drivetrain) [W]; NaN: the
  /// profile's last value.
  double hover_power_W = std::numeric_limits<double>::quiet_NaN();
  bool compute_margin = true;  ///< false: margin_s is NaN (saves the hover simulation)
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
