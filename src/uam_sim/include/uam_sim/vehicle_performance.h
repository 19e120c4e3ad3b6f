/// @file vehicle_performance.h
/// Adapter from uam_vehicle_models (the one vehicle loader) to the simulator's VehiclePerformance.
#pragma once

#include <uam_vehicle_models/vehicle.h>

#include "uam_sim/profile.h"

namespace uam_sim {

/// Performance of @p config for the fallback and the ETA: nominal cruise speed, VMO, slowest
/// fallback speed (tilt-wing: cruise_speed_min_mps; multirotor: max(ground_speed_min_mps,
/// min_speed_fraction * cruise)), fastest VRS-safe descent cruise_altitude -> meter fix, hover power
/// and level-flight trim power at cruise altitude (multirotor levelTrim, tilt-wing cruiseTrim), the
/// battery's nominal energy when the vehicle file has a battery block, and the cell-model pack when it
/// has a pack block (then each aircraft's pack is simulated; without one the sim's state of charge is
/// energy counting: initial SoC - energy used / nominal energy). The reserve SoC is pack_reserve_soc,
/// else battery_reserve_soc.
VehiclePerformance performanceFromVehicleConfig(const uam_vehicle_models::VehicleConfig& config,
                                                double cruise_altitude_m, double meter_fix_altitude_m,
                                                double min_speed_fraction);

}  // namespace uam_sim
