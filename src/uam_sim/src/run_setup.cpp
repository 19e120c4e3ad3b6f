#include "uam_sim/run_setup.h"

#include <algorithm>

#include <uam_vehicle_models/vehicle.h>

#include "uam_sim/vehicle_performance.h"

namespace uam_sim {

std::map<std::string, VehiclePerformance> loadVehiclePerformances(const std::vector<Arrival>& traffic,
                                                                  const std::string& config_dir,
                                                                  double meter_fix_altitude_m,
                                                                  double fallback_min_speed_fraction) {
  std::map<std::string, double> max_alt;
  for (const Arrival& a : traffic) max_alt[a.vehicle_type] = std::max(max_alt[a.vehicle_type], a.altitude_m);
  std::map<std::string, VehiclePerformance> vehicles;
  for (const auto& [type, alt] : max_alt) {
    const auto cfg = uam_vehicle_models::loadVehicleConfig(type, config_dir);
    vehicles[type] = performanceFromVehicleConfig(cfg, alt, meter_fix_altitude_m, fallback_min_speed_fraction);
  }
  return vehicles;
}

nlohmann::json runSummaryJson(const TrafficSimulator& sim, double end_time_s, double wall_s, bool timed_out) {
  const ScenarioConfig& scenario = sim.scenario();
  nlohmann::json j = summaryToJson(sim.summary());
  j["scenario"] = scenario.name;
  j["operations"] = operationsName(scenario.operations);
  j["seed"] = scenario.seed;
  j["num_pads"] = scenario.vertiport.num_pads;
  j["start_time"] = scenario.start_time_s;
  j["end_time"] = end_time_s;
  j["time_factor"] = scenario.time_factor;
  j["wall_time_s"] = wall_s;
  j["timed_out"] = timed_out;
  const ScenarioWind& wind = scenario.wind;
  j["wind"] = {{"forecast_file", wind.forecast_file},
               {"truth_file", wind.truth_file},
               {"turbulence_seed", wind.turbulence ? nlohmann::json(wind.turbulence->seed) : nlohmann::json()},
               {"route_planner", scenario.route_planner},
               {"no_fly_file", scenario.no_fly_file}};
  nlohmann::json initial_soc = nlohmann::json::object();
  for (const AircraftRecord& r : sim.records()) initial_soc[r.arrival.id] = r.arrival.initial_soc;
  j["initial_soc"] = initial_soc;
  return j;
}

}  // namespace uam_sim
