// Battery pack, load profiles and the reference cell integration (docs/battery.md).
#include <uam_vehicle_models/battery_pack.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <uam_vehicle_models/text_input.h>

#include "model_util.h"

namespace uam_vehicle_models {

using detail::require;
using detail::requireNonNegative;
using detail::requirePositive;

void validateFeasibilityParams(const FeasibilityParams& p) {
  require(std::isfinite(p.reserve_soc) && p.reserve_soc >= 0.0 && p.reserve_soc < 1.0, "pack_reserve_soc",
          "in [0, 1)", p.reserve_soc);
  require(std::isfinite(p.required_probability) && p.required_probability > 0.0 && p.required_probability <= 1.0,
          "pack_required_probability", "in (0, 1]", p.required_probability);
  require(std::isfinite(p.initial_charge_mean) && p.initial_charge_mean > 0.0 && p.initial_charge_mean <= 1.0,
          "pack_initial_charge_mean", "in (0, 1]", p.initial_charge_mean);
  requireNonNegative("pack_initial_charge_std", p.initial_charge_std);
  requireNonNegative("pack_capacity_std_fraction", p.capacity_std_fraction);
  requireNonNegative("pack_resistance_std_fraction", p.resistance_std_fraction);
  requireNonNegative("pack_power_error_std", p.power_error_std);
  require(p.monte_carlo_samples >= 1 && p.monte_carlo_samples <= 1000000, "pack_monte_carlo_samples",
          "in [1, 1000000]", p.monte_carlo_samples);
}

void validatePackParams(const PackParams& p) {
  if (p.cell_model != "electrochem" && p.cell_model != "resistance") {
    throw std::invalid_argument("pack_cell_model must be 'electrochem' or 'resistance' (got '" + p.cell_model + "')");
  }
  require(p.series_cells >= 1, "pack_series_cells", ">= 1", p.series_cells);
  require(p.parallel_cells >= 1, "pack_parallel_cells", ">= 1", p.parallel_cells);
  requirePositive("pack_cell_capacity_scale", p.cell_capacity_scale);
  requirePositive("pack_nominal_cell_voltage_V", p.nominal_cell_voltage_V);
  require(std::isfinite(p.drivetrain_efficiency) && p.drivetrain_efficiency > 0.0 && p.drivetrain_efficiency <= 1.0,
          "pack_drivetrain_efficiency", "in (0, 1]", p.drivetrain_efficiency);
  if (p.cell_model == "electrochem") {
    validateElectrochemCellParams(p.electrochem);
  } else {
    validateResistanceCellParams(p.resistance);
  }
  validateFeasibilityParams(p.feasibility);
}

PackParams resistancePackParams(const BatteryParams& battery) {
  validateBatteryParams(battery);
  PackParams pack;
  pack.cell_model = "resistance";
  pack.series_cells = battery.series_cells;
  pack.parallel_cells = 1;
  pack.nominal_cell_voltage_V = 3.7;
  pack.resistance.capacity_Ah = battery.capacity_Ah;
  pack.resistance.resistance_ohm = battery.resistance_ohm / battery.series_cells;
  pack.resistance.V_EOD_V = battery.cutoff_voltage_V / battery.series_cells;
  pack.feasibility.reserve_soc = battery.reserve_soc;
  pack.feasibility.required_probability = battery.required_success_probability;
  pack.feasibility.initial_charge_mean = battery.initial_soc_mean;
  pack.feasibility.initial_charge_std = battery.initial_soc_std;
  pack.feasibility.capacity_std_fraction = battery.capacity_std_fraction;
  pack.feasibility.resistance_std_fraction = battery.resistance_std_fraction;
  pack.feasibility.power_error_std = 0.0;
  pack.feasibility.monte_carlo_samples = battery.monte_carlo_samples;
  validatePackParams(pack);
  return pack;
}

// ---- load profiles ----

LoadProfile LoadProfile::constant(LoadKind kind, double value, double end_s) {
  LoadProfile profile;
  profile.kind = kind;
  profile.time_s = {0.0};
  profile.value = {value};
  if (end_s > 0.0) {
    profile.time_s.push_back(end_s);
    profile.value.push_back(value);
  }
  return profile;
}

double LoadProfile::at(double t_s) const {
  const auto after = std::upper_bound(time_s.begin(), time_s.end(), t_s);
  const std::size_t k = after == time_s.begin() ? 0 : static_cast<std::size_t>(after - time_s.begin()) - 1;
  return value.at(k);
}

LoadProfile LoadProfile::scaled(double factor) const {
  LoadProfile out = *this;
  for (double& v : out.value) v *= factor;
  return out;
}

void validateLoadProfile(const LoadProfile& profile) {
  if (profile.time_s.empty() || profile.time_s.size() != profile.value.size()) {
    throw std::invalid_argument("load profile: needs >= 1 sample and as many times as values");
  }
  for (std::size_t k = 0; k < profile.time_s.size(); ++k) {
    const double t = profile.time_s[k];
    if (!std::isfinite(t) || t < 0.0 || (k > 0 && !(t > profile.time_s[k - 1]))) {
      throw std::invalid_argument("load profile: times must be finite, >= 0 and strictly increasing (sample " +
                                  std::to_string(k + 1) + ")");
    }
    if (!std::isfinite(profile.value[k])) {
      throw std::invalid_argument("load profile: value of sample " + std::to_string(k + 1) + " is not finite");
    }
  }
}

LoadProfile readLoadProfileCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TextInputError(path + ": cannot open the load profile");
  CsvReader csv(in, path);
  const bool current = csv.hasColumn("current_A"), power = csv.hasColumn("power_W");
  if (current == power) throw TextInputError(path + ": the header needs t_s and exactly one of current_A, power_W");
  csv.requireColumns({"t_s"});
  LoadProfile profile;
  profile.kind = current ? LoadKind::Current : LoadKind::Power;
  const std::string column = current ? "current_A" : "power_W";
  while (csv.next()) {
    profile.time_s.push_back(csv.number("t_s", true));
    profile.value.push_back(csv.number(column, true));
    const std::size_t n = profile.time_s.size();
    if (profile.time_s.back() < 0.0 || (n > 1 && !(profile.time_s[n - 1] > profile.time_s[n - 2]))) {
      throw TextInputError(csv.where() + ": t_s must be >= 0 and strictly increasing");
    }
  }
  if (profile.time_s.empty()) throw TextInputError(path + ": the load profile has no rows");
  validateLoadProfile(profile);
  return profile;
}

// ---- integration ----

std::string stopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::EndOfDischarge: return "eod";
    case StopReason::EndOfLife: return "eol";
    case StopReason::End: return "end";
  }
  return "end";
}

void validateTimeStep(double dt_s) {
  require(std::isfinite(dt_s) && dt_s > 0.0 && dt_s <= 1.0, "dt_s", "in (0, 1] s", dt_s);
}

double stepLength_s(double t_s, double dt_s, double end_s) {
  const double left = end_s - t_s;
  return left <= dt_s * (1.0 + 1e-9) ? left : dt_s;
}

SimulationResult simulateCell(const CellModel& cell, const CellState& initial, const LoadProfile& load,
                              const SimulationOptions& options, const SimulationObserver& observer, double v_prev_V) {
  validateTimeStep(options.dt_s);
  validateLoadProfile(load);
  if (std::isnan(options.end_time_s) || options.end_time_s < 0.0) {
    throw std::invalid_argument("simulation end_time_s must be >= 0");
  }
  const bool cycling = options.cycle_low.has_value() || options.cycle_high.has_value();
  if (cycling) {
    const double low = options.cycle_low.value_or(NAN), high = options.cycle_high.value_or(NAN);
    if (!(low >= 0.0 && low < high && high <= 1.0)) {
      throw std::invalid_argument("cycle limits must satisfy 0 <= LOW < HIGH <= 1");
    }
  }
  const double v_eod = cell.endOfDischargeVoltage_V();

  SimulationResult result;
  CellState state = initial;
  double t = 0.0, current = 0.0;
  double v = cell.voltage_V(state);
  result.v0_V = v;
  result.min_voltage_V = v;
  double v_prev = std::isnan(v_prev_V) ? v : v_prev_V;
  bool charging = false;
  result.reason = StopReason::End;

  const auto observe = [&]() {
    if (!observer) return true;
    SimulationPoint point;
    point.t_s = t;
    point.current_A = current;
    point.voltage_V = v;
    point.soc = cell.stateOfCharge(state, v);
    point.eol_state = cell.endOfLifeState(state);
    point.state = &state;
    return observer(point);
  };
  // Returns true when the run stops at the current point.
  const auto stopsHere = [&]() {
    if (!(v >= v_eod)) {
      result.below_eod = true;
      if (!cycling || options.until == StopAt::EndOfDischarge || !std::isfinite(v)) {
        result.reason = StopReason::EndOfDischarge;
        return true;
      }
    }
    if (options.until == StopAt::EndOfLife && cell.agingEnabled() && !(cell.endOfLifeState(state) > 0.0)) {
      result.reason = StopReason::EndOfLife;
      return true;
    }
    return false;
  };

  bool go_on = observe() && !stopsHere();
  while (go_on && t < options.end_time_s) {
    const double h = stepLength_s(t, options.dt_s, options.end_time_s);
    double value = load.at(t + 0.5 * h);
    if (cycling) value = charging ? -std::fabs(value) : std::fabs(value);
    current = load.kind == LoadKind::Current ? value : value / v_prev;
    cell.step(state, current, h);
    t = t + h >= options.end_time_s - 1e-9 * options.dt_s ? options.end_time_s : t + h;
    v = cell.voltage_V(state);
    v_prev = v;
    result.min_voltage_V = std::min(result.min_voltage_V, v);
    go_on = observe() && !stopsHere();
    if (go_on && cycling) {
      const double soc = cell.stateOfCharge(state, v);
      if (!charging && soc < *options.cycle_low) {
        charging = true;
      } else if (charging && soc > *options.cycle_high) {
        charging = false;
      }
    }
  }
  result.t_end_s = t;
  result.v_end_V = v;
  result.soc_end = cell.stateOfCharge(state, v);
  result.eol_end = cell.endOfLifeState(state);
  result.final_state = std::move(state);
  return result;
}

// ---- pack ----

BatteryPack::BatteryPack(const PackParams& params) : params_(params) {
  validatePackParams(params_);
  if (params_.cell_model == "electrochem") {
    cell_ = makeElectrochemCell(params_.electrochem);
  } else {
    cell_ = makeResistanceCell(params_.resistance);
  }
}

double BatteryPack::cellPower_W(double profile_power_W) const {
  return profile_power_W / (params_.drivetrain_efficiency * params_.series_cells * equivalentParallelCells());
}

LoadProfile BatteryPack::cellLoad(const LoadProfile& pack_load) const {
  return pack_load.scaled(pack_load.kind == LoadKind::Current ? cellCurrent_A(1.0) : cellPower_W(1.0));
}

double BatteryPack::nominalEnergy_J() const {
  return params_.series_cells * equivalentParallelCells() * cell_->nominalCharge_C() * params_.nominal_cell_voltage_V;
}

}  // namespace uam_vehicle_models
