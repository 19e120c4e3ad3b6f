// Momentum-theory relations of n identical rotors sharing a thrust T (docs/vehicle_models.md), one copy for the
// multirotor and the tilt-wing model (internal, not installed). Params: any struct with num_rotors,
// rotor_radius_m and sea_level_density; Scalar: any struct with value, d_thrust and d_altitude.
#pragma once

#include <cmath>

#include <uam_vehicle_models/atmosphere.h>

namespace uam_vehicle_models {
namespace detail {

/// Disk area of one rotor A = pi R^2 [m^2].
inline double rotorDiskArea_m2(double rotor_radius_m) { return M_PI * rotor_radius_m * rotor_radius_m; }

/// c = 1 / (2 n A) [1/m^2], so that v_h^2 = c T / rho.
template <class Params>
double hoverInducedVelocitySquaredPerThrust(const Params& p) {
  return 1.0 / (2.0 * p.num_rotors * rotorDiskArea_m2(p.rotor_radius_m));
}

/// Hover induced velocity v_h = sqrt(T / (2 n rho A)) [m/s] with d/dT and d/dh; all 0 for T <= 0.
template <class Scalar, class Params>
Scalar hoverInducedVelocity(const Params& p, double thrust_N, double altitude_m) {
  Scalar out;
  if (thrust_N <= 0.0) return out;
  const double rho = airDensity(altitude_m, p.sea_level_density);
  const double vh = std::sqrt(thrust_N / (p.num_rotors * 2.0 * rho * rotorDiskArea_m2(p.rotor_radius_m)));
  out.value = vh;
  out.d_thrust = vh / (2.0 * thrust_N);
  out.d_altitude = -0.5 * vh * airDensityLogDerivative(altitude_m, p.sea_level_density);  // v_h ~ rho^(-1/2)
  return out;
}

/// Sets d/dT and d/dh of a ratio r = u / (k v_h(T, h)) (u, k independent of T and h; v_h ~ sqrt(T / rho)),
/// given its value in ratio.value. Used for the VRS ratio of both models.
template <class Scalar, class Params>
void setHoverVelocityRatioPartials(const Params& p, double thrust_N, double altitude_m, Scalar& ratio) {
  ratio.d_thrust = -ratio.value / (2.0 * thrust_N);
  ratio.d_altitude = 0.5 * ratio.value * airDensityLogDerivative(altitude_m, p.sea_level_density);  // ~ rho^(1/2)
}

}  // namespace detail
}  // namespace uam_vehicle_models
