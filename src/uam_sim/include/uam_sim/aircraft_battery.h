/// @file aircraft_battery.h
/// The battery pack one simulated aircraft carries (docs/battery.md): a uam_vehicle_models BatteryPack
/// shared by the aircraft of one vehicle type, and this aircraft's own cell state, drained by the power
/// it flies with the reference integration convention of simulateCell(). ROS-free.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include <uam_vehicle_models/battery_pack.h>

namespace uam_sim {

/// Capacity and resistance scales of one aircraft's cells (1 = the vehicle file's nominal pack).
struct CellSpread {
  double capacity_scale = 1.0;    ///< q_Mobile (or Q) over its nominal value [-]
  double resistance_scale = 1.0;  ///< R_o (or R) over its nominal value [-]
};

/// Random generator of one aircraft: std::mt19937_64 seeded with (@p seed, FNV-1a hash of @p aircraft_id) and,
/// for @p stream > 0, the stream number, so each use (cell spread: 0, telemetry noise: 2) draws its own numbers
/// and the same seed and id give the same numbers whatever the other aircraft.
std::mt19937_64 aircraftRng(std::uint32_t seed, const std::string& aircraft_id, std::uint32_t stream = 0);

/// Seeded per-aircraft spread as the feasibility Monte Carlo draws it (docs/battery.md "Feasibility"):
/// capacity 1 + capacity_std_fraction N(0, 1) (>= 0.01), then resistance 1 + resistance_std_fraction N(0, 1)
/// (>= 0), from aircraftRng(@p seed, @p aircraft_id).
CellSpread drawCellSpread(const uam_vehicle_models::FeasibilityParams& spreads, std::uint32_t seed,
                          const std::string& aircraft_id);

/// One aircraft's pack. advance() steps the cell state on a grid of whole steps of step_s from the
/// last exact time (entry, or the last profile change): explicit Euler, the profile power at the step's
/// midpoint, the cell current P_cell / v_prev through the previous step's voltage (v_0 the rest voltage),
/// which is simulateCell() on the same load. At the end of discharge (v < V_EOD) the pack stops drawing
/// current: its state, voltage and SoC (0) stay as they were after that step (the voltage NaN if that
/// step left no finite voltage).
class AircraftBattery {
 public:
  /// Profile power (rotor / propeller side, before the drivetrain) at an absolute time [W].
  using PowerAt = std::function<double(double time_s)>;
  /// Called after every step with the battery in its new state.
  using StepObserver = std::function<void(const AircraftBattery&)>;

  /// Cells at rest with charge fraction @p initial_charge (clipped to [0, 1]) and @p spread, at @p start_time_s.
  /// @throws std::invalid_argument for a null pack, a non-finite charge or time, or step_s outside (0, 1] s.
  AircraftBattery(std::shared_ptr<const uam_vehicle_models::BatteryPack> pack, double initial_charge,
                  CellSpread spread, double start_time_s, double step_s = 1.0);

  /// Advances to @p time_s with the power @p power_W flown meanwhile: whole steps of step_s while they fit
  /// (a remainder under one step waits for the next call), and with @p exact also the shortened last step
  /// that ends at @p time_s (a landing, a diversion, or a profile about to change). Earlier times are ignored.
  /// @p after_step (optional) sees the battery after each step (telemetry samples on the step grid).
  void advance(double time_s, const PowerAt& power_W, bool exact, const StepObserver& after_step = {});

  /// Time of the cell state [s] (at most step_s before the last advance() time unless it was exact).
  double time_s() const { return time_s_; }
  /// End-of-discharge event state of the cells (docs/battery.md) [-].
  double stateOfCharge() const { return soc_; }
  /// Cell current of the last step [A] (> 0 discharging; 0 before the first step and after end of discharge).
  double cellCurrent_A() const { return current_A_; }
  /// Pack current of the last step [A].
  double packCurrent_A() const { return current_A_ * pack_->equivalentParallelCells(); }
  /// Cell temperature [K].
  double temperature_K() const { return pack_->cell().temperature_K(state_); }
  /// Pack terminal voltage [V].
  double packVoltage_V() const { return pack_->packVoltage_V(v_prev_); }
  /// Cell terminal voltage [V].
  double cellVoltage_V() const { return v_prev_; }
  /// Charge fraction the cells started with (clipped to [0, 1]) [-].
  double initialChargeFraction() const { return charge0_; }
  /// SoC and voltage at the start (rest state).
  double initialStateOfCharge() const { return soc0_; }
  double initialPackVoltage_V() const { return pack_->packVoltage_V(v0_); }
  /// True once the cell voltage went below V_EOD; endOfDischargeTime_s() is the end of that step [s].
  bool endOfDischarge() const { return eod_; }
  double endOfDischargeTime_s() const { return eod_time_s_; }
  const CellSpread& spread() const { return spread_; }
  const uam_vehicle_models::BatteryPack& pack() const { return *pack_; }

 private:
  void step(double h_s, const PowerAt& power_W);

  std::shared_ptr<const uam_vehicle_models::BatteryPack> pack_;
  uam_vehicle_models::CellState state_;
  CellSpread spread_;
  double step_s_;
  double time_s_;
  double v0_, v_prev_, soc0_, soc_;
  double current_A_ = 0.0;
  double charge0_ = 0.0;
  bool eod_ = false;
  double eod_time_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace uam_sim
