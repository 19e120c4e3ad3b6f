/// @file tiltwing_ocp.h
/// @brief Tandem tilt-wing (Airbus Vahana) arrival of docs/vehicle_models.md: level cruise, constant-altitude
/// transition (drag-only deceleration), hover above the vertiport absorbing the remaining delay,
/// vertical descent; the RTA is on the end of the descent. In a forecast wind (docs/conops.md "Wind") the level
/// phases fly the airspeed V - W(h0) of the along-track tailwind W at cruise altitude.
#pragma once

#include <uam_trajopt/along_track_wind.h>
#include <uam_trajopt/flight_types.h>
#include <uam_trajopt/ocp.h>
#include <uam_vehicle_models/tiltwing.h>

#include <memory>

namespace uam_trajopt
{
/// One tilt-wing phase on uam_vehicle_models::TiltWingModel (all derivatives from the model).
///  - cruise:     w = [x, V, alpha, T]; g = [T sin(alpha) + L - W (= 0), P, C_L, dV/dt]; L = P
///  - transition: w = [x, V];           dV/dt = -D/m at T = W; L = W v_h / eta
///  - hover:      w = [x];              L = hover power
///  - descent:    w = [h, V_c, T | dT/dt]; g = [V_c / v_h (VRS), P];
///                L = T (V_c + v_i) / eta + w_T (dT/dt)^2
/// V is the ground speed (dx/dt = V); lift, drag and power of the level phases use the airspeed V - W_0, W_0 the
/// along-track tailwind at their altitude (docs/conops.md "Wind"). The hover and the vertical descent are
/// stationary over the ground; their rotor model is axial (docs/vehicle_models.md), so the horizontal wind does not
/// enter their power.
/// In the descent the thrust T of docs/vehicle_models.md is a state driven by its rate (as on the multirotor):
/// with T as a plain control the energy-optimal descent is a singular arc, T rang between nodes
/// and midpoints and open-loop RK4 missed the fix by up to 50 m. The small rate regularization
/// w_T (dT/dt)^2 is not energy: the planner reports the integral of P (toProfile's power) alone.
class TiltWingPhaseDynamics : public PhaseDynamics, public ProfileMapper
{
public:
  /// @param altitude_m         altitude of the level phases [m]
  /// @param x_m                along-track position of the descent [m]
  /// @param thrust_rate_weight w_T of the descent's rate regularization [W/(N/s)^2]
  /// @param tailwind_mps       along-track tailwind W_0 at altitude_m (negative: headwind) [m/s]
  TiltWingPhaseDynamics(std::shared_ptr<const uam_vehicle_models::TiltWingModel> model, FlightPhase kind,
                        double altitude_m, double x_m, double thrust_rate_weight = 0.0, double tailwind_mps = 0.0);
  int numStates() const override;
  int numControls() const override;
  int numPathConstraints() const override;
  /// The descent's re-integration integrates [h, V_c] under the collocated thrust cubic.
  int numIntegratedStates() const override { return kind_ == FlightPhase::Descent ? 2 : numStates(); }
  void evaluate(const double* w, double* out, double* jacobian) const override;
  void toProfile(const double* w, const double* out, ProfilePoint& pt) const override;
  double alongTrack(const PhaseSolution& phase, int point) const override;
  void alongTrackAltitude(const Eigen::VectorXd& state, double& x_m, double& h_m) const override;
  bool carriesAlongTrack() const override { return kind_ != FlightPhase::Descent; }
  bool carriesAltitude() const override { return kind_ == FlightPhase::Descent; }

private:
  std::shared_ptr<const uam_vehicle_models::TiltWingModel> model_;
  FlightPhase kind_;
  double altitude_m_;  ///< level phases' altitude
  double x_m_;         ///< descent's along-track position (above the vertiport)
  double thrust_rate_weight_;  ///< w_T [W/(N/s)^2]
  double tailwind_mps_;        ///< W_0 of the level phases [m/s]
};

/// Resolved tilt-wing mission. In wind the cruise speed is an airspeed: the nominal cruise speed and
/// TrajectoryRequest::cruise_speed_mps of CruiseMode::ConstantSpeed are flown through the air, over the ground at that
/// airspeed plus W(initial_altitude_m); TrajectoryRequest::initial_speed_mps of CruiseMode::FreeSpeed is a ground speed.
struct TiltWingMission
{
  double distance_m = 50000.0;
  double initial_altitude_m = 500.0;
  double final_altitude_m = 5.0;
  /// Ground speed at the start [m/s]: the cruise airspeed plus the tailwind at the initial altitude.
  double initial_speed_mps = 45.5;
  /// Cruise at initial_speed_mps throughout (a constant airspeed, W_0 being constant at cruise altitude; else the
  /// speed is free within the cruise speed bounds).
  bool constant_speed = true;
  /// The wind along the track (calm by default).
  AlongTrackWind wind;
  /// Airspeed at the start [m/s]: initial_speed_mps - W(initial_altitude_m).
  double initialAirspeed_mps() const { return initial_speed_mps - wind.at(initial_altitude_m); }
};

/// The drag-only transition of docs/vehicle_models.md at constant altitude in a steady along-track wind W_0: the
/// airspeed decays as dV_a/dt = -k V_a^2 until the ground speed or the airspeed has fallen to
/// transition_end_speed_mps, whichever comes first, so the transition ends at the ground speed
/// transition_end_speed_mps + max(0, W_0) (drag alone cannot slow the aircraft below the speed of a tailwind).
struct TiltWingTransition
{
  double start_airspeed_mps = 0.0;   ///< V_a at the start [m/s]
  double end_airspeed_mps = 0.0;     ///< V_a at the end [m/s]
  double end_ground_speed_mps = 0.0; ///< V_a + W_0 at the end [m/s]
  double duration_s = 0.0;           ///< [s]
  double air_distance_m = 0.0;       ///< through the air [m]
  double distance_m = 0.0;           ///< over the ground: air_distance_m + W_0 duration_s [m]
};

/// The transition from ground speed @p initial_speed_mps at @p altitude_m in the tailwind @p tailwind_mps.
TiltWingTransition tiltWingTransition(const uam_vehicle_models::TiltWingModel& model, double initial_speed_mps,
                                      double altitude_m, double tailwind_mps);

/// The four-phase arrival (Energy: sum of durations = time_to_arrival; MinimumTime: earliest). The cruise speed bounds
/// [cruise_speed_min_mps, min(cruise_speed_max_mps, vmo_mps)] are airspeed limits (the stall margin and VMO): in wind
/// they bound the ground speed V to [bounds] + W_0. The vehicle has no ground-speed limits of its own.
FlightOcp buildTiltWingArrival(std::shared_ptr<const uam_vehicle_models::TiltWingModel> model,
                               const TiltWingMission& mission, OcpObjective objective, double time_to_arrival_s,
                               const MeshSizes& mesh);

}  // namespace uam_trajopt
