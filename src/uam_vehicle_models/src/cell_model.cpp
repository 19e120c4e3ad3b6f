// Cell models (docs/battery.md): one set of dynamics per model, written once for a scalar (one cell)
// and for Eigen arrays (many cells advancing together).
#include <uam_vehicle_models/cell_model.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <uam_vehicle_models/battery.h>

#include "model_util.h"

namespace uam_vehicle_models {

using detail::require;
using detail::requireNonNegative;
using detail::requirePositive;
using Eigen::ArrayXd;

namespace {

// ---- elementwise math for double and ArrayXd ----
inline double sqrtOf(double x) { return std::sqrt(x); }
inline ArrayXd sqrtOf(const ArrayXd& x) { return x.sqrt(); }
inline double logOf(double x) { return std::log(x); }
inline ArrayXd logOf(const ArrayXd& x) { return x.log(); }
// asinh(x) = sign(x) ln(|x| + sqrt(x^2 + 1)), the same formula for scalars and arrays (Eigen's array asinh
// is not vectorized).
inline double asinhOf(double x) { return std::copysign(std::log(std::fabs(x) + std::sqrt(x * x + 1.0)), x); }
inline ArrayXd asinhOf(const ArrayXd& x) {
  const ArrayXd magnitude = (x.abs() + (x * x + 1.0).sqrt()).log();
  return (x < 0.0).select(-magnitude, magnitude);
}
inline double powOf(double x, double e) { return e == 0.5 ? std::sqrt(x) : std::pow(x, e); }
inline ArrayXd powOf(const ArrayXd& x, double e) { return e == 0.5 ? ArrayXd(x.sqrt()) : ArrayXd(x.pow(e)); }
inline double absOf(double x) { return std::fabs(x); }
inline ArrayXd absOf(const ArrayXd& x) { return x.abs(); }
inline void clampNonNegative(double& x) { x = std::max(x, 0.0); }
inline void clampNonNegative(ArrayXd& x) { x = x.max(0.0); }
inline double minOf(double a, double b) { return std::min(a, b); }
inline ArrayXd minOf(const ArrayXd& a, const ArrayXd& b) { return a.min(b); }
inline double clip01(double x) { return std::clamp(x, 0.0, 1.0); }
inline ArrayXd clip01(const ArrayXd& x) { return x.max(0.0).min(1.0); }
inline double openCircuitOf(double charge_fraction) { return cellOpenCircuitVoltage(charge_fraction); }
inline ArrayXd openCircuitOf(const ArrayXd& charge_fraction) {
  return charge_fraction.unaryExpr([](double c) { return cellOpenCircuitVoltage(c); });
}
inline double filled(double value, const double&) { return value; }
inline ArrayXd filled(double value, const ArrayXd& like) { return ArrayXd::Constant(like.size(), value); }

constexpr double kGasConstant = 8.3144621;  // R [J/(mol K)]
constexpr double kFaraday = 96487.0;        // F [C/mol]

/// Lumped electrochemistry cell (Daigle & Kulkarni 2013; ageing: Daigle & Kulkarni 2016).
class ElectrochemDynamics {
 public:
  enum Index { qnB, qnS, qpB, qpS, Vo, Vsn, Vsp, tb, qMobile, tDiffusion, Ro, kCount };
  static constexpr const char* kKind = "electrochem";

  explicit ElectrochemDynamics(const ElectrochemCellParams& p) : p_(p) {
    validateElectrochemCellParams(p_);
    for (int k = 1; k < 13; ++k) {
      rk_p_[k] = p_.A_p[k] / kFaraday;
      rk_n_[k] = p_.A_n[k] / kFaraday;
    }
  }

  static std::vector<std::string> names() {
    return {"q_nB_C", "q_nS_C", "q_pB_C", "q_pS_C", "V_o_V", "V_sn_V", "V_sp_V", "t_b_K",
            "q_Mobile_C", "t_Diffusion_s", "R_o_ohm"};
  }
  bool aging() const { return p_.aging; }
  double eodVoltage() const { return p_.V_EOD_V; }
  double nominalCharge() const { return p_.q_Mobile_C; }

  template <class T>
  void rest(std::vector<T>& s, const T& charge_fraction, const T& capacity_scale, const T& resistance_scale) const {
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

  template <class T>
  T voltage(const std::vector<T>& s) const {
    const T q_surface_max = s[qMobile] * (p_.VolS_fraction / (p_.x_nMax - p_.x_nMin));
    const T x_n = s[qnS] / q_surface_max;
    const T x_p = s[qpS] / q_surface_max;
    const T thermal = s[tb] * (kGasConstant / kFaraday);
    // V_ep - V_en with the two Nernst terms in one logarithm: ln((1 - x_p) x_n / (x_p (1 - x_n))).
    const T nernst = thermal * logOf(T(((1.0 - x_p) * x_n) / (x_p * (1.0 - x_n))));
    return (p_.U0_p_V - p_.U0_n_V) + nernst + redlichKister(p_.A_p, rk_p_, x_p) - redlichKister(p_.A_n, rk_n_, x_n) -
           s[Vo] - s[Vsn] - s[Vsp];
  }

  template <class T>
  T stateOfCharge(const std::vector<T>& s, const T& v) const {
    const T q_n_max = s[qMobile] * (p_.x_nMax / (p_.x_nMax - p_.x_nMin));
    return clip01(minOf(T((s[qnS] + s[qnB]) / q_n_max), T((v - p_.V_EOD_V) / p_.V_dropoff_V)));
  }

  template <class T>
  T endOfLife(const std::vector<T>& s) const {
    return clip01(T((s[qMobile] - p_.q_Mobile_EOL_C) / (p_.q_Mobile_C - p_.q_Mobile_EOL_C)));
  }

  template <class T>
  void step(std::vector<T>& s, const T& i, double dt) const {
    const double vol_s = p_.VolS_fraction * p_.Vol_m3, vol_b = p_.Vol_m3 - vol_s;
    const T q_surface_max = s[qMobile] * (p_.VolS_fraction / (p_.x_nMax - p_.x_nMin));
    const T qdot_n = (s[qnB] / vol_b - s[qnS] / vol_s) / s[tDiffusion];
    const T qdot_p = (s[qpB] / vol_b - s[qpS] / vol_s) / s[tDiffusion];
    const T x_n = s[qnS] / q_surface_max;
    const T x_p = s[qpS] / q_surface_max;
    const T v_part = s[tb] * (kGasConstant / (kFaraday * p_.alpha));
    const T j_n0 = p_.k_n * powOf(T((1.0 - x_n) * x_n), p_.alpha);
    const T j_p0 = p_.k_p * powOf(T((1.0 - x_p) * x_p), p_.alpha);
    const T d_vsn = (v_part * asinhOf(T(i / (2.0 * p_.S_n_m2 * j_n0))) - s[Vsn]) / p_.t_sn_s;
    const T d_vsp = (v_part * asinhOf(T(i / (2.0 * p_.S_p_m2 * j_p0))) - s[Vsp]) / p_.t_sp_s;
    const T d_vo = (i * s[Ro] - s[Vo]) / p_.t_o_s;
    const T d_tb = (s[Vo] + s[Vsn] + s[Vsp]) * i / p_.m_C + (p_.t_b0_K - s[tb]) / p_.tau_s;

    s[qnB] -= dt * qdot_n;
    s[qnS] += dt * (qdot_n - i);
    s[qpB] -= dt * qdot_p;
    s[qpS] += dt * (qdot_p + i);
    s[Vo] += dt * d_vo;
    s[Vsn] += dt * d_vsn;
    s[Vsp] += dt * d_vsp;
    s[tb] += dt * d_tb;
    if (p_.aging) {
      const T throughput = dt * absOf(i);
      s[qMobile] += p_.w_q * throughput;
      s[tDiffusion] += p_.w_d * throughput;
      s[Ro] += p_.w_r * throughput;
      for (int k : {qMobile, tDiffusion, Ro}) clampNonNegative(s[k]);
    }
    for (int k : {qnB, qnS, qpB, qpS, tb}) clampNonNegative(s[k]);
  }

 private:
  /// RK(A, x) = sum_k (A_k / F) [(2x - 1)^(k+1) - 2 x k (1 - x) (2x - 1)^(k-1)], as
  /// (A_0 / F) y + y^2 P(y) - 2 x (1 - x) P'(y) with y = 2x - 1, P(y) = sum_{k>=1} c_k y^(k-1),
  /// P'(y) = sum_{k>=1} k c_k y^(k-1) (Horner).
  template <class T>
  static T redlichKister(const std::array<double, 13>& a, const std::array<double, 13>& c, const T& x) {
    const T y = 2.0 * x - 1.0;
    int top = 12;
    while (top >= 1 && c[top] == 0.0) --top;
    T sum = (a[0] / kFaraday) * y;
    if (top < 1) return sum;
    T poly = filled(c[top], x), weighted = filled(top * c[top], x);
    for (int k = top - 1; k >= 1; --k) {
      poly = poly * y + c[k];
      weighted = weighted * y + k * c[k];
    }
    return sum + y * y * poly - 2.0 * x * (1.0 - x) * weighted;
  }

  ElectrochemCellParams p_;
  std::array<double, 13> rk_p_{}, rk_n_{};  // A_k / F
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
  template <class T>
  T voltage(const std::vector<T>& s) const {
    return openCircuitOf(s[charge]) - s[drop];
  }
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
      return s[ElectrochemDynamics::tb];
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
  ArrayXd voltages_V(const CellStateBatch& s) const override { return d_.voltage(checked(s)); }
  ArrayXd statesOfCharge(const CellStateBatch& s, const ArrayXd& v) const override {
    return d_.stateOfCharge(checked(s), v);
  }
  void stepBatch(CellStateBatch& s, const ArrayXd& i, double dt) const override { d_.step(checked(s), i, dt); }

 private:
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
