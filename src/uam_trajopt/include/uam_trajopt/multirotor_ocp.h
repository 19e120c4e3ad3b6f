/// @file multirotor_ocp.h
/// @brief Multirotor (EHang 184, DJI Phantom 4) phases and the CONOP 0-5 problems of docs/conops.md.
#pragma once

#include <uam_trajopt/ocp.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/multirotor.h>

#include <memory>
#include <vector>

namespace uam_trajopt
{
/// The multirotor point-mass model (docs/vehicle_models.md) as a phase. Its controls theta, T are carried as
/// states driven by their rates (continuous controls across phases, no control ringing on the
/// singular arcs of the energy-optimal problem): w = [x, h, V_x, V_h, theta, T | dtheta/dt,
/// dT/dt | v_i]; path constraints g = [induced-velocity residual (= 0), power (<= P_max),
/// VRS ratio, dV_x/dt, dV_h/dt] (VRS ratio in [min, 0] in descent phases, >= min elsewhere;
/// the accelerations are outputs only: restricted flight is ReducedMultirotorDynamics);
/// L = P + w_theta (dtheta/dt)^2 + w_T (dT/dt)^2 (a small rate regularization; the reported
/// energy is the integral of P alone). All model derivatives come from MultirotorModel.
class MultirotorPhaseDynamics : public PhaseDynamics, public ProfileMapper
{
public:
  MultirotorPhaseDynamics(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                          double pitch_rate_weight, double thrust_rate_weight);
  int numStates() const override { return 6; }
  int numControls() const override { return 2; }
  int numAlgebraic() const override { return 1; }
  int numPathConstraints() const override { return 5; }
  /// Re-integration integrates [x, h, V_x, V_h] under the collocated pitch and thrust (the
  /// controls of docs/vehicle_models.md).
  int numIntegratedStates() const override { return 4; }
  void evaluate(const double* w, double* out, double* jacobian) const override;
  const uam_vehicle_models::MultirotorModel& model() const { return *model_; }
  /// Weights of the rate regularization w_theta dtheta^2 + w_T dT^2 in L [W s^2/rad^2, W s^2/N^2].
  double pitchRateWeight() const { return pitch_rate_weight_; }
  double thrustRateWeight() const { return thrust_rate_weight_; }

  void toProfile(const double* w, const double* out, ProfilePoint& pt) const override;
  double alongTrack(const PhaseSolution& phase, int point) const override;
  void alongTrackAltitude(const Eigen::VectorXd& state, double& x_m, double& h_m) const override;

private:
  std::shared_ptr<const uam_vehicle_models::MultirotorModel> model_;
  double pitch_rate_weight_, thrust_rate_weight_;
};

/// The flight a multirotor phase is restricted to. Each restriction is its own reduced model of
/// docs/vehicle_models.md (no state that the restriction holds constant is carried, so no redundant
/// constraints, and level flight cannot drift in altitude when re-integrated):
enum class MultirotorPhaseShape
{
  Free,      ///< [x, h, V_x, V_h, theta, T | dtheta/dt, dT/dt | v_i]: the full model
  Steady,    ///< [x]: level trim at a constant speed (hover at speed 0); P constant
  Level,     ///< [x, V_x, theta | dtheta/dt | v_i] at constant altitude, T = m g / cos(theta)
  Vertical   ///< [h, V_h, T | dT/dt | v_i] above a fixed point, theta = 0, V_x = 0
};

/// the model of docs/vehicle_models.md restricted to a MultirotorPhaseShape: maps its point to the full model's point,
/// evaluates MultirotorPhaseDynamics there and keeps the outputs of its own states, with the
/// chain rule through the map (d T / d theta = m g sin(theta) / cos^2(theta) in level flight).
/// Path constraints: [induced-velocity residual (= 0), power (<= P_max), VRS ratio] (Steady: none).
class ReducedMultirotorDynamics : public PhaseDynamics, public ProfileMapper
{
public:
  /// @param altitude_m constant altitude of Steady and Level [m]
  /// @param speed_mps  constant ground speed of Steady [m/s]
  /// @param x_m        constant along-track position of Vertical [m]
  ReducedMultirotorDynamics(std::shared_ptr<const MultirotorPhaseDynamics> full, MultirotorPhaseShape shape,
                            double altitude_m, double speed_mps, double x_m);
  int numStates() const override { return static_cast<int>(states_.size()); }
  int numControls() const override { return static_cast<int>(controls_.size()); }
  int numAlgebraic() const override { return static_cast<int>(algebraic_.size()); }
  int numPathConstraints() const override { return static_cast<int>(path_.size()); }
  int numIntegratedStates() const override { return num_integrated_; }
  void evaluate(const double* w, double* out, double* jacobian) const override;
  /// The outputs are affine in x and in the rate controls, but for the rate cost w u^2 in L: only
  /// the other variables are differenced (PhaseDynamics::differenceHessian), the rate controls'
  /// diagonal is 2 w weight_L. A third fewer evaluations than differencing every variable.
  void hessian(const double* w, const double* weights, double* H) const override;

  MultirotorPhaseShape shape() const { return shape_; }
  /// Full-model point indices of this model's states, controls and algebraic variables, and
  /// full-model path-constraint indices of its path constraints.
  const std::vector<int>& stateMap() const { return states_; }
  const std::vector<int>& controlMap() const { return controls_; }
  const std::vector<int>& algebraicMap() const { return algebraic_; }
  const std::vector<int>& pathMap() const { return path_; }
  /// Index among this model's states of full state `full_index` (0 x, 1 h, 2 V_x, 3 V_h,
  /// 4 theta, 5 T), or -1 when the shape holds it constant.
  int stateIndex(int full_index) const;
  /// Value the shape holds for a full-model kinematic state it does not carry (0 x, 1 h, 2 V_x, 3 V_h).
  double heldValue(int full_index) const { return constants_[full_index]; }
  /// Full-model point [x, h, V_x, V_h, theta, T, dtheta, dT, v_i] of this model's point w.
  void expand(const double* w, double* full_point) const;

  void toProfile(const double* w, const double* out, ProfilePoint& pt) const override;
  double alongTrack(const PhaseSolution& phase, int point) const override;
  void alongTrackAltitude(const Eigen::VectorXd& state, double& x_m, double& h_m) const override;
  bool carriesAlongTrack() const override { return stateIndex(0) >= 0; }
  bool carriesAltitude() const override { return stateIndex(1) >= 0; }

private:
  static constexpr int kFullVars = 9, kFullOutputs = 12;  ///< MultirotorPhaseDynamics point / outputs
  void buildMaps();
  std::vector<int> nonlinear_columns_;  ///< point variables that are differenced in hessian()
  std::shared_ptr<const MultirotorPhaseDynamics> full_;
  MultirotorPhaseShape shape_;
  std::vector<int> states_, controls_, algebraic_, path_;
  std::vector<int> output_rows_;    ///< full-model output row of each output
  std::vector<int> point_columns_;  ///< full-model point index of each point variable
  int num_integrated_ = 0;
  double constants_[9];  ///< full point values of what the shape holds constant
};

/// Resolved mission geometry of a multirotor request.
struct MultirotorMission
{
  double distance_m = 20000.0;
  double initial_altitude_m = 500.0;
  double final_altitude_m = 5.0;
  double initial_speed_mps = 27.78;
  double nominal_speed_mps = 27.78;  ///< cruise speed of the CONOPs that fly "nominal"
  double pitch_max_rad = 0.436;
  double tod_glide_angle_rad = 3.0 * M_PI / 180.0;
  /// Duration of the vertical descent of CONOPs 3 and 4 [s] (min-energy sub-problem).
  double vertical_descent_s = 0.0;
  /// Duration of the CONOP 4 deceleration to hover [s].
  double transition_s = 0.0;
  /// Along-track distance of the 3 deg TOD before the fix: (h0 - hf) / tan(angle) [m].
  double fixedTodDistance() const;
};

enum class OcpObjective
{
  Energy,       ///< minimum energy, sum of durations = time_to_arrival
  MinimumTime   ///< earliest arrival (sum of durations minimized)
};

/// A multiphase problem plus what each phase is.
struct FlightOcp
{
  OcpProblem problem;
  std::vector<FlightPhase> kinds;  ///< per phase
  int tod_phase = -1;              ///< index of the phase starting at the top of descent
};

/// Mesh of a flight problem: each phase gets about duration / target_interval_s intervals.
struct MeshSizes
{
  double target_interval_s = 15.0;  ///< aimed-at interval length [s]
  int min_intervals = 6;
  int max_intervals = 150;
  std::vector<int> fixed;  ///< if sized like the phases: intervals per phase (warm starts)
  /// Rate regularization weights [W/(rad/s)^2] and [W/(N/s)^2] (0 = derive from hover power:
  /// a rate of 0.02 rad/s, or 1 % of the weight per second, costs 2 % of hover power).
  double pitch_rate_weight = 0.0;
  double thrust_rate_weight = 0.0;
  int intervalsFor(double duration_s, size_t phase) const;
};

/// CONOP problem of docs/conops.md (phases, bounds, linkages, RTA event, initial guess from trim).
FlightOcp buildMultirotorConop(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                               const MultirotorMission& mission, Conop conop, OcpObjective objective,
                               double time_to_arrival_s, const MeshSizes& mesh);

/// Vertical descent h0 -> hf from hover to hover above the pad; fixed duration (Energy) or
/// minimum time.
FlightOcp buildVerticalDescent(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                               const MultirotorMission& mission, OcpObjective objective, double duration_s,
                               const MeshSizes& mesh);

/// DJI Phantom mission (docs/vehicle_models.md): fixed total duration, h0 -> h0, 0.1 m/s at both ends,
/// range free, constant cruise ground speed: accelerate, cruise at `cruise_speed_mps`, decelerate
/// (the two transients last at most 30 s each and never exceed the cruise speed).
FlightOcp buildConstantSpeedMission(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                                    double altitude_m, double end_speed_mps, double cruise_speed_mps,
                                    double duration_s, const MeshSizes& mesh);

}  // namespace uam_trajopt
