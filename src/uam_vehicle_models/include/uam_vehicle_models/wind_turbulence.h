/**
 * @file wind_turbulence.h
 * @brief Seeded turbulence on top of any WindField (docs/wind.md "Turbulence"): a constant bias plus a
 *        first-order Gauss-Markov (Ornstein-Uhlenbeck) process per component, sampled at increasing times
 *        with the exact discretization.
 *
 * ROS-free. Between samples dt apart each gust component follows
 * g(t + dt) = phi g(t) + sigma sqrt(1 - phi^2) n,  phi = exp(-dt / tau),  n ~ N(0, 1),
 * which keeps the stationary variance sigma^2 and the autocorrelation exp(-|lag| / tau) for any dt.
 */
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include <uam_vehicle_models/wind.h>

namespace uam_vehicle_models {

/// Parameters of TurbulentWind; components are (east, north, up).
struct TurbulenceParams {
  Eigen::Vector3d bias_mps = Eigen::Vector3d::Zero();          ///< constant offset added to the field [m/s], finite
  Eigen::Vector3d sigma_mps = Eigen::Vector3d::Zero();         ///< stationary standard deviation of the gust [m/s], >= 0
  Eigen::Vector3d tau_s = Eigen::Vector3d::Constant(10.0);     ///< correlation time of the gust [s], > 0
  std::uint64_t seed = 0;                                      ///< random seed (with the stream of TurbulentWind)
};

/// Throws std::invalid_argument naming the parameter and component unless every value is in its stated range.
void validate(const TurbulenceParams& params);

/**
 * The "true" wind a simulated aircraft flies: base field + bias + Gauss-Markov gust. The gust is a
 * function of time only (one process per object: give each aircraft its own stream). It starts from a
 * draw of its stationary distribution at the first sample time. Deterministic for (seed, stream) and
 * the sequence of sample times.
 */
class TurbulentWind {
 public:
  /// @param stream selects an independent random sequence for the same seed (e.g. one per aircraft).
  /// @throws std::invalid_argument for a null field or a parameter out of range.
  TurbulentWind(WindFieldPtr base, const TurbulenceParams& params, std::uint64_t stream = 0);

  /// Advances the gust to @p t_s and returns base->windAt(x, y, h, t) + bias + gust [m/s]; if the base field
  /// throws (a point outside an `outside: error` grid), the gust is not advanced.
  /// @throws std::invalid_argument if @p t_s is not finite or earlier than the previous sample time.
  Eigen::Vector3d sample(double x_m, double y_m, double h_m, double t_s);

  /// Advances the gust process to @p t_s (same rules as sample()) and returns it [m/s].
  const Eigen::Vector3d& advance(double t_s);

  /// The gust at the last sample time [m/s] (zero before the first sample).
  const Eigen::Vector3d& gust() const { return gust_mps_; }
  /// Last sample time [s]; NaN before the first sample.
  double time() const { return time_s_; }
  const TurbulenceParams& params() const { return params_; }
  const WindField& base() const { return *base_; }

 private:
  WindFieldPtr base_;
  TurbulenceParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  Eigen::Vector3d gust_mps_ = Eigen::Vector3d::Zero();
  double time_s_;
};

}  // namespace uam_vehicle_models
