/// @file profile.h
/// Flight profiles flown by the simulator: time-stamped samples (from a Trajectory4D or the
/// kinematic fallback), linear interpolation, ETA computation (docs/scheduling.md). ROS-free.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <uam_vehicle_models/battery_pack.h>

#include "uam_sim/scenario.h"

namespace uam_sim {

/// Flight phase (values match uam_msgs/VehicleState PHASE_*).
enum class Phase : std::uint8_t {
  Unknown = 0, Cruise = 1, Transition = 2, Hover = 3, Descent = 4, Landed = 5, Diverted = 6
};

/// One sample of a flight profile, ENU in the `vertiport` frame.
struct ProfileSample {
  double time_s = 0.0;             ///< absolute (ROS) time [s]
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;          ///< position [m] (z = altitude above the pad)
  double vx_mps = 0.0, vy_mps = 0.0, vz_mps = 0.0; ///< velocity [m/s]
  double power_W = 0.0;            ///< electrical power [W]
  Phase phase = Phase::Cruise;
};

/// A flight profile: samples with strictly increasing time. sample(t) interpolates linearly
/// (phase of the earlier sample) and clamps outside [startTime, endTime].
class FlightProfile {
 public:
  FlightProfile() = default;
  /// Throws ScenarioError (naming @p source) when empty, non-finite or not strictly increasing in time.
  FlightProfile(std::vector<ProfileSample> samples, const std::string& source);
  bool empty() const { return samples_.empty(); }
  double startTime() const { return samples_.front().time_s; }
  double endTime() const { return samples_.back().time_s; }
  ProfileSample sample(double time_s) const;
  const std::vector<ProfileSample>& samples() const { return samples_; }
  /// Energy [J] of the power flown from @p from_s to @p to_s [s] (0 if to_s <= from_s): the trapezoid over the
  /// profile's own breakpoints, exact for its piecewise-linear power.
  double energy_J(double from_s, double to_s) const;

 private:
  std::vector<ProfileSample> samples_;
};

/// Performance figures of one vehicle type that the kinematic fallback and the ETA need.
/// Filled by the node from uam_vehicle_models (the core does not parse vehicle files).
struct VehiclePerformance {
  std::string vehicle_type;
  AircraftClass vehicle_class = AircraftClass::Wingless;
  double cruise_speed_mps = 27.78;   ///< nominal cruise speed (ETA) [m/s]
  double vmo_mps = 33.33;            ///< maximum operating speed [m/s]
  double min_speed_mps = 13.89;      ///< slowest fallback cruise speed [m/s] (winged: 1.3 V_stall)
  double descent_time_s = 165.0;     ///< fastest vertical descent cruise altitude -> meter fix [s]
  double hover_power_W = 36.4e3;     ///< hover / holding / vertical descent power [W]
  /// Level-flight power at a ground speed [W]; empty = hover_power_W.
  std::function<double(double speed_mps)> cruise_power_W;
  double battery_capacity_J = 0.0;   ///< nominal pack energy [J]; 0 = unknown (SoC reported NaN)
  /// Cell-model pack (the vehicle file's pack_* block, docs/battery.md): each aircraft of this type carries
  /// its own cell state, drained by the power it flies. Null: the SoC is energy counting against
  /// battery_capacity_J (initial SoC - energy used / battery_capacity_J) and the voltage is unknown (NaN).
  std::shared_ptr<const uam_vehicle_models::BatteryPack> pack;
  /// SoC needed at landing [-] (pack_reserve_soc, else battery_reserve_soc); NaN = no reserve known.
  double reserve_soc = std::numeric_limits<double>::quiet_NaN();
};

/// Time from now to MF1 at nominal cruise speed (docs/scheduling.md). Emergent: distance / V_cruise (MF1 is
/// above the pad). Early expanded: (distance - r_MG) / V_cruise + t_transition.
double timeToMf1_s(double distance_to_go_m, double cruise_speed_mps, Operations ops,
                   const VertiportConfig& vertiport);

/// Start state of a fallback profile.
struct FallbackStart {
  double time_s = 0.0;
  double x_m = 0.0, y_m = 0.0, altitude_m = 500.0;  ///< current position (ENU, vertiport frame)
};

/// Result of building a fallback profile.
struct FallbackPlan {
  FlightProfile profile;
  double mf1_time_s = 0.0;       ///< time it reaches MF1 (above the pad at cruise altitude) [s]
  double landing_time_s = 0.0;   ///< time it reaches the meter fix above the pad (= landing) [s]
  double cruise_speed_mps = 0.0; ///< cruise speed flown to MF1 [m/s]
  double hold_s = 0.0;           ///< holding time at the start position before proceeding [s]
};

/// Kinematic fallback (used while no optimized Trajectory4D is available): fly straight at
/// constant altitude toward MF1 above the pad (pad_x, pad_y) at the speed that reaches it at
/// @p rta_s, clamped to [min_speed, VMO]; if even min_speed is too fast, hold (hover) at the
/// current position first and then cruise at min_speed; if VMO is too slow, arrive late at VMO.
/// Then a vertical descent at constant rate to the meter fix, lasting
/// max(descent_time_s, landing_time_s - MF1 time) (landing_time_s <= 0: descent_time_s).
/// Speed changes are instantaneous (a kinematic profile, not a dynamic one). Power: cruise_power_W
/// in cruise, hover_power_W in hold and descent.
FallbackPlan buildFallbackProfile(const FallbackStart& start, double pad_x_m, double pad_y_m,
                                  double rta_s, double landing_time_s, double meter_fix_altitude_m,
                                  const VehiclePerformance& vehicle);

/// Nominal cruise (no RTA yet): straight toward MF1 above (pad_x, pad_y) at cruise airspeed, then a
/// hover at MF1 until @p hold_until_s. @p ground_speed_mps: its speed over the ground in the forecast wind
/// (<= 0: the cruise speed, calm air); the power is the cruise power at the cruise airspeed either way.
FlightProfile buildNominalProfile(const FallbackStart& start, double pad_x_m, double pad_y_m,
                                  double hold_until_s, const VehiclePerformance& vehicle,
                                  double ground_speed_mps = 0.0);

}  // namespace uam_sim
