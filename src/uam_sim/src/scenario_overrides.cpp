#include "uam_sim/scenario_overrides.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

namespace uam_sim {

namespace fs = std::filesystem;

namespace {
// Keys the loaders read (scenario.cpp) that a file may leave out.
const std::set<std::string> kScenarioKeys = {"name",          "seed",           "scheduler_profile", "vertiport",
                                             "id_prefix",     "start_time_s",   "time_factor",       "max_duration_s",
                                             "battery_spread", "battery_telemetry", "airways", "wind",
                                             "route_planner", "no_fly"};
const std::set<std::string> kWindKeys = {"forecast", "truth", "turbulence"};
const std::set<std::string> kTelemetryKeys = {"rate_hz", "voltage_noise_std_V", "current_noise_std_A",
                                              "temperature_noise_std_K", "onboard_estimation", "initial_soc_std"};
const std::set<std::string> kAirwayKeys = {"name",           "vehicle_type",     "vehicle_class",   "bearing_deg",
                                           "bearing_spread_deg", "start_distance_m", "cruise_altitude_m",
                                           "rate_per_hour",  "count",            "window_start_s",  "window_end_s",
                                           "initial_soc_min", "initial_soc_max"};
const std::set<std::string> kVertiportKeys = {"name",          "layout",          "num_pads",
                                              "pad_radius_m",  "pad_positions",   "metering_gate_radius_m",
                                              "transition_time_s", "meter_fix_altitude_m", "pad_zone_radius_m",
                                              "min_pad_spacing_m", "map_x_m",     "map_y_m",
                                              "map_z_m"};

YAML::Node loadFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ": " + e.what());
  }
}

bool hasKey(const YAML::Node& map, const std::string& key) {
  if (!map.IsMap()) return false;
  for (const auto& kv : map)
    if (kv.first.as<std::string>() == key) return true;
  return false;
}

std::string listing(const std::set<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

/// Sets @p key of @p map when the file holds it or the loader knows it, else throws naming @p full_key.
void setKnown(YAML::Node map, const std::string& key, const std::string& value, const std::set<std::string>& known,
              const std::string& full_key, const std::string& where) {
  if (!hasKey(map, key) && !known.count(key))
    throw ScenarioError("unknown key '" + full_key + "' (" + where + " keys: " + listing(known) + ")");
  map[key] = YAML::Load(value);
}

void setAirway(YAML::Node airway, const std::string& key, const std::string& value, const std::string& full_key) {
  setKnown(airway, key, value, kAirwayKeys, full_key, "airway");
  if (key == "rate_per_hour") airway.remove("count");
  if (key == "count") airway.remove("rate_per_hour");
}

void writeYaml(const std::string& path, const YAML::Node& node) {
  std::ofstream out(path);
  out << "# written by uam_headless: the run's configuration with its --set overrides\n" << node << "\n";
  if (!out) throw ScenarioError("cannot write '" + path + "'");
}
}  // namespace

std::pair<std::string, std::string> parseOverride(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set '" + text + "': expected KEY=VALUE (e.g. scheduler.num_pads=3)");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

EffectiveScenario writeEffectiveScenario(const std::string& scenario_path, const std::string& config_dir,
                                         const std::vector<std::pair<std::string, std::string>>& overrides,
                                         const std::vector<std::string>& handled_prefixes,
                                         const std::string& out_dir) {
  EffectiveScenario result;
  YAML::Node scenario = loadFile(scenario_path);
  if (!scenario.IsMap()) throw ScenarioError(scenario_path + ": a scenario is a mapping");
  std::vector<std::pair<std::string, std::string>> vertiport_sets;
  const auto prefixed = [](const std::string& key, const std::string& prefix) {
    return key.compare(0, prefix.size(), prefix) == 0;
  };
  try {
    for (const auto& [key, value] : overrides) {
      if (prefixed(key, "vertiport.")) {
        vertiport_sets.emplace_back(key.substr(10), value);
      } else if (key == "scheduler.num_pads") {
        vertiport_sets.emplace_back("num_pads", value);
      } else if (std::any_of(handled_prefixes.begin(), handled_prefixes.end(),
                             [&](const std::string& p) { return prefixed(key, p); })) {
        result.rest.emplace_back(key, value);
      } else if (prefixed(key, "traffic.")) {
        YAML::Node airways = scenario["airways"];
        if (!airways.IsSequence()) throw ScenarioError(scenario_path + ": 'airways' must be a list");
        for (std::size_t i = 0; i < airways.size(); ++i) setAirway(airways[i], key.substr(8), value, key);
      } else if (prefixed(key, "airways.")) {
        const std::string rest = key.substr(8);
        const std::size_t dot = rest.find('.');
        std::size_t index = 0;
        YAML::Node airways = scenario["airways"];
        bool ok = dot != std::string::npos && dot > 0 && airways.IsSequence();
        try {
          if (ok) index = std::stoul(rest.substr(0, dot));
        } catch (const std::exception&) {
          ok = false;
        }
        if (!ok || index >= airways.size())
          throw ScenarioError("unknown key '" + key + "' (airways.N.KEY with N in 0.." +
                              std::to_string(airways.IsSequence() ? airways.size() - 1 : 0) + ")");
        setAirway(airways[index], rest.substr(dot + 1), value, key);
      } else if (prefixed(key, "battery_telemetry.")) {
        YAML::Node block = scenario["battery_telemetry"];
        if (!block) scenario["battery_telemetry"] = YAML::Node(YAML::NodeType::Map);
        setKnown(scenario["battery_telemetry"], key.substr(18), value, kTelemetryKeys, key, "battery_telemetry");
      } else if (prefixed(key, "wind.")) {
        if (!scenario["wind"]) scenario["wind"] = YAML::Node(YAML::NodeType::Map);
        if (key != "wind.turbulence" && value.empty())  // "" = calm (an empty YAML value would be null)
          setKnown(scenario["wind"], key.substr(5), "\"\"", kWindKeys, key, "wind");
        else
          setKnown(scenario["wind"], key.substr(5), value, kWindKeys, key, "wind");
      } else if (key.find('.') == std::string::npos) {
        setKnown(scenario, key, value, kScenarioKeys, key, "scenario");
      } else {
        std::string prefixes = "traffic., airways.N., battery_telemetry., wind., vertiport., scheduler.num_pads";
        for (const std::string& p : handled_prefixes) prefixes += ", " + p;
        throw ScenarioError("unknown key '" + key + "' (known prefixes: " + prefixes + ")");
      }
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError(std::string("--set: bad YAML value: ") + e.what());
  }
  const auto name = [&](const char* key) {
    if (!scenario[key] || !scenario[key].IsScalar())
      throw ScenarioError(scenario_path + ": required field '" + std::string(key) + "' is missing");
    return scenario[key].as<std::string>();
  };
  const std::string vertiport_name = name("vertiport"), profile_name = name("scheduler_profile");
  const std::string vertiport_path = config_dir + "/vertiports/" + vertiport_name + ".yaml";
  const std::string profile_path = config_dir + "/scheduler/" + profile_name + ".yaml";
  for (const std::string& p : {vertiport_path, profile_path})
    if (!fs::exists(p)) throw ScenarioError(scenario_path + ": no file '" + p + "'");
  YAML::Node vertiport = loadFile(vertiport_path);
  try {
    for (const auto& [key, value] : vertiport_sets) {
      const std::string full = key == "num_pads" ? "vertiport.num_pads" : "vertiport." + key;
      setKnown(vertiport, key, value, kVertiportKeys, full, "vertiport");
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError(std::string("--set: bad YAML value: ") + e.what());
  }

  fs::create_directories(out_dir);
  for (const char* sub : {"scenarios", "scheduler", "vertiports"}) fs::create_directories(fs::path(out_dir) / sub);
  for (const auto& entry : fs::directory_iterator(config_dir)) {
    const std::string sub = entry.path().filename().string();
    const fs::path link = fs::path(out_dir) / sub;
    if (sub == "scenarios" || sub == "scheduler" || sub == "vertiports" || fs::exists(fs::symlink_status(link)))
      continue;
    fs::create_symlink(fs::absolute(entry.path()), link);
  }
  result.config_dir = out_dir;
  result.profile_name = profile_name;
  result.scenario_path = out_dir + "/scenarios/" + fs::path(scenario_path).stem().string() + ".yaml";
  writeYaml(result.scenario_path, scenario);
  writeYaml(out_dir + "/vertiports/" + vertiport_name + ".yaml", vertiport);
  fs::copy_file(profile_path, out_dir + "/scheduler/" + profile_name + ".yaml", fs::copy_options::overwrite_existing);
  return result;
}

}  // namespace uam_sim
