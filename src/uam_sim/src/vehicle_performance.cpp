#include "uam_sim/vehicle_performance.h"

#include <algorithm>
#include <memory>

namespace uam_sim {

namespace vm = uam_vehicle_models;

VehiclePerformance performanceFromVehicleConfig(const vm::VehicleConfig& config, double cruise_alt,
                                                double mf_alt, double min_speed_fraction) {
  VehiclePerformance p;
  p.vehicle_type = config.name;
  p.vehicle_class = config.vehicle_class == vm::VehicleClass::Winged ? AircraftClass::Winged : AircraftClass::Wingless;
  p.cruise_speed_mps = vm::cruiseSpeed_mps(config);
  p.vmo_mps = vm::vmo_mps(config);
  p.descent_time_s = vm::verticalDescentTime_s(config, cruise_alt, mf_alt);
  p.hover_power_W = vm::hoverPower_W(config, cruise_alt);
  if (config.isMultirotor()) {
    const auto model = std::make_shared<vm::MultirotorModel>(config.multirotor());
    p.min_speed_mps = std::max(config.multirotor().ground_speed_min_mps, min_speed_fraction * p.cruise_speed_mps);
    p.cruise_power_W = [model, cruise_alt](double v) { return model->levelTrim(v, cruise_alt).power_W; };
  } else {
    const auto model = std::make_shared<vm::TiltWingModel>(config.tiltWing());
    p.min_speed_mps = config.tiltWing().cruise_speed_min_mps;
    const double vmin = p.min_speed_mps;
    p.cruise_power_W = [model, cruise_alt, vmin](double v) {
      return model->cruiseTrim(std::max(v, vmin), cruise_alt).power_W;
    };
  }
  p.min_speed_mps = std::min(p.min_speed_mps, p.cruise_speed_mps);
  if (config.battery) {
    p.battery_capacity_J = vm::BatteryModel(*config.battery).nominalEnergy_J();
    p.reserve_soc = config.battery->reserve_soc;
  }
  if (config.pack) {
    p.pack = std::make_shared<const vm::BatteryPack>(*config.pack);
    p.reserve_soc = config.pack->feasibility.reserve_soc;
  }
  return p;
}

}  // namespace uam_sim
