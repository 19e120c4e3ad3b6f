/// @file tiltwing_ocp.h
/// @brief Tandem tilt-wing (Airbus Vahana) arrival of docs/vehicle_models.md: level cruise, constant-altitude
/// transition (drag-only deceleration), hover above the vertiport absorbing the remaining delay,
/// vertical descent; the RTA is on the end of the descent.
#pragma once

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
  TiltWingPhaseDynamics(std::shared_ptr<const uam_vehicle_models::TiltWingModel> model, FlightPhase kind,
                        double altitude_m, double x_m, double thrust_rate_weight = 0.0);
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
};

/// Resolved tilt-wing mission.
struct TiltWingMission
{
  double distance_m = 50000.0;
  double initial_altitude_m = 500.0;
  double final_altitude_m = 5.0;
  double initial_speed_mps = 45.5;
  bool constant_speed = true;  ///< cruise at initial_speed_mps throughout (else free in bounds)
};

/// The four-phase arrival (Energy: sum of durations = time_to_arrival; MinimumTime: earliest).
FlightOcp buildTiltWingArrival(std::shared_ptr<const uam_vehicle_models::TiltWingModel> model,
                               const TiltWingMission& mission, OcpObjective objective, double time_to_arrival_s,
                               const MeshSizes& mesh);

}  // namespace uam_trajopt
