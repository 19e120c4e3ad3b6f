// Li-ion pack: Rint equivalent circuit, SoC integration, Monte Carlo feasibility (docs/vehicle_models.md "Battery", Taye & Wei).
#include <uam_vehicle_models/battery.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>

#include "model_util.h"

namespace uam_vehicle_models {

using detail::require;
using detail::requireNonNegative;
using detail::requirePositive;

void validateBatteryParams(const BatteryParams& p) {
  require(p.series_cells >= 1, "battery_series_cells", ">= 1", p.series_cells);
  requirePositive("battery_capacity_Ah", p.capacity_Ah);
  requireNonNegative("battery_resistance_ohm", p.resistance_ohm);
  requireNonNegative("battery_cutoff_voltage_V", p.cutoff_voltage_V);
  require(p.cutoff_voltage_V < p.series_cells * cellOpenCircuitVoltage(1.0), "battery_cutoff_voltage_V",
          "below the full-charge open-circuit voltage (series_cells x 4.2 V)", p.cutoff_voltage_V);
  require(p.reserve_soc >= 0.0 && p.reserve_soc < 1.0, "battery_reserve_soc", "in [0, 1)", p.reserve_soc);
  require(p.required_success_probability > 0.0 && p.required_success_probability <= 1.0,
          "battery_required_success_probability", "in (0, 1]", p.required_success_probability);
  require(p.initial_soc_mean > 0.0 && p.initial_soc_mean <= 1.0, "battery_initial_soc_mean", "in (0, 1]",
          p.initial_soc_mean);
  requireNonNegative("battery_initial_soc_std", p.initial_soc_std);
  requireNonNegative("battery_capacity_std_fraction", p.capacity_std_fraction);
  requireNonNegative("battery_resistance_std_fraction", p.resistance_std_fraction);
  require(p.monte_carlo_samples >= 1, "battery_monte_carlo_samples", ">= 1", p.monte_carlo_samples);
}

double cellOpenCircuitVoltage(double soc) {
  // Generic NMC cell, SoC 0, 0.1, ..., 1.0.
  static const std::array<double, 11> kOcv = {3.00, 3.45, 3.55, 3.62, 3.68, 3.74, 3.80, 3.87, 3.95, 4.06, 4.20};
  const double x = std::clamp(soc, 0.0, 1.0) * 10.0;
  const int i = std::min(static_cast<int>(x), 9);
  return kOcv[i] + (x - i) * (kOcv[i + 1] - kOcv[i]);
}

BatteryModel::BatteryModel(const BatteryParams& params) : params_(params) { validateBatteryParams(params_); }

BatteryState BatteryModel::nominalState() const {
  return {params_.initial_soc_mean, params_.capacity_Ah, params_.resistance_ohm};
}

double BatteryModel::nominalEnergy_J() const { return params_.series_cells * 3.7 * params_.capacity_Ah * 3600.0; }

double BatteryModel::current_A(double power_W, double soc, const BatteryState& state) const {
  const double ocv = params_.series_cells * cellOpenCircuitVoltage(soc);
  const double r = state.resistance_ohm;
  if (r <= 0.0) return power_W / ocv;
  const double disc = ocv * ocv - 4.0 * r * power_W;
  if (disc < 0.0) return std::numeric_limits<double>::quiet_NaN();
  return 2.0 * power_W / (ocv + std::sqrt(disc));  // = (OCV - sqrt(disc)) / (2R), without cancellation
}

DischargeResult BatteryModel::discharge(const std::vector<PowerSample>& profile, const BatteryState& state,
                                        double max_step_s) const {
  if (profile.size() < 2) throw std::invalid_argument("battery discharge: the power profile needs >= 2 samples");
  requirePositive("battery discharge max_step_s", max_step_s);
  DischargeResult result;
  double soc = state.initial_soc;
  result.soc.push_back(soc);
  result.min_voltage_V = params_.series_cells * cellOpenCircuitVoltage(soc);
  const double charge_As = state.capacity_Ah * 3600.0;
  const auto dsoc = [&](double s, double power) { return -current_A(power, s, state) / charge_As; };
  for (size_t k = 0; k + 1 < profile.size(); ++k) {
    const double duration = profile[k + 1].time_s - profile[k].time_s;
    if (!(duration >= 0.0)) {
      throw std::invalid_argument("battery discharge: profile time decreases at sample " + std::to_string(k + 1));
    }
    const double power = profile[k].power_W;
    const int steps = std::max(1, static_cast<int>(std::ceil(duration / max_step_s)));
    const double dt = duration / steps;
    for (int i = 0; i < steps && duration > 0.0; ++i) {
      const double k1 = dsoc(soc, power), k2 = dsoc(soc + 0.5 * dt * k1, power),
                   k3 = dsoc(soc + 0.5 * dt * k2, power), k4 = dsoc(soc + dt * k3, power);
      soc += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      const double current = current_A(power, soc, state);
      const double voltage = params_.series_cells * cellOpenCircuitVoltage(soc) - current * state.resistance_ohm;
      if (!std::isfinite(soc) || soc < 0.0 || !std::isfinite(current) || voltage < params_.cutoff_voltage_V) {
        result.feasible = false;
        result.final_soc = std::max(0.0, std::isfinite(soc) ? soc : 0.0);
        result.min_voltage_V = std::isfinite(voltage) ? std::min(result.min_voltage_V, voltage) : 0.0;
        return result;
      }
      result.min_voltage_V = std::min(result.min_voltage_V, voltage);
      result.energy_J += power * dt;
    }
    result.soc.push_back(soc);
  }
  result.final_soc = soc;
  return result;
}

std::vector<BatteryState> BatteryModel::sampleStates(std::uint64_t seed) const {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<BatteryState> states(params_.monte_carlo_samples);
  for (BatteryState& s : states) {
    s.initial_soc = std::clamp(params_.initial_soc_mean + params_.initial_soc_std * unit(rng), 0.0, 1.0);
    s.capacity_Ah = std::max(0.01 * params_.capacity_Ah,
                             params_.capacity_Ah * (1.0 + params_.capacity_std_fraction * unit(rng)));
    s.resistance_ohm = std::max(0.0, params_.resistance_ohm * (1.0 + params_.resistance_std_fraction * unit(rng)));
  }
  return states;
}

FeasibilityAssessment BatteryModel::assess(const std::vector<PowerSample>& profile, std::uint64_t seed) const {
  FeasibilityAssessment out;
  int successes = 0;
  double soc_sum = 0.0;
  for (const BatteryState& state : sampleStates(seed)) {
    const DischargeResult r = discharge(profile, state);
    if (r.feasible && r.final_soc >= params_.reserve_soc) ++successes;
    soc_sum += r.final_soc;
    ++out.samples;
  }
  out.success_probability = static_cast<double>(successes) / out.samples;
  out.mean_final_soc = soc_sum / out.samples;
  out.go = out.success_probability >= params_.required_success_probability;
  return out;
}

double BatteryModel::hoverTimeToLimit_s(const BatteryState& state, double soc_start, double hover_power_W) const {
  const auto voltage_ok = [&](double soc) {
    const double current = current_A(hover_power_W, soc, state);
    return std::isfinite(current) &&
           params_.series_cells * cellOpenCircuitVoltage(soc) - current * state.resistance_ohm >= params_.cutoff_voltage_V;
  };
  double soc_end = params_.reserve_soc;
  if (soc_start <= soc_end || !voltage_ok(soc_start)) return 0.0;
  if (!voltage_ok(soc_end)) {  // the voltage limit comes first: bisection for the SoC where it binds
    double lo = soc_end, hi = soc_start;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (voltage_ok(mid) ? hi : lo) = mid;
    }
    soc_end = hi;
  }
  if (hover_power_W <= 0.0) return std::numeric_limits<double>::infinity();
  // t = Q integral_{soc_end}^{soc_start} dSoC / I(SoC), split at the OCV table points (smooth pieces).
  const double charge_As = state.capacity_Ah * 3600.0;
  const auto inverse_current = [&](double soc) { return 1.0 / current_A(hover_power_W, soc, state); };
  double time = 0.0;
  double a = soc_end;
  while (a < soc_start) {
    const double b = std::min(soc_start, (std::floor(a * 10.0 + 1e-12) + 1.0) / 10.0);
    constexpr int kPanels = 20;
    const double h = (b - a) / kPanels;
    double sum = inverse_current(a) + inverse_current(b);
    for (int i = 1; i < kPanels; ++i) sum += (i % 2 ? 4.0 : 2.0) * inverse_current(a + i * h);
    time += sum * h / 3.0;
    a = b;
  }
  return charge_As * time;
}

double BatteryModel::maxAdditionalHover_s(const std::vector<PowerSample>& profile, double hover_power_W,
                                          double max_hover_s, std::uint64_t seed) const {
  if (profile.size() < 2) throw std::invalid_argument("maxAdditionalHover_s: the power profile needs >= 2 samples");
  requireNonNegative("maxAdditionalHover_s max_hover_s", max_hover_s);
  std::vector<double> hover_times;  // per sample; -1 = the mission alone already fails
  for (const BatteryState& state : sampleStates(seed)) {
    const DischargeResult r = discharge(profile, state);
    const bool ok = r.feasible && r.final_soc >= params_.reserve_soc;
    hover_times.push_back(ok ? hoverTimeToLimit_s(state, r.final_soc, hover_power_W) : -1.0);
  }
  // Largest d with #{t_i >= d} >= ceil(p N): the k-th largest hover time.
  const size_t n = hover_times.size();
  const size_t k = std::min(n, static_cast<size_t>(std::ceil(params_.required_success_probability * n - 1e-9)));
  std::sort(hover_times.begin(), hover_times.end(), std::greater<double>());
  const double d = hover_times[std::max<size_t>(k, 1) - 1];
  return d < 0.0 ? 0.0 : std::min(d, max_hover_s);
}

}  // namespace uam_vehicle_models
