/// @file arrival_assessment.h
/// @brief Battery feasibility of an arrival (docs/battery.md "Feasibility", README "Battery in the
/// optimizer"): the minimum-energy trajectories of a start state over its feasible times to arrival, each
/// power profile flown by the vehicle's cell-model pack in the Monte Carlo of uam_vehicle_models
/// (feasibility.h), and the latest time to arrival the battery allows. ROS-free; the node's
/// ~assess_arrival service and the CLI's --assess are thin wrappers.
#pragma once

#include <uam_trajopt/trajectory_planner.h>

#include <uam_vehicle_models/battery_pack.h>
#include <uam_vehicle_models/feasibility.h>
#include <uam_vehicle_models/vehicle.h>

#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace uam_trajopt
{
/// Status of an assessment; values equal uam_msgs/AssessArrival response constants.
enum class AssessmentStatus : std::uint8_t
{
  Ok = 0,                 ///< assessed (go may still be false)
  NoFeasibleArrival = 1,  ///< not even the earliest time to arrival keeps P_success >= required
  SolverFailed = 2,       ///< the optimizer failed at the earliest time to arrival
  BadRequest = 3,         ///< nonsense request
  UnknownVehicle = 4,     ///< no config for the vehicle
  NoPack = 5              ///< the vehicle file has no pack_* block
};
const char* toString(AssessmentStatus status);
/// The assessment's answer to a planner failure @p plan_status: BadRequest and UnknownVehicle as themselves, every
/// other failure SolverFailed.
AssessmentStatus assessmentStatusOf(PlanStatus plan_status);

/// Parameters of ArrivalAssessor (defaults documented per field); validate() throws naming the field.
struct ArrivalAssessorParams
{
  double grid_step_s = 60.0;          ///< spacing of the time-to-arrival grid [s], > 0
  double latest_tolerance_s = 5.0;    ///< bisection stops when the go/hold bracket is this narrow [s], > 0
  /// The grid ends at its first point past the energy minimum (energy above the previous point's) where no
  /// Monte Carlo sample succeeds (P_success = 0): from there more delay costs more energy for the multirotor
  /// CONOPs, so later points cannot succeed either. false: the grid runs to the latest feasible arrival.
  bool stop_at_zero_probability = true;
  int max_grid_points = 200;          ///< the grid holds at most this many points [-], >= 2
  double distance_rounding_m = 10.0;  ///< start distance rounded to this for planning and the cache [m], > 0
  double altitude_rounding_m = 1.0;   ///< start / final altitude rounding [m], > 0
  double speed_rounding_mps = 0.1;    ///< start and cruise speed rounding [m/s], > 0
  double time_rounding_s = 1.0;       ///< times to arrival planned on multiples of this [s], > 0
  std::size_t max_cached_trajectories = 5000;  ///< oldest power profiles are dropped beyond this [-], >= 1
  std::uint64_t default_seed = 1;     ///< Monte Carlo seed when a request gives 0 [-]
  double monte_carlo_dt_s = 1.0;      ///< Euler step of the Monte Carlo, (0, 1] s
  double max_margin_s = 3600.0;       ///< the hover-margin search stops here [s], > 0
  /// Grid points planned and assessed at once (one thread each, started per request) [-], in [1, 64].
  int threads = 1;

  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// One assessment request (AssessArrival.srv request fields; 0 means "pack default" where noted).
struct AssessmentRequest
{
  /// Vehicle, CONOP and start state; time_to_arrival_s = the time to evaluate (0 = none: the earliest).
  TrajectoryRequest trajectory;
  double state_of_charge = 0.0;       ///< SoC at the start [-], (0, 1]
  double state_of_charge_std = 0.0;   ///< its standard deviation [-], [0, 0.5); 0 = pack_initial_charge_std
  double reserve_soc = 0.0;           ///< SoC needed at the meter fix [-], [0, 1); 0 = pack_reserve_soc
  double required_probability = 0.0;  ///< P_success for go [-], [0, 1]; 0 = pack_required_probability
  std::uint64_t seed = 0;             ///< Monte Carlo seed; 0 = ArrivalAssessorParams::default_seed
  /// The onboard estimate of the representative cell's state (mean and covariance, uam_vehicle_models
  /// feasibility.h): when given, every Monte Carlo sample starts from a state drawn from it instead of the
  /// rest state at state_of_charge +- state_of_charge_std (electrochemistry packs only). Empty: rest states.
  uam_vehicle_models::InitialCellDistribution initial_cell;
};

/// Outcome of an assessment (AssessArrival.srv response fields).
struct ArrivalAssessment
{
  AssessmentStatus status = AssessmentStatus::BadRequest;
  std::string message;
  std::vector<double> time_to_arrival_grid_s;  ///< increasing [s]
  std::vector<double> energy_grid_J;           ///< minimum energy at each (NaN where the optimizer failed) [J]
  std::vector<double> p_success_grid;          ///< P_success at each [-] (0 where the optimizer failed)
  double earliest_feasible_arrival_s = std::numeric_limits<double>::quiet_NaN();
  double latest_feasible_arrival_s = std::numeric_limits<double>::quiet_NaN();
  double latest_battery_arrival_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN when none
  double evaluated_time_to_arrival_s = std::numeric_limits<double>::quiet_NaN();  ///< where the fields below hold
  double p_success = 0.0;
  bool go = false;
  double margin_s = 0.0;          ///< longest extra hover at the fix keeping P_success >= required [s]
  double soc_landing_mean = std::numeric_limits<double>::quiet_NaN();
  double soc_landing_p05 = std::numeric_limits<double>::quiet_NaN();
  double reserve_soc = std::numeric_limits<double>::quiet_NaN();           ///< used [-]
  double required_probability = std::numeric_limits<double>::quiet_NaN();  ///< used [-]
  double solve_time_s = 0.0;      ///< wall clock of the answer [s]
  bool cached_profiles = false;   ///< every trajectory came from the cache (no optimizer call)
  int optimizer_calls = 0;        ///< planner calls this answer made [-]
  int monte_carlo_runs = 0;       ///< feasibility assessments this answer ran (grid, bisection, evaluation) [-]
};

/// Battery outcome of one planned trajectory (the OptimizeTrajectory check).
struct BatteryCheck
{
  bool checked = false;   ///< false: no state of charge given (nothing below is set)
  double p_success = std::numeric_limits<double>::quiet_NaN();
  double soc_landing_mean = std::numeric_limits<double>::quiet_NaN();
  double reserve_soc = std::numeric_limits<double>::quiet_NaN();
  double required_probability = std::numeric_limits<double>::quiet_NaN();
  double latest_battery_arrival_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN when none
};

/// Energy and P_success of arrivals against the time to arrival, with a member cache of the planned power
/// profiles per (vehicle, CONOP, rounded start state, time to arrival): a second aircraft from the same
/// entry point needs no optimizer call; the Monte Carlo runs per request. Thread-safe.
class ArrivalAssessor
{
public:
  /// @p planner is referenced (it must outlive the assessor). @throws std::invalid_argument for bad @p params.
  ArrivalAssessor(const TrajectoryPlanner& planner, ArrivalAssessorParams params = ArrivalAssessorParams());
  const ArrivalAssessorParams& params() const { return params_; }

  /// The full assessment: grid, latest battery arrival, go / margin / SoC at the requested time (at the
  /// earliest when none). Never throws for a bad request (status BadRequest, message naming the field).
  ArrivalAssessment assess(const AssessmentRequest& request) const;

  /// Battery check of a trajectory already planned for @p request.trajectory (its RTA): P_success and the
  /// mean SoC at the fix from @p result's own profile, and the latest battery arrival (assess()).
  /// Unchecked when request.state_of_charge is 0. @throws std::invalid_argument for a bad battery input.
  BatteryCheck checkPlanned(const AssessmentRequest& request, const TrajectoryResult& result) const;

  /// checkPlanned() applied to @p result: an Optimal result whose P_success is below the required one becomes
  /// InfeasibleRta with the reason in its message; a checked result's latest feasible arrival becomes the
  /// earlier of the trajectory's and the battery's.
  static void applyBatteryCheck(const BatteryCheck& check, TrajectoryResult& result);

  /// Number of cached power profiles.
  std::size_t cachedTrajectories() const;

  /// Validation of the battery fields of a request at the boundary: empty when fine, else a message naming
  /// the field. @p require_soc: state_of_charge must be in (0, 1] (else 0 is also accepted).
  static std::string validateBatteryInput(const AssessmentRequest& request, bool require_soc);

  /// The power profile of a trajectory as a pack load (LoadKind::Power, rotor / propeller side): piecewise
  /// constant, each interval at the mean of its end points (the trapezoidal energy), from t = 0 to the fix.
  static uam_vehicle_models::LoadProfile powerProfile(const std::vector<ProfilePoint>& profile);
  /// The pack's Monte Carlo parameters with the request's SoC, std, reserve and probability (0 = the pack's).
  static uam_vehicle_models::FeasibilityParams feasibilityFor(const uam_vehicle_models::BatteryPack& pack,
                                                              const AssessmentRequest& request);

private:
  struct PlannedProfile
  {
    PlanStatus status = PlanStatus::SolverFailed;
    std::string message;
    double energy_J = std::numeric_limits<double>::quiet_NaN();
    uam_vehicle_models::LoadProfile load;
  };
  struct Window
  {
    PlanStatus status = PlanStatus::SolverFailed;
    std::string message;
    double earliest_s = std::numeric_limits<double>::quiet_NaN();
    double latest_s = std::numeric_limits<double>::quiet_NaN();
  };
  struct Context;

  /// assess(); @p evaluate false skips the go / margin / SoC evaluation at the requested time.
  ArrivalAssessment run(const AssessmentRequest& request, bool evaluate) const;

  /// The vehicle's pack and mission defaults (cached); nullptr with @p status and @p message on failure.
  std::shared_ptr<const uam_vehicle_models::BatteryPack> pack(const std::string& vehicle, AssessmentStatus& status,
                                                              std::string& message,
                                                              uam_vehicle_models::MissionDefaults* defaults = nullptr) const;
  /// The request with the vehicle defaults filled in and the start state rounded (what is planned and cached).
  TrajectoryRequest rounded(const TrajectoryRequest& request, const uam_vehicle_models::MissionDefaults& defaults) const;
  std::string geometryKey(const TrajectoryRequest& rounded_request) const;
  Window window(const TrajectoryRequest& rounded_request, Context& context) const;
  std::shared_ptr<const PlannedProfile> planned(const TrajectoryRequest& rounded_request, double time_to_arrival_s,
                                                Context& context) const;

  const TrajectoryPlanner& planner_;
  ArrivalAssessorParams params_;

  mutable std::mutex cache_mutex_;  ///< guards the members below
  mutable std::map<std::string, std::shared_ptr<const PlannedProfile>> profiles_;
  mutable std::deque<std::string> profile_order_;  ///< insertion order (oldest first) for the size bound
  mutable std::map<std::string, Window> windows_;
  mutable std::map<std::string, std::shared_ptr<const uam_vehicle_models::BatteryPack>> packs_;
  mutable std::map<std::string, uam_vehicle_models::MissionDefaults> mission_defaults_;
};

}  // namespace uam_trajopt
