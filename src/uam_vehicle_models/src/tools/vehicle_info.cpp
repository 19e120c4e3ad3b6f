// uam_vehicle_info: steady-state numbers of one vehicle config.
//   rosrun uam_vehicle_models uam_vehicle_info --vehicle NAME [--speed V_mps] [--altitude H_m] [--config-dir DIR]
// Human-readable lines, then (last stdout line) one JSON object. Bad input: one line on stderr, exit 2.
// Limits: speed in [0, 200] m/s, altitude in [0, 20000] m.
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/json_util.h>
#include <uam_vehicle_models/vehicle.h>

namespace uvm = uam_vehicle_models;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
/// Documented limits of the command line (README "Command-line tools").
constexpr double kMaxAltitude_m = 20000.0;
constexpr double kMaxSpeed_mps = 200.0;

struct Options {
  std::string vehicle;
  std::optional<double> speed_mps;
  std::optional<double> altitude_m;
  std::string config_dir = uvm::defaultConfigDir();
};


// ---- parts both vehicle types report (Model: MultirotorModel or TiltWingModel) ----

/// --altitude [m] / --speed [m/s], else the vehicle's default cruise altitude and cruise speed.
struct OperatingPoint {
  double altitude_m;
  double speed_mps;
};

template <class Params>
OperatingPoint operatingPoint(const Params& params, const Options& options) {
  return {options.altitude_m.value_or(params.default_cruise_altitude_m),
          options.speed_mps.value_or(params.cruise_speed_mps)};
}

template <class Model>
void printAtmosphere(const Model& model, double altitude_m) {
  std::cout << "altitude " << altitude_m << " m, density " << model.density(altitude_m) << " kg/m^3"
            << (model.params().sea_level_density ? " (pinned to sea level)" : " (ISA)") << "\n";
}

/// Fastest VRS-safe vertical descent: rate at the report altitude [m/s], time 500 -> 5 m [s].
struct VerticalDescent {
  double rate_mps;
  double time_500_to_5_s;
};

template <class Model>
VerticalDescent verticalDescent(const Model& model, double altitude_m) {
  return {model.maxVrsSafeDescentRate(altitude_m), model.fastestVerticalDescentTime(500.0, 5.0)};
}

void printVerticalDescent(const VerticalDescent& descent) {
  std::cout << "fastest VRS-safe descent rate " << descent.rate_mps << " m/s; 500 -> 5 m in "
            << descent.time_500_to_5_s << " s (no accel/decel)\n";
}

void addVerticalDescentJson(const VerticalDescent& descent, uvm::json::Object& json) {
  json["max_descent_rate_mps"] = uvm::json::number(descent.rate_mps);
  json["vertical_descent_time_500_to_5_s"] = uvm::json::number(descent.time_500_to_5_s);
}

/// Trim point (MultirotorLevelTrim or TiltWingCruiseTrim); angle_rad: pitch, or angle of attack.
template <class Trim>
void addTrimJson(const Trim& trim, double angle_rad, uvm::json::Object& json) {
  json["speed_mps"] = uvm::json::number(trim.speed_mps);
  json["theta_deg"] = uvm::json::number(angle_rad * kRadToDeg);
  json["thrust_N"] = uvm::json::number(trim.thrust_N);
  json["power_W"] = uvm::json::number(trim.power_W);
  json["induced_W"] = uvm::json::number(trim.induced_W);
  json["parasite_W"] = uvm::json::number(trim.parasite_W);
}

// ---- per type ----

void reportMultirotor(const uvm::MultirotorParams& params, const Options& options, uvm::json::Object& json) {
  const uvm::MultirotorModel model(params);
  const auto [h, v] = operatingPoint(params, options);
  const uvm::MultirotorLevelTrim trim = model.levelTrim(v, h);
  const double hover_W = model.hoverPower(h);
  const double v_hover = model.hoverInducedVelocity(model.weight_N(), h).value;
  const double vmax6 = model.maxLevelSpeed(6.0 * M_PI / 180.0, h);
  const double vmax_pitch = model.maxLevelSpeed(params.pitch_max_deg * M_PI / 180.0, h);
  const VerticalDescent descent = verticalDescent(model, h);
  const double v_min_power = model.minPowerSpeed(h);

  printAtmosphere(model, h);
  std::cout << "hover: T = " << model.weight_N() << " N, v_h = " << v_hover << " m/s, P = " << hover_W << " W\n"
            << "level trim at " << v << " m/s: theta = " << trim.theta_rad * kRadToDeg << " deg, T = " << trim.thrust_N
            << " N, P = " << trim.power_W << " W (induced " << trim.induced_W << ", parasite " << trim.parasite_W
            << ")\n"
            << "max level speed: " << vmax6 << " m/s at 6 deg, " << vmax_pitch << " m/s at " << params.pitch_max_deg
            << " deg\n";
  printVerticalDescent(descent);
  std::cout << "minimum-power speed " << v_min_power << " m/s\n";

  json["altitude_m"] = uvm::json::number(h);
  json["hover_power_W"] = uvm::json::number(hover_W);
  json["hover_induced_velocity_mps"] = uvm::json::number(v_hover);
  addTrimJson(trim, trim.theta_rad, json);
  json["max_level_speed_6deg_mps"] = uvm::json::number(vmax6);
  json["max_level_speed_pitch_max_mps"] = uvm::json::number(vmax_pitch);
  addVerticalDescentJson(descent, json);
  json["min_power_speed_mps"] = uvm::json::number(v_min_power);
}

void reportTiltWing(const uvm::TiltWingParams& params, const Options& options, uvm::json::Object& json) {
  const uvm::TiltWingModel model(params);
  const auto [h, v] = operatingPoint(params, options);
  const uvm::TiltWingCruiseTrim trim = model.cruiseTrim(v, h);
  const double hover_W = model.hoverPower(h);
  const VerticalDescent descent = verticalDescent(model, h);
  const double transition_s = model.transitionTime_s(v, h);
  const double transition_m = model.transitionDistance_m(v, h);

  printAtmosphere(model, h);
  std::cout << "hover: P = " << hover_W << " W\n"
            << "cruise trim at " << v << " m/s: alpha = " << trim.alpha_rad * kRadToDeg << " deg, C_L = "
            << trim.lift_coefficient << ", T = " << trim.thrust_N << " N, P = " << trim.power_W << " W (induced drag "
            << trim.induced_W << ", zero-lift drag " << trim.parasite_W << ")\n"
            << "transition from " << v << " to " << params.transition_end_speed_mps << " m/s: " << transition_s
            << " s, " << transition_m << " m\n";
  printVerticalDescent(descent);

  json["altitude_m"] = uvm::json::number(h);
  json["hover_power_W"] = uvm::json::number(hover_W);
  // theta_deg: angle of attack; induced_W: induced-drag power; parasite_W: zero-lift-drag power.
  addTrimJson(trim, trim.alpha_rad, json);
  json["lift_coefficient"] = uvm::json::number(trim.lift_coefficient);
  json["max_level_speed_6deg_mps"] = nullptr;
  json["max_level_speed_pitch_max_mps"] = nullptr;
  addVerticalDescentJson(descent, json);
  json["min_power_speed_mps"] = nullptr;
  json["transition_time_s"] = uvm::json::number(transition_s);
  json["transition_distance_m"] = uvm::json::number(transition_m);
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app("Steady-state numbers of one vehicle configuration; the last stdout line is one JSON object.",
               "uam_vehicle_info");
  app.add_option("--vehicle", options.vehicle, "vehicle name: config/vehicles/NAME.yaml")->required();
  app.add_option("--speed", options.speed_mps, "airspeed [m/s] (default: the vehicle's cruise speed)")
      ->check(uvm::cli::finiteRange(0.0, kMaxSpeed_mps, "m/s"));
  app.add_option("--altitude", options.altitude_m, "altitude [m] (ISA; default: the vehicle's cruise altitude)")
      ->check(uvm::cli::finiteRange(0.0, kMaxAltitude_m, "m"));
  app.add_option("--config-dir", options.config_dir, "configuration directory (holds vehicles/)")
      ->capture_default_str();
  const int parsed = uvm::cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  try {
    const uvm::VehicleConfig config = uvm::loadVehicleConfig(options.vehicle, options.config_dir);
    std::cout << "vehicle " << config.name << " (" << config.type << ", " << uvm::vehicleClassName(config.vehicle_class)
              << ") from " << config.source << "\n";
    uvm::json::Object json;
    json["vehicle"] = config.name;
    json["type"] = config.type;
    json["vehicle_class"] = uvm::vehicleClassName(config.vehicle_class);
    json["mass_kg"] = uvm::json::number(uvm::mass_kg(config));
    if (config.isMultirotor()) reportMultirotor(config.multirotor(), options, json);
    else reportTiltWing(config.tiltWing(), options, json);
    if (config.battery) {
      const uvm::BatteryModel battery(*config.battery);
      std::cout << "battery: " << battery.nominalEnergy_J() / 3.6e6 << " kWh nominal, reserve SoC "
                << config.battery->reserve_soc << "\n";
      json["battery_energy_J"] = uvm::json::number(battery.nominalEnergy_J());
    } else {
      json["battery_energy_J"] = nullptr;
    }
    std::cout << uvm::json::line(json) << std::endl;
    return 0;
  } catch (const std::exception& e) {
    return uvm::cli::reportError("uam_vehicle_info", e.what());
  }
}
