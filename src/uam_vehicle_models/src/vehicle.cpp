// Vehicle configuration loading (flat-key YAML, docs/vehicle_models.md: "vehicles are data") and type-independent helpers.
#include <uam_vehicle_models/vehicle.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <uam_vehicle_models/yaml_util.h>

#ifndef UAM_CONFIG_DIR_DEFAULT
#error "UAM_CONFIG_DIR_DEFAULT must be defined by the build"
#endif

namespace uam_vehicle_models {
namespace {

template <class Params>
struct FieldSpec {
  const char* key;
  std::variant<double Params::*, int Params::*, bool Params::*> member;
  bool required;
};

// Keys are the struct field names. Only abs_smoothing_mps is optional (documented default).
const std::vector<FieldSpec<MultirotorParams>>& multirotorFields() {
  using P = MultirotorParams;
  static const std::vector<FieldSpec<P>> fields = {
      {"mass_kg", &P::mass_kg, true},
      {"num_rotors", &P::num_rotors, true},
      {"coaxial", &P::coaxial, true},
      {"rotors_per_arm", &P::rotors_per_arm, true},
      {"rotor_radius_m", &P::rotor_radius_m, true},
      {"flat_plate_front_m2", &P::flat_plate_front_m2, true},
      {"flat_plate_top_m2", &P::flat_plate_top_m2, true},
      {"drag_coefficient", &P::drag_coefficient, true},
      {"coaxial_interference_chi", &P::coaxial_interference_chi, true},
      {"max_power_W", &P::max_power_W, true},
      {"thrust_min_N", &P::thrust_min_N, true},
      {"thrust_max_N", &P::thrust_max_N, true},
      {"ground_speed_min_mps", &P::ground_speed_min_mps, true},
      {"ground_speed_max_mps", &P::ground_speed_max_mps, true},
      {"cruise_speed_mps", &P::cruise_speed_mps, true},
      {"vmo_mps", &P::vmo_mps, true},
      {"altitude_min_m", &P::altitude_min_m, true},
      {"altitude_max_m", &P::altitude_max_m, true},
      {"pitch_max_deg", &P::pitch_max_deg, true},
      {"pitch_max_fixed_deg", &P::pitch_max_fixed_deg, true},
      {"vrs_ratio_min", &P::vrs_ratio_min, true},
      {"climb_rate_max_mps", &P::climb_rate_max_mps, true},
      {"descent_rate_max_mps", &P::descent_rate_max_mps, true},
      {"pitch_rate_max_dps", &P::pitch_rate_max_dps, true},
      {"thrust_rate_max_g_per_s", &P::thrust_rate_max_g_per_s, true},
      {"default_distance_m", &P::default_distance_m, true},
      {"default_cruise_altitude_m", &P::default_cruise_altitude_m, true},
      {"default_final_altitude_m", &P::default_final_altitude_m, true},
      {"sea_level_density", &P::sea_level_density, true},
      {"abs_smoothing_mps", &P::abs_smoothing_mps, false},
  };
  return fields;
}

const std::vector<FieldSpec<TiltWingParams>>& tiltWingFields() {
  using P = TiltWingParams;
  static const std::vector<FieldSpec<P>> fields = {
      {"mass_kg", &P::mass_kg, true},
      {"span_m", &P::span_m, true},
      {"wing_area_m2", &P::wing_area_m2, true},
      {"aspect_ratio", &P::aspect_ratio, true},
      {"oswald_efficiency", &P::oswald_efficiency, true},
      {"mean_chord_m", &P::mean_chord_m, true},
      {"cd0_wing", &P::cd0_wing, true},
      {"cd0_fuselage", &P::cd0_fuselage, true},
      {"cl_max", &P::cl_max, true},
      {"lift_to_drag_cruise", &P::lift_to_drag_cruise, true},
      {"lift_curve_slope_per_rad", &P::lift_curve_slope_per_rad, true},
      {"zero_lift_alpha_deg", &P::zero_lift_alpha_deg, true},
      {"propeller_efficiency", &P::propeller_efficiency, true},
      {"flat_plate_top_m2", &P::flat_plate_top_m2, true},
      {"vertical_drag_coefficient", &P::vertical_drag_coefficient, true},
      {"num_rotors", &P::num_rotors, true},
      {"rotor_radius_m", &P::rotor_radius_m, true},
      {"stall_speed_mps", &P::stall_speed_mps, true},
      {"cruise_speed_min_mps", &P::cruise_speed_min_mps, true},
      {"cruise_speed_max_mps", &P::cruise_speed_max_mps, true},
      {"cruise_speed_mps", &P::cruise_speed_mps, true},
      {"vmo_mps", &P::vmo_mps, true},
      {"vrs_ratio_min", &P::vrs_ratio_min, true},
      {"transition_drag_coefficient", &P::transition_drag_coefficient, true},
      {"wing_tilt_deg", &P::wing_tilt_deg, true},
      {"transition_end_speed_mps", &P::transition_end_speed_mps, true},
      {"max_power_W", &P::max_power_W, true},
      {"thrust_max_N", &P::thrust_max_N, true},
      {"altitude_min_m", &P::altitude_min_m, true},
      {"altitude_max_m", &P::altitude_max_m, true},
      {"climb_rate_max_mps", &P::climb_rate_max_mps, true},
      {"descent_rate_max_mps", &P::descent_rate_max_mps, true},
      {"thrust_rate_max_g_per_s", &P::thrust_rate_max_g_per_s, true},
      {"default_distance_m", &P::default_distance_m, true},
      {"default_cruise_altitude_m", &P::default_cruise_altitude_m, true},
      {"default_final_altitude_m", &P::default_final_altitude_m, true},
      {"sea_level_density", &P::sea_level_density, true},
      {"abs_smoothing_mps", &P::abs_smoothing_mps, false},
  };
  return fields;
}

// Optional battery block (docs/vehicle_models.md "Battery"): all keys required as soon as one battery_ key is present.
const std::vector<FieldSpec<BatteryParams>>& batteryFields() {
  using P = BatteryParams;
  static const std::vector<FieldSpec<P>> fields = {
      {"battery_series_cells", &P::series_cells, true},
      {"battery_capacity_Ah", &P::capacity_Ah, true},
      {"battery_resistance_ohm", &P::resistance_ohm, true},
      {"battery_cutoff_voltage_V", &P::cutoff_voltage_V, true},
      {"battery_reserve_soc", &P::reserve_soc, true},
      {"battery_required_success_probability", &P::required_success_probability, true},
      {"battery_initial_soc_mean", &P::initial_soc_mean, true},
      {"battery_initial_soc_std", &P::initial_soc_std, true},
      {"battery_capacity_std_fraction", &P::capacity_std_fraction, true},
      {"battery_resistance_std_fraction", &P::resistance_std_fraction, true},
      {"battery_monte_carlo_samples", &P::monte_carlo_samples, true},
  };
  return fields;
}

// Optional pack block (docs/battery.md): pack_cell_model plus these keys, all required as soon as one pack_ key is present.
const char* const kPackCellModelKey = "pack_cell_model";

const std::vector<FieldSpec<PackParams>>& packFields() {
  using P = PackParams;
  static const std::vector<FieldSpec<P>> fields = {
      {"pack_series_cells", &P::series_cells, true},
      {"pack_parallel_cells", &P::parallel_cells, true},
      {"pack_cell_capacity_scale", &P::cell_capacity_scale, true},
      {"pack_nominal_cell_voltage_V", &P::nominal_cell_voltage_V, true},
      {"pack_drivetrain_efficiency", &P::drivetrain_efficiency, true},
  };
  return fields;
}

const std::vector<FieldSpec<FeasibilityParams>>& packFeasibilityFields() {
  using P = FeasibilityParams;
  static const std::vector<FieldSpec<P>> fields = {
      {"pack_reserve_soc", &P::reserve_soc, true},
      {"pack_required_probability", &P::required_probability, true},
      {"pack_initial_charge_mean", &P::initial_charge_mean, true},
      {"pack_initial_charge_std", &P::initial_charge_std, true},
      {"pack_capacity_std_fraction", &P::capacity_std_fraction, true},
      {"pack_resistance_std_fraction", &P::resistance_std_fraction, true},
      {"pack_power_error_std", &P::power_error_std, true},
      {"pack_monte_carlo_samples", &P::monte_carlo_samples, true},
  };
  return fields;
}

// Optional cell block (docs/battery.md "Power-cell packs"): the scalar cell_<field> keys of the pack's cell model,
// all required as soon as one cell_ key is present; the Redlich-Kister arrays (sequences of 13 numbers) are optional.
const char* const kCellKeyPrefix = "cell_";

const std::vector<FieldSpec<ElectrochemCellParams>>& electrochemCellFields() {
  using P = ElectrochemCellParams;
  static const std::vector<FieldSpec<P>> fields = {
      {"cell_q_Mobile_C", &P::q_Mobile_C, true},       {"cell_x_nMax", &P::x_nMax, true},
      {"cell_x_nMin", &P::x_nMin, true},               {"cell_x_pMax", &P::x_pMax, true},
      {"cell_x_pMin", &P::x_pMin, true},               {"cell_R_o_ohm", &P::R_o_ohm, true},
      {"cell_alpha", &P::alpha, true},                 {"cell_S_n_m2", &P::S_n_m2, true},
      {"cell_S_p_m2", &P::S_p_m2, true},               {"cell_k_n", &P::k_n, true},
      {"cell_k_p", &P::k_p, true},                     {"cell_Vol_m3", &P::Vol_m3, true},
      {"cell_VolS_fraction", &P::VolS_fraction, true}, {"cell_t_Diffusion_s", &P::t_Diffusion_s, true},
      {"cell_t_o_s", &P::t_o_s, true},                 {"cell_t_sn_s", &P::t_sn_s, true},
      {"cell_t_sp_s", &P::t_sp_s, true},               {"cell_U0_p_V", &P::U0_p_V, true},
      {"cell_U0_n_V", &P::U0_n_V, true},               {"cell_V_EOD_V", &P::V_EOD_V, true},
      {"cell_V_dropoff_V", &P::V_dropoff_V, true},     {"cell_t_b0_K", &P::t_b0_K, true},
      {"cell_m_C", &P::m_C, true},                     {"cell_tau_s", &P::tau_s, true},
      {"cell_aging", &P::aging, true},                 {"cell_w_q", &P::w_q, true},
      {"cell_w_d", &P::w_d, true},                     {"cell_w_r", &P::w_r, true},
      {"cell_q_Mobile_EOL_C", &P::q_Mobile_EOL_C, true},
  };
  return fields;
}

const std::vector<std::pair<const char*, std::array<double, 13> ElectrochemCellParams::*>>& electrochemCellArrays() {
  using P = ElectrochemCellParams;
  static const std::vector<std::pair<const char*, std::array<double, 13> P::*>> arrays = {{"cell_A_p", &P::A_p},
                                                                                         {"cell_A_n", &P::A_n}};
  return arrays;
}

const std::vector<FieldSpec<ResistanceCellParams>>& resistanceCellFields() {
  using P = ResistanceCellParams;
  static const std::vector<FieldSpec<P>> fields = {
      {"cell_capacity_Ah", &P::capacity_Ah, true},
      {"cell_resistance_ohm", &P::resistance_ohm, true},
      {"cell_V_EOD_V", &P::V_EOD_V, true},
      {"cell_V_dropoff_V", &P::V_dropoff_V, true},
  };
  return fields;
}

// Optional multirotor key: VehicleConfig::mission_cruise_altitude_m.
const char* const kMissionCruiseAltitudeKey = "mission_cruise_altitude_m";

// Keys every vehicle file has besides the parameters; "description" is free text.
const std::set<std::string> kHeaderKeys = {"name", "type", "vehicle_class", "description"};

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  throw VehicleConfigError(source + ": " + message);
}

std::string scalarText(const YAML::Node& node) { return node.IsScalar() ? node.Scalar() : std::string("<non-scalar>"); }

template <class Params>
void addKeys(std::set<std::string>& keys, const std::vector<FieldSpec<Params>>& fields) {
  for (const auto& field : fields) keys.insert(field.key);
}

bool isCellKey(const std::string& key) { return key.rfind(kCellKeyPrefix, 0) == 0; }

/// Rejects unknown keys; cell_ keys are checked as the cell block (parseCellBlock).
void rejectUnknownKeys(const YAML::Node& node, const std::set<std::string>& known, const std::string& source,
                       const std::string& type) {
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (!known.count(key) && !isCellKey(key)) fail(source, "unknown parameter '" + key + "' for type " + type + " (typo?)");
  }
}

template <class Params>
Params parseParams(const YAML::Node& node, const std::vector<FieldSpec<Params>>& fields, const std::string& source) {
  Params params;
  for (const auto& field : fields) {
    const YAML::Node value = node[field.key];
    if (!value || value.IsNull()) {
      if (field.required) fail(source, "missing required parameter '" + std::string(field.key) + "'");
      continue;
    }
    try {
      if (const auto* d = std::get_if<double Params::*>(&field.member)) {
        const double x = value.as<double>();
        if (!std::isfinite(x)) throw YAML::BadConversion(value.Mark());
        params.*(*d) = x;
      } else if (const auto* i = std::get_if<int Params::*>(&field.member)) {
        params.*(*i) = value.as<int>();
      } else {
        params.*(std::get<bool Params::*>(field.member)) = value.as<bool>();
      }
    } catch (const YAML::Exception&) {
      const char* expected = std::holds_alternative<double Params::*>(field.member) ? "a finite number"
                             : std::holds_alternative<int Params::*>(field.member) ? "an integer"
                                                                                    : "true or false";
      fail(source, "parameter '" + std::string(field.key) + "' must be " + expected + " (got '" + scalarText(value) +
                       "')");
    }
  }
  return params;
}

/// Parameters of one vehicle type: checks the vehicle class, rejects unknown keys (header, battery and
/// this type's keys are known), parses and validates (std::invalid_argument for non-physical values).
template <class Params>
Params parseTypeParams(const YAML::Node& node, const VehicleConfig& config, VehicleClass required_class,
                       const std::vector<FieldSpec<Params>>& fields, void (*validate)(const Params&)) {
  if (config.vehicle_class != required_class) {
    fail(config.source, "vehicle_class of a " + config.type + " must be " + vehicleClassName(required_class));
  }
  std::set<std::string> known(kHeaderKeys);
  addKeys(known, batteryFields());
  addKeys(known, packFields());
  addKeys(known, packFeasibilityFields());
  known.insert(kPackCellModelKey);
  known.insert(kMissionCruiseAltitudeKey);
  addKeys(known, fields);
  rejectUnknownKeys(node, known, config.source, config.type);
  const Params params = parseParams(node, fields, config.source);
  validate(params);
  return params;
}

/// VehicleConfig::mission_cruise_altitude_m of a parsed multirotor config: a finite number above the mission's end
/// altitude default_cruise_altitude_m and at most altitude_max_m.
double parseMissionCruiseAltitude(const YAML::Node& value, const VehicleConfig& config) {
  const std::string key = kMissionCruiseAltitudeKey;
  if (!config.isMultirotor()) fail(config.source, "parameter '" + key + "' is for multirotors only");
  double altitude_m = std::numeric_limits<double>::quiet_NaN();
  try {
    altitude_m = value.as<double>();
  } catch (const YAML::Exception&) {
  }
  if (!std::isfinite(altitude_m))
    fail(config.source, "parameter '" + key + "' must be a finite number (got '" + scalarText(value) + "')");
  const MultirotorParams& p = std::get<MultirotorParams>(config.params);
  if (!(altitude_m > p.default_cruise_altitude_m && altitude_m <= p.altitude_max_m))
    fail(config.source, "non-physical parameter: " + key + " " + std::to_string(altitude_m) +
                            " m must be above default_cruise_altitude_m (" + std::to_string(p.default_cruise_altitude_m) +
                            " m) and at most altitude_max_m (" + std::to_string(p.altitude_max_m) + " m)");
  return altitude_m;
}

template <class Params>
const Params& typedParams(const VehicleConfig& config, const char* type) {
  if (!std::holds_alternative<Params>(config.params)) {
    throw VehicleConfigError("vehicle '" + config.name + "' is of type " + config.type + ", not " + type);
  }
  return std::get<Params>(config.params);
}

/// f(model) with the model of the config's type.
template <class Function>
double withModel(const VehicleConfig& config, Function f) {
  return config.isMultirotor() ? f(MultirotorModel(config.multirotor())) : f(TiltWingModel(config.tiltWing()));
}

std::vector<std::string> cellKeys(const YAML::Node& node) {
  std::vector<std::string> keys;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (isCellKey(key)) keys.push_back(key);
  }
  return keys;
}

/// The cell model a cell block describes: pack_cell_model, or without a pack block the model whose keys it uses.
std::string cellBlockModel(const YAML::Node& node, const std::vector<std::string>& keys) {
  const YAML::Node model = node[kPackCellModelKey];
  if (model && model.IsScalar()) return model.Scalar();
  for (const auto& key : keys) {
    if (key == "cell_capacity_Ah" || key == "cell_resistance_ohm") return "resistance";
  }
  return "electrochem";
}

/// The cell block (all cell_ keys of @p cell_model, or none): sets @p electrochem or @p resistance. An unknown
/// cell_ key (for that model) fails naming it and the known ones, a missing one naming it.
void parseCellBlock(const YAML::Node& node, const std::string& cell_model, ElectrochemCellParams& electrochem,
                    ResistanceCellParams& resistance, const std::string& source) {
  const std::vector<std::string> keys = cellKeys(node);
  if (keys.empty()) return;
  std::set<std::string> known;
  if (cell_model == "electrochem") {
    addKeys(known, electrochemCellFields());
    for (const auto& array : electrochemCellArrays()) known.insert(array.first);
  } else {
    addKeys(known, resistanceCellFields());
  }
  for (const std::string& key : keys) {
    if (known.count(key)) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    fail(source, "unknown cell parameter '" + key + "' for pack_cell_model " + cell_model + " (known: " + list + ")");
  }
  if (cell_model != "electrochem") {
    resistance = parseParams(node, resistanceCellFields(), source);
    validateResistanceCellParams(resistance);
    return;
  }
  electrochem = parseParams(node, electrochemCellFields(), source);
  for (const auto& [key, member] : electrochemCellArrays()) {
    const YAML::Node value = node[key];
    if (!value || value.IsNull()) continue;  // optional: Daigle & Kulkarni's coefficients
    auto& coefficients = electrochem.*member;
    if (!value.IsSequence() || value.size() != coefficients.size()) {
      fail(source, "parameter '" + std::string(key) + "' must be a sequence of " + std::to_string(coefficients.size()) +
                       " numbers");
    }
    for (std::size_t k = 0; k < coefficients.size(); ++k) {
      bool finite = false;
      try {
        coefficients[k] = value[k].as<double>();
        finite = std::isfinite(coefficients[k]);
      } catch (const YAML::Exception&) {
      }
      if (!finite) {
        fail(source, "parameter '" + std::string(key) + "' entry " + std::to_string(k) + " must be a finite number");
      }
    }
  }
  validateElectrochemCellParams(electrochem);
}

std::string requiredString(const YAML::Node& node, const std::string& key, const std::string& source) {
  const YAML::Node value = node[key];
  if (!value || value.IsNull()) fail(source, "missing required parameter '" + key + "'");
  if (!value.IsScalar() || value.Scalar().empty()) fail(source, "parameter '" + key + "' must be a non-empty string");
  return value.Scalar();
}

}  // namespace

std::string vehicleClassName(VehicleClass vehicle_class) {
  return vehicle_class == VehicleClass::Winged ? "winged" : "wingless";
}

VehicleClass parseVehicleClass(const std::string& text) {
  if (text == "wingless") return VehicleClass::Wingless;
  if (text == "winged") return VehicleClass::Winged;
  throw std::invalid_argument("vehicle_class must be 'wingless' or 'winged' (got '" + text + "')");
}

const MultirotorParams& VehicleConfig::multirotor() const { return typedParams<MultirotorParams>(*this, "multirotor"); }

const TiltWingParams& VehicleConfig::tiltWing() const { return typedParams<TiltWingParams>(*this, "tiltwing"); }

std::string defaultConfigDir() {
  const char* env = std::getenv("UAM_CONFIG_DIR");
  if (env && *env) return env;
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(UAM_CONFIG_DIR_DEFAULT, ec);
  return ec ? std::string(UAM_CONFIG_DIR_DEFAULT) : canonical.string();
}

VehicleConfig vehicleConfigFromYaml(const YAML::Node& node, const std::string& source) {
  if (!node || !node.IsMap()) fail(source, "a vehicle config must be a YAML map of flat keys");
  VehicleConfig config;
  config.source = source;
  config.name = requiredString(node, "name", source);
  config.type = requiredString(node, "type", source);
  try {
    config.vehicle_class = parseVehicleClass(requiredString(node, "vehicle_class", source));
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  try {
    if (config.type == "multirotor") {
      config.params =
          parseTypeParams(node, config, VehicleClass::Wingless, multirotorFields(), &validateMultirotorParams);
    } else if (config.type == "tiltwing") {
      config.params = parseTypeParams(node, config, VehicleClass::Winged, tiltWingFields(), &validateTiltWingParams);
    } else {
      fail(source, "type must be 'multirotor' or 'tiltwing' (got '" + config.type + "')");
    }
    if (const YAML::Node altitude = node[kMissionCruiseAltitudeKey])
      config.mission_cruise_altitude_m = parseMissionCruiseAltitude(altitude, config);
    bool has_battery = false;
    for (const auto& field : batteryFields()) has_battery = has_battery || node[field.key];
    if (has_battery) {
      const BatteryParams battery = parseParams(node, batteryFields(), source);
      validateBatteryParams(battery);
      config.battery = battery;
    }
    bool has_pack = static_cast<bool>(node[kPackCellModelKey]);
    for (const auto& field : packFields()) has_pack = has_pack || node[field.key];
    for (const auto& field : packFeasibilityFields()) has_pack = has_pack || node[field.key];
    if (has_pack) {
      PackParams pack = parseParams(node, packFields(), source);
      pack.cell_model = requiredString(node, kPackCellModelKey, source);
      pack.feasibility = parseParams(node, packFeasibilityFields(), source);
      parseCellBlock(node, pack.cell_model, pack.electrochem, pack.resistance, source);
      validatePackParams(pack);
      config.pack = pack;
    } else {
      // a cell block without a pack block describes no pack: checked like one, unused
      ElectrochemCellParams electrochem;
      ResistanceCellParams resistance;
      parseCellBlock(node, cellBlockModel(node, cellKeys(node)), electrochem, resistance, source);
    }
  } catch (const std::invalid_argument& e) {
    fail(source, std::string("non-physical parameter: ") + e.what());
  }
  return config;
}

VehicleConfig loadVehicleConfigFile(const std::string& yaml_path) {
  const YAML::Node node = loadYamlFileStrictOr<VehicleConfigError>(yaml_path, "cannot open vehicle file");
  return vehicleConfigFromYaml(node, yaml_path);
}

VehicleConfig loadVehicleConfig(const std::string& name, const std::string& config_dir) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(config_dir) / "vehicles";
  const bool plain_name = !name.empty() && name.find('/') == std::string::npos && name.find("..") == std::string::npos;
  const fs::path file = dir / (name + ".yaml");
  std::error_code ec;
  if (!plain_name || !fs::is_regular_file(file, ec)) {
    std::vector<std::string> available;
    if (fs::is_directory(dir, ec)) {
      for (const auto& entry : fs::directory_iterator(dir, ec)) {
        if (entry.path().extension() == ".yaml") available.push_back(entry.path().stem().string());
      }
    }
    std::sort(available.begin(), available.end());
    std::string list;
    for (const auto& a : available) list += (list.empty() ? "" : ", ") + a;
    throw VehicleConfigError("unknown vehicle '" + name + "': no file " + file.string() +
                             " (available: " + (list.empty() ? "none" : list) + ")");
  }
  VehicleConfig config = loadVehicleConfigFile(file.string());
  if (config.name != name) {
    fail(file.string(), "name '" + config.name + "' does not match the file name '" + name + "'");
  }
  return config;
}

double mass_kg(const VehicleConfig& config) {
  return std::visit([](const auto& p) { return p.mass_kg; }, config.params);
}

double cruiseSpeed_mps(const VehicleConfig& config) {
  return std::visit([](const auto& p) { return p.cruise_speed_mps; }, config.params);
}

double vmo_mps(const VehicleConfig& config) {
  return std::visit([](const auto& p) { return p.vmo_mps; }, config.params);
}

double hoverPower_W(const VehicleConfig& config, double altitude_m) {
  return withModel(config, [&](const auto& model) { return model.hoverPower(altitude_m); });
}

double maxVrsSafeDescentRate_mps(const VehicleConfig& config, double altitude_m) {
  return withModel(config, [&](const auto& model) { return model.maxVrsSafeDescentRate(altitude_m); });
}

double verticalDescentTime_s(const VehicleConfig& config, double h_from_m, double h_to_m) {
  return withModel(config, [&](const auto& model) { return model.fastestVerticalDescentTime(h_from_m, h_to_m); });
}

MissionDefaults missionDefaults(const VehicleConfig& config) {
  return std::visit(
      [](const auto& p) {
        return MissionDefaults{p.default_distance_m, p.default_cruise_altitude_m, p.default_final_altitude_m};
      },
      config.params);
}

}  // namespace uam_vehicle_models
