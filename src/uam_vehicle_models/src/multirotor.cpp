// Multirotor point-mass model and momentum-theory power (docs/vehicle_models.md).
#include <uam_vehicle_models/multirotor.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>
#include <unsupported/Eigen/Polynomials>

#include <uam_vehicle_models/atmosphere.h>
#include "model_util.h"
#include "rotor_momentum.h"

namespace uam_vehicle_models {

using detail::require;
using detail::requireNonNegative;
using detail::requireOrdered;
using detail::requirePositive;

void validateMultirotorParams(const MultirotorParams& p) {
  requirePositive("mass_kg", p.mass_kg);
  require(p.num_rotors >= 1, "num_rotors", ">= 1", p.num_rotors);
  require(p.rotors_per_arm >= 1, "rotors_per_arm", ">= 1", p.rotors_per_arm);
  require(p.num_rotors % p.rotors_per_arm == 0, "num_rotors", "a multiple of rotors_per_arm", p.num_rotors);
  if (p.coaxial) require(p.rotors_per_arm == 2, "rotors_per_arm", "2 for a coaxial vehicle", p.rotors_per_arm);
  requirePositive("rotor_radius_m", p.rotor_radius_m);
  requireNonNegative("flat_plate_front_m2", p.flat_plate_front_m2);
  requireNonNegative("flat_plate_top_m2", p.flat_plate_top_m2);
  requireNonNegative("drag_coefficient", p.drag_coefficient);
  requireNonNegative("coaxial_interference_chi", p.coaxial_interference_chi);
  requirePositive("max_power_W", p.max_power_W);
  requireNonNegative("thrust_min_N", p.thrust_min_N);
  requirePositive("thrust_max_N", p.thrust_max_N);
  requireOrdered("thrust_min_N", p.thrust_min_N, "thrust_max_N", p.thrust_max_N);
  require(p.thrust_max_N > p.mass_kg * kGravity_mps2, "thrust_max_N", "> the weight m g (cannot hover)",
          p.thrust_max_N);
  requireNonNegative("ground_speed_min_mps", p.ground_speed_min_mps);
  requirePositive("ground_speed_max_mps", p.ground_speed_max_mps);
  requireOrdered("ground_speed_min_mps", p.ground_speed_min_mps, "ground_speed_max_mps", p.ground_speed_max_mps);
  requirePositive("cruise_speed_mps", p.cruise_speed_mps);
  requireOrdered("cruise_speed_mps", p.cruise_speed_mps, "ground_speed_max_mps", p.ground_speed_max_mps);
  requirePositive("vmo_mps", p.vmo_mps);
  requireOrdered("ground_speed_max_mps", p.ground_speed_max_mps, "vmo_mps", p.vmo_mps);
  detail::requireAltitudeBand(p);
  require(p.pitch_max_deg > 0.0 && p.pitch_max_deg < 90.0, "pitch_max_deg", "in (0, 90)", p.pitch_max_deg);
  require(p.pitch_max_fixed_deg > 0.0 && p.pitch_max_fixed_deg < 90.0, "pitch_max_fixed_deg", "in (0, 90)",
          p.pitch_max_fixed_deg);
  require(p.vrs_ratio_min < 0.0 && p.vrs_ratio_min > -2.0, "vrs_ratio_min", "in (-2, 0)", p.vrs_ratio_min);
  detail::requireVerticalLimitsAndMissionDefaults(p);
  requirePositive("pitch_rate_max_dps", p.pitch_rate_max_dps);
  requirePositive("thrust_rate_max_g_per_s", p.thrust_rate_max_g_per_s);
}

MultirotorModel::MultirotorModel(const MultirotorParams& params) : params_(params) {
  validateMultirotorParams(params_);
}

double MultirotorModel::weight_N() const { return params_.mass_kg * kGravity_mps2; }
double MultirotorModel::rotorDiskArea_m2() const { return detail::rotorDiskArea_m2(params_.rotor_radius_m); }
double MultirotorModel::inducedPowerFactor() const {
  return params_.coaxial ? 1.0 + params_.coaxial_interference_chi : 1.0;
}
double MultirotorModel::density(double altitude_m) const {
  return airDensity(altitude_m, params_.sea_level_density);
}
double MultirotorModel::densityDerivative(double altitude_m) const {
  return airDensityDerivative(altitude_m, params_.sea_level_density);
}

Eigen::Vector4d MultirotorModel::dynamics(const MultirotorState& y, const MultirotorControl& u,
                                          MultirotorDynamicsJacobian* jacobian) const {
  const double h = y(1), vx = y(2), vh = y(3);
  const double theta = u(0), thrust = u(1);
  const double m = params_.mass_kg;
  const double rho = density(h), drho_dh = rho * airDensityLogDerivative(h, params_.sea_level_density);
  // D_x = kx rho V_x |V_x|: equal to docs/conops.md's smooth kx rho V_x^2 on the NLP's V_x >= 0, and still
  // opposing the motion when an open-loop re-integration overshoots to V_x < 0
  const double kx = 0.5 * params_.drag_coefficient * params_.flat_plate_front_m2;
  const double kh = 0.5 * params_.drag_coefficient * params_.flat_plate_top_m2;    // D_h = kh rho V_h |V_h|
  const double eps = params_.abs_smoothing_mps;
  const double abs_vh = std::sqrt(vh * vh + eps * eps);
  const double drag_x = kx * rho * vx * std::fabs(vx);
  const double drag_h = kh * rho * vh * abs_vh;
  const double s = std::sin(theta), c = std::cos(theta);

  Eigen::Vector4d f;
  f << vx, vh, (thrust * s - drag_x) / m, (thrust * c - drag_h) / m - kGravity_mps2;

  if (jacobian) {
    jacobian->df_dy.setZero();
    jacobian->df_du.setZero();
    jacobian->df_dy(0, 2) = 1.0;
    jacobian->df_dy(1, 3) = 1.0;
    jacobian->df_dy(2, 1) = -kx * drho_dh * vx * std::fabs(vx) / m;
    jacobian->df_dy(2, 2) = -2.0 * kx * rho * std::fabs(vx) / m;
    jacobian->df_dy(3, 1) = -kh * drho_dh * vh * abs_vh / m;
    jacobian->df_dy(3, 3) = -kh * rho * (abs_vh + vh * vh / abs_vh) / m;
    jacobian->df_du(2, 0) = thrust * c / m;
    jacobian->df_du(2, 1) = s / m;
    jacobian->df_du(3, 0) = -thrust * s / m;
    jacobian->df_du(3, 1) = c / m;
  }
  return f;
}

MultirotorScalar MultirotorModel::hoverInducedVelocity(double thrust_N, double altitude_m) const {
  return detail::hoverInducedVelocity<MultirotorScalar>(params_, thrust_N, altitude_m);
}

MultirotorScalar MultirotorModel::inducedVelocityResidual(double vi, double thrust_N, double vx, double vh,
                                                          double theta, double altitude_m) const {
  const double sn = std::sin(theta), cs = std::cos(theta);
  const double axial = vx * sn + vh * cs;          // V sin(alpha)
  const double daxial_dtheta = vx * cs - vh * sn;
  const double speed_sq = vx * vx + vh * vh;       // V^2
  // v_h^4 = (c T / rho)^2 with c = 1 / (2 n A); written without dividing by T.
  const double rho = density(altitude_m);
  const double c = detail::hoverInducedVelocitySquaredPerThrust(params_);
  const double vh2 = c * thrust_N / rho;
  const double vh4 = vh2 * vh2;

  MultirotorScalar r;
  r.value = vi * vi * (speed_sq + 2.0 * vi * axial + vi * vi) - vh4;
  r.d_induced_velocity = 2.0 * vi * speed_sq + 6.0 * vi * vi * axial + 4.0 * vi * vi * vi;
  const double vi2 = vi * vi, vi3 = vi2 * vi;
  r.d_vx = 2.0 * vi2 * vx + 2.0 * vi3 * sn;
  r.d_vh = 2.0 * vi2 * vh + 2.0 * vi3 * cs;
  r.d_theta = 2.0 * vi3 * daxial_dtheta;
  r.d_thrust = -2.0 * c * c * thrust_N / (rho * rho);
  r.d_altitude = 2.0 * vh4 * airDensityLogDerivative(altitude_m, params_.sea_level_density);  // v_h^4 ~ rho^-2
  return r;
}

MultirotorScalar MultirotorModel::inducedVelocity(double thrust_N, double vx, double vh, double theta,
                                                  double altitude_m) const {
  MultirotorScalar out;
  if (thrust_N <= 0.0) return out;
  // Largest positive root of g(v) = v^4 + 2 s v^3 + V^2 v^2 - v_h^4 (s = V sin alpha). g is increasing
  // and convex on (L, inf), L = max(0, -s): if g(L) < 0 the root is there and Newton from
  // L + v_h (where g >= 0) decreases monotonically to it. Otherwise (near-axial fast descent) the
  // largest root lies in (0, L] and is taken from the companion-matrix eigenvalues, then polished.
  const double axial = vx * std::sin(theta) + vh * std::cos(theta);
  const double speed_sq = vx * vx + vh * vh;
  const double v_hover = hoverInducedVelocity(thrust_N, altitude_m).value;
  const double vh4 = v_hover * v_hover * v_hover * v_hover;
  const auto g = [&](double v) { return v * v * (speed_sq + 2.0 * v * axial + v * v) - vh4; };
  const auto dg = [&](double v) { return 2.0 * v * speed_sq + 6.0 * v * v * axial + 4.0 * v * v * v; };
  const double lower = std::max(0.0, -axial);
  double v = 0.0;
  if (g(lower) < 0.0) {
    const auto value_and_slope = [&](double x, double* slope) {
      *slope = dg(x);
      return g(x);
    };
    v = detail::safeguardedNewton(value_and_slope, lower + v_hover, lower, lower + v_hover,
                                  [](double step, double x) { return step <= 1e-14 * (1.0 + x); });
  } else {
    Eigen::Matrix<double, 5, 1> coefficients;  // increasing powers
    coefficients << -vh4, 0.0, speed_sq, 2.0 * axial, 1.0;
    Eigen::PolynomialSolver<double, 4> solver(coefficients);
    bool has_real_root = false;
    v = solver.greatestRealRoot(has_real_root, 1e-6 * (lower + v_hover));
    if (!has_real_root || !(v > 0.0) || v > lower) v = lower;  // g(0) < 0 <= g(L): a root in (0, L] exists
    for (int iter = 0; iter < 20; ++iter) {                      // polish
      const double slope = dg(v);
      if (!(slope > 0.0)) break;
      const double next = v - g(v) / slope;
      if (!(next > 0.0) || std::fabs(g(next)) >= std::fabs(g(v))) break;
      v = next;
    }
  }
  const MultirotorScalar r = inducedVelocityResidual(v, thrust_N, vx, vh, theta, altitude_m);
  out.value = v;
  const double dr_dv = r.d_induced_velocity;
  if (dr_dv > 0.0) {  // implicit function theorem: dv/dx = -(dr/dx) / (dr/dv)
    out.d_thrust = -r.d_thrust / dr_dv;
    out.d_vx = -r.d_vx / dr_dv;
    out.d_vh = -r.d_vh / dr_dv;
    out.d_theta = -r.d_theta / dr_dv;
    out.d_altitude = -r.d_altitude / dr_dv;
  }
  return out;
}

MultirotorScalar MultirotorModel::inducedPower(double thrust_N, double vi) const {
  const double k = inducedPowerFactor();
  MultirotorScalar p;
  p.value = k * thrust_N * vi;
  p.d_thrust = k * vi;
  p.d_induced_velocity = k * thrust_N;
  return p;
}

MultirotorScalar MultirotorModel::parasitePower(double thrust_N, double vx, double vh, double theta) const {
  const double sn = std::sin(theta), cs = std::cos(theta);
  MultirotorScalar p;
  p.value = thrust_N * (vx * sn + vh * cs);
  p.d_thrust = vx * sn + vh * cs;
  p.d_vx = thrust_N * sn;
  p.d_vh = thrust_N * cs;
  p.d_theta = thrust_N * (vx * cs - vh * sn);
  return p;
}

MultirotorScalar MultirotorModel::power(double thrust_N, double vi, double vx, double vh, double theta) const {
  const MultirotorScalar a = inducedPower(thrust_N, vi);
  const MultirotorScalar b = parasitePower(thrust_N, vx, vh, theta);
  MultirotorScalar p;
  p.value = a.value + b.value;
  p.d_induced_velocity = a.d_induced_velocity + b.d_induced_velocity;
  p.d_thrust = a.d_thrust + b.d_thrust;
  p.d_vx = a.d_vx + b.d_vx;
  p.d_vh = a.d_vh + b.d_vh;
  p.d_theta = a.d_theta + b.d_theta;
  return p;
}

MultirotorPowerSplit MultirotorModel::powerSplit(double thrust_N, double vi, double vx, double vh,
                                                 double theta) const {
  MultirotorPowerSplit split;
  split.induced_W = inducedPower(thrust_N, vi).value;
  split.parasite_W = parasitePower(thrust_N, vx, vh, theta).value;
  split.total_W = split.induced_W + split.parasite_W;
  return split;
}

MultirotorScalar MultirotorModel::vrsRatio(double thrust_N, double vx, double vh, double theta,
                                           double altitude_m) const {
  MultirotorScalar out;
  if (thrust_N <= 0.0) return out;
  const double sn = std::sin(theta), cs = std::cos(theta);
  const double axial = vx * sn + vh * cs;
  const double vhe = std::sqrt(2.0) * hoverInducedVelocity(thrust_N, altitude_m).value;  // (v_h)_e
  out.value = axial / vhe;
  out.d_vx = sn / vhe;
  out.d_vh = cs / vhe;
  out.d_theta = (vx * cs - vh * sn) / vhe;
  detail::setHoverVelocityRatioPartials(params_, thrust_N, altitude_m, out);
  return out;
}

double MultirotorModel::hoverPower(double altitude_m) const {
  const double w = weight_N();
  return inducedPowerFactor() * w * hoverInducedVelocity(w, altitude_m).value;
}

MultirotorLevelTrim MultirotorModel::levelTrim(double speed_mps, double altitude_m) const {
  detail::require(std::isfinite(speed_mps), "levelTrim speed_mps", "finite", speed_mps);
  const double w = weight_N();
  // D_x = kx rho V |V|: a negative airspeed (a tailwind faster than the ground speed) trims with the pitch back
  const double drag = 0.5 * density(altitude_m) * params_.drag_coefficient * params_.flat_plate_front_m2 *
                      speed_mps * std::fabs(speed_mps);
  MultirotorLevelTrim trim;
  trim.speed_mps = speed_mps;
  trim.theta_rad = std::atan2(drag, w);
  trim.thrust_N = std::hypot(w, drag);
  trim.induced_velocity_mps = inducedVelocity(trim.thrust_N, speed_mps, 0.0, trim.theta_rad, altitude_m).value;
  const MultirotorPowerSplit split =
      powerSplit(trim.thrust_N, trim.induced_velocity_mps, speed_mps, 0.0, trim.theta_rad);
  trim.power_W = split.total_W;
  trim.induced_W = split.induced_W;
  trim.parasite_W = split.parasite_W;
  return trim;
}

namespace {
// d P_trim / d V along the level-trim curve (chain rule through theta(V), T(V), v_i(V)).
double levelTrimPowerDerivative(const MultirotorModel& model, double speed, double altitude_m) {
  const MultirotorParams& p = model.params();
  const double w = model.weight_N();
  const double kx = 0.5 * model.density(altitude_m) * p.drag_coefficient * p.flat_plate_front_m2;
  const double drag = kx * speed * speed, ddrag = 2.0 * kx * speed;
  const double thrust = std::hypot(w, drag);
  const double theta = std::atan2(drag, w);
  const double dthrust = drag * ddrag / thrust;
  const double dtheta = w * ddrag / (w * w + drag * drag);
  const MultirotorScalar vi = model.inducedVelocity(thrust, speed, 0.0, theta, altitude_m);
  const double dvi = vi.d_thrust * dthrust + vi.d_vx + vi.d_theta * dtheta;
  const MultirotorScalar pw = model.power(thrust, vi.value, speed, 0.0, theta);
  return pw.d_thrust * dthrust + pw.d_induced_velocity * dvi + pw.d_vx + pw.d_theta * dtheta;
}
}  // namespace

double MultirotorModel::minPowerSpeed(double altitude_m) const {
  const double v_lo = params_.ground_speed_min_mps, v_hi = params_.vmo_mps;
  // Coarse scan for the seed (the trim-power curve is unimodal, the scan guards the local search).
  constexpr int kScan = 40;
  double best_v = v_lo, best_p = levelTrim(v_lo, altitude_m).power_W;
  for (int i = 1; i <= kScan; ++i) {
    const double v = v_lo + (v_hi - v_lo) * i / kScan;
    const double pw = levelTrim(v, altitude_m).power_W;
    if (pw < best_p) { best_p = pw; best_v = v; }
  }
  nlopt::opt opt(nlopt::LD_MMA, 1);
  opt.set_lower_bounds(std::vector<double>{v_lo});
  opt.set_upper_bounds(std::vector<double>{v_hi});
  opt.set_xtol_rel(1e-10);
  opt.set_ftol_rel(1e-14);
  opt.set_maxeval(200);
  struct Context { const MultirotorModel* model; double altitude_m; } context{this, altitude_m};
  opt.set_min_objective(
      [](unsigned, const double* x, double* grad, void* data) -> double {
        const auto* ctx = static_cast<const Context*>(data);
        if (grad) grad[0] = levelTrimPowerDerivative(*ctx->model, x[0], ctx->altitude_m);
        return ctx->model->levelTrim(x[0], ctx->altitude_m).power_W;
      },
      &context);
  std::vector<double> x{best_v};
  double value = best_p;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // the iterate is still the best point found
  }
  return value <= best_p ? x[0] : best_v;
}

double MultirotorModel::maxLevelSpeed(double pitch_max_rad, double altitude_m) const {
  detail::require(pitch_max_rad > 0.0 && pitch_max_rad < M_PI / 2, "maxLevelSpeed pitch_max_rad", "in (0, pi/2)",
                  pitch_max_rad);
  const double w = weight_N();
  const double kx = 0.5 * density(altitude_m) * params_.drag_coefficient * params_.flat_plate_front_m2;
  if (params_.thrust_max_N < w) return 0.0;
  // Drag limit from the pitch bound (tan theta = D / W) and from the thrust bound (T^2 = W^2 + D^2).
  const double drag_max = std::min(w * std::tan(pitch_max_rad),
                                   std::sqrt(params_.thrust_max_N * params_.thrust_max_N - w * w));
  const double v_cap = kx > 0.0 ? std::sqrt(drag_max / kx) : params_.vmo_mps;
  const auto power_at = [&](double v) { return levelTrim(v, altitude_m).power_W; };
  if (power_at(v_cap) <= params_.max_power_W) return v_cap;
  // Power limit binds: bisection on the increasing branch of the trim-power curve.
  double lo = std::min(minPowerSpeed(altitude_m), v_cap), hi = v_cap;
  if (power_at(lo) > params_.max_power_W) return 0.0;
  for (int i = 0; i < 100 && hi - lo > 1e-9; ++i) {
    const double mid = 0.5 * (lo + hi);
    (power_at(mid) <= params_.max_power_W ? lo : hi) = mid;
  }
  return lo;
}

double MultirotorModel::maxVrsSafeDescentRate(double altitude_m) const {
  return -params_.vrs_ratio_min * std::sqrt(2.0) * hoverInducedVelocity(weight_N(), altitude_m).value;
}

double MultirotorModel::fastestVerticalDescentTime(double h_from_m, double h_to_m) const {
  return detail::descentTime([this](double h) { return maxVrsSafeDescentRate(h); }, params_.descent_rate_max_mps,
                             h_from_m, h_to_m);
}

double MultirotorModel::endurance_s(double speed_mps, double energy_J, double altitude_m) const {
  detail::requireNonNegative("endurance_s energy_J", energy_J);
  return energy_J / levelTrim(speed_mps, altitude_m).power_W;
}

double MultirotorModel::range_m(double speed_mps, double energy_J, double altitude_m) const {
  return speed_mps * endurance_s(speed_mps, energy_J, altitude_m);
}

}  // namespace uam_vehicle_models
