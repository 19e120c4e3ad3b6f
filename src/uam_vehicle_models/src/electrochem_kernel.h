// Lumped electrochemistry cell (docs/battery.md): folded constants and the batch kernels (internal, not
// installed). The equations are written once (electrochem_equations.inc) for one cell (double) and for
// SIMD lanes of cells (GCC vector types: SSE2 on every x86-64, AVX2 + FMA selected at run time).
#pragma once

#include <array>
#include <cstddef>

#include <uam_vehicle_models/cell_model.h>

namespace uam_vehicle_models {
namespace detail {

/// Parameters of the cell with the constants of the equations folded in (electrochemConstants()).
struct ElectrochemConstants {
  double inv_vol_b = 0.0;          ///< 1 / bulk volume [1/m^3]
  double inv_vol_s = 0.0;          ///< 1 / surface volume [1/m^3]
  double surface_share = 0.0;      ///< VolS_fraction / (x_nMax - x_nMin): q_S,max = q_Mobile * surface_share
  double thermal_V_per_K = 0.0;    ///< R / F [V/K] (Nernst term)
  double surface_V_per_K = 0.0;    ///< R / (F alpha) [V/K] (Butler-Volmer overpotentials)
  double alpha = 0.5;              ///< Butler-Volmer symmetry factor [-]
  double asinh_n_per_A = 0.0;      ///< 1 / (2 S_n k_n) [1/A]: asinh argument i / (2 S_n k_n (x(1-x))^alpha)
  double asinh_p_per_A = 0.0;      ///< 1 / (2 S_p k_p) [1/A]
  double inv_t_o = 0.0, inv_t_sn = 0.0, inv_t_sp = 0.0;  ///< 1 / overpotential time constants [1/s]
  double heating_K_per_J = 0.0;    ///< 1 / m_C [K/J]
  double inv_tau = 0.0;            ///< 1 / thermal time constant [1/s]
  double t_b0_K = 0.0;             ///< ambient temperature [K]
  double U0_V = 0.0;               ///< U0_p - U0_n [V]
  std::array<double, 14> rk_p{}, rk_n{};  ///< Redlich-Kister polynomials in y = 2x - 1 [V]
  int rk_p_degree = 0, rk_n_degree = 0;   ///< highest non-zero coefficient of each
  bool aging = false;
  double w_q = 0.0, w_d = 0.0, w_r = 0.0;  ///< ageing rates per |charge| [C/C, s/C, ohm/C]
};

/// The constants of @p params. @throws std::invalid_argument if validateElectrochemCellParams() rejects it.
ElectrochemConstants electrochemConstants(const ElectrochemCellParams& params);

/// State variables of the cell, in CellState order.
enum ElectrochemIndex { qnB, qnS, qpB, qpS, Vo, Vsn, Vsp, tb, qMobile, tDiffusion, Ro, kElectrochemStates };

/// Instruction set of a batch kernel.
enum class SimdPath { Baseline, Avx2Fma };

/// Avx2Fma when the CPU runs AVX2 and FMA, else Baseline (SSE2).
SimdPath fastestSimdPath();
/// True when @p path runs on this CPU.
bool simdPathSupported(SimdPath path);

/// One explicit Euler step of @p n cells: states[j][k] is state j of cell k, current_A[k] its current [A];
/// with @p voltage_V (not null) also the terminal voltages after the step [V], in the same pass.
void electrochemStepBatch(const ElectrochemConstants& c, double* const* states, const double* current_A, double dt_s,
                          std::ptrdiff_t n, SimdPath path, double* voltage_V = nullptr);
/// CellModel::dischargeBatchAtPower() of @p n cells (states as for electrochemStepBatch()): @p count steps of
/// dt_s[m] [s] at power_W[m] [W] times power_scale[k]; voltage_V[k] [V] and drawing[k] in and out.
void electrochemDischargeBatch(const ElectrochemConstants& c, double* const* states, std::ptrdiff_t n,
                               const double* dt_s, const double* power_W, std::ptrdiff_t count,
                               const double* power_scale, double cutoff_V, double* voltage_V, bool* drawing,
                               SimdPath path);
/// Terminal voltages [V] of @p n cells into voltage_V[k].
void electrochemVoltageBatch(const ElectrochemConstants& c, const double* const* states, double* voltage_V,
                             std::ptrdiff_t n, SimdPath path);

}  // namespace detail
}  // namespace uam_vehicle_models
