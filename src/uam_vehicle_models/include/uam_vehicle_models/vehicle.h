/// @file vehicle.h
/// Vehicle configuration (one YAML file per aircraft under config/vehicles/) and type-independent
/// convenience functions for the scheduler and the simulator.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <variant>

#include <uam_vehicle_models/battery.h>
#include <uam_vehicle_models/battery_pack.h>
#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/tiltwing.h>

namespace YAML {
class Node;
}

namespace uam_vehicle_models {

/// Separation class of an aircraft (docs/scheduling.md): multirotors are wingless, tilt-wings winged.
enum class VehicleClass { Wingless, Winged };

/// "wingless" / "winged".
std::string vehicleClassName(VehicleClass vehicle_class);
/// Parses "wingless" / "winged"; @throws std::invalid_argument otherwise.
VehicleClass parseVehicleClass(const std::string& text);

/// Error of the vehicle loader; the message names the file (or rosparam namespace) and the field.
class VehicleConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One aircraft: name, model type and the parameters of the right kind.
struct VehicleConfig {
  std::string name;                  ///< config name, e.g. "ehang184"
  std::string type;                  ///< "multirotor" or "tiltwing"
  VehicleClass vehicle_class = VehicleClass::Wingless;
  std::variant<MultirotorParams, TiltWingParams> params;  ///< MultirotorParams iff type == "multirotor"
  /// Battery pack (docs/vehicle_models.md "Battery") if the file has the battery_* keys (all of them, or none).
  std::optional<BatteryParams> battery;
  /// Cell-model battery pack (docs/battery.md) if the file has the pack_* keys (all of them, or none).
  std::optional<PackParams> pack;
  /// Cruise altitude of the multirotor's fixed-duration validation mission (docs/vehicle_models.md) [m], key
  /// mission_cruise_altitude_m (optional, multirotors only): above default_cruise_altitude_m (the mission's end
  /// altitude), at most altitude_max_m. Without it the mission flies level at its end altitude.
  std::optional<double> mission_cruise_altitude_m;
  std::string source;                ///< file path or rosparam namespace it was loaded from

  bool isMultirotor() const { return std::holds_alternative<MultirotorParams>(params); }
  bool isTiltWing() const { return std::holds_alternative<TiltWingParams>(params); }
  /// @throws VehicleConfigError if the vehicle is not a multirotor.
  const MultirotorParams& multirotor() const;
  /// @throws VehicleConfigError if the vehicle is not a tilt-wing.
  const TiltWingParams& tiltWing() const;
};

/// Directory holding vehicles/, scenarios/, ...: env UAM_CONFIG_DIR if set and non-empty, else the
/// repository's config/ directory (baked in at compile time).
std::string defaultConfigDir();

/// Builds a config from a YAML map with flat keys (name, type, vehicle_class and the parameter keys,
/// named exactly like the struct fields; battery keys are battery_<BatteryParams field>). Every key is
/// required except abs_smoothing_mps (documented default), mission_cruise_altitude_m (multirotor), the battery block (all battery_* keys or
/// none) and the pack block (pack_cell_model and pack_<PackParams / FeasibilityParams field>: all or
/// none); unknown keys are rejected (typo protection).
/// @param source used in error messages (file path or rosparam namespace).
/// @throws VehicleConfigError naming @p source and the missing / mistyped / non-physical field.
VehicleConfig vehicleConfigFromYaml(const YAML::Node& node, const std::string& source);

/// Loads and validates a vehicle YAML file. @throws VehicleConfigError.
VehicleConfig loadVehicleConfigFile(const std::string& yaml_path);

/// Loads <config_dir>/vehicles/<name>.yaml. @throws VehicleConfigError (also for an unknown name:
/// the message lists the available vehicles).
VehicleConfig loadVehicleConfig(const std::string& name, const std::string& config_dir = defaultConfigDir());

// ---- type-independent convenience ----

/// Mass [kg].
double mass_kg(const VehicleConfig& config);
/// Nominal cruise speed [m/s].
double cruiseSpeed_mps(const VehicleConfig& config);
/// Maximum operating speed [m/s].
double vmo_mps(const VehicleConfig& config);
/// Hover power at altitude h [W].
double hoverPower_W(const VehicleConfig& config, double altitude_m);
/// Fastest VRS-safe vertical descent rate at altitude h, positive [m/s].
double maxVrsSafeDescentRate_mps(const VehicleConfig& config, double altitude_m);
/// Fastest VRS-safe vertical descent time h_from -> h_to (h_to <= h_from) [s]; no accel/decel transients.
double verticalDescentTime_s(const VehicleConfig& config, double h_from_m, double h_to_m);

/// Default mission geometry of the vehicle.
struct MissionDefaults {
  double distance_m = 0.0;         ///< along-track distance to go [m]
  double cruise_altitude_m = 0.0;  ///< cruise / metering-fix altitude [m]
  double final_altitude_m = 0.0;   ///< final altitude [m]
};
MissionDefaults missionDefaults(const VehicleConfig& config);

}  // namespace uam_vehicle_models
