// Cell models (docs/battery.md): one set of dynamics per model, written once for a scalar (one cell)
// and for Eigen arrays (many cells advancing together).
#include <uam_vehicle_models/cell_model.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <uam_vehicle_models/battery.h>

#include "model_util.h"

namespace uam_vehicle_models {

using detail::require;
using detail::requireNonNegative;
using detail::requirePositive;
using Eigen::ArrayXd;

namespace {

// ---- elementwise math for double and Eigen arrays (dynamic, or fixed-size chunks) ----
template <class D>
using Plain = typename D::PlainObject;

inline double sqrtOf(double x) { return std::sqrt(x); }
template <class D>
Plain<D> sqrtOf(const Eigen::ArrayBase<D>& x) { return x.sqrt(); }
inline double logOf(double x) { return std::log(x); }
template <class D>
Plain<D> logOf(const Eigen::ArrayBase<D>& x) { return x.log(); }
// asinh(x) = sign(x) ln(|x| + sqrt(x^2 + 1)), the same formula for scalars and arrays (Eigen's array asinh
// is not vectorized).
inline double asinhOf(double x) { return std::copysign(std::log(std::fabs(x) + std::sqrt(x * x + 1.0)), x); }
template <class D>
Plain<D> asinhOf(const Eigen::ArrayBase<D>& x) {
  const Plain<D> magnitude = (x.abs() + (x.square() + 1.0).sqrt()).log();
  return (x < 0.0).select(-magnitude, magnitude);
}
inline double powOf(double x, double e) { return e == 0.5 ? std::sqrt(x) : std::pow(x, e); }
template <class D>
Plain<D> powOf(const Eigen::ArrayBase<D>& x, double e) { return e == 0.5 ? Plain<D>(x.sqrt()) : Plain<D>(x.pow(e)); }
inline double absOf(double x) { return std::fabs(x); }
template <class D>
Plain<D> absOf(const Eigen::ArrayBase<D>& x) { return x.abs(); }
inline void clampNonNegative(double& x) { x = std::max(x, 0.0); }
template <class D>
void clampNonNegative(Eigen::ArrayBase<D>& x) { x.derived() = x.max(0.0); }
inline double minOf(double a, double b) { return std::min(a, b); }
template <class D>
Plain<D> minOf(const Eigen::ArrayBase<D>& a, const Eigen::ArrayBase<D>& b) { return a.min(b); }
inline double clip01(double x) { return std::clamp(x, 0.0, 1.0); }
template <class D>
Plain<D> clip01(const Eigen::ArrayBase<D>& x) { return x.max(0.0).min(1.0); }
inline double openCircuitOf(double charge_fraction) { return cellOpenCircuitVoltage(charge_fraction); }
template <class D>
Plain<D> openCircuitOf(const Eigen::ArrayBase<D>& charge_fraction) {
  return charge_fraction.unaryExpr([](double c) { return cellOpenCircuitVoltage(c); });
}
inline double filled(double value, const double&) { return value; }
template <class D>
Plain<D> filled(double value, const Eigen::ArrayBase<D>& like) { return Plain<D>::Constant(like.size(), value); }

/// Element type of a state container (std::vector or std::array of double or arrays).
template <class State>
using ElementOf = std::decay_t<decltype(std::declval<State&>()[0])>;

/// Cells per chunk of a batch step: fixed-size arrays without heap temporaries.
constexpr int kChunk = 16;
using Chunk = Eigen::Array<double, kChunk, 1>;

constexpr double kGasConstant = 8.3144621;  // R [J/(mol K)]
constexpr double kFaraday = 96487.0;        // F [C/mol]

/// Lumped electrochemistry cell (Daigle & Kulkarni 2013; ageing: Daigle & Kulkarni 2016).
class ElectrochemDynamics {
 public:
  enum Index { qnB, qnS, qpB, qpS, Vo, Vsn, Vsp, tb, qMobile, tDiffusion, Ro, kCount };
  static constexpr const char* kKind = "electrochem";

  explicit ElectrochemDynamics(const ElectrochemCellParams& p)
      : p_(p), rk_p_(redlichKisterPolynomial(p.A_p)), rk_n_(redlichKisterPolynomial(p.A_n)) {
    validateElectrochemCellParams(p_);
    const double vol_s = p_.VolS_fraction * p_.Vol_m3;
    inv_vol_s_ = 1.0 / vol_s;
    inv_vol_b_ = 1.0 / (p_.Vol_m3 - vol_s);
    surface_share_ = p_.VolS_fraction / (p_.x_nMax - p_.x_nMin);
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

  template <class State, class T = ElementOf<State>>
  T voltage(const State& s) const {
    const T inv_q_surface_max = 1.0 / (s[qMobile] * surface_share_);
    const T x_n = s[qnS] * inv_q_surface_max;
    const T x_p = s[qpS] * inv_q_surface_max;
    const T thermal = s[tb] * (kGasConstant / kFaraday);
    // V_ep - V_en with the two Nernst terms in one logarithm: ln((1 - x_p) x_n / (x_p (1 - x_n))).
    const T nernst = thermal * logOf(T(((1.0 - x_p) * x_n) / (x_p * (1.0 - x_n))));
    return (p_.U0_p_V - p_.U0_n_V) + nernst + horner(rk_p_, T(2.0 * x_p - 1.0)) - horner(rk_n_, T(2.0 * x_n - 1.0)) -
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

  template <class State, class T = ElementOf<State>>
  void step(State& s, const T& i, double dt) const {
    const T inv_t_diffusion = 1.0 / s[tDiffusion];
    const T qdot_n = (s[qnB] * inv_vol_b_ - s[qnS] * inv_vol_s_) * inv_t_diffusion;
    const T qdot_p = (s[qpB] * inv_vol_b_ - s[qpS] * inv_vol_s_) * inv_t_diffusion;
    const T inv_q_surface_max = 1.0 / (s[qMobile] * surface_share_);
    const T x_n = s[qnS] * inv_q_surface_max;
    const T x_p = s[qpS] * inv_q_surface_max;
    const T v_part = s[tb] * (kGasConstant / (kFaraday * p_.alpha));
    const T j_n0 = p_.k_n * powOf(T((1.0 - x_n) * x_n), p_.alpha);
    const T j_p0 = p_.k_p * powOf(T((1.0 - x_p) * x_p), p_.alpha);
    const T d_vsn = (v_part * asinhOf(T(i / ((2.0 * p_.S_n_m2) * j_n0))) - s[Vsn]) * (1.0 / p_.t_sn_s);
    const T d_vsp = (v_part * asinhOf(T(i / ((2.0 * p_.S_p_m2) * j_p0))) - s[Vsp]) * (1.0 / p_.t_sp_s);
    const T d_vo = (i * s[Ro] - s[Vo]) * (1.0 / p_.t_o_s);
    const T d_tb = (s[Vo] + s[Vsn] + s[Vsp]) * i * (1.0 / p_.m_C) + (p_.t_b0_K - s[tb]) * (1.0 / p_.tau_s);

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
  /// sum_m b_m y^m (Horner, from the highest non-zero coefficient).
  template <class T>
  static T horner(const std::array<double, 14>& b, const T& y) {
    int top = 13;
    while (top > 0 && b[top] == 0.0) --top;
    T sum = filled(b[top], y);
    for (int m = top - 1; m >= 0; --m) sum = sum * y + b[m];
    return sum;
  }

  ElectrochemCellParams p_;
  std::array<double, 14> rk_p_, rk_n_;          // Redlich-Kister polynomials in y = 2x - 1
  double inv_vol_s_, inv_vol_b_, surface_share_;  // 1 / Vol_S, 1 / Vol_B, VolS_fraction / (x_nMax - x_nMin)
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
  template <class State, class T = ElementOf<State>>
  T voltage(const State& s) const {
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
  template <class State, class T = ElementOf<State>>
  void step(State& s, const T& i, double dt) const {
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
  ArrayXd voltages_V(const CellStateBatch& s) const override {
    checked(s);
    const Eigen::Index n = s[0].size();
    ArrayXd v(n);
    std::array<Chunk, Dynamics::kCount> chunk;
    Eigen::Index c = 0;
    for (; c + kChunk <= n; c += kChunk) {
      for (int j = 0; j < Dynamics::kCount; ++j) chunk[j] = s[j].template segment<kChunk>(c);
      v.template segment<kChunk>(c) = d_.voltage(chunk);
    }
    if (c < n) v.segment(c, n - c) = d_.voltage(tail(s, c));
    return v;
  }
  ArrayXd statesOfCharge(const CellStateBatch& s, const ArrayXd& v) const override {
    return d_.stateOfCharge(checked(s), v);
  }
  void stepBatch(CellStateBatch& s, const ArrayXd& i, double dt) const override {
    checked(s);
    const Eigen::Index n = i.size();
    if (s[0].size() != n) throw std::invalid_argument("stepBatch: as many currents as cells needed");
    std::array<Chunk, Dynamics::kCount> chunk;
    Eigen::Index c = 0;
    for (; c + kChunk <= n; c += kChunk) {
      for (int j = 0; j < Dynamics::kCount; ++j) chunk[j] = s[j].template segment<kChunk>(c);
      d_.step(chunk, Chunk(i.template segment<kChunk>(c)), dt);
      for (int j = 0; j < Dynamics::kCount; ++j) s[j].template segment<kChunk>(c) = chunk[j];
    }
    if (c < n) {
      CellStateBatch rest = tail(s, c);
      d_.step(rest, ArrayXd(i.segment(c, n - c)), dt);
      for (int j = 0; j < Dynamics::kCount; ++j) s[j].segment(c, n - c) = rest[j];
    }
  }

 private:
  /// Cells from @p first on (the part of a batch that does not fill a chunk).
  static CellStateBatch tail(const CellStateBatch& s, Eigen::Index first) {
    CellStateBatch out(s.size());
    for (std::size_t j = 0; j < s.size(); ++j) out[j] = s[j].segment(first, s[j].size() - first);
    return out;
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
