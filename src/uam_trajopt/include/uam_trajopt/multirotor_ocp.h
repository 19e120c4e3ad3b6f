/// @file multirotor_ocp.h
/// @brief Multirotor (EHang 184, DJI Phantom 4) phases and the kit the CONOP builders of docs/conops.md
/// (conop.h, src/conops/) assemble their problems with.
#pragma once

#include <uam_trajopt/along_track_wind.h>
#include <uam_trajopt/conop.h>
#include <uam_trajopt/flight_types.h>
#include <uam_trajopt/ocp.h>
#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/wind.h>

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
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
  /// @param wind the along-track wind: V_x is the ground speed, the model sees the airspeed V_x - W(h)
  MultirotorPhaseDynamics(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                          double pitch_rate_weight, double thrust_rate_weight, AlongTrackWind wind = {});
  const AlongTrackWind& wind() const { return wind_; }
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
  AlongTrackWind wind_;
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
  /// Duration of the CONOP 4 deceleration to hover and of the deceleration into the hold of CONOP 2 [s].
  double transition_s = 0.0;
  /// Fastest feasible descent from the 3 deg TOD (at the initial speed) to the fix [s] (minimum-time
  /// sub-problem; CONOP 5's nominal descent time, docs/conops.md "Nominal time and delay"); 0 = not solved.
  double fastest_tod_descent_s = 0.0;
  /// The wind along the track (calm by default).
  AlongTrackWind wind;
  /// Along-track distance of the 3 deg TOD before the fix: (h0 - hf) / tan(angle) [m].
  double fixedTodDistance() const;
  /// The cruise to the 3 deg TOD at the initial speed [s]: (D - min(D, fixedTodDistance())) / V0.
  double cruiseToFixedTodTime_s() const;
};

/// What a multirotor phase of a CONOP allows (each maps to a MultirotorPhaseShape).
enum class MultirotorSegment
{
  Free,        ///< every state free within the vehicle bounds (Free)
  LevelFixed,  ///< constant altitude, constant speed (Steady)
  LevelFree,   ///< constant altitude, free speed (Level)
  Hover,       ///< stationary (Steady at speed 0)
  Vertical     ///< vertical descent above the pad (Vertical)
};

/// Kinematic quantities of the multirotor state, by their index in [x, h, V_x, V_h].
enum class MultirotorKinematic : int
{
  AlongTrack = 0,
  Altitude = 1,
  GroundSpeed = 2,
  VerticalSpeed = 3
};

/// One phase of a multirotor CONOP before assembly: kind, segment, held values, bounds and the end
/// points of its initial guess (a smooth kinematic plan flown by inverse dynamics).
struct MultirotorPhaseBuild
{
  FlightPhase kind = FlightPhase::Cruise;
  MultirotorSegment shape = MultirotorSegment::Free;
  double speed_mps = 0.0;        ///< LevelFixed speed [m/s]
  double altitude_m = 0.0;       ///< level / hover altitude [m]
  double x_m = 0.0;              ///< Hover / Vertical along-track position [m]
  double speed_max_mps = 0.0;    ///< V_x bound [m/s]; 0 = the vehicle's max ground speed
  double speed_min_mps = 0.0;    ///< V_x lower bound [m/s]; 0 = the vehicle's min ground speed
  /// Along-track bounds of the phase's points [m]; none unless x_upper_m > x_lower_m.
  double x_lower_m = 0.0, x_upper_m = 0.0;
  double duration_lower = 1.0, duration_upper = 1e4;  ///< [s]
  double guess_duration = 100.0;                      ///< [s]
  /// Guessed [x, h, V_x, V_h] at the start and the end of the phase [m, m, m/s, m/s].
  Eigen::Vector4d guess_start = Eigen::Vector4d::Zero(), guess_end = Eigen::Vector4d::Zero();
};

/// What a ConopBuilder's BAD_REQUEST rules see: the vehicle and the resolved mission.
struct MultirotorConopCheck
{
  const uam_vehicle_models::MultirotorModel& model;
  const MultirotorMission& mission;
  bool fixed_pitch;  ///< the fixed-pitch (+-pitch_max_fixed_deg) variant
  /// A CONOP starting in level cruise at the initial speed: with fixed pitch that speed must not
  /// exceed the maximum level speed at the pitch bound. Empty if it does not.
  std::string levelCruiseRule() const;
  /// A CONOP cruising level to the fixed top of descent: levelCruiseRule(), then the distance to go
  /// must exceed the glide distance MultirotorMission::fixedTodDistance(). Empty if both hold.
  std::string fixedTodRules() const;
};

/// Assembles one multirotor CONOP problem (docs/conops.md): the builder adds its phases in flight
/// order, assemble() chains them (x, h, V_x, V_h continuous), fixes the start and the fix, and adds
/// the RTA event (Energy) or the minimum-time objective; the builder then adds its own constraints.
class MultirotorConopKit
{
public:
  /// @param time_to_arrival_s the RTA [s] (Energy; ignored for MinimumTime)
  MultirotorConopKit(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model, const MultirotorMission& mission,
                     OcpObjective objective, double time_to_arrival_s, const MeshSizes& mesh);
  const MultirotorMission& mission() const { return mission_; }
  const uam_vehicle_models::MultirotorModel& model() const { return *model_; }
  OcpObjective objective() const { return objective_; }
  /// Total flight time to guess with [s]: the RTA (Energy), else a guess of the earliest arrival.
  double totalTime_s() const { return total_s_; }
  /// Upper bound of every free phase duration [s].
  double durationMax_s() const { return duration_max_s_; }
  /// Along-track distance of the fixed top of descent before the fix, at most the distance [m].
  double fixedTodDistance_m() const;
  /// Time of a cruise at the initial speed to the fixed top of descent [s].
  double cruiseToFixedTodTime_s() const;

  /// Append a phase.
  void add(const MultirotorPhaseBuild& phase) { phases_.push_back(phase); }
  /// Cruise at the initial altitude from the start to (x_end, v_end), guessed to last duration_s.
  void addCruise(MultirotorSegment shape, double x_end_m, double v_end_mps, double duration_s);
  /// Free descent from (x_tod, h0, v_tod) to the fix, guessed to last duration_s.
  void addFreeDescent(double x_tod_m, double v_tod_mps, double duration_s);
  /// Vertical descent above the pad, lasting MultirotorMission::vertical_descent_s.
  void addVerticalDescent();
  /// Hover above the pad at altitude_m for a free duration (>= 0), guessed duration_s.
  void addPadHover(double altitude_m, double duration_s);
  /// Hold: hover at the initial (cruise) altitude at along-track x_m for a free duration (>= 0), guessed
  /// duration_s.
  void addHold(double x_m, double duration_s);
  /// Cruise in `shape` to the fixed top of descent's guessed position, then a free descent
  /// (CONOPs 0 and 1).
  void addCruiseThenFreeDescent(MultirotorSegment shape);
  /// Descent from the fixed top of descent to the fix. Minimum-time solves: one free descent (the fastest
  /// descent never waits). RTA solves: a glide (ground speed >= kGlideSpeedMin_mps), then a flare to rest at
  /// the fix lasting at most kFlareMax_s, so the descent cannot hover. `available_s` is the
  /// time from the TOD to the fix that a flight without a hold has [s]. An RTA solve whose available time
  /// exceeds the fastest descent (MultirotorMission::fastest_tod_descent_s, else the steady-glide estimate)
  /// by more than kTodHoldMinDelay_s first holds at cruise altitude (docs/conops.md "Where the delay
  /// waits"): the phase before decelerates to a stop (a level cruise at a fixed speed through a level
  /// deceleration lasting MultirotorMission::transition_s), the hold (addHold, free duration >= 0) waits
  /// before the TOD (within V0 transition_s of it after a fixed-speed cruise), and the cruise resumes, a
  /// level acceleration (a Cruise phase of free duration) to the TOD. Otherwise the glide starts at the TOD
  /// at the speed of the phase before and absorbs the delay. Fixes the end of the phase before the glide at
  /// the TOD (applied by assemble()).
  void addFixedTodDescent(double available_s);
  /// Ground-speed floor of the fixed-TOD glide [m/s] (a hover inside the descent is impossible).
  static constexpr double kGlideSpeedMin_mps = 1.0;
  /// Longest flare of the fixed-TOD descent [s]: from the glide's speed floor to rest at the fix.
  static constexpr double kFlareMax_s = 20.0;
  /// Delay beyond the fastest descent from the fixed TOD above which an RTA solve holds [s]: a smaller one
  /// the slower glide absorbs for less energy than the stop at cruise altitude costs (EHang CONOP 5 at
  /// 25 min, 90 s: 39.70 MJ gliding slower, 39.83 MJ with the hold; docs/conops.md).
  static constexpr double kTodHoldMinDelay_s = 100.0;
  const std::vector<MultirotorPhaseBuild>& phases() const { return phases_; }
  /// The problem of the phases added so far.
  FlightOcp assemble() const;

  /// Fix quantity q at the end of phase `phase` of an assembled problem (if the phase carries it).
  static void fixFinal(FlightOcp& ocp, int phase, MultirotorKinematic q, double value);
  /// Phase `phase` ends stopped above the vertiport (x = distance, V_x = 0).
  static void stopAboveVertiport(FlightOcp& ocp, int phase, const MultirotorMission& mission);

private:
  std::shared_ptr<const uam_vehicle_models::MultirotorModel> model_;
  MultirotorMission mission_;
  OcpObjective objective_;
  double time_to_arrival_s_, total_s_, duration_max_s_;
  MeshSizes mesh_;
  std::vector<MultirotorPhaseBuild> phases_;
  /// End conditions assemble() applies: (phase, kinematic quantity, value).
  struct FinalFix
  {
    int phase;
    MultirotorKinematic quantity;
    double value;
  };
  std::vector<FinalFix> final_fixes_;
  void addHover(double x_m, double altitude_m, double duration_s);
  /// Level flight at cruise altitude from (x_start, v_start) to (x_end, v_end) lasting duration_s (fixed).
  MultirotorPhaseBuild levelTransition(double x_start_m, double v_start_mps, double x_end_m, double v_end_mps,
                                       double duration_s) const;
};

/// CONOP problem of docs/conops.md (phases, bounds, linkages, RTA event, initial guess from trim):
/// `conop` built on a MultirotorConopKit.
FlightOcp buildMultirotorConop(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                               const MultirotorMission& mission, const ConopBuilder& conop, OcpObjective objective,
                               double time_to_arrival_s, const MeshSizes& mesh);

/// The fixed-TOD descent alone: from the 3 deg top of descent at the initial speed and altitude to the fix,
/// as CONOP 2 flies it (free speed and path, the descending-flow bound); minimum time, or fixed duration
/// @p duration_s (Energy; the descent alone, no hold).
FlightOcp buildFixedTodDescent(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                               const MultirotorMission& mission, OcpObjective objective, double duration_s,
                               const MeshSizes& mesh);

/// Vertical descent h0 -> hf from hover to hover above the pad; fixed duration (Energy) or
/// minimum time.
FlightOcp buildVerticalDescent(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                               const MultirotorMission& mission, OcpObjective objective, double duration_s,
                               const MeshSizes& mesh);

/// Minimum-energy vertical descent h0 -> hf (hover to hover above the pad) with its duration free in
/// [duration_lower_s, duration_upper_s]; the guess lasts duration_lower_s.
FlightOcp buildMinimumEnergyVerticalDescent(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                                            const MultirotorMission& mission, double duration_lower_s,
                                            double duration_upper_s, const MeshSizes& mesh);

/// Geometry of the DJI Phantom validation mission (docs/vehicle_models.md).
struct ConstantSpeedMission
{
  double end_altitude_m = 5.0;     ///< altitude at the start and at the end [m]
  double cruise_altitude_m = 5.0;  ///< level-cruise altitude [m]; equal to end_altitude_m: a level mission
  double end_speed_mps = 0.1;      ///< ground speed at the start and at the end [m/s]
  double cruise_speed_mps = 10.0;  ///< constant cruise ground speed [m/s]
  double duration_s = 1200.0;      ///< fixed total duration [s]
};

/// Longest part of a mission transient beyond its fastest vertical climb or descent [s]: a level transient lasts at
/// most this long, a climb at most this plus its altitude change over the climb-rate bound, a descent this plus
/// its altitude change over the descent-rate bound.
constexpr double kMissionTransientMax_s = 30.0;

/// DJI Phantom mission (docs/vehicle_models.md): fixed total duration, 0.1 m/s at both ends, range free, one
/// constant cruise ground speed. Above the end altitude: climb (free path and speed), level cruise at
/// `cruise_speed_mps` at the cruise altitude, descent (free path and speed, the descending-flow VRS bound), the
/// climb reported as the transition phase. At the end altitude: accelerate, cruise, decelerate, all level. The
/// transients last at most kMissionTransientMax_s beyond their fastest vertical part, never exceed the cruise speed
/// and never go below the end altitude. @throws std::invalid_argument for a cruise altitude below the end altitude or above altitude_max_m.
FlightOcp buildConstantSpeedMission(std::shared_ptr<const uam_vehicle_models::MultirotorModel> model,
                                    const ConstantSpeedMission& mission, const MeshSizes& mesh);

}  // namespace uam_trajopt
