// rosrun uam_sim uam_traffic --scenario NAME|PATH [--config-dir DIR] [--seed N] [--output OUT.csv]
// Generates the seeded Poisson traffic of a scenario (the same the sim would fly) and writes the
// traffic CSV (stdout without --output); the last stdout line is a JSON object with the counts.
#include <cstdint>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/json_util.h>
#include <uam_vehicle_models/vehicle.h>

#include "uam_sim/traffic.h"

int main(int argc, char** argv) {
  namespace cli = uam_vehicle_models::cli;
  std::string scenario, config_dir = uam_vehicle_models::defaultConfigDir(), output;
  std::optional<std::uint32_t> seed;
  CLI::App app("Seeded Poisson traffic of a scenario (the traffic the sim flies) as a traffic CSV; "
               "the last stdout line is a JSON object with the counts.",
               "uam_traffic");
  app.add_option("--scenario", scenario, "scenario name (config/scenarios/NAME.yaml) or path to a YAML file")
      ->required();
  app.add_option("--config-dir", config_dir, "configuration directory (holds scenarios/, vehicles/)")
      ->capture_default_str();
  app.add_option("--seed", seed, "random seed replacing the scenario's [integer in 0..4294967295]")
      ->check(cli::integerRange(0, 4294967295LL));
  app.add_option("--output", output, "write the CSV here instead of stdout");
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  try {
    const bool is_path = scenario.find('/') != std::string::npos ||
                         (scenario.size() > 5 && scenario.compare(scenario.size() - 5, 5, ".yaml") == 0);
    const std::string path = is_path ? scenario : config_dir + "/scenarios/" + scenario + ".yaml";
    uam_sim::ScenarioConfig s = uam_sim::loadScenarioFile(path, config_dir);
    if (seed) s.seed = *seed;
    const auto traffic = uam_sim::generateTraffic(s);
    std::map<std::string, int> per_class;
    for (const auto& a : traffic) ++per_class[uam_sim::aircraftClassName(a.vehicle_class)];
    if (!output.empty()) uam_sim::writeTrafficCsv(output, traffic);
    else uam_sim::writeTrafficCsv("/dev/stdout", traffic);
    uam_vehicle_models::json::Object summary;
    summary["scenario"] = s.name;
    summary["seed"] = s.seed;
    summary["arrivals"] = traffic.size();
    summary["winged"] = per_class["winged"];
    summary["wingless"] = per_class["wingless"];
    summary["last_entry_s"] = uam_vehicle_models::json::number(traffic.empty() ? 0.0 : traffic.back().entry_time_s, 6);
    std::cout << uam_vehicle_models::json::line(summary) << std::endl;
  } catch (const std::exception& e) {
    return cli::reportError("uam_traffic", e.what());
  }
  return 0;
}
