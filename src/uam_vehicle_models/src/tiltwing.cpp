// Tandem tilt-wing (Vahana) model: cruise, transition, vertical descent (docs/vehicle_models.md).
#include <uam_vehicle_models/tiltwing.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <uam_vehicle_models/atmosphere.h>
#include "model_util.h"
#include "rotor_momentum.h"

namespace uam_vehicle_models {

using detail::require;
using detail::requireNonNegative;
using detail::requireOrdered;
using detail::requirePositive;

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

void validateTiltWingParams(const TiltWingParams& p) {
  requirePositive("mass_kg", p.mass_kg);
  requirePositive("span_m", p.span_m);
  requirePositive("wing_area_m2", p.wing_area_m2);
  requirePositive("aspect_ratio", p.aspect_ratio);
  const double ar_geometric = p.span_m * p.span_m / p.wing_area_m2;
  if (std::fabs(ar_geometric - p.aspect_ratio) > 0.05 * p.aspect_ratio) {
    throw std::invalid_argument("aspect_ratio (" + detail::formatValue(p.aspect_ratio) +
                                ") must agree with span_m^2 / wing_area_m2 (" + detail::formatValue(ar_geometric) +
                                ") within 5 %");
  }
  requirePositive("oswald_efficiency", p.oswald_efficiency);
  requirePositive("mean_chord_m", p.mean_chord_m);
  requireNonNegative("cd0_wing", p.cd0_wing);
  requireNonNegative("cd0_fuselage", p.cd0_fuselage);
  requirePositive("cl_max", p.cl_max);
  requirePositive("lift_to_drag_cruise", p.lift_to_drag_cruise);
  requirePositive("lift_curve_slope_per_rad", p.lift_curve_slope_per_rad);
  require(std::fabs(p.zero_lift_alpha_deg) < 20.0, "zero_lift_alpha_deg", "in (-20, 20)", p.zero_lift_alpha_deg);
  require(p.zero_lift_alpha_deg + p.cl_max / p.lift_curve_slope_per_rad / kDegToRad < 80.0, "cl_max",
          "reachable below 80 deg angle of attack (cl_max / lift_curve_slope_per_rad + zero_lift_alpha_deg)",
          p.cl_max);
  require(p.propeller_efficiency > 0.0 && p.propeller_efficiency <= 1.0, "propeller_efficiency", "in (0, 1]",
          p.propeller_efficiency);
  requireNonNegative("flat_plate_top_m2", p.flat_plate_top_m2);
  requireNonNegative("vertical_drag_coefficient", p.vertical_drag_coefficient);
  require(p.num_rotors >= 1, "num_rotors", ">= 1", p.num_rotors);
  requirePositive("rotor_radius_m", p.rotor_radius_m);
  requirePositive("stall_speed_mps", p.stall_speed_mps);
  requireOrdered("stall_speed_mps", p.stall_speed_mps, "cruise_speed_min_mps", p.cruise_speed_min_mps);
  requireOrdered("cruise_speed_min_mps", p.cruise_speed_min_mps, "cruise_speed_mps", p.cruise_speed_mps);
  requireOrdered("cruise_speed_mps", p.cruise_speed_mps, "cruise_speed_max_mps", p.cruise_speed_max_mps);
  requireOrdered("cruise_speed_max_mps", p.cruise_speed_max_mps, "vmo_mps", p.vmo_mps);
  require(p.vrs_ratio_min < 0.0 && p.vrs_ratio_min > -2.0, "vrs_ratio_min", "in (-2, 0)", p.vrs_ratio_min);
  requireNonNegative("transition_drag_coefficient", p.transition_drag_coefficient);
  require(p.wing_tilt_deg >= 0.0 && p.wing_tilt_deg <= 90.0, "wing_tilt_deg", "in [0, 90]", p.wing_tilt_deg);
  require(p.cd0_fuselage + p.transition_drag_coefficient * std::sin(p.wing_tilt_deg * kDegToRad) > 0.0,
          "transition_drag_coefficient", "> 0 (or cd0_fuselage > 0): the transition would never decelerate",
          p.transition_drag_coefficient);
  requirePositive("transition_end_speed_mps", p.transition_end_speed_mps);
  requireOrdered("transition_end_speed_mps", p.transition_end_speed_mps, "stall_speed_mps", p.stall_speed_mps);
  requirePositive("max_power_W", p.max_power_W);
  require(p.thrust_max_N > p.mass_kg * kGravity_mps2, "thrust_max_N", "> the weight m g (cannot hover)",
          p.thrust_max_N);
  detail::requireAltitudeBand(p);
  detail::requireVerticalLimitsAndMissionDefaults(p);
  detail::requirePositive("thrust_rate_max_g_per_s", p.thrust_rate_max_g_per_s);
}

TiltWingModel::TiltWingModel(const TiltWingParams& params) : params_(params) { validateTiltWingParams(params_); }

double TiltWingModel::weight_N() const { return params_.mass_kg * kGravity_mps2; }
double TiltWingModel::rotorDiskArea_m2() const { return detail::rotorDiskArea_m2(params_.rotor_radius_m); }
double TiltWingModel::cd0Total() const { return params_.cd0_wing + params_.cd0_fuselage; }
double TiltWingModel::density(double altitude_m) const { return airDensity(altitude_m, params_.sea_level_density); }
double TiltWingModel::densityDerivative(double altitude_m) const {
  return airDensityDerivative(altitude_m, params_.sea_level_density);
}

// ---- cruise ----

TiltWingScalar TiltWingModel::liftCoefficient(double alpha_rad) const {
  TiltWingScalar cl;
  cl.value = params_.lift_curve_slope_per_rad * (alpha_rad - params_.zero_lift_alpha_deg * kDegToRad);
  cl.d_alpha = params_.lift_curve_slope_per_rad;
  return cl;
}

TiltWingScalar TiltWingModel::lift(double speed, double alpha, double altitude_m) const {
  const double rho = density(altitude_m), s = params_.wing_area_m2;
  const TiltWingScalar cl = liftCoefficient(alpha);
  TiltWingScalar out;
  out.value = 0.5 * rho * speed * speed * s * cl.value;
  out.d_speed = rho * speed * s * cl.value;
  out.d_alpha = 0.5 * rho * speed * speed * s * cl.d_alpha;
  out.d_altitude = 0.5 * densityDerivative(altitude_m) * speed * speed * s * cl.value;
  return out;
}

TiltWingScalar TiltWingModel::cruiseDrag(double speed, double alpha, double altitude_m) const {
  const double rho = density(altitude_m), s = params_.wing_area_m2;
  const double k_induced = 1.0 / (M_PI * params_.aspect_ratio * params_.oswald_efficiency);
  const TiltWingScalar cl = liftCoefficient(alpha);
  const double cd = cd0Total() + k_induced * cl.value * cl.value;
  TiltWingScalar out;
  out.value = 0.5 * rho * speed * speed * s * cd;
  out.d_speed = rho * speed * s * cd;
  out.d_alpha = 0.5 * rho * speed * speed * s * 2.0 * k_induced * cl.value * cl.d_alpha;
  out.d_altitude = 0.5 * densityDerivative(altitude_m) * speed * speed * s * cd;
  return out;
}

TiltWingScalar TiltWingModel::cruiseAcceleration(double speed, double alpha, double thrust, double altitude_m) const {
  const double m = params_.mass_kg;
  const TiltWingScalar d = cruiseDrag(speed, alpha, altitude_m);
  TiltWingScalar out;
  out.value = (thrust * std::cos(alpha) - d.value) / m;
  out.d_speed = -d.d_speed / m;
  out.d_alpha = (-thrust * std::sin(alpha) - d.d_alpha) / m;
  out.d_thrust = std::cos(alpha) / m;
  out.d_altitude = -d.d_altitude / m;
  return out;
}

TiltWingScalar TiltWingModel::cruiseVerticalForceResidual(double speed, double alpha, double thrust,
                                                          double altitude_m) const {
  const TiltWingScalar l = lift(speed, alpha, altitude_m);
  TiltWingScalar out;
  out.value = thrust * std::sin(alpha) + l.value - weight_N();
  out.d_speed = l.d_speed;
  out.d_alpha = thrust * std::cos(alpha) + l.d_alpha;
  out.d_thrust = std::sin(alpha);
  out.d_altitude = l.d_altitude;
  return out;
}

TiltWingScalar TiltWingModel::cruisePower(double speed, double alpha, double thrust) const {
  const double eta = params_.propeller_efficiency;
  TiltWingScalar out;
  out.value = thrust * speed * std::cos(alpha) / eta;
  out.d_speed = thrust * std::cos(alpha) / eta;
  out.d_alpha = -thrust * speed * std::sin(alpha) / eta;
  out.d_thrust = speed * std::cos(alpha) / eta;
  return out;
}

TiltWingCruiseTrim TiltWingModel::cruiseTrim(double speed, double altitude_m) const {
  require(std::isfinite(speed) && speed > 0.0, "cruiseTrim speed_mps", "> 0", speed);
  // Level trim: T cos(alpha) = D(alpha)  =>  g(alpha) = D(alpha) tan(alpha) + L(alpha) - W = 0,
  // increasing in alpha on [alpha_0, alpha(C_Lmax)].
  const double w = weight_N();
  const auto g = [&](double alpha, double* dg) {
    const TiltWingScalar d = cruiseDrag(speed, alpha, altitude_m);
    const TiltWingScalar l = lift(speed, alpha, altitude_m);
    const double t = std::tan(alpha), sec2 = 1.0 + t * t;
    if (dg) *dg = d.d_alpha * t + d.value * sec2 + l.d_alpha;
    return d.value * t + l.value - w;
  };
  const double alpha_zero = params_.zero_lift_alpha_deg * kDegToRad;
  const double lo = std::min(alpha_zero, 0.0);
  const double hi = alpha_zero + params_.cl_max / params_.lift_curve_slope_per_rad;
  if (g(hi, nullptr) < 0.0) {
    throw std::runtime_error("cruiseTrim: level flight at " + detail::formatValue(speed) + " m/s and " +
                             detail::formatValue(altitude_m) + " m needs C_L > cl_max (" +
                             detail::formatValue(params_.cl_max) + "): below the stall speed");
  }
  const double alpha_guess = alpha_zero + w / (0.5 * density(altitude_m) * speed * speed * params_.wing_area_m2) /
                                              params_.lift_curve_slope_per_rad;  // lift alone carries W
  const double alpha = detail::safeguardedNewton(g, std::clamp(alpha_guess, lo, hi), lo, hi,
                                                 [](double step, double) { return step < 1e-14; });
  TiltWingCruiseTrim trim;
  const double rho = density(altitude_m), q_s = 0.5 * rho * speed * speed * params_.wing_area_m2;
  const double eta = params_.propeller_efficiency;
  const double cl = liftCoefficient(alpha).value;
  const double k_induced = 1.0 / (M_PI * params_.aspect_ratio * params_.oswald_efficiency);
  trim.speed_mps = speed;
  trim.alpha_rad = alpha;
  trim.lift_coefficient = cl;
  trim.drag_N = cruiseDrag(speed, alpha, altitude_m).value;
  trim.thrust_N = trim.drag_N / std::cos(alpha);
  trim.power_W = cruisePower(speed, alpha, trim.thrust_N).value;
  trim.induced_W = q_s * k_induced * cl * cl * speed / eta;
  trim.parasite_W = q_s * cd0Total() * speed / eta;
  return trim;
}

// ---- transition ----

double TiltWingModel::transitionDragFactor(double altitude_m) const {
  const double cd = params_.cd0_fuselage +
                    params_.transition_drag_coefficient * std::sin(params_.wing_tilt_deg * kDegToRad);
  return density(altitude_m) * params_.wing_area_m2 * cd / (2.0 * params_.mass_kg);
}

TiltWingScalar TiltWingModel::transitionDrag(double speed, double altitude_m) const {
  const double k = transitionDragFactor(altitude_m) * params_.mass_kg;  // D = k V^2
  TiltWingScalar out;
  out.value = k * speed * speed;
  out.d_speed = 2.0 * k * speed;
  out.d_altitude = k * densityDerivative(altitude_m) / density(altitude_m) * speed * speed;
  return out;
}

TiltWingScalar TiltWingModel::transitionAcceleration(double speed, double altitude_m) const {
  const TiltWingScalar d = transitionDrag(speed, altitude_m);
  TiltWingScalar out;
  out.value = -d.value / params_.mass_kg;
  out.d_speed = -d.d_speed / params_.mass_kg;
  out.d_altitude = -d.d_altitude / params_.mass_kg;
  return out;
}

TiltWingScalar TiltWingModel::transitionPower(double altitude_m) const {
  const double w = weight_N(), eta = params_.propeller_efficiency;
  const TiltWingScalar vh = hoverInducedVelocity(w, altitude_m);
  TiltWingScalar out;
  out.value = w * vh.value / eta;
  out.d_altitude = w * vh.d_altitude / eta;
  return out;
}

double TiltWingModel::transitionTime_s(double initial_speed, double altitude_m) const {
  return transitionTime_s(initial_speed, altitude_m, params_.transition_end_speed_mps);
}

double TiltWingModel::transitionTime_s(double initial_speed, double altitude_m, double v_end) const {
  require(std::isfinite(v_end) && v_end > 0.0, "transitionTime_s end_speed_mps", "> 0", v_end);
  if (initial_speed <= v_end) return 0.0;
  return (1.0 / v_end - 1.0 / initial_speed) / transitionDragFactor(altitude_m);
}

double TiltWingModel::transitionDistance_m(double initial_speed, double altitude_m) const {
  return transitionDistance_m(initial_speed, altitude_m, params_.transition_end_speed_mps);
}

double TiltWingModel::transitionDistance_m(double initial_speed, double altitude_m, double v_end) const {
  require(std::isfinite(v_end) && v_end > 0.0, "transitionDistance_m end_speed_mps", "> 0", v_end);
  if (initial_speed <= v_end) return 0.0;
  return std::log(initial_speed / v_end) / transitionDragFactor(altitude_m);
}

double TiltWingModel::transitionEnergy_J(double initial_speed, double altitude_m) const {
  return transitionPower(altitude_m).value * transitionTime_s(initial_speed, altitude_m);
}

// ---- vertical flight ----

TiltWingScalar TiltWingModel::hoverInducedVelocity(double thrust, double altitude_m) const {
  return detail::hoverInducedVelocity<TiltWingScalar>(params_, thrust, altitude_m);
}

TiltWingScalar TiltWingModel::verticalAcceleration(double vc, double thrust, double altitude_m) const {
  const double m = params_.mass_kg, eps = params_.abs_smoothing_mps;
  const double kd = 0.5 * params_.vertical_drag_coefficient * params_.flat_plate_top_m2;
  const double rho = density(altitude_m), abs_vc = std::sqrt(vc * vc + eps * eps);
  TiltWingScalar out;
  out.value = (thrust - weight_N() - kd * rho * vc * abs_vc) / m;
  out.d_speed = -kd * rho * (abs_vc + vc * vc / abs_vc) / m;
  out.d_thrust = 1.0 / m;
  out.d_altitude = -kd * densityDerivative(altitude_m) * vc * abs_vc / m;
  return out;
}

TiltWingScalar TiltWingModel::verticalInducedVelocity(double vc, double thrust, double altitude_m) const {
  TiltWingScalar out;
  const double rho = density(altitude_m);
  const double c = detail::hoverInducedVelocitySquaredPerThrust(params_);
  const double vh2 = thrust > 0.0 ? c * thrust / rho : 0.0;
  const double root = std::sqrt(0.25 * vc * vc + vh2);
  out.value = -0.5 * vc + root;
  if (root <= 0.0) return out;
  out.d_speed = -0.5 + 0.25 * vc / root;
  if (thrust > 0.0) {
    const double dv_dvh2 = 0.5 / root;
    out.d_thrust = dv_dvh2 * c / rho;
    out.d_altitude = -dv_dvh2 * vh2 * densityDerivative(altitude_m) / rho;
  }
  return out;
}

TiltWingScalar TiltWingModel::verticalPower(double vc, double thrust, double altitude_m) const {
  const double eta = params_.propeller_efficiency;
  const TiltWingScalar vi = verticalInducedVelocity(vc, thrust, altitude_m);
  TiltWingScalar out;
  out.value = thrust * (vc + vi.value) / eta;
  out.d_speed = thrust * (1.0 + vi.d_speed) / eta;
  out.d_thrust = ((vc + vi.value) + thrust * vi.d_thrust) / eta;
  out.d_altitude = thrust * vi.d_altitude / eta;
  return out;
}

TiltWingScalar TiltWingModel::vrsRatio(double vc, double thrust, double altitude_m) const {
  TiltWingScalar out;
  if (thrust <= 0.0) return out;
  const double vh = hoverInducedVelocity(thrust, altitude_m).value;
  out.value = vc / vh;
  out.d_speed = 1.0 / vh;
  detail::setHoverVelocityRatioPartials(params_, thrust, altitude_m, out);
  return out;
}

double TiltWingModel::hoverPower(double altitude_m) const { return transitionPower(altitude_m).value; }

double TiltWingModel::maxVrsSafeDescentRate(double altitude_m) const {
  return -params_.vrs_ratio_min * hoverInducedVelocity(weight_N(), altitude_m).value;
}

double TiltWingModel::fastestVerticalDescentTime(double h_from_m, double h_to_m) const {
  return detail::descentTime([this](double h) { return maxVrsSafeDescentRate(h); }, params_.descent_rate_max_mps,
                             h_from_m, h_to_m);
}

}  // namespace uam_vehicle_models
