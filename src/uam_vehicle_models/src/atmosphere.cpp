#include <uam_vehicle_models/atmosphere.h>

#include <algorithm>
#include <cmath>

namespace uam_vehicle_models {
namespace {
// docs/vehicle_models.md: rho(h) = 1.225 (1 - 2.25577e-5 h)^4.2559.
constexpr double kLapseFactor_per_m = 2.25577e-5;
constexpr double kDensityExponent = 4.2559;
constexpr double kMinBase = 1e-9;

double densityBase(double altitude_m) { return std::max(1.0 - kLapseFactor_per_m * altitude_m, kMinBase); }
}  // namespace

double isaDensity(double altitude_m) {
  return kSeaLevelDensity_kgpm3 * std::pow(densityBase(altitude_m), kDensityExponent);
}

double isaDensityDerivative(double altitude_m) {
  const double base = 1.0 - kLapseFactor_per_m * altitude_m;
  if (base <= kMinBase) return 0.0;
  return -kSeaLevelDensity_kgpm3 * kDensityExponent * kLapseFactor_per_m * std::pow(base, kDensityExponent - 1.0);
}

namespace {
// d ln(rho) / d h = -4.2559 * 2.25577e-5 / (1 - 2.25577e-5 h)
double isaDensityLogDerivative(double altitude_m) {
  const double base = 1.0 - kLapseFactor_per_m * altitude_m;
  if (base <= kMinBase) return 0.0;
  return -kDensityExponent * kLapseFactor_per_m / base;
}
}  // namespace

double airDensity(double altitude_m, bool sea_level_density) {
  return sea_level_density ? kSeaLevelDensity_kgpm3 : isaDensity(altitude_m);
}

double airDensityDerivative(double altitude_m, bool sea_level_density) {
  return sea_level_density ? 0.0 : isaDensityDerivative(altitude_m);
}

double airDensityLogDerivative(double altitude_m, bool sea_level_density) {
  return sea_level_density ? 0.0 : isaDensityLogDerivative(altitude_m);
}

}  // namespace uam_vehicle_models
