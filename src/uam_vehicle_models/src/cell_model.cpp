// Cell models (docs/battery.md): one set of dynamics per model, written once for one cell and for many
// cells advancing together (the electrochemistry cell through the SIMD kernels of electrochem_kernel.cpp).
#include <uam_vehicle_models/cell_model.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <uam_vehicle_models/battery.h>

#include "electrochem_kernel.h"
#include "model_util.h"

namespace uam_vehicle_models {
namespace detail {
namespace {
namespace scalar {  // the electrochemistry equations for one cell, with the C library's sqrt, log and pow
inline double sqrtOf(double x) { return std::sqrt(x); }
inline double logOf(double x) { return std::log(x); }
inline double powOf(double x, double exponent) { return exponent == 0.5 ? std::sqrt(x) : std::pow(x, exponent); }
inline double loadOf(const double* p) { return *p; }
inline void storeOf(double* p, double x) { *p = x; }
#include "electrochem_equations.inc"
}  // namespace scalar
}  // namespace
}  // namespace detail

using detail::require;
using detail::requireNonNegative;
using detail::requirePositive;
using Eigen::ArrayXd;

namespace {

void checkDischargeSizes(Eigen::Index cells, const ArrayXd& power_scale, const ArrayXd& voltage_V,
                         const CellMask& drawing) {
  if (power_scale.size() != cells || voltage_V.size() != cells || drawing.size() != cells) {
    throw std::invalid_argument("dischargeBatchAtPower: as many power scales, voltages and flags as cells needed");
  }
}

// ---- elementwise helpers for double and Eigen arrays (rest states, SoC, the resistance cell) ----
template <class D>
using Plain = typename D::PlainObject;

inline void clampNonNegative(double& x) { x = std::max(x, 0.0); }
template <class D>
void clampNonNegative(Eigen::ArrayBase<D>& x) { x.derived() = x.max(0.0); }
inline double minOf(double a, double b) { return std::min(a, b); }
template <class D>
Plain<D> minOf(const Eigen::ArrayBase<D>& a, const Eigen::ArrayBase<D>& b) { return a.min(b); }
inline double clip01(double x) { return std::clamp(x, 0.0, 1.0); }
template <class D>
Plain<D> clip01(const Eigen::ArrayBase<D>& x) { return x.max(0.0).min(1.0); }
template <class D>
Plain<D> openCircuitOf(const Eigen::ArrayBase<D>& charge_fraction) {
  return charge_fraction.unaryExpr([](double c) { return cellOpenCircuitVoltage(c); });
}
inline double filled(double value, const double&) { return value; }
template <class D>
Plain<D> filled(double value, const Eigen::ArrayBase<D>& like) { return Plain<D>::Constant(like.size(), value); }

constexpr double kGasConstant = 8.3144621;  // R [J/(mol K)]
constexpr double kFaraday = 96487.0;        // F [C/mol]

/// Lumped electrochemistry cell (Daigle & Kulkarni 2013; ageing: Daigle & Kulkarni 2016). The equations are
/// electrochem_equations.inc: here for one cell, in electrochem_kernel.cpp for SIMD lanes of cells.
class ElectrochemDynamics {
 public:
  static constexpr int kCount = detail::kElectrochemStates;
  static constexpr const char* kKind = "electrochem";

  explicit ElectrochemDynamics(const ElectrochemCellParams& p)
      : p_(p), c_(detail::electrochemConstants(p)), simd_(detail::fastestSimdPath()) {}

  static std::vector<std::string> names() {
    return {"q_nB_C", "q_nS_C", "q_pB_C", "q_pS_C", "V_o_V", "V_sn_V", "V_sp_V", "t_b_K",
            "q_Mobile_C", "t_Diffusion_s", "R_o_ohm"};
  }
  bool aging() const { return p_.aging; }
  double eodVoltage() const { return p_.V_EOD_V; }
  double nominalCharge() const { return p_.q_Mobile_C; }

  template <class T>
  void rest(std::vector<T>& s, const T& charge_fraction, const T& capacity_scale, const T& resistance_scale) const {
    using namespace detail;
    s.assign(kCount, T());
    s[qMobile] = p_.q_Mobile_C * capacity_scale;
    const T q_max = s[qMobile] / (p_.x_nMax - p_.x_nMin);
    const T x_n = p_.x_nMin + charge_fraction * (p_.x_nMax - p_.x_nMin);
    const T x_p = p_.x_pMax - charge_fraction * (p_.x_pMax - p_.x_pMin);
    s[qnS] = q_max * x_n * p_.VolS_fraction;
    s[qnB] = q_max * x_n * (1.0 - p_.VolS_fraction);
    s[qpS] = q_max * x_p * p_.VolS_fraction;
    s[qpB] = q_max * x_p * (1.0 - p_.VolS_fraction);
    s[Vo] = filled(0.0, charge_fraction);
    s[Vsn] = filled(0.0, charge_fraction);
    s[Vsp] = filled(0.0, charge_fraction);
    s[tb] = filled(p_.t_b0_K, charge_fraction);
    s[tDiffusion] = filled(p_.t_Diffusion_s, charge_fraction);
    s[Ro] = p_.R_o_ohm * resistance_scale;
  }

  double voltage(const CellState& s) const { return detail::scalar::electrochemVoltage(c_, s.data()); }
  void voltages(const CellStateBatch& s, ArrayXd& v) const {
    std::array<const double*, kCount> arrays;
    for (int j = 0; j < kCount; ++j) arrays[j] = s[j].data();
    detail::electrochemVoltageBatch(c_, arrays.data(), v.data(), v.size(), simd_);
  }

  template <class T>
  T stateOfCharge(const std::vector<T>& s, const T& v) const {
    const T q_n_max = s[detail::qMobile] * (p_.x_nMax / (p_.x_nMax - p_.x_nMin));
    return clip01(minOf(T((s[detail::qnS] + s[detail::qnB]) / q_n_max), T((v - p_.V_EOD_V) / p_.V_dropoff_V)));
  }

  template <class T>
  T endOfLife(const std::vector<T>& s) const {
    return clip01(T((s[detail::qMobile] - p_.q_Mobile_EOL_C) / (p_.q_Mobile_C - p_.q_Mobile_EOL_C)));
  }

  void step(CellState& s, double i, double dt) const { detail::scalar::electrochemStep(c_, s.data(), i, dt); }
  /// With @p v (not null) also the voltages after the step, in the same pass.
  void stepBatch(CellStateBatch& s, const ArrayXd& i, double dt, ArrayXd* v = nullptr) const {
    std::array<double*, kCount> arrays;
    for (int j = 0; j < kCount; ++j) arrays[j] = s[j].data();
    detail::electrochemStepBatch(c_, arrays.data(), i.data(), dt, i.size(), simd_, v ? v->data() : nullptr);
  }
  void discharge(CellStateBatch& s, const std::vector<PowerStep>& steps, const ArrayXd& power_scale, double cutoff_V,
                 ArrayXd& v, CellMask& drawing) const {
    std::array<double*, kCount> arrays;
    for (int j = 0; j < kCount; ++j) arrays[j] = s[j].data();
    std::vector<double> dt(steps.size()), power(steps.size());
    for (std::size_t m = 0; m < steps.size(); ++m) {
      dt[m] = steps[m].dt_s;
      power[m] = steps[m].power_W;
    }
    detail::electrochemDischargeBatch(c_, arrays.data(), v.size(), dt.data(), power.data(),
                                      static_cast<std::ptrdiff_t>(steps.size()), power_scale.data(), cutoff_V, v.data(),
                                      drawing.data(), simd_);
  }

 /// Coefficients b_m (m = 0..13, of y^m, y = 2x - 1) of the Redlich-Kister expansion
  /// RK(A, x) = sum_k (A_k / F) [(2x - 1)^(k+1) - 2 x k (1 - x) (2x - 1)^(k-1)]: with x (1 - x) = (1 - y^2) / 4,
  /// term k is c_k [(1 + k/2) y^(k+1) - (k/2) y^(k-1)], c_k = A_k / F (term 0: c_0 y).
  static std::array<double, 14> redlichKisterPolynomial(const std::array<double, 13>& a) {
    std::array<double, 14> b{};
    b[1] = a[0] / kFaraday;
    for (int k = 1; k < 13; ++k) {
      const double c = a[k] / kFaraday;
      b[k + 1] += c * (1.0 + 0.5 * k);
      b[k - 1] -= c * 0.5 * k;
    }
    return b;
  }
  /// Highest non-zero coefficient (0 for the zero polynomial).
  static int degree(const std::array<double, 14>& b) {
    int top = 13;
    while (top > 0 && b[top] == 0.0) --top;
    return top;
  }

 private:
  ElectrochemCellParams p_;
  detail::ElectrochemConstants c_;
  detail::SimdPath simd_;  // batch kernel: AVX2 + FMA when the CPU has them, else SSE2
};

/// Resistance cell: v = OCV(charge fraction) - i R, the drop i R held from the last step.
class ResistanceDynamics {
 public:
  enum Index { charge, drop, capacity, resistance, kCount };
  static constexpr const char* kKind = "resistance";

  explicit ResistanceDynamics(const ResistanceCellParams& p) : p_(p) { validateResistanceCellParams(p_); }

  static std::vector<std::string> names() { return {"charge_fraction", "V_drop_V", "capacity_C", "R_ohm"}; }
  bool aging() const { return false; }
  double eodVoltage() const { return p_.V_EOD_V; }
  double nominalCharge() const { return p_.capacity_Ah * 3600.0; }

  template <class T>
  void rest(std::vector<T>& s, const T& charge_fraction, const T& capacity_scale, const T& resistance_scale) const {
    s.assign(kCount, T());
    s[charge] = charge_fraction;
    s[drop] = filled(0.0, charge_fraction);
    s[capacity] = (p_.capacity_Ah * 3600.0) * capacity_scale;
    s[resistance] = p_.resistance_ohm * resistance_scale;
  }
  double voltage(const CellState& s) const { return cellOpenCircuitVoltage(s[charge]) - s[drop]; }
  void voltages(const CellStateBatch& s, ArrayXd& v) const { v = openCircuitOf(s[charge]) - s[drop]; }
  template <class T>
  T stateOfCharge(const std::vector<T>& s, const T& v) const {
    return clip01(minOf(s[charge], T((v - p_.V_EOD_V) / p_.V_dropoff_V)));
  }
  template <class T>
  T endOfLife(const std::vector<T>& s) const {
    return filled(1.0, s[charge]);
  }
  template <class T>
  void step(std::vector<T>& s, const T& i, double dt) const {
    s[charge] -= dt * i / s[capacity];
    s[drop] = i * s[resistance];
    clampNonNegative(s[charge]);
  }
  void stepBatch(CellStateBatch& s, const ArrayXd& i, double dt, ArrayXd* v = nullptr) const {
    step(s, i, dt);
    if (v) voltages(s, *v);
  }

 private:
  ResistanceCellParams p_;
};

/// CellModel over one Dynamics (scalar and batch entry points share the dynamics' templates).
template <class Dynamics>
class DynamicsCellModel final : public CellModel {
 public:
  explicit DynamicsCellModel(const Dynamics& dynamics) : d_(dynamics) {}

  std::string kind() const override { return Dynamics::kKind; }
  std::vector<std::string> stateNames() const override { return Dynamics::names(); }
  bool agingEnabled() const override { return d_.aging(); }
  double endOfDischargeVoltage_V() const override { return d_.eodVoltage(); }
  double nominalCharge_C() const override { return d_.nominalCharge(); }

  CellState restState(double charge_fraction, double capacity_scale, double resistance_scale) const override {
    CellState s;
    d_.rest(s, charge_fraction, capacity_scale, resistance_scale);
    return s;
  }
  double voltage_V(const CellState& s) const override { return d_.voltage(checked(s)); }
  double stateOfCharge(const CellState& s, double v) const override { return d_.stateOfCharge(checked(s), v); }
  double endOfLifeState(const CellState& s) const override { return d_.endOfLife(checked(s)); }
  double temperature_K(const CellState& s) const override {
    checked(s);
    if constexpr (std::is_same_v<Dynamics, ElectrochemDynamics>) {
      return s[detail::tb];
    } else {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
  void step(CellState& s, double i, double dt) const override { d_.step(checked(s), i, dt); }

  CellStateBatch restStates(const ArrayXd& charge_fraction, const ArrayXd& capacity_scale,
                            const ArrayXd& resistance_scale) const override {
    if (capacity_scale.size() != charge_fraction.size() || resistance_scale.size() != charge_fraction.size()) {
      throw std::invalid_argument("restStates: the arrays differ in size");
    }
    CellStateBatch s;
    d_.rest(s, charge_fraction, capacity_scale, resistance_scale);
    return s;
  }
  ArrayXd voltages_V(const CellStateBatch& s) const override {
    ArrayXd v(checkedBatch(s));
    d_.voltages(s, v);
    return v;
  }
  ArrayXd statesOfCharge(const CellStateBatch& s, const ArrayXd& v) const override {
    if (checkedBatch(s) != v.size()) throw std::invalid_argument("statesOfCharge: as many voltages as cells needed");
    return d_.stateOfCharge(s, v);
  }
  void stepBatch(CellStateBatch& s, const ArrayXd& i, double dt) const override {
    if (checkedBatch(s) != i.size()) throw std::invalid_argument("stepBatch: as many currents as cells needed");
    d_.stepBatch(s, i, dt);
  }
  void stepBatchWithVoltages(CellStateBatch& s, const ArrayXd& i, double dt, ArrayXd& v) const override {
    if (checkedBatch(s) != i.size()) throw std::invalid_argument("stepBatch: as many currents as cells needed");
    v.resize(i.size());
    d_.stepBatch(s, i, dt, &v);
  }
  void dischargeBatchAtPower(CellStateBatch& s, const std::vector<PowerStep>& steps, const ArrayXd& power_scale,
                             double cutoff_V, ArrayXd& v, CellMask& drawing) const override {
    if constexpr (std::is_same_v<Dynamics, ElectrochemDynamics>) {
      checkDischargeSizes(checkedBatch(s), power_scale, v, drawing);
      d_.discharge(s, steps, power_scale, cutoff_V, v, drawing);
    } else {
      CellModel::dischargeBatchAtPower(s, steps, power_scale, cutoff_V, v, drawing);
    }
  }

 private:
  /// Number of cells of a batch whose arrays all have the same size.
  static Eigen::Index checkedBatch(const CellStateBatch& s) {
    checked(s);
    for (const ArrayXd& a : s) {
      if (a.size() != s[0].size()) throw std::invalid_argument(std::string(Dynamics::kKind) + " cell: the state arrays differ in size");
    }
    return s[0].size();
  }
  template <class State>
  static State& checked(State& s) {
    if (s.size() != Dynamics::kCount) {
      throw std::invalid_argument(std::string(Dynamics::kKind) + " cell: a state has " +
                                  std::to_string(Dynamics::kCount) + " variables (got " + std::to_string(s.size()) +
                                  ")");
    }
    return s;
  }
  Dynamics d_;
};

}  // namespace

void CellModel::dischargeBatchAtPower(CellStateBatch& states, const std::vector<PowerStep>& steps,
                                      const ArrayXd& power_scale, double cutoff_V, ArrayXd& voltage_V,
                                      CellMask& drawing) const {
  checkDischargeSizes(states.empty() ? 0 : states[0].size(), power_scale, voltage_V, drawing);
  ArrayXd current(power_scale.size());
  for (const PowerStep& step : steps) {
    current = drawing.select((step.power_W * power_scale) / voltage_V, 0.0);
    stepBatchWithVoltages(states, current, step.dt_s, voltage_V);
    drawing = drawing && (voltage_V >= cutoff_V);
  }
}

void validateElectrochemCellParams(const ElectrochemCellParams& p) {
  requirePositive("cell_q_Mobile_C", p.q_Mobile_C);
  require(std::isfinite(p.x_nMin) && p.x_nMin >= 0.0 && p.x_nMin < p.x_nMax && p.x_nMax <= 1.0, "cell_x_nMax",
          "in (x_nMin, 1]", p.x_nMax);
  require(std::isfinite(p.x_pMin) && p.x_pMin > 0.0 && p.x_pMin < p.x_pMax && p.x_pMax <= 1.0, "cell_x_pMin",
          "in (0, x_pMax)", p.x_pMin);
  requireNonNegative("cell_R_o_ohm", p.R_o_ohm);
  require(std::isfinite(p.alpha) && p.alpha > 0.0 && p.alpha < 1.0, "cell_alpha", "in (0, 1)", p.alpha);
  requirePositive("cell_S_n_m2", p.S_n_m2);
  requirePositive("cell_S_p_m2", p.S_p_m2);
  requirePositive("cell_k_n", p.k_n);
  requirePositive("cell_k_p", p.k_p);
  requirePositive("cell_Vol_m3", p.Vol_m3);
  require(std::isfinite(p.VolS_fraction) && p.VolS_fraction > 0.0 && p.VolS_fraction < 1.0, "cell_VolS_fraction",
          "in (0, 1)", p.VolS_fraction);
  requirePositive("cell_t_Diffusion_s", p.t_Diffusion_s);
  requirePositive("cell_t_o_s", p.t_o_s);
  requirePositive("cell_t_sn_s", p.t_sn_s);
  requirePositive("cell_t_sp_s", p.t_sp_s);
  detail::requireFinite("cell_U0_p_V", p.U0_p_V);
  detail::requireFinite("cell_U0_n_V", p.U0_n_V);
  for (double a : p.A_p) detail::requireFinite("cell_A_p", a);
  for (double a : p.A_n) detail::requireFinite("cell_A_n", a);
  requirePositive("cell_V_EOD_V", p.V_EOD_V);
  requirePositive("cell_V_dropoff_V", p.V_dropoff_V);
  requirePositive("cell_t_b0_K", p.t_b0_K);
  requirePositive("cell_m_C", p.m_C);
  requirePositive("cell_tau_s", p.tau_s);
  detail::requireFinite("cell_w_q", p.w_q);
  detail::requireFinite("cell_w_d", p.w_d);
  detail::requireFinite("cell_w_r", p.w_r);
  require(std::isfinite(p.q_Mobile_EOL_C) && p.q_Mobile_EOL_C >= 0.0 && p.q_Mobile_EOL_C < p.q_Mobile_C,
          "cell_q_Mobile_EOL_C", "in [0, q_Mobile_C)", p.q_Mobile_EOL_C);
}

detail::ElectrochemConstants detail::electrochemConstants(const ElectrochemCellParams& p) {
  validateElectrochemCellParams(p);
  detail::ElectrochemConstants c;
  const double vol_s = p.VolS_fraction * p.Vol_m3;
  c.inv_vol_s = 1.0 / vol_s;
  c.inv_vol_b = 1.0 / (p.Vol_m3 - vol_s);
  c.surface_share = p.VolS_fraction / (p.x_nMax - p.x_nMin);
  c.thermal_V_per_K = kGasConstant / kFaraday;
  c.surface_V_per_K = kGasConstant / (kFaraday * p.alpha);
  c.alpha = p.alpha;
  c.asinh_n_per_A = 1.0 / (2.0 * p.S_n_m2 * p.k_n);
  c.asinh_p_per_A = 1.0 / (2.0 * p.S_p_m2 * p.k_p);
  c.inv_t_o = 1.0 / p.t_o_s;
  c.inv_t_sn = 1.0 / p.t_sn_s;
  c.inv_t_sp = 1.0 / p.t_sp_s;
  c.heating_K_per_J = 1.0 / p.m_C;
  c.inv_tau = 1.0 / p.tau_s;
  c.t_b0_K = p.t_b0_K;
  c.U0_V = p.U0_p_V - p.U0_n_V;
  c.rk_p = ElectrochemDynamics::redlichKisterPolynomial(p.A_p);
  c.rk_n = ElectrochemDynamics::redlichKisterPolynomial(p.A_n);
  c.rk_p_degree = ElectrochemDynamics::degree(c.rk_p);
  c.rk_n_degree = ElectrochemDynamics::degree(c.rk_n);
  c.aging = p.aging;
  c.w_q = p.w_q;
  c.w_d = p.w_d;
  c.w_r = p.w_r;
  return c;
}

void validateResistanceCellParams(const ResistanceCellParams& p) {
  requirePositive("cell_capacity_Ah", p.capacity_Ah);
  requireNonNegative("cell_resistance_ohm", p.resistance_ohm);
  require(std::isfinite(p.V_EOD_V) && p.V_EOD_V > 0.0 && p.V_EOD_V < cellOpenCircuitVoltage(1.0), "cell_V_EOD_V",
          "in (0, 4.2) V", p.V_EOD_V);
  requirePositive("cell_V_dropoff_V", p.V_dropoff_V);
}

std::unique_ptr<CellModel> makeElectrochemCell(const ElectrochemCellParams& params) {
  return std::make_unique<DynamicsCellModel<ElectrochemDynamics>>(ElectrochemDynamics(params));
}

std::unique_ptr<CellModel> makeResistanceCell(const ResistanceCellParams& params) {
  return std::make_unique<DynamicsCellModel<ResistanceDynamics>>(ResistanceDynamics(params));
}

}  // namespace uam_vehicle_models
