#include "uam_sim/scenario.h"

#include <yaml-cpp/yaml.h>
#include <uam_vehicle_models/wind_config.h>
#include <uam_vehicle_models/yaml_util.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <type_traits>
#include <utility>

namespace uam_sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// Optional scalar: keeps @p fallback when absent; throws naming the field when of wrong type.
template <typename T>
T get(const YAML::Node& node, const std::string& key, const T& fallback, const std::string& where) {
  const YAML::Node v = node[key];
  if (!v) return fallback;
  T value;
  try {
    value = v.as<T>();
  } catch (const YAML::Exception&) {
    throw ScenarioError(where + " line " + std::to_string(v.Mark().line + 1) + ": field '" + key +
                        "' has a bad value");
  }
  if constexpr (std::is_floating_point<T>::value) {
    if (!std::isfinite(value))
      throw ScenarioError(where + " line " + std::to_string(v.Mark().line + 1) + ": field '" + key +
                          "' must be a finite number");
  }
  return value;
}

template <typename T>
T require(const YAML::Node& node, const std::string& key, const std::string& where) {
  if (!node[key]) throw ScenarioError(where + ": required field '" + key + "' is missing");
  return get<T>(node, key, T(), where);
}

void check(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw ScenarioError(where + ": " + what);
}

YAML::Node loadYaml(const std::string& path) {
  try {
    return uam_vehicle_models::loadYamlFileStrict(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError("cannot open '" + path + "'");
  } catch (const uam_vehicle_models::YamlDuplicateKeyError& e) {
    throw ScenarioError(e.what());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ": YAML syntax error: " + e.what());
  }
}

/// "a, b": the NAME of every NAME.yaml in dir.
std::string availableNames(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

/// <dir>/<name>.yaml named by the scenario's @p key; an unknown name is an error naming both.
std::string namedFile(const std::string& scenario_path, const std::string& key, const std::string& name,
                      const std::string& dir) {
  const std::string path = dir + "/" + name + ".yaml";
  if (!std::filesystem::is_regular_file(path))
    throw ScenarioError(scenario_path + ": " + key + " '" + name + "': no file '" + path +
                        "' (available: " + availableNames(dir) + ")");
  return path;
}

/// The wind file @p file (resolved), loaded; a WindConfigError becomes a ScenarioError naming the scenario key.
uam_vehicle_models::WindModel loadScenarioWind(const std::string& scenario_path, const std::string& key,
                                               const std::string& file) {
  try {
    return uam_vehicle_models::loadWindField(file);
  } catch (const std::exception& e) {
    throw ScenarioError(scenario_path + ": " + key + ": " + e.what());
  }
}

/// The `wind` block: forecast, truth (default: the forecast) and turbulence (default: the truth file's).
ScenarioWind parseWind(const YAML::Node& w, const std::string& path, const std::string& config_dir) {
  check(w.IsMap(), path, "wind must be a map of forecast, truth, turbulence");
  for (const auto& kv : w) {
    const std::string key = kv.first.as<std::string>();
    check(key == "forecast" || key == "truth" || key == "turbulence", path + ": wind",
          "unknown key '" + key + "' (forecast, truth, turbulence)");
  }
  const std::string where = path + ": wind";
  ScenarioWind out;
  out.forecast_file =
      resolveConfigFile(path, "wind.forecast", get<std::string>(w, "forecast", "", where), config_dir, "wind");
  std::optional<uam_vehicle_models::TurbulenceParams> file_turbulence;
  if (!out.forecast_file.empty()) {
    const uam_vehicle_models::WindModel m = loadScenarioWind(path, "wind.forecast", out.forecast_file);
    out.forecast = m.field;
    file_turbulence = m.turbulence;
  }
  out.truth_file = out.forecast_file;
  out.truth = out.forecast;
  if (w["truth"]) {
    out.truth_file = resolveConfigFile(path, "wind.truth", get<std::string>(w, "truth", "", where), config_dir, "wind");
    out.truth = nullptr;
    file_turbulence.reset();
    if (!out.truth_file.empty()) {
      const uam_vehicle_models::WindModel m = loadScenarioWind(path, "wind.truth", out.truth_file);
      out.truth = m.field;
      file_turbulence = m.turbulence;
    }
  }
  out.turbulence = file_turbulence;
  if (const YAML::Node t = w["turbulence"]) {
    // the wind file format's own turbulence block, parsed and checked by the wind library
    YAML::Node holder(YAML::NodeType::Map);
    holder["type"] = "calm";
    holder["turbulence"] = t;
    try {
      out.turbulence = uam_vehicle_models::windFieldFromYaml(holder, where).turbulence;
    } catch (const std::exception& e) {
      throw ScenarioError(e.what());
    }
  }
  return out;
}

}  // namespace

std::string resolveConfigFile(const std::string& scenario_path, const std::string& key, const std::string& value,
                              const std::string& config_dir, const std::string& subdir) {
  if (value.empty()) return "";
  const bool is_path = value.find('/') != std::string::npos ||
                       (value.size() > 5 && value.compare(value.size() - 5, 5, ".yaml") == 0);
  if (!is_path) return namedFile(scenario_path, key, value, config_dir + "/" + subdir);
  const std::filesystem::path p(value);
  const std::string full = p.is_absolute() ? value : config_dir + "/" + value;
  if (!std::filesystem::is_regular_file(full))
    throw ScenarioError(scenario_path + ": " + key + " '" + value + "': no file '" + full + "'");
  return full;
}

AircraftClass parseAircraftClass(const std::string& text, const std::string& context) {
  const std::string t = lower(text);
  if (t == "wingless" || t == "0") return AircraftClass::Wingless;
  if (t == "winged" || t == "1") return AircraftClass::Winged;
  throw ScenarioError(context + ": unknown vehicle class '" + text + "' (winged or wingless)");
}

std::string aircraftClassName(AircraftClass cls) {
  return cls == AircraftClass::Winged ? "winged" : "wingless";
}

Operations parseOperations(const std::string& text, const std::string& context) {
  const std::string t = lower(text);
  if (t == "emergent") return Operations::Emergent;
  if (t == "expanded") return Operations::Expanded;
  throw ScenarioError(context + ": unknown operations '" + text + "' (emergent or expanded)");
}

std::string operationsName(Operations ops) { return ops == Operations::Expanded ? "expanded" : "emergent"; }

void layoutPads(VertiportConfig* v) {
  const std::string where = "vertiport '" + v->name + "'";
  if (v->layout == "explicit") {
    check(!v->pad_x_m.empty() && v->pad_x_m.size() == v->pad_y_m.size(), where,
          "layout explicit needs pad_positions");
    v->num_pads = static_cast<int>(v->pad_x_m.size());
    return;
  }
  check(v->num_pads >= 1, where, "num_pads must be >= 1");
  check(v->pad_radius_m >= 0.0 && std::isfinite(v->pad_radius_m), where, "pad_radius_m must be >= 0");
  v->pad_x_m.assign(v->num_pads, 0.0);
  v->pad_y_m.assign(v->num_pads, 0.0);
  if (v->layout == "point") {
    check(v->num_pads == 1, where, "layout point has exactly one pad");
  } else if (v->layout == "line") {
    for (int i = 0; i < v->num_pads; ++i)
      v->pad_x_m[i] = v->num_pads == 1 ? 0.0 : -v->pad_radius_m + 2.0 * v->pad_radius_m * i / (v->num_pads - 1);
  } else if (v->layout == "polygon") {
    for (int i = 0; i < v->num_pads; ++i) {
      const double a = M_PI / 2.0 + 2.0 * M_PI * i / v->num_pads;  // first pad north of the centroid
      v->pad_x_m[i] = v->num_pads == 1 ? 0.0 : v->pad_radius_m * std::cos(a);
      v->pad_y_m[i] = v->num_pads == 1 ? 0.0 : v->pad_radius_m * std::sin(a);
    }
  } else {
    throw ScenarioError(where + ": unknown layout '" + v->layout + "' (point, line, polygon, explicit)");
  }
}

void validatePadSpacing(const VertiportConfig& v) {
  const std::string where = "vertiport '" + v.name + "'";
  check(v.min_pad_spacing_m >= 0.0 && std::isfinite(v.min_pad_spacing_m), where, "min_pad_spacing_m must be >= 0");
  for (std::size_t i = 0; i < v.pad_x_m.size(); ++i)
    for (std::size_t j = i + 1; j < v.pad_x_m.size(); ++j) {
      const double d = std::hypot(v.pad_x_m[i] - v.pad_x_m[j], v.pad_y_m[i] - v.pad_y_m[j]);
      std::ostringstream msg;
      msg << "pads " << i << " and " << j << " are " << d << " m apart, closer than min_pad_spacing_m "
          << v.min_pad_spacing_m << " m (a larger pad_radius_m or other pad_positions)";
      check(d >= v.min_pad_spacing_m - 1e-6, where, msg.str());
    }
}

VertiportConfig loadVertiportFile(const std::string& path) {
  const YAML::Node y = loadYaml(path);
  VertiportConfig v;
  v.name = get<std::string>(y, "name", v.name, path);
  v.layout = lower(get<std::string>(y, "layout", v.layout, path));
  v.num_pads = get<int>(y, "num_pads", v.num_pads, path);
  v.pad_radius_m = get<double>(y, "pad_radius_m", v.pad_radius_m, path);
  v.metering_gate_radius_m = get<double>(y, "metering_gate_radius_m", v.metering_gate_radius_m, path);
  v.transition_time_s = get<double>(y, "transition_time_s", v.transition_time_s, path);
  v.meter_fix_altitude_m = get<double>(y, "meter_fix_altitude_m", v.meter_fix_altitude_m, path);
  v.pad_zone_radius_m = get<double>(y, "pad_zone_radius_m", v.pad_zone_radius_m, path);
  v.min_pad_spacing_m = get<double>(y, "min_pad_spacing_m", v.min_pad_spacing_m, path);
  v.map_x_m = get<double>(y, "map_x_m", v.map_x_m, path);
  v.map_y_m = get<double>(y, "map_y_m", v.map_y_m, path);
  v.map_z_m = get<double>(y, "map_z_m", v.map_z_m, path);
  if (y["pad_positions"]) {
    const YAML::Node pads = y["pad_positions"];
    check(pads.IsSequence(), path, "pad_positions must be a list of [x, y]");
    for (std::size_t i = 0; i < pads.size(); ++i) {
      check(pads[i].IsSequence() && pads[i].size() == 2, path,
            "pad_positions[" + std::to_string(i) + "] must be [x, y]");
      v.pad_x_m.push_back(pads[i][0].as<double>());
      v.pad_y_m.push_back(pads[i][1].as<double>());
    }
  }
  check(v.metering_gate_radius_m > 0.0, path, "metering_gate_radius_m must be > 0");
  check(v.transition_time_s >= 0.0, path, "transition_time_s must be >= 0");
  check(v.meter_fix_altitude_m >= 0.0, path, "meter_fix_altitude_m must be >= 0");
  check(v.pad_zone_radius_m > 0.0, path, "pad_zone_radius_m must be > 0");
  layoutPads(&v);
  try {
    validatePadSpacing(v);
  } catch (const ScenarioError& e) {
    throw ScenarioError(path + ": " + e.what());
  }
  return v;
}

ScenarioConfig loadScenarioFile(const std::string& path, const std::string& config_dir) {
  const YAML::Node y = loadYaml(path);
  ScenarioConfig s;
  s.name = get<std::string>(y, "name", s.name, path);
  s.seed = get<std::uint32_t>(y, "seed", s.seed, path);
  for (const char* misplaced : {"operations", "num_pads"})
    check(!y[misplaced], path,
          std::string("key '") + misplaced + "' does not belong in a scenario: it lives in " +
              (std::string(misplaced) == "operations" ? "the scheduler profile (config/scheduler/<scheduler_profile>.yaml)"
                                                       : "the vertiport (config/vertiports/<vertiport>.yaml)"));
  s.vertiport_name = require<std::string>(y, "vertiport", path);
  s.scheduler_profile = require<std::string>(y, "scheduler_profile", path);
  s.id_prefix = get<std::string>(y, "id_prefix", s.id_prefix, path);
  s.start_time_s = get<double>(y, "start_time_s", s.start_time_s, path);
  s.time_factor = get<double>(y, "time_factor", s.time_factor, path);
  s.max_duration_s = get<double>(y, "max_duration_s", s.max_duration_s, path);
  s.battery_spread = get<bool>(y, "battery_spread", s.battery_spread, path);
  if (const YAML::Node t = y["battery_telemetry"]) {
    const std::string where = path + ": battery_telemetry";
    BatteryTelemetryParams& b = s.battery_telemetry;
    const std::pair<const char*, double*> numbers[] = {{"rate_hz", &b.rate_hz},
                                                       {"voltage_noise_std_V", &b.voltage_noise_std_V},
                                                       {"current_noise_std_A", &b.current_noise_std_A},
                                                       {"temperature_noise_std_K", &b.temperature_noise_std_K},
                                                       {"initial_soc_std", &b.initial_soc_std}};
    check(t.IsMap(), path, "battery_telemetry must be a map of rate_hz, voltage_noise_std_V, current_noise_std_A, "
                           "temperature_noise_std_K, onboard_estimation, initial_soc_std");
    for (const auto& kv : t) {
      const std::string key = kv.first.as<std::string>();
      const bool known = key == "onboard_estimation" ||
                         std::any_of(std::begin(numbers), std::end(numbers), [&](const auto& n) { return key == n.first; });
      check(known, where, "unknown key '" + key + "'");
    }
    for (const auto& [key, field] : numbers) *field = get<double>(t, key, *field, where);
    b.onboard_estimation = get<bool>(t, "onboard_estimation", b.onboard_estimation, where);
    try {
      validateBatteryTelemetryParams(b);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(path + ": " + e.what());
    }
  }
  if (const YAML::Node w = y["wind"]) s.wind = parseWind(w, path, config_dir);
  s.route_planner = lower(get<std::string>(y, "route_planner", s.route_planner, path));
  check(std::any_of(std::begin(kRoutePlanners), std::end(kRoutePlanners),
                    [&](const char* name) { return s.route_planner == name; }),
        path, "route_planner '" + s.route_planner + "' is not one of straight, mdp, ocp");
  s.no_fly_file = resolveConfigFile(path, "no_fly", get<std::string>(y, "no_fly", "", path), config_dir, "airspace");
  check(s.start_time_s > 0.0, path, "start_time_s must be > 0 (zero times mean 'unset' in the messages)");
  check(s.time_factor > 0.0, path, "time_factor must be > 0");
  check(s.max_duration_s > 0.0, path, "max_duration_s must be > 0");
  s.vertiport = loadVertiportFile(namedFile(path, "vertiport", s.vertiport_name, config_dir + "/vertiports"));
  const std::string profile_path =
      namedFile(path, "scheduler_profile", s.scheduler_profile, config_dir + "/scheduler");
  s.operations = parseOperations(require<std::string>(loadYaml(profile_path), "operations", profile_path),
                                 profile_path + ": operations");

  const YAML::Node airways = y["airways"];
  check(airways && airways.IsSequence() && airways.size() > 0, path, "'airways' must be a non-empty list");
  for (std::size_t i = 0; i < airways.size(); ++i) {
    const YAML::Node a = airways[i];
    AirwayConfig w;
    const std::string where = path + ": airways[" + std::to_string(i) + "]";
    w.name = get<std::string>(a, "name", "airway" + std::to_string(i), where);
    w.vehicle_type = require<std::string>(a, "vehicle_type", where);
    w.vehicle_class = parseAircraftClass(require<std::string>(a, "vehicle_class", where), where);
    w.bearing_rad = require<double>(a, "bearing_deg", where) * kDegToRad;
    w.bearing_spread_rad = get<double>(a, "bearing_spread_deg", 0.0, where) * kDegToRad;
    w.start_distance_m = get<double>(a, "start_distance_m", w.start_distance_m, where);
    w.cruise_altitude_m = get<double>(a, "cruise_altitude_m", w.cruise_altitude_m, where);
    w.rate_per_hour = get<double>(a, "rate_per_hour", 0.0, where);
    w.count = get<int>(a, "count", 0, where);
    w.window_start_s = get<double>(a, "window_start_s", w.window_start_s, where);
    w.window_end_s = get<double>(a, "window_end_s", w.window_end_s, where);
    w.initial_soc_min = get<double>(a, "initial_soc_min", w.initial_soc_min, where);
    w.initial_soc_max = get<double>(a, "initial_soc_max", w.initial_soc_max, where);
    check((w.rate_per_hour > 0.0) != (w.count > 0), where, "give exactly one of rate_per_hour (> 0) or count (> 0)");
    check(w.count >= 0 && w.rate_per_hour >= 0.0, where, "count and rate_per_hour must be >= 0");
    check(w.window_end_s > w.window_start_s && w.window_start_s >= 0.0, where,
          "window must satisfy 0 <= window_start_s < window_end_s");
    check(w.start_distance_m > s.vertiport.pad_zone_radius_m, where,
          "start_distance_m must exceed the vertiport's pad_zone_radius_m");
    check(w.cruise_altitude_m > s.vertiport.meter_fix_altitude_m, where,
          "cruise_altitude_m must exceed the meter fix altitude");
    check(w.initial_soc_min >= 0.0 && w.initial_soc_max <= 1.0 && w.initial_soc_min <= w.initial_soc_max, where,
          "need 0 <= initial_soc_min <= initial_soc_max <= 1");
    check(w.bearing_spread_rad >= 0.0, where, "bearing_spread_deg must be >= 0");
    s.airways.push_back(w);
  }
  return s;
}

}  // namespace uam_sim
