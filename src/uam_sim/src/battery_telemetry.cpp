#include "uam_sim/battery_telemetry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uam_sim {

namespace vm = uam_vehicle_models;

namespace {
constexpr std::uint32_t kTelemetryRngStream = 2;
constexpr double kCoulombPerAh = 3600.0;

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok)
    throw std::invalid_argument("battery_telemetry." + field + " must be " + rule + " (got " + std::to_string(value) +
                                ")");
}
}  // namespace

void validateBatteryTelemetryParams(const BatteryTelemetryParams& p) {
  require(p.rate_hz >= 0.0 && p.rate_hz <= 1.0, "rate_hz", "in [0, 1] (0: off; the pack steps once per second)",
          p.rate_hz);
  require(p.voltage_noise_std_V >= 0.0 && std::isfinite(p.voltage_noise_std_V), "voltage_noise_std_V", "finite and >= 0",
          p.voltage_noise_std_V);
  require(p.current_noise_std_A >= 0.0 && std::isfinite(p.current_noise_std_A), "current_noise_std_A", "finite and >= 0",
          p.current_noise_std_A);
  require(p.temperature_noise_std_K >= 0.0 && std::isfinite(p.temperature_noise_std_K), "temperature_noise_std_K",
          "finite and >= 0", p.temperature_noise_std_K);
  require(std::isnan(p.initial_soc_std) || (p.initial_soc_std >= 0.0 && p.initial_soc_std < 0.5), "initial_soc_std",
          "in [0, 0.5) or unset (the pack's initial_charge_std)", p.initial_soc_std);
}

BatteryMonitor::BatteryMonitor(std::shared_ptr<const vm::BatteryPack> pack, const BatteryTelemetryParams& params,
                               std::uint32_t seed, const std::string& aircraft_id, const std::string& vehicle_type)
    : pack_(std::move(pack)),
      params_(params),
      aircraft_id_(aircraft_id),
      vehicle_type_(vehicle_type),
      rng_(aircraftRng(seed, aircraft_id, kTelemetryRngStream)) {
  if (!pack_) throw std::invalid_argument("BatteryMonitor: no pack");
  validateBatteryTelemetryParams(params_);
  soc_guess_std_ =
      std::isnan(params_.initial_soc_std) ? pack_->params().feasibility.initial_charge_std : params_.initial_soc_std;
  if (params_.onboard_estimation && pack_->params().cell_model == "electrochem") {
    vm::CellEstimatorParams tuning;
    const int series = pack_->params().series_cells;
    tuning.voltage_noise_std_V = std::max(1e-6, params_.voltage_noise_std_V / std::sqrt(static_cast<double>(series)));
    tuning.current_noise_std_A = std::max(1e-6, pack_->cellCurrent_A(params_.current_noise_std_A));
    tuning.temperature_noise_std_K = std::max(1e-6, params_.temperature_noise_std_K);
    filter_.emplace(pack_->params().electrochem, tuning);
  }
}

void BatteryMonitor::observeStep(const AircraftBattery& battery) {
  if (measurements_ == 0) return;  // not started: the interval begins at the first sample
  const double h = battery.time_s() - observed_time_s_;
  if (!(h > 0.0)) return;
  interval_charge_C_ += battery.packCurrent_A() * h;
  interval_time_s_ += h;
  observed_time_s_ = battery.time_s();
}

bool BatteryMonitor::due(const AircraftBattery& battery) const {
  if (params_.rate_hz <= 0.0) return false;
  if (measurements_ == 0) return true;
  return battery.time_s() >= last_time_s_ + 1.0 / params_.rate_hz - 1e-9;
}

vm::SocEstimate BatteryMonitor::estimate() const {
  if (!filter_ || measurements_ == 0)
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  return filter_->stateOfCharge();
}

vm::InitialCellDistribution BatteryMonitor::cellDistribution() const {
  if (!filter_ || measurements_ == 0) return {};
  return filter_->distribution();
}

BatteryTelemetry BatteryMonitor::measure(const AircraftBattery& battery) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const vm::PackParams& pp = pack_->params();
  BatteryTelemetry m;
  m.aircraft_id = aircraft_id_;
  m.vehicle_type = vehicle_type_;
  m.time_s = battery.time_s();
  m.end_of_discharge = battery.endOfDischarge();
  m.true_soc = battery.stateOfCharge();
  m.true_pack_voltage_V = battery.packVoltage_V();
  m.true_pack_current_A = interval_time_s_ > 0.0 ? interval_charge_C_ / interval_time_s_ : 0.0;
  m.true_temperature_K = battery.temperature_K();
  m.capacity_Ah = pack_->cell().nominalCharge_C() * pack_->equivalentParallelCells() / kCoulombPerAh;

  // measurements: every series cell's voltage, the pack current and temperature, each with its own noise
  const double v_cell = battery.cellVoltage_V();
  m.cell_voltages_V.resize(static_cast<std::size_t>(pp.series_cells));
  double v_sum = 0.0;
  for (double& v : m.cell_voltages_V) {
    v = v_cell + params_.voltage_noise_std_V * normal(rng_);
    v_sum += v;
  }
  m.pack_voltage_V = v_sum;  // NaN after an end of discharge that left no finite voltage
  m.pack_current_A = m.true_pack_current_A + params_.current_noise_std_A * normal(rng_);
  m.temperature_K = m.true_temperature_K + params_.temperature_noise_std_K * normal(rng_);

  if (filter_) {
    try {
      const double v_mean = v_sum / pp.series_cells;
      if (measurements_ == 0) {
        const double guess = std::clamp(battery.initialChargeFraction() + soc_guess_std_ * normal(rng_), 0.0, 1.0);
        filter_->initialize(guess, soc_guess_std_);
      } else {
        // predict over the time since the last sample at the measured mean current of that interval, in steps <= 1 s
        const double dt = m.time_s - last_time_s_;
        int steps = std::max(1, static_cast<int>(std::ceil(dt)));
        if (dt / steps > 1.0) ++steps;  // a sample interval of 1 s plus round-off (e.g. 1.0000000002 s)
        const double cell_current_A = pack_->cellCurrent_A(m.pack_current_A);
        for (int k = 0; k < steps; ++k) filter_->predict(cell_current_A, dt / steps);
      }
      if (std::isfinite(v_mean) && v_mean > 0.0) filter_->update(v_mean, m.temperature_K);
      if (!filter_->mean().allFinite() || !filter_->covariance().allFinite())
        throw std::runtime_error("the estimate is no longer finite");
    } catch (const std::exception& e) {
      filter_failure_ = e.what();
      filter_.reset();
    }
  }
  last_time_s_ = observed_time_s_ = m.time_s;
  interval_charge_C_ = interval_time_s_ = 0.0;
  ++measurements_;
  const vm::SocEstimate est = estimate();
  m.soc_estimate = est.mean;
  m.soc_estimate_std = est.std;
  if (measurements_ == 1) {
    entry_estimate_ = est;
    entry_distribution_ = cellDistribution();
  }
  return m;
}

}  // namespace uam_sim
