/// @file route_mdp.h
/// @brief Decision-step route planner in wind (Taye & Wei, upper layer; docs/lateral_route.md "MDP planner").
///
/// A point-mass reduction of the paper's 12-state octocopter: state (x, y, V_T, psi) at the cruise altitude,
/// actions a grid of turn-rate and airspeed-change commands. At every decision step each action is simulated
/// forward over a short horizon in the wind (the aircraft flying the lateral model of lateral_ocp.h in steady
/// trim) and scored by reward sources with decay, V = sum_k R_k gamma_k^(d_k), plus shaped terms for energy,
/// deviation from the direct course, path length and wind; the best action is applied for one decision step.
/// Actions whose rollout enters a no-fly zone (with its margin) or comes closer than the separation to an
/// aircraft planned before are discarded.
#pragma once

#include <uam_trajopt/lateral_ocp.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace uam_trajopt
{
/// Parameters of the decision-step planner (defaults: Taye & Wei's reward sources and weights).
struct RouteMdpParams
{
  double decision_step_s = 5.0;              ///< an action is applied this long [s]
  double horizon_s = 30.0;                   ///< each action is simulated this far ahead [s]
  double max_turn_rate_rad_s = 0.05;         ///< largest turn-rate command [rad/s]
  int turn_rate_levels = 7;                  ///< odd: -max .. 0 .. +max
  double speed_change_mps2 = 0.5;            ///< airspeed change per second of one command level [m/s^2]
  int speed_levels = 3;                      ///< odd: slower, hold, faster
  double destination_reward = 200.0;         ///< R of the destination
  double destination_decay = 0.999;          ///< gamma per metre of remaining distance
  double aircraft_penalty = 500.0;           ///< -(aircraft_penalty_per_s t + aircraft_penalty) inside another's set
  double aircraft_penalty_per_s = 100.0;     ///< [1/s]
  double aircraft_decay = 0.97;              ///< gamma per metre beyond the separation
  double weight_length = 0.1;                ///< w_L, per km of rollout ground track
  double weight_deviation = 0.5;             ///< w_D, per km of distance from the direct course
  double weight_energy = 0.2;                ///< w_E, per MJ of rollout energy (rotor power)
  double weight_wind = 0.2;                  ///< w_W on -(B - A cos chi) per rollout
  double wind_bias = 1.0, wind_gain = 1.0;   ///< B, A of the wind term
  double separation_m = 300.0;               ///< minimum distance to aircraft planned before [m]
  double arrival_radius_m = 50.0;            ///< the route ends within this distance of the fix [m]
  double max_time_s = 7200.0;                ///< give up after this flight time [s]
};

/// A planned route: ENU samples every decision step (time, position, airspeed, heading, power).
struct MdpRoute
{
  bool reached = false;           ///< the fix was reached within arrival_radius_m
  std::string message;            ///< why not, if not
  std::vector<LateralRoutePoint> samples;
  double energy_J = 0.0, length_m = 0.0, duration_s = 0.0;
  double min_no_fly_clearance_m = 0.0;   ///< over the samples; +inf without zones
  double min_separation_m = 0.0;         ///< to the earlier routes at equal times; +inf without any
  double planning_time_s = 0.0;          ///< CPU time of the planning [s]
};

/// Plans `model` from `from` to `to` at `options.altitude_m` in `wind`, outside the zones and apart from
/// `earlier` (routes of aircraft planned before, compared at equal times from their common start).
/// @throws std::invalid_argument naming the field for bad parameters.
MdpRoute planMdpRoute(const uam_vehicle_models::MultirotorModel& model, const Eigen::Vector2d& from_m,
                      const Eigen::Vector2d& to_m, const HorizontalWindField& wind, const NoFlyZones& zones,
                      const std::vector<MdpRoute>& earlier, const LateralRouteOptions& options,
                      const RouteMdpParams& params = RouteMdpParams());
}  // namespace uam_trajopt
