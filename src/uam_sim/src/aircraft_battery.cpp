#include "uam_sim/aircraft_battery.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace uam_sim {

namespace vm = uam_vehicle_models;

namespace {
std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}
}  // namespace

std::mt19937_64 aircraftRng(std::uint32_t seed, const std::string& aircraft_id, std::uint32_t stream) {
  const std::uint64_t h = fnv1a64(aircraft_id);
  const auto lo = static_cast<std::uint32_t>(h & 0xffffffffu), hi = static_cast<std::uint32_t>(h >> 32);
  if (stream == 0) {
    std::seed_seq seq{seed, lo, hi};
    return std::mt19937_64(seq);
  }
  std::seed_seq seq{seed, lo, hi, stream};
  return std::mt19937_64(seq);
}

CellSpread drawCellSpread(const vm::FeasibilityParams& spreads, std::uint32_t seed, const std::string& aircraft_id) {
  std::mt19937_64 rng = aircraftRng(seed, aircraft_id);
  std::normal_distribution<double> normal(0.0, 1.0);
  CellSpread s;
  s.capacity_scale = std::max(0.01, 1.0 + spreads.capacity_std_fraction * normal(rng));
  s.resistance_scale = std::max(0.0, 1.0 + spreads.resistance_std_fraction * normal(rng));
  return s;
}

AircraftBattery::AircraftBattery(std::shared_ptr<const vm::BatteryPack> pack, double initial_charge,
                                 CellSpread spread, double start_time_s, double step_s)
    : pack_(std::move(pack)), spread_(spread), step_s_(step_s), time_s_(start_time_s) {
  if (!pack_) throw std::invalid_argument("AircraftBattery: no pack");
  if (!std::isfinite(initial_charge)) throw std::invalid_argument("AircraftBattery: initial charge is not finite");
  if (!std::isfinite(start_time_s)) throw std::invalid_argument("AircraftBattery: start time is not finite");
  vm::validateTimeStep(step_s);
  const vm::CellModel& cell = pack_->cell();
  charge0_ = std::clamp(initial_charge, 0.0, 1.0);
  state_ = cell.restState(charge0_, spread.capacity_scale, spread.resistance_scale);
  v0_ = v_prev_ = cell.voltage_V(state_);
  soc0_ = soc_ = cell.stateOfCharge(state_, v0_);
  if (!(v0_ >= cell.endOfDischargeVoltage_V())) {
    eod_ = true;
    eod_time_s_ = start_time_s;
    soc_ = soc0_ = 0.0;
  }
}

void AircraftBattery::step(double h_s, const PowerAt& power_W) {
  const vm::CellModel& cell = pack_->cell();
  current_A_ = pack_->cellPower_W(power_W(time_s_ + 0.5 * h_s)) / v_prev_;
  cell.step(state_, current_A_, h_s);
  v_prev_ = cell.voltage_V(state_);
  soc_ = cell.stateOfCharge(state_, v_prev_);
}

void AircraftBattery::advance(double time_s, const PowerAt& power_W, bool exact, const StepObserver& after_step) {
  const double tolerance_s = 1e-9 * step_s_;
  while (!eod_) {
    const double left_s = time_s - time_s_;
    if (left_s > step_s_ * (1.0 + 1e-9) || (!exact && left_s >= step_s_ - tolerance_s)) {
      step(step_s_, power_W);
      time_s_ += step_s_;
    } else if (exact && left_s > tolerance_s) {
      step(left_s, power_W);
      time_s_ = time_s;
    } else {
      break;
    }
    if (!(v_prev_ >= pack_->cell().endOfDischargeVoltage_V())) {
      eod_ = true;
      eod_time_s_ = time_s_;
      soc_ = 0.0;  // the EOD event state below V_EOD (also when the voltage is no longer finite)
      current_A_ = 0.0;
      if (!std::isfinite(v_prev_)) v_prev_ = std::numeric_limits<double>::quiet_NaN();
    }
    if (after_step) after_step(*this);
  }
}

}  // namespace uam_sim
