// rosrun uam_sim uam_scenario_param --scenario-file FILE --config-dir DIR --key KEY
// Prints (without a newline) the value the trajectory optimizer gets from a scenario, for launch files
// (<param name=... command="rosrun uam_sim uam_scenario_param ..."/>): KEY wind_file (the resolved
// wind.forecast file, "" = calm), route_planner (straight | mdp | ocp) or no_fly_file (the resolved no_fly
// file, "" = none). The scenario is loaded and checked in full: a bad one fails with exit code 2 and a
// one-line error on stderr naming the file and key.
#include <iostream>
#include <string>

#include <uam_vehicle_models/cli_util.h>

#include "uam_sim/scenario.h"

int main(int argc, char** argv) {
  namespace cli = uam_vehicle_models::cli;
  std::string scenario_file, config_dir, key;
  CLI::App app("One value the trajectory optimizer takes from a scenario file, printed without a newline.",
               "uam_scenario_param");
  app.add_option("--scenario-file", scenario_file, "scenario YAML file")->required();
  app.add_option("--config-dir", config_dir, "configuration directory (holds scenarios/, wind/, airspace/)")
      ->required();
  app.add_option("--key", key, "wind_file, route_planner or no_fly_file")
      ->required()
      ->check(CLI::IsMember({"wind_file", "route_planner", "no_fly_file"}));
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  try {
    const uam_sim::ScenarioConfig s = uam_sim::loadScenarioFile(scenario_file, config_dir);
    if (key == "wind_file") std::cout << s.wind.forecast_file;
    if (key == "route_planner") std::cout << s.route_planner;
    if (key == "no_fly_file") std::cout << s.no_fly_file;
    std::cout.flush();
  } catch (const std::exception& e) {
    return cli::reportError("uam_scenario_param", e.what());
  }
  return 0;
}
