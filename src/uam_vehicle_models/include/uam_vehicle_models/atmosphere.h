/// @file atmosphere.h
/// ISA troposphere density and physical constants (docs/vehicle_models.md "Air density").
#pragma once

namespace uam_vehicle_models {

/// Standard gravity [m/s^2].
constexpr double kGravity_mps2 = 9.80665;
/// ISA sea-level air density [kg/m^3].
constexpr double kSeaLevelDensity_kgpm3 = 1.225;

/// ISA troposphere density rho(h) = 1.225 (1 - 2.25577e-5 h)^4.2559 [kg/m^3].
/// Valid in the troposphere (0..11 km); the base is clamped at a tiny positive value
/// so that absurd altitudes (> 44 km) give a tiny density instead of NaN.
/// @param altitude_m geometric altitude [m]
double isaDensity(double altitude_m);

/// d rho / d h of isaDensity() [kg/m^4] (negative in the troposphere).
double isaDensityDerivative(double altitude_m);

/// Density used by the vehicle models: 1.225 kg/m^3 if @p sea_level_density, else isaDensity(h) [kg/m^3].
double airDensity(double altitude_m, bool sea_level_density);

/// d airDensity / d h [kg/m^4]; 0 when @p sea_level_density.
double airDensityDerivative(double altitude_m, bool sea_level_density);

/// (d rho / d h) / rho of airDensity() [1/m]: -4.2559 * 2.25577e-5 / (1 - 2.25577e-5 h) in the ISA, 0 when
/// @p sea_level_density or where the base is clamped. No power function: the models use it for the altitude
/// partials of quantities ~ rho^a (d/dh = a * value * this).
double airDensityLogDerivative(double altitude_m, bool sea_level_density);

}  // namespace uam_vehicle_models
