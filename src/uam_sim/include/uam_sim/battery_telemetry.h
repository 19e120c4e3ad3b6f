/// @file battery_telemetry.h
/// Pack telemetry of one simulated aircraft and its onboard state-of-charge estimation
/// (docs/battery_estimation.md "In the simulation"): the aircraft's battery management system measures its
/// pack (aircraft_battery.h) with seeded noise and runs an unscented Kalman filter (uam_vehicle_models
/// CellStateEstimator) on the measurements, so what the aircraft reports about its charge is an estimate
/// with a standard deviation, not the simulator's truth. ROS-free.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <uam_vehicle_models/battery_estimator.h>
#include <uam_vehicle_models/battery_pack.h>
#include <uam_vehicle_models/feasibility.h>

#include "uam_sim/aircraft_battery.h"

namespace uam_sim {

/// Telemetry and estimation settings of a scenario (YAML block `battery_telemetry`, keys = field names).
struct BatteryTelemetryParams {
  double rate_hz = 1.0;                 ///< measurements per simulated second, (0, 1]; 0 = no telemetry, no filter
  double voltage_noise_std_V = 0.01;    ///< noise of each series-cell voltage measurement [V], >= 0
  double current_noise_std_A = 1.0;     ///< noise of the pack current measurement [A], >= 0
  double temperature_noise_std_K = 0.5; ///< noise of the pack temperature measurement [K], >= 0
  /// Each aircraft runs a filter on its telemetry and reports its estimate; false: it reports the true SoC.
  bool onboard_estimation = true;
  /// Std of the filter's initial SoC guess around the true entry charge [-], in [0, 0.5); NaN = the
  /// vehicle's pack_initial_charge_std. The guess is drawn from that distribution and the filter starts with it.
  double initial_soc_std = std::numeric_limits<double>::quiet_NaN();
};

/// Throws std::invalid_argument naming the first bad field ("battery_telemetry.<field>").
void validateBatteryTelemetryParams(const BatteryTelemetryParams& params);

/// One telemetry sample of one aircraft's pack.
struct BatteryTelemetry {
  std::string aircraft_id;
  std::string vehicle_type;
  double time_s = 0.0;                  ///< measurement time (simulation clock) [s]
  // measured (with noise)
  double pack_voltage_V = 0.0;          ///< sum of the measured series-cell voltages [V] (NaN after end of discharge)
  double pack_current_A = 0.0;          ///< mean pack current since the last sample [A], > 0 discharging
  double temperature_K = 0.0;           ///< pack temperature [K]
  std::vector<double> cell_voltages_V;  ///< measured voltage of each series cell [V]
  // the onboard estimate after this measurement (NaN without a filter)
  double soc_estimate = std::numeric_limits<double>::quiet_NaN();
  double soc_estimate_std = std::numeric_limits<double>::quiet_NaN();
  // the simulated pack's truth at the measurement time
  double true_soc = 0.0;
  double true_pack_voltage_V = 0.0;
  double true_pack_current_A = 0.0;     ///< mean since the last sample (0 at the first) [A]
  double true_temperature_K = 0.0;
  double capacity_Ah = 0.0;             ///< nominal pack capacity [Ah]
  bool end_of_discharge = false;        ///< the pack is past its end of discharge
};

/// The battery management system of one aircraft: measures its AircraftBattery at rate_hz (on the pack's
/// own step grid; the current sensor reports the mean current since the last sample) and, with
/// onboard_estimation and an electrochemistry cell, keeps a CellStateEstimator on the representative cell:
/// predict over the time since the last measurement at that measured mean cell current,
/// update with the mean measured cell voltage (noise voltage_noise_std_V / sqrt(N_s)) and the temperature.
/// The filter uses the vehicle file's nominal cell (it does not know this aircraft's cell spread).
/// Noise comes from a std::mt19937_64 seeded with (seed, FNV-1a hash of the aircraft id, 2).
class BatteryMonitor {
 public:
  /// @throws std::invalid_argument for a null pack or bad @p params.
  BatteryMonitor(std::shared_ptr<const uam_vehicle_models::BatteryPack> pack, const BatteryTelemetryParams& params,
                 std::uint32_t seed, const std::string& aircraft_id, const std::string& vehicle_type);

  /// Accounts one step of @p battery (call after every step): the current sensor averages over the interval.
  void observeStep(const AircraftBattery& battery);
  /// True if @p battery's time has reached the next measurement time.
  bool due(const AircraftBattery& battery) const;
  /// Measures @p battery at its current time, runs the filter (the first call starts it from its guess around
  /// the battery's initial charge) and returns the sample. A filter input it rejects stops the filter for good
  /// (estimate NaN afterwards, filterFailure() says why); the measurement itself is still returned.
  BatteryTelemetry measure(const AircraftBattery& battery);

  /// True while a filter runs.
  bool estimating() const { return filter_.has_value(); }
  /// SoC estimate after the last measurement (NaN mean and std without a running filter or before the first).
  uam_vehicle_models::SocEstimate estimate() const;
  /// The estimate after the first measurement (the aircraft's entry).
  uam_vehicle_models::SocEstimate entryEstimate() const { return entry_estimate_; }
  /// The filter's cell-state mean and covariance now (empty without a running filter or before the first
  /// measurement), as the feasibility Monte Carlo takes them.
  uam_vehicle_models::InitialCellDistribution cellDistribution() const;
  /// The same after the first measurement.
  const uam_vehicle_models::InitialCellDistribution& entryCellDistribution() const { return entry_distribution_; }
  int measurements() const { return measurements_; }
  const std::string& filterFailure() const { return filter_failure_; }
  const BatteryTelemetryParams& params() const { return params_; }

 private:
  std::shared_ptr<const uam_vehicle_models::BatteryPack> pack_;
  BatteryTelemetryParams params_;
  std::string aircraft_id_, vehicle_type_;
  std::mt19937_64 rng_;
  std::optional<uam_vehicle_models::CellStateEstimator> filter_;
  double soc_guess_std_ = 0.0;
  double last_time_s_ = std::numeric_limits<double>::quiet_NaN();
  double interval_charge_C_ = 0.0;   ///< pack charge drawn since the last sample [C]
  double interval_time_s_ = 0.0;     ///< pack time stepped since the last sample [s]
  double observed_time_s_ = std::numeric_limits<double>::quiet_NaN();
  int measurements_ = 0;
  uam_vehicle_models::SocEstimate entry_estimate_{std::numeric_limits<double>::quiet_NaN(),
                                                  std::numeric_limits<double>::quiet_NaN()};
  uam_vehicle_models::InitialCellDistribution entry_distribution_;
  std::string filter_failure_;
};

}  // namespace uam_sim
