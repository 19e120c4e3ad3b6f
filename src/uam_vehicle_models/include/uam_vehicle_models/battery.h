/// @file battery.h
/// Li-ion pack model driven by a trajectory's power profile and Monte Carlo feasibility
/// assessment (docs/vehicle_models.md "Battery", after Taye & Wei): state of charge over time, probability of landing
/// above the reserve, go / hold decision, longest extra hover that keeps the required probability.
#pragma once

#include <cstdint>
#include <vector>

namespace uam_vehicle_models {

/// Battery pack parameters (YAML keys battery_*; all required when any battery_ key is present).
/// Equivalent circuit: open-circuit voltage OCV(SoC) = series_cells * cellOpenCircuitVoltage(SoC)
/// in series with a resistance R. Defaults: the EHang 184 pack (14.4 kWh; cell layout assumed).
struct BatteryParams {
  int series_cells = 100;                  ///< cells in series [-]
  double capacity_Ah = 38.9;               ///< pack capacity [Ah] (14.4 kWh at 3.7 V per cell)
  double resistance_ohm = 0.1;             ///< pack internal resistance [ohm] (assumed)
  double cutoff_voltage_V = 300.0;         ///< minimum terminal voltage [V] (3.0 V per cell)
  double reserve_soc = 0.5;                ///< reserve state of charge at landing [-] (Taye & Wei: 50 %)
  double required_success_probability = 0.95;  ///< P_success needed for a "go" [-] (Taye & Wei: 95 %)
  double initial_soc_mean = 1.0;           ///< mean initial state of charge [-]
  double initial_soc_std = 0.02;           ///< std of the initial state of charge [-]
  double capacity_std_fraction = 0.03;     ///< std of the capacity as a fraction of capacity_Ah [-]
  double resistance_std_fraction = 0.1;    ///< std of the resistance as a fraction of resistance_ohm [-]
  int monte_carlo_samples = 1000;          ///< Monte Carlo sample count [-]
};

/// Throws std::invalid_argument naming the first non-physical field.
void validateBatteryParams(const BatteryParams& params);

/// Open-circuit voltage of one Li-ion (NMC) cell [V] at state of charge @p soc in [0, 1]:
/// piecewise-linear table from 3.0 V (empty) to 4.2 V (full); clamped outside [0, 1].
double cellOpenCircuitVoltage(double soc);

/// One sample of a power profile: electrical power @p power_W drawn from time @p time_s on
/// (piecewise constant until the next sample).
struct PowerSample {
  double time_s = 0.0;
  double power_W = 0.0;
};

/// Result of discharging the pack along a power profile.
struct DischargeResult {
  bool feasible = true;          ///< false if the pack cannot deliver the power or the voltage drops below cutoff
  double final_soc = 0.0;        ///< state of charge at the end of the profile [-]
  double min_voltage_V = 0.0;    ///< lowest terminal voltage seen [V]
  double energy_J = 0.0;         ///< electrical energy drawn [J]
  /// State of charge at each profile sample time (size = profile size; shorter if it stopped infeasible).
  std::vector<double> soc;
};

/// Uncertain pack state of one Monte Carlo sample.
struct BatteryState {
  double initial_soc = 1.0;      ///< [-]
  double capacity_Ah = 0.0;      ///< [Ah]
  double resistance_ohm = 0.0;   ///< [ohm]
};

/// Outcome of a Monte Carlo feasibility assessment.
struct FeasibilityAssessment {
  double success_probability = 0.0;  ///< share of samples landing feasible with SoC >= reserve [-]
  bool go = false;                   ///< success_probability >= required_success_probability
  double mean_final_soc = 0.0;       ///< mean final SoC over the samples [-]
  int samples = 0;
};

/// Battery pack model (docs/vehicle_models.md "Battery").
class BatteryModel {
 public:
  /// @throws std::invalid_argument if validateBatteryParams() rejects @p params.
  explicit BatteryModel(const BatteryParams& params);
  const BatteryParams& params() const { return params_; }

  /// Nominal pack state (mean initial SoC, nominal capacity and resistance).
  BatteryState nominalState() const;
  /// Nominal energy content series_cells * 3.7 V * capacity_Ah [J].
  double nominalEnergy_J() const;

  /// Pack current for electrical power P at state @p state and SoC: I = (OCV - sqrt(OCV^2 - 4 R P)) / (2 R)
  /// [A] (negative when charging, P < 0); NaN if P exceeds the maximum deliverable OCV^2 / (4 R).
  double current_A(double power_W, double soc, const BatteryState& state) const;

  /// Discharges @p state along @p profile (samples in increasing time; the last sample only closes
  /// the previous segment). Each segment is integrated with RK4 substeps of at most @p max_step_s.
  /// @throws std::invalid_argument if the profile has fewer than 2 samples or decreasing time.
  DischargeResult discharge(const std::vector<PowerSample>& profile, const BatteryState& state,
                            double max_step_s = 5.0) const;

  /// Monte Carlo over initial SoC, capacity and resistance (normal, truncated to physical values)
  /// with a fixed @p seed: the share of samples that stay feasible and land with SoC >= reserve.
  FeasibilityAssessment assess(const std::vector<PowerSample>& profile, std::uint64_t seed = 1) const;

  /// Hover endurance from state of charge @p soc_start at constant power: time until the SoC reaches
  /// reserve_soc or the terminal voltage reaches cutoff_voltage_V (or the power becomes undeliverable),
  /// whichever comes first: t = Q integral dSoC / I(SoC) (Simpson per OCV-table piece) [s]; 0 if already there.
  double hoverTimeToLimit_s(const BatteryState& state, double soc_start, double hover_power_W) const;

  /// Longest hover (at @p hover_power_W) that can be appended to @p profile while assess() still
  /// says go [s]: per Monte Carlo sample (the same samples as assess(profile, seed)), the mission is
  /// discharged and hoverTimeToLimit_s() taken; the answer is the largest d with a share >=
  /// required_success_probability of samples reaching d. 0 if the profile alone is a "hold";
  /// at most @p max_hover_s. Meant for the latest landing time L(i) (docs/vehicle_models.md "Battery"); no caller yet.
  double maxAdditionalHover_s(const std::vector<PowerSample>& profile, double hover_power_W,
                              double max_hover_s = 7200.0, std::uint64_t seed = 1) const;

 private:
  std::vector<BatteryState> sampleStates(std::uint64_t seed) const;
  BatteryParams params_;
};

}  // namespace uam_vehicle_models
