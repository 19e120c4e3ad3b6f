/// @file sim_test_vehicle.h
/// The simple EHang-like performance of the simulator gtests (test_simulator.cpp, test_wind_sim.cpp): constant
/// cruise power, round numbers, so expected times and energies follow by hand.
#pragma once

#include "uam_sim/vehicle_performance.h"

namespace uam_sim_test {

/// Cruise 25 m/s, VMO 33 m/s, slowest fallback 12.5 m/s, descent 160 s, hover 36 kW, cruise 40 kW at any speed,
/// a 400 MJ battery.
inline uam_sim::VehiclePerformance simpleEhang() {
  uam_sim::VehiclePerformance v;
  v.vehicle_type = "ehang184";
  v.cruise_speed_mps = 25.0;
  v.vmo_mps = 33.0;
  v.min_speed_mps = 12.5;
  v.descent_time_s = 160.0;
  v.hover_power_W = 36000.0;
  v.cruise_power_W = [](double) { return 40000.0; };
  v.battery_capacity_J = 400e6;
  return v;
}

}  // namespace uam_sim_test
