/// @file battery_pack.h
/// Battery pack of N_s x N_p identical cells (cell_model.h), load profiles (current or power,
/// piecewise constant) and the reference time integration of one cell (docs/battery.md
/// "Integration convention").
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <uam_vehicle_models/battery.h>
#include <uam_vehicle_models/cell_model.h>

namespace uam_vehicle_models {

/// Uncertainty and decision parameters of the Monte Carlo feasibility assessment (feasibility.h).
/// YAML keys pack_<field> of the pack block. Defaults after Taye & Wei (reserve 50 %, 95 %, 500 samples).
struct FeasibilityParams {
  double reserve_soc = 0.5;                ///< SoC (EOD event state) needed at landing [-]
  double required_probability = 0.95;      ///< P_success needed for "go" [-]
  double initial_charge_mean = 1.0;        ///< mean initial charge fraction [-] (1 = full)
  double initial_charge_std = 0.02;        ///< std of the initial charge fraction (estimator spread) [-]
  double capacity_std_fraction = 0.03;     ///< std of q_Mobile as a fraction of its nominal value [-]
  double resistance_std_fraction = 0.1;    ///< std of R_o as a fraction of its nominal value [-]
  double power_error_std = 0.05;           ///< std of the multiplicative power-profile error [-]
  int monte_carlo_samples = 500;           ///< sample count [-]
};

/// Throws std::invalid_argument naming the first non-physical field ("pack_<field>").
void validateFeasibilityParams(const FeasibilityParams& params);

/// Pack of series_cells x parallel_cells identical cells. Each cell is the chosen cell model scaled by
/// cell_capacity_scale (charge, volume, electrode areas and heat capacity times s, resistance over s), which
/// is the same as the unscaled cell carrying 1/s of the current: i_cell = I_pack / (N_p s).
struct PackParams {
  std::string cell_model = "electrochem";  ///< "electrochem" or "resistance"
  int series_cells = 1;                    ///< N_s [-]
  int parallel_cells = 1;                  ///< N_p [-]
  double cell_capacity_scale = 1.0;        ///< s: cell charge over the model cell's charge [-]
  double nominal_cell_voltage_V = 3.7;     ///< nominal voltage for the nominal energy [V]
  double drivetrain_efficiency = 1.0;      ///< eta: battery power = profile power / eta [-]
  ElectrochemCellParams electrochem;       ///< cell parameters when cell_model == "electrochem"
  ResistanceCellParams resistance;         ///< cell parameters when cell_model == "resistance"
  FeasibilityParams feasibility;           ///< Monte Carlo parameters
};

/// Throws std::invalid_argument naming the first non-physical field ("pack_<field>", "cell_<field>").
void validatePackParams(const PackParams& params);

/// The pack of a BatteryModel (battery.h, the battery_* keys) as a resistance-cell pack behind the same
/// interface: series_cells x 1 cells of capacity_Ah, resistance_ohm / series_cells, V_EOD = cutoff_voltage_V /
/// series_cells, nominal 3.7 V; the Monte Carlo spreads and decision parameters carried over (no power
/// error, which BatteryModel does not sample). @throws std::invalid_argument for invalid @p battery.
PackParams resistancePackParams(const BatteryParams& battery);

/// What a load profile prescribes.
enum class LoadKind { Current, Power };

/// Piecewise-constant load: value[k] from time_s[k] on (the first value also before time_s[0]).
/// end_s() (the last time) is where a profile-driven run ends.
struct LoadProfile {
  LoadKind kind = LoadKind::Current;
  std::vector<double> time_s;  ///< strictly increasing [s]
  std::vector<double> value;   ///< current [A] (> 0 discharging) or power [W] (> 0 discharging)

  /// One value from time 0 on, ending at @p end_s.
  static LoadProfile constant(LoadKind kind, double value, double end_s = 0.0);
  /// Value at time @p t_s.
  double at(double t_s) const;
  /// Last time of the profile [s].
  double end_s() const { return time_s.empty() ? 0.0 : time_s.back(); }
  /// Every value multiplied by @p factor.
  LoadProfile scaled(double factor) const;
};

/// Throws std::invalid_argument unless the profile has >= 1 sample, finite values, equal sizes and
/// strictly increasing finite times >= 0.
void validateLoadProfile(const LoadProfile& profile);

/// Reads a CSV with columns t_s and either current_A or power_W (text_input.h CsvReader).
/// @throws TextInputError naming the file and line; std::invalid_argument for a bad profile.
LoadProfile readLoadProfileCsv(const std::string& path);

/// Why a simulation stopped.
enum class StopReason { EndOfDischarge, EndOfLife, End };
/// "eod", "eol", "end".
std::string stopReasonName(StopReason reason);

/// When simulateCell() stops (besides end_time_s, always a stop).
enum class StopAt { EndOfDischarge, EndOfLife, End };

/// Options of simulateCell().
struct SimulationOptions {
  double dt_s = 1.0;                                        ///< Euler step, (0, 1] s
  StopAt until = StopAt::EndOfDischarge;                    ///< the event that ends the run
  double end_time_s = std::numeric_limits<double>::infinity();  ///< the run ends here at the latest [s]
  /// Cycling between charge levels: discharge at the load's magnitude until the SoC is below
  /// cycle_low, then charge at the same magnitude until it is above cycle_high, and so on.
  std::optional<double> cycle_low, cycle_high;
};

/// One point of a simulated trajectory (after each step, and the start).
struct SimulationPoint {
  double t_s = 0.0;
  double current_A = 0.0;  ///< current of the step that ended here (0 at the start) [A]
  double voltage_V = 0.0;
  double soc = 0.0;        ///< EOD event state
  double eol_state = 1.0;  ///< EOL event state
  const CellState* state = nullptr;
};

/// Outcome of simulateCell().
struct SimulationResult {
  double t_end_s = 0.0;
  StopReason reason = StopReason::End;
  double v0_V = 0.0;        ///< voltage of the initial state
  double v_end_V = 0.0;
  double soc_end = 0.0;
  double eol_end = 1.0;
  double min_voltage_V = 0.0;
  bool below_eod = false;   ///< the voltage went below V_EOD
  CellState final_state;
};

/// Called at the start and after each step; return false to stop (reason End).
using SimulationObserver = std::function<bool(const SimulationPoint&)>;

/// Integrates one cell under @p load with the reference convention: explicit Euler with steps of dt_s
/// (the last one shortened to end at end_time_s), the load evaluated at the step's midpoint with the
/// state at the step's start; a power load P becomes the current P / v_prev through the previous step's
/// voltage (@p v_prev_V, the initial state's voltage when NaN). Without cycling the run always stops at
/// the end of discharge; with cycling, only when until is EndOfDischarge.
/// @throws std::invalid_argument for a bad dt, profile or state.
SimulationResult simulateCell(const CellModel& cell, const CellState& initial, const LoadProfile& load,
                              const SimulationOptions& options, const SimulationObserver& observer = {},
                              double v_prev_V = std::numeric_limits<double>::quiet_NaN());

/// Length of the step that starts at @p t_s: dt_s, shortened to end at @p end_s.
double stepLength_s(double t_s, double dt_s, double end_s);

/// Throws std::invalid_argument unless dt is in (0, 1] s.
void validateTimeStep(double dt_s);

/// A pack built from PackParams.
class BatteryPack {
 public:
  /// @throws std::invalid_argument if validatePackParams() rejects @p params.
  explicit BatteryPack(const PackParams& params);
  const PackParams& params() const { return params_; }
  const CellModel& cell() const { return *cell_; }

  /// N_p s: how many model cells share the pack current.
  double equivalentParallelCells() const { return params_.parallel_cells * params_.cell_capacity_scale; }
  /// Cell current for a pack current [A].
  double cellCurrent_A(double pack_current_A) const { return pack_current_A / equivalentParallelCells(); }
  /// Cell power for a profile power (rotor / propeller side, before the drivetrain) [W].
  double cellPower_W(double profile_power_W) const;
  /// Pack voltage for a cell voltage [V].
  double packVoltage_V(double cell_voltage_V) const { return params_.series_cells * cell_voltage_V; }
  /// The cell load of a pack load: currents / (N_p s), powers / (eta N_s N_p s).
  LoadProfile cellLoad(const LoadProfile& pack_load) const;
  /// N_s N_p s q_nominal V_nominal [J].
  double nominalEnergy_J() const;

 private:
  PackParams params_;
  std::shared_ptr<const CellModel> cell_;
};

}  // namespace uam_vehicle_models
