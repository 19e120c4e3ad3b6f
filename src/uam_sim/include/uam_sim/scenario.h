/// @file scenario.h
/// Scenario and vertiport configuration (docs/scheduling.md): airways with Poisson traffic,
/// vertiport geometry (pads, metering gate), simulation settings. Loaded from YAML
/// (config/scenarios/<name>.yaml, config/vertiports/<name>.yaml). ROS-free.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <uam_vehicle_models/wind.h>
#include <uam_vehicle_models/wind_turbulence.h>

#include "uam_sim/battery_telemetry.h"

namespace uam_sim {

/// Error in a scenario, vertiport or traffic file; the message names the file and field/row.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(const std::string& what) : std::runtime_error(what) {}
};

/// Aircraft class as used by the scheduler's separation rules (matches uam_msgs/EtaRequest CLASS_*).
enum class AircraftClass : std::uint8_t { Wingless = 0, Winged = 1 };

/// "wingless" / "winged" (case-insensitive) -> class; throws ScenarioError naming @p context otherwise.
AircraftClass parseAircraftClass(const std::string& text, const std::string& context);
/// Lower-case name of the class ("wingless" / "winged").
std::string aircraftClassName(AircraftClass cls);

/// Operations concept of the vertiport (docs/scheduling.md); the scheduler profile's `operations` key.
enum class Operations { Emergent, Expanded };
Operations parseOperations(const std::string& text, const std::string& context);
std::string operationsName(Operations ops);

/// One airway: a stream of arrivals of one vehicle type entering the planning horizon.
struct AirwayConfig {
  std::string name;                   ///< airway name (used in messages)
  std::string vehicle_type;           ///< config/vehicles/<vehicle_type>.yaml
  AircraftClass vehicle_class = AircraftClass::Wingless;
  double bearing_rad = 0.0;           ///< direction vertiport -> entry point, ENU (0 = east, CCW) [rad]
  double bearing_spread_rad = 0.0;    ///< entry bearing drawn uniformly in bearing +- spread [rad]
  double start_distance_m = 20000.0;  ///< along-track distance to the vertiport at entry [m]
  double cruise_altitude_m = 500.0;   ///< cruise altitude above the pad [m]
  double rate_per_hour = 0.0;         ///< Poisson rate [1/h]; used when count == 0
  int count = 0;                      ///< > 0: exactly this many arrivals, uniform in the window
  double window_start_s = 0.0;        ///< arrivals enter in [window_start_s, window_end_s) after the scenario start [s]
  double window_end_s = 3600.0;
  double initial_soc_min = 0.9;       ///< initial battery state of charge drawn uniformly in [min, max] [-]
  double initial_soc_max = 0.9;
};

/// Vertiport geometry (docs/scheduling.md): pads around the centroid under MF1, metering gate circle.
struct VertiportConfig {
  std::string name = "default";
  std::string layout = "point";          ///< point | line | polygon | explicit (pad_positions given)
  int num_pads = 1;
  double pad_radius_m = 30.0;            ///< distance of each pad from the centroid (line: half spacing) [m]
  std::vector<double> pad_x_m, pad_y_m;  ///< ENU pad positions in the `vertiport` frame [m] (filled by layoutPads)
  double metering_gate_radius_m = 400.0; ///< early expanded ops: metering gates on this circle [m]
  double transition_time_s = 30.0;       ///< early expanded ops: ETA(MF1) = ETA(MG) + transition [s]
  double meter_fix_altitude_m = 5.0;     ///< end of the descent above the pad (= landing) [m]
  double pad_zone_radius_m = 60.0;       ///< horizontal radius around the centroid that counts as "over the pads" [m]
  /// Smallest allowed centre-to-centre distance of two pads [m]: 61 m (200 ft), the spacing Pradeep's
  /// dissertation uses for a multi-pad vertiport (docs/scheduling.md "Vertiport").
  double min_pad_spacing_m = 61.0;
  double map_x_m = 0.0, map_y_m = 0.0, map_z_m = 0.0;  ///< position of `vertiport` in `map` [m]
};

/// The wind of a scenario (YAML block `wind`, docs/wind.md): the forecast the ETAs and the trajectory optimizer
/// use, and the truth the simulated aircraft fly (its field plus seeded turbulence).
struct ScenarioWind {
  std::string forecast_file;  ///< wind YAML of `wind.forecast` (resolved path; "" = calm)
  std::string truth_file;     ///< wind YAML of `wind.truth` (resolved path; "" = calm); default forecast_file
  uam_vehicle_models::WindFieldPtr forecast;  ///< forecast field; null = calm
  uam_vehicle_models::WindFieldPtr truth;     ///< true field; null = calm (the same object as forecast by default)
  /// Turbulence on top of the truth: `wind.turbulence`, else the truth file's `turbulence:` block; none = steady.
  std::optional<uam_vehicle_models::TurbulenceParams> turbulence;
  /// True when the aircraft fly their plans unchanged: calm forecast and truth, no turbulence.
  bool calm() const { return !forecast && !truth && !turbulence; }
};

/// Lateral route planners of the trajectory optimizer (its `route_planner` parameter).
constexpr const char* kRoutePlanners[] = {"straight", "mdp", "ocp"};

/// Whole scenario: traffic, vertiport, simulation settings.
struct ScenarioConfig {
  std::string name = "scenario";
  std::uint32_t seed = 1;
  std::string scheduler_profile = "emergent";  ///< config/scheduler/<name>.yaml (the scheduler's parameters)
  Operations operations = Operations::Emergent;  ///< the scheduler profile's `operations`
  std::string vertiport_name = "single_pad";  ///< config/vertiports/<name>.yaml
  VertiportConfig vertiport;
  std::vector<AirwayConfig> airways;
  std::string id_prefix = "UAM";        ///< aircraft ids are <prefix><nnn> in entry order
  double start_time_s = 1000.0;         ///< ROS time of the scenario start [s] (non-zero: zero means "unset" in messages)
  double time_factor = 50.0;            ///< simulated seconds per wall-clock second
  double max_duration_s = 14400.0;      ///< hard stop of the simulation after the start [s]
  /// Each aircraft's cells get their own capacity and resistance scale, drawn from its vehicle's
  /// pack_capacity_std_fraction / pack_resistance_std_fraction with (seed, aircraft id) (aircraft_battery.h
  /// drawCellSpread); false: every pack is the vehicle file's nominal one. YAML key battery_spread.
  bool battery_spread = false;
  /// Pack telemetry and onboard SoC estimation (YAML block battery_telemetry; battery_telemetry.h).
  BatteryTelemetryParams battery_telemetry;
  /// Forecast and true wind (YAML block `wind`); default calm.
  ScenarioWind wind;
  /// Lateral route planner handed to the trajectory optimizer: straight | mdp | ocp (YAML key route_planner).
  std::string route_planner = "straight";
  /// No-fly zones file handed to the trajectory optimizer (YAML key no_fly: a config/airspace name or a
  /// path; resolved path, "" = none).
  std::string no_fly_file;
};

/// Places num_pads pads around the centroid: point (1 pad at the centroid), line (evenly spaced
/// on the east axis, half-length pad_radius_m), polygon (regular polygon of circumradius
/// pad_radius_m: triangle .. hexagon), explicit (keeps pad_x_m/pad_y_m). Throws on bad input.
void layoutPads(VertiportConfig* vertiport);

/// Throws ScenarioError naming the vertiport, the two closest pads and their distance when two pads are closer
/// than min_pad_spacing_m (1e-6 m tolerance).
void validatePadSpacing(const VertiportConfig& vertiport);

/// Reads config/vertiports/<name>.yaml (keys = VertiportConfig field names, pad_positions as [[x, y], ...]);
/// the pads must keep min_pad_spacing_m (validatePadSpacing).
VertiportConfig loadVertiportFile(const std::string& path);

/// Reads a scenario file (keys: src/uam_sim/README.md "Scenario files"). The scenario names its scheduler
/// profile once (`scheduler_profile`: <config_dir>/scheduler/<name>.yaml, whose `operations` it takes) and
/// its vertiport once (`vertiport`: <config_dir>/vertiports/<name>.yaml). Angles in the file are in
/// degrees (bearing_deg, bearing_spread_deg). Throws ScenarioError naming the file and key for an
/// unknown profile or vertiport name (listing the available ones) and for `operations` or `num_pads`
/// in the scenario (they live in the profile and the vertiport).
/// The wind keys (`wind.forecast`, `wind.truth`: a config/wind name or a path) are loaded with
/// uam_vehicle_models::loadWindField(), `wind.turbulence` is a turbulence block of the wind file format, `no_fly`
/// is a config/airspace name or a path; an unknown name is an error naming it (listing the available ones),
/// an unknown key of the `wind` block, a bad wind file or turbulence value, or a `route_planner` other than
/// straight | mdp | ocp an error naming the key.
ScenarioConfig loadScenarioFile(const std::string& path, const std::string& config_dir);

/// The file a scenario names with @p key: @p value is a path when it contains '/' or ends in ".yaml" (relative
/// to @p config_dir), else the name of <config_dir>/<subdir>/<value>.yaml; "" stays "". Throws ScenarioError
/// naming @p scenario_path, the key and the value (listing the available names) when the file does not exist.
std::string resolveConfigFile(const std::string& scenario_path, const std::string& key, const std::string& value,
                              const std::string& config_dir, const std::string& subdir);

}  // namespace uam_sim
