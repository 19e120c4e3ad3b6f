/// @file wind_flight.h
/// Flying in the wind (src/uam_sim/README.md "Wind in the sim", docs/wind.md): the forecast ground speed
/// that the ETAs use, the seeded gust each aircraft flies, and the flight of a planned Trajectory4D profile
/// in the true wind. ROS-free.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <uam_vehicle_models/wind.h>
#include <uam_vehicle_models/wind_turbulence.h>

#include "uam_sim/profile.h"

namespace uam_sim {

/// Slowest ground speed an ETA or a planned track accepts [m/s]: at or below it the forecast ETA is an error,
/// and a planned sample this slow (hover, vertical descent) is flown in the plan's own time.
constexpr double kMinGroundSpeed_mps = 1.0;

/// Smallest rate of progress along a plan in the true wind, as a fraction of the planned one [-]: a true
/// headwind that would stop the aircraft or push it back is met with more airspeed (the power stays the plan's).
constexpr double kMinPlanProgress = 0.1;

/// Step of the flight of a plan in the true wind, and of the gust series [s].
constexpr double kWindFlightStep_s = 1.0;

/// Mean ground speed [m/s] of a straight cruise at @p airspeed_mps [m/s] from (@p x0_m, @p y0_m) to
/// (@p x1_m, @p y1_m) at altitude @p altitude_m in @p forecast at time @p time_s: the length divided by the
/// flight time, the time the sum over pieces of at most 500 m of piece / (airspeed + tailwind at its middle).
/// Null field, a zero-length track, or no wind along it: exactly @p airspeed_mps. Each piece's ground speed is at
/// most @p max_ground_speed_mps [m/s] (the multirotor's VMO: the trajectory optimizer bounds its ground speed,
/// docs/conops.md "Wind").
/// @throws ScenarioError naming @p aircraft_id when a piece's ground speed is <= kMinGroundSpeed_mps.
double forecastGroundSpeed_mps(const uam_vehicle_models::WindField* forecast, double x0_m, double y0_m, double x1_m,
                               double y1_m, double altitude_m, double time_s, double airspeed_mps,
                               const std::string& aircraft_id,
                               double max_ground_speed_mps = std::numeric_limits<double>::infinity());

/// The turbulence one aircraft flies: uam_vehicle_models::TurbulentWind's gust sampled on a fixed grid of
/// kWindFlightStep_s from @p start_s and interpolated linearly, so that the gust at a time does not depend
/// on when or how often it is asked for (re-planned trajectories see the same gusts).
class GustSeries {
 public:
  /// @param stream the aircraft's own random stream (TurbulentWind).
  /// @throws std::invalid_argument for a parameter out of range.
  GustSeries(const uam_vehicle_models::TurbulenceParams& params, std::uint64_t stream, double start_s);
  /// Bias + gust (east, north, up) [m/s] at @p time_s [s] (the value at start_s before it).
  Eigen::Vector3d at(double time_s);

 private:
  uam_vehicle_models::TurbulentWind process_;
  Eigen::Vector3d bias_mps_;
  double start_s_;
  std::vector<Eigen::Vector3d> grid_;  ///< gust at start_s + k kWindFlightStep_s
};

/// A plan flown in the true wind.
struct WindFlight {
  FlightProfile profile;  ///< the flown profile (times as flown)
  /// Flown time at which the aircraft reaches the plan's point of time @p mf1_plan_time_s [s]; NaN when that
  /// time is not inside the part flown.
  double mf1_time_s = std::numeric_limits<double>::quiet_NaN();
};

/**
 * Flies @p plan from @p start_s on in the true wind. The aircraft keeps the plan's path and its air-relative
 * profile: at plan time tau its airspeed along the planned track is the planned ground speed g minus the
 * forecast tailwind W_f (the forecast at the planned position and altitude at tau), and it advances along
 * the path at that airspeed plus the true tailwind W_t (the true field at the same point at the flown time
 * t, plus the gust): d tau / d t = max(kMinPlanProgress, 1 + (W_t - W_f) / g). g and the track are those of
 * the plan segment (between two samples) that tau is in. Segments with g <= kMinGroundSpeed_mps (hover,
 * vertical descent) and segments whose first sample is in the Transition or Hover phase (a winged aircraft
 * slowing down to its hover point over the pad, which it flies over the ground) are flown in the plan's time
 * (rate 1). Reported velocities are the plan's times the rate. The power at tau is the
 * plan's: the airspeed is the plan's, the true wind changes only the ground speed (crosswind and vertical
 * wind are not modelled). Explicit Euler in the flown time with steps of at most kWindFlightStep_s that end
 * on every plan breakpoint and at @p mf1_plan_time_s, so with W_t = W_f the flight is the plan.
 * @param forecast null = calm; @param truth null = calm; @param gust null = none.
 */
WindFlight flyPlanInWind(const FlightProfile& plan, double start_s, double mf1_plan_time_s,
                         const uam_vehicle_models::WindField* forecast, const uam_vehicle_models::WindField* truth,
                         GustSeries* gust);

}  // namespace uam_sim
