/// @file run_setup.h
/// What every driver of a TrafficSimulator needs around it (the uam_sim node and the headless run,
/// uam_headless): the vehicle performances of the traffic and the run summary JSON. ROS-free.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uam_sim/simulator.h"

namespace uam_sim {

/// Performance of every vehicle type in @p traffic (config_dir/vehicles/<type>.yaml), at the highest cruise
/// altitude of that type's arrivals, descending to @p meter_fix_altitude_m; @p fallback_min_speed_fraction:
/// slowest multirotor fallback cruise as a fraction of the nominal [-]. Throws on a missing or bad vehicle file.
std::map<std::string, VehiclePerformance> loadVehiclePerformances(const std::vector<Arrival>& traffic,
                                                                  const std::string& config_dir,
                                                                  double meter_fix_altitude_m,
                                                                  double fallback_min_speed_fraction);

/// The sim summary JSON without message counts: summaryToJson() plus scenario, operations, seed, num_pads,
/// start_time, end_time (@p end_time_s), time_factor, wall_time_s, timed_out, wind (forecast and
/// truth files, turbulence seed, route planner, no-fly file) and initial_soc (the true entry
/// charge per aircraft: the traffic as flown).
nlohmann::json runSummaryJson(const TrafficSimulator& sim, double end_time_s, double wall_s, bool timed_out);

}  // namespace uam_sim
