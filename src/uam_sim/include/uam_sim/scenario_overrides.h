/// @file scenario_overrides.h
/// `--set KEY=VALUE` for the headless run (uam_headless): a scenario, its vertiport and its traffic changed
/// by dotted key, then written as an effective config directory that the ordinary loaders read
/// (loadScenarioFile()). ROS-free. Keys (src/uam_sim/README.md "Headless runs"):
///   NAME                  a scenario key (seed, time_factor, max_duration_s, battery_spread, ...)
///   battery_telemetry.K   a key of the scenario's battery_telemetry block
///   airways.N.K           key K of airway N (0-based)
///   traffic.K             key K of every airway; rate_per_hour drops count and count drops rate_per_hour
///   vertiport.K           a key of the scenario's vertiport file
///   scheduler.num_pads    the vertiport's pad count (the scheduler takes it from the vertiport)
/// Other `scheduler.*` keys and `sim.*` keys are not handled here (ScenarioOverrides::rest).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "uam_sim/scenario.h"

namespace uam_sim {

/// "KEY=VALUE" -> (KEY, VALUE); throws ScenarioError naming the text without '=' or with an empty key.
std::pair<std::string, std::string> parseOverride(const std::string& text);

/// Paths of a scenario with its overrides applied.
struct EffectiveScenario {
  std::string scenario_path;   ///< <config_dir>/scenarios/<name>.yaml
  std::string config_dir;      ///< the effective config directory (scenarios/, scheduler/, vertiports/ written,
                               ///< every other entry of the original config directory linked)
  std::string profile_name;    ///< the scheduler profile the scenario names
  /// Overrides not applied here, in order ("scheduler.K" other than num_pads, "sim.K", anything else the
  /// caller handles); their keys still carry the prefix.
  std::vector<std::pair<std::string, std::string>> rest;
};

/// Reads @p scenario_path (and the vertiport and scheduler profile it names under @p config_dir), applies the
/// overrides in order and writes the three files under @p out_dir (created; other config entries linked).
/// VALUE is YAML text ("3", "true", "[1, 2]"). Throws ScenarioError "unknown key 'KEY' (...)" for a key that
/// the scenario, airway or vertiport neither holds nor knows, and for a prefix no one handles
/// (@p handled_prefixes lists the prefixes the caller takes, e.g. {"scheduler.", "sim."}).
EffectiveScenario writeEffectiveScenario(const std::string& scenario_path, const std::string& config_dir,
                                         const std::vector<std::pair<std::string, std::string>>& overrides,
                                         const std::vector<std::string>& handled_prefixes,
                                         const std::string& out_dir);

}  // namespace uam_sim
