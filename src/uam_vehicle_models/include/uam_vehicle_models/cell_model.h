/// @file cell_model.h
/// Li-ion cell models behind one interface (docs/battery.md): the lumped electrochemistry cell of
/// Daigle & Kulkarni, "Electrochemistry-based battery modeling for prognostics" (PHM 2013), with the
/// optional ageing states of Daigle & Kulkarni (2016), and the resistance cell (open-circuit voltage
/// table in series with a resistance) as a fast alternative. Each model advances one cell (scalar
/// state) or many cells at once (one Eigen array per state variable, one entry per cell).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace uam_vehicle_models {

/// Parameters of the lumped electrochemistry cell (defaults: one 18650-size cell, Daigle & Kulkarni 2013;
/// docs/battery.md lists the equations).
struct ElectrochemCellParams {
  double q_Mobile_C = 7600.0;         ///< mobile Li-ion charge [C]
  double x_nMax = 0.6;                ///< max mole fraction, negative electrode [-]
  double x_nMin = 0.0;                ///< min mole fraction, negative electrode [-]
  double x_pMax = 1.0;                ///< max mole fraction, positive electrode [-]
  double x_pMin = 0.4;                ///< min mole fraction, positive electrode [-]
  double R_o_ohm = 0.117215;          ///< lumped ohmic resistance [ohm]
  double alpha = 0.5;                 ///< Butler-Volmer symmetry factor [-]
  double S_n_m2 = 0.000437545;        ///< negative electrode surface area [m^2]
  double S_p_m2 = 0.00030962;         ///< positive electrode surface area [m^2]
  double k_n = 2120.96;               ///< negative electrode reaction rate constant [A/m^2]
  double k_p = 248898.0;              ///< positive electrode reaction rate constant [A/m^2]
  double Vol_m3 = 2e-5;               ///< electrode volume [m^3]
  double VolS_fraction = 0.1;         ///< surface share of the volume [-]
  double t_Diffusion_s = 7e6;         ///< diffusion time constant [s]
  double t_o_s = 6.08671;             ///< ohmic overpotential time constant [s]
  double t_sn_s = 1001.38;            ///< negative surface overpotential time constant [s]
  double t_sp_s = 46.4311;            ///< positive surface overpotential time constant [s]
  double U0_p_V = 4.03;               ///< positive electrode reference potential [V]
  double U0_n_V = 0.01;               ///< negative electrode reference potential [V]
  /// Redlich-Kister coefficients of the positive electrode [J/mol].
  std::array<double, 13> A_p = {-31593.7, 0.106747, 24606.4, -78561.9, 13317.9,  307387.0, 84916.1,
                                -1.07469e6, 2285.04, 990894.0,  283920.0, -161513.0, -469218.0};
  /// Redlich-Kister coefficients of the negative electrode [J/mol].
  std::array<double, 13> A_n = {86.19, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double V_EOD_V = 3.0;               ///< end-of-discharge voltage [V]
  double V_dropoff_V = 0.1;           ///< voltage span of the SoC's voltage term [V]
  double t_b0_K = 292.1;              ///< ambient (and initial) temperature [K]
  double m_C = 37.04;                 ///< lumped heat capacity term [J/K per the model's units]
  double tau_s = 100.0;               ///< thermal time constant [s]
  bool aging = false;                 ///< q_Mobile, t_Diffusion and R_o evolve with |i| (Daigle & Kulkarni 2016)
  double w_q = -1e-2;                 ///< d q_Mobile / d|charge| [C/C]
  double w_d = 1e-2;                  ///< d t_Diffusion / d|charge| [s/C]
  double w_r = 1e-6;                  ///< d R_o / d|charge| [ohm/C]
  double q_Mobile_EOL_C = 5320.0;     ///< end of life below this q_Mobile [C]
};

/// Throws std::invalid_argument naming the first non-physical field ("cell_<field>").
void validateElectrochemCellParams(const ElectrochemCellParams& params);

/// Parameters of the resistance cell: open-circuit voltage cellOpenCircuitVoltage(charge fraction)
/// (battery.h) in series with a resistance; defaults sized like the electrochemistry cell.
struct ResistanceCellParams {
  double capacity_Ah = 7600.0 / 3600.0;  ///< usable charge [Ah]
  double resistance_ohm = 0.117215;      ///< series resistance [ohm]
  double V_EOD_V = 3.0;                  ///< end-of-discharge voltage [V]
  double V_dropoff_V = 0.1;              ///< voltage span of the SoC's voltage term [V]
};

/// Throws std::invalid_argument naming the first non-physical field ("cell_<field>").
void validateResistanceCellParams(const ResistanceCellParams& params);

/// State of one cell: the model's stateNames(), in that order.
using CellState = std::vector<double>;
/// States of many cells: one array per state variable (stateNames() order), one entry per cell.
using CellStateBatch = std::vector<Eigen::ArrayXd>;

/// Per-cell flags of a batch (one entry per cell).
using CellMask = Eigen::Array<bool, Eigen::Dynamic, 1>;

/// One step of a power schedule shared by the cells of a batch.
struct PowerStep {
  double dt_s;     ///< step length [s]
  double power_W;  ///< power before the per-cell scale [W]
};

/// A Li-ion cell model. Input current i [A] > 0 discharges. step() is one explicit Euler step
/// (state derivatives at the step's start); charges (and temperature) are clamped at >= 0 after it.
/// Cells of a batch differ only by their states; capacity and resistance are states so that every
/// cell may have its own (and ageing can move them).
class CellModel {
 public:
  virtual ~CellModel() = default;

  /// "electrochem" or "resistance".
  virtual std::string kind() const = 0;
  /// Names of the state variables (CellState order).
  virtual std::vector<std::string> stateNames() const = 0;
  /// True when the ageing states evolve (endOfLifeState() can fall below 1).
  virtual bool agingEnabled() const = 0;
  /// End-of-discharge voltage [V]: end of discharge when the voltage is below it.
  virtual double endOfDischargeVoltage_V() const = 0;
  /// Nominal (new-cell) usable charge [C].
  virtual double nominalCharge_C() const = 0;

  /// Cell at rest with charge fraction @p charge_fraction in [0, 1] (1 = full, 0 = the minimum mole
  /// fraction / empty), capacity and resistance multiplied by the given scales.
  virtual CellState restState(double charge_fraction, double capacity_scale = 1.0,
                              double resistance_scale = 1.0) const = 0;
  /// Terminal voltage of the state [V].
  virtual double voltage_V(const CellState& state) const = 0;
  /// End-of-discharge event state (the paper's SoC): clip(min(charge fraction, (v - V_EOD) / V_dropoff), 0, 1).
  virtual double stateOfCharge(const CellState& state, double voltage_V) const = 0;
  /// End-of-life event state in [0, 1] (1 when new or without ageing).
  virtual double endOfLifeState(const CellState& state) const = 0;
  /// Cell temperature [K]; NaN for a model without a thermal state.
  virtual double temperature_K(const CellState& state) const = 0;
  /// One explicit Euler step of @p dt_s [s] at current @p current_A [A].
  virtual void step(CellState& state, double current_A, double dt_s) const = 0;

  /// restState() for every entry of the arrays (same sizes).
  virtual CellStateBatch restStates(const Eigen::ArrayXd& charge_fraction, const Eigen::ArrayXd& capacity_scale,
                                    const Eigen::ArrayXd& resistance_scale) const = 0;
  /// voltage_V() per cell [V].
  virtual Eigen::ArrayXd voltages_V(const CellStateBatch& states) const = 0;
  /// stateOfCharge() per cell.
  virtual Eigen::ArrayXd statesOfCharge(const CellStateBatch& states, const Eigen::ArrayXd& voltage_V) const = 0;
  /// step() for every cell, cell k at current_A[k].
  virtual void stepBatch(CellStateBatch& states, const Eigen::ArrayXd& current_A, double dt_s) const = 0;
  /// stepBatch(), then voltages_V() of the new states into @p voltage_V [V] (resized to the number of cells;
  /// no allocation when it has that size), in one pass over the states.
  virtual void stepBatchWithVoltages(CellStateBatch& states, const Eigen::ArrayXd& current_A, double dt_s,
                                     Eigen::ArrayXd& voltage_V) const = 0;
  /// The cells through @p steps at power: in each step cell k draws
  /// current_A = (power_W * power_scale[k]) / voltage_V[k] (its voltage before the step) while drawing[k], else 0,
  /// as stepBatchWithVoltages(); after a step whose voltage is below @p cutoff_V (or NaN) drawing[k] turns false
  /// for good. On entry @p voltage_V holds the voltages of @p states; on return those after the last step.
  /// @throws std::invalid_argument if the arrays differ in size.
  virtual void dischargeBatchAtPower(CellStateBatch& states, const std::vector<PowerStep>& steps,
                                     const Eigen::ArrayXd& power_scale, double cutoff_V, Eigen::ArrayXd& voltage_V,
                                     CellMask& drawing) const;
};

/// Lumped electrochemistry cell. @throws std::invalid_argument if validateElectrochemCellParams() rejects @p params.
std::unique_ptr<CellModel> makeElectrochemCell(const ElectrochemCellParams& params = {});
/// Resistance cell. @throws std::invalid_argument if validateResistanceCellParams() rejects @p params.
std::unique_ptr<CellModel> makeResistanceCell(const ResistanceCellParams& params = {});

}  // namespace uam_vehicle_models
