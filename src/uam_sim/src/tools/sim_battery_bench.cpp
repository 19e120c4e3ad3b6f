// Per-tick cost of the simulator with and without each aircraft's pack:
//   rosrun uam_sim uam_sim_battery_bench [--config-dir DIR] [--vehicle ehang184] [--aircraft 100] [--ticks 600]
//       [--tick-s 1] [--repeat 3]
// Every aircraft enters at the scenario start 20 km out and flies (cruise, then hover at MF1) without an RTA;
// the same traffic runs once with the vehicle's pack and once with energy counting only. One JSON line:
// CPU time per tick [us] (best of the repeats) for both and their difference (the battery stepping).
#include <algorithm>
#include <cmath>
#include <ctime>
#include <iostream>

#include <nlohmann/json.hpp>
#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/vehicle.h>

#include "uam_sim/simulator.h"
#include "uam_sim/vehicle_performance.h"

namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time per tick [s] of @p ticks advances of @p tick_s for @p aircraft aircraft of @p vehicle.
/// Also gives the lowest SoC at the end and how many packs reached the end of discharge (they step no more).
double perTick_s(const uam_sim::VehiclePerformance& vehicle, int aircraft, int ticks, double tick_s, double* min_soc,
                 int* end_of_discharge) {
  uam_sim::ScenarioConfig scenario;
  uam_sim::layoutPads(&scenario.vertiport);
  std::vector<uam_sim::Arrival> arrivals;
  for (int k = 0; k < aircraft; ++k) {
    uam_sim::Arrival a;
    a.id = "B" + std::to_string(k);
    a.vehicle_type = vehicle.vehicle_type;
    a.distance_m = 20000.0;
    a.altitude_m = 500.0;
    a.bearing_rad = 2.0 * M_PI * k / aircraft;
    a.initial_soc = 0.95;
    arrivals.push_back(a);
  }
  uam_sim::TrafficSimulator sim(scenario, arrivals, {{vehicle.vehicle_type, vehicle}}, uam_sim::SimSettings{});
  sim.advance(scenario.start_time_s);
  const double start = cpuSeconds();
  for (int i = 1; i <= ticks; ++i) sim.advance(scenario.start_time_s + i * tick_s);
  const double per_tick = (cpuSeconds() - start) / ticks;
  *min_soc = 1.0;
  for (const uam_sim::AircraftSnapshot& s : sim.flyingSnapshots()) *min_soc = std::min(*min_soc, s.true_state_of_charge);
  *end_of_discharge = sim.summary().end_of_discharge;
  return per_tick;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = uam_vehicle_models::cli;
  std::string config_dir = uam_vehicle_models::defaultConfigDir(), vehicle_name = "ehang184";
  int aircraft = 100, ticks = 600, repeat = 3;
  double tick_s = 1.0;
  CLI::App app("Per-tick CPU time of the simulator with each aircraft's pack and with energy counting only; "
               "one JSON line.",
               "uam_sim_battery_bench");
  app.add_option("--config-dir", config_dir, "configuration directory (holds vehicles/)")->capture_default_str();
  app.add_option("--vehicle", vehicle_name, "config/vehicles/NAME.yaml (needs the pack_* block)")
      ->capture_default_str();
  app.add_option("--aircraft", aircraft, "aircraft flying at once")->check(cli::integerRange(1, 100000));
  app.add_option("--ticks", ticks, "sim ticks timed")->check(cli::integerRange(1, 10000000));
  app.add_option("--tick-s", tick_s, "simulated time per tick")->check(cli::finiteRange(0.001, 3600.0, "s"));
  app.add_option("--repeat", repeat, "runs of each variant (the best counts)")->check(cli::integerRange(1, 100));
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  try {
    const auto config = uam_vehicle_models::loadVehicleConfig(vehicle_name, config_dir);
    uam_sim::VehiclePerformance with_pack = uam_sim::performanceFromVehicleConfig(config, 500.0, 5.0, 0.5);
    if (!with_pack.pack) throw std::invalid_argument("vehicle '" + vehicle_name + "' has no pack_* block");
    uam_sim::VehiclePerformance energy_only = with_pack;
    energy_only.pack.reset();
    double best_pack = INFINITY, best_energy = INFINITY, min_soc_pack = 0.0, min_soc_energy = 0.0;
    int eod = 0, eod_energy = 0;
    for (int r = 0; r < repeat; ++r) {
      best_pack = std::min(best_pack, perTick_s(with_pack, aircraft, ticks, tick_s, &min_soc_pack, &eod));
      best_energy = std::min(best_energy, perTick_s(energy_only, aircraft, ticks, tick_s, &min_soc_energy, &eod_energy));
    }
    std::cout << nlohmann::json{{"vehicle", vehicle_name},
                                {"aircraft", aircraft},
                                {"ticks", ticks},
                                {"tick_s", tick_s},
                                {"per_tick_us_pack", 1e6 * best_pack},
                                {"per_tick_us_energy_counting", 1e6 * best_energy},
                                {"battery_us_per_tick", 1e6 * (best_pack - best_energy)},
                                {"min_soc_pack", min_soc_pack},
                                {"min_soc_energy_counting", min_soc_energy},
                                {"end_of_discharge", eod}}
                     .dump()
              << "\n";
  } catch (const std::exception& e) {
    std::cerr << "uam_sim_battery_bench: error: " << cli::oneLine(e.what()) << "\n";
    return cli::kUsageErrorExitCode;
  }
  return 0;
}
