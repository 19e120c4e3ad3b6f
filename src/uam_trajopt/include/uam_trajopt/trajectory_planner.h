/// @file trajectory_planner.h
/// @brief Energy-optimal arrival with an RTA (docs/conops.md): request/result types and the planner
/// that builds the multiphase OCP of a vehicle and CONOP, solves it and post-processes it. The vehicle
/// types (arrival_model.h) and the CONOPs (conop.h) are registries in PlannerOptions.
/// ROS-free; the node and the CLI are thin wrappers around TrajectoryPlanner::plan().
#pragma once

#include <uam_vehicle_models/wind.h>
#include <uam_trajopt/conop.h>
#include <uam_trajopt/flight_types.h>
#include <uam_trajopt/ocp.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace uam_trajopt
{
/// Result status; values equal uam_msgs/OptimizeTrajectory response constants.
enum class PlanStatus : std::uint8_t
{
  Optimal = 0,
  InfeasibleRta = 1,
  SolverFailed = 2,
  BadRequest = 3,
  UnknownVehicle = 4,
  TimeLimit = 5
};
const char* toString(PlanStatus status);

/// Tilt-wing cruise modes (OptimizeTrajectory CRUISE_*).
enum class CruiseMode : int
{
  ConstantSpeed = 0,
  FreeSpeed = 1
};

/// One request (OptimizeTrajectory request fields; 0 means "vehicle default" where noted).
struct TrajectoryRequest
{
  std::string vehicle_type = "ehang184";
  int conop = 0;  ///< CONOP number (PlannerOptions::conops); multirotor arrivals only
  double distance_m = 0.0;          ///< along-track distance to the vertiport [m]; 0 = default
  double initial_altitude_m = 0.0;  ///< [m]; 0 = default cruise altitude
  double initial_speed_mps = 0.0;   ///< start ground speed [m/s]; 0 = nominal cruise speed
  double final_altitude_m = 0.0;    ///< meter-fix altitude [m]; 0 = default
  double time_to_arrival_s = 0.0;   ///< RTA minus start time [s]; for phantom4 the mission duration
  bool fixed_pitch = false;         ///< multirotor fixed-pitch (+-pitch_max_fixed_deg) variant
  int cruise_mode = 0;              ///< tilt-wing / phantom4: CruiseMode
  double cruise_speed_mps = 0.0;    ///< constant cruise speed [m/s]; 0 = nominal
  /// Multirotor validation mission of docs/vehicle_models.md instead of an arrival: time_to_arrival is the
  /// fixed mission duration, altitude initial_altitude -> same, 0.1 m/s at both ends, range
  /// free, climb, level cruise at cruise_speed at mission_cruise_altitude_m, descent.
  bool fixed_duration_mission = false;
  /// Cruise altitude of the fixed-duration mission [m]; 0 = the vehicle's mission_cruise_altitude_m (without
  /// it: level at initial_altitude); equal to the mission's end altitude: level. No OptimizeTrajectory field.
  double mission_cruise_altitude_m = 0.0;
  /// Direction from the vertiport to the start point [rad, ENU counter-clockwise from east] (placement, and the
  /// track the wind is resolved on; must be finite).
  double approach_bearing_rad = 0.0;
  /// Forecast wind (ENU, docs/wind.md); null = calm air. Multirotor and tilt-wing arrivals fly its tailwind component
  /// along the track (docs/conops.md "Wind"); the Phantom mission refuses a wind.
  std::shared_ptr<const uam_vehicle_models::WindField> wind;
  /// Lateral route (ENU [m], vertiport frame) from the start to the meter fix above the vertiport origin; empty =
  /// the straight line from distance_m out along approach_bearing_rad. With a route, distance_m is its length (0, or
  /// within 1 m of it), the wind is resolved along its segments (docs/conops.md "Routed arrivals") and the profile
  /// is placed on it (TrackPlacement, route_arrival.h). Planned by planArrivalRoute() (route_arrival.h).
  std::vector<Eigen::Vector2d> route_m;
  /// Start time on the caller's clock (ROS time) [s]: start_time_s + time_to_arrival_s must lie
  /// within [0, kMaxClockTime_s].
  double start_time_s = 0.0;
};

/// Largest disagreement accepted between a request's distance_to_go and its route's length [m].
constexpr double kRouteLengthTolerance_m = 1.0;
/// A route ends at the meter fix above the vertiport origin, within this distance [m].
constexpr double kRouteEndTolerance_m = 1.0;

/// Largest representable clock time (ros::Time holds unsigned 32-bit seconds) [s].
constexpr double kMaxClockTime_s = 4294967295.0;

/// SolverOptions with the exact-Hessian mode (the faster one on the EHang set, README.md).
inline SolverOptions exactHessian()
{
  SolverOptions o;
  o.hessian = HessianMode::Exact;
  return o;
}

class ArrivalModelRegistry;
/// A registry holding the built-in arrival models (multirotor, tiltwing; arrival_model.h), shared, immutable.
std::shared_ptr<const ArrivalModelRegistry> builtinArrivalModels();

struct PlannerOptions
{
  /// CONOPs by number (conop.h): requests naming another CONOP are BAD_REQUEST.
  std::shared_ptr<const ConopRegistry> conops = builtinConops();
  /// Arrival models by vehicle type (arrival_model.h): a vehicle of another type is UNKNOWN_VEHICLE.
  std::shared_ptr<const ArrivalModelRegistry> arrival_models = builtinArrivalModels();
  std::string config_dir;  ///< directory with vehicles/; empty = uam_vehicle_models::defaultConfigDir()
  /// Mesh: each phase gets about duration / (target_interval_s / mesh_factor) Hermite-Simpson
  /// intervals, clamped to [min_intervals, max_intervals] * mesh_factor.
  double target_interval_s = 15.0;
  int min_intervals = 6;
  int max_intervals = 150;
  double mesh_factor = 1.0;
  /// Mesh continuation for cold multirotor solves: first solve on a mesh this many times
  /// coarser and start the real solve from it (1 = off).
  double coarse_mesh_factor = 1.0;
  SolverOptions solver = exactHessian();  ///< Ipopt settings (Hessian mode, tolerances, CPU limit)
  double max_time_to_arrival_s = 7200.0; ///< latest accepted RTA (endurance bound) [s]
  /// Longest accepted distance_to_go [m]: 1000 km, beyond what any configured vehicle flies within
  /// max_time_to_arrival_s (Vahana at its VMO of 80 m/s for 2 h: 576 km); longer is BAD_REQUEST.
  double max_distance_to_go_m = 1.0e6;
  /// Shortest accepted non-zero distance_to_go [m] for every vehicle; multirotors further need the
  /// distance to stop from the initial speed at the pitch bound (BAD_REQUEST below either).
  double min_distance_to_go_m = 100.0;
  double tod_glide_angle_deg = 3.0;      ///< CONOP 2/5 TOD path angle [deg]
  /// CONOP 4 deceleration to hover lasts transition_time_factor * V / (g tan(pitch_max)) [s].
  double transition_time_factor = 2.0;
  /// Fixed-pitch nominal speed = min(cruise speed, margin * max level speed at the pitch bound).
  double fixed_pitch_speed_margin = 0.99;
  double sample_step_s = 1.0;            ///< output sample step [s]
  /// Compute the earliest feasible arrival for every request (true) or only when the RTA
  /// solve fails (false).
  bool always_compute_earliest = false;
  /// Mesh refinement: while the re-integration check (RK4 from the optimal controls) misses the fix
  /// by more than reintegration_altitude_tolerance_m in altitude or reintegration_distance_tolerance
  /// times the distance along track, re-solve on refineMesh() (intervals with a local error of at
  /// least refine_split_fraction of the largest are halved), at most max_mesh_refinements times.
  double reintegration_altitude_tolerance_m = 2.0;
  double reintegration_distance_tolerance = 0.01;
  int max_mesh_refinements = 4;
  double refine_split_fraction = 0.1;
};

struct TrajectoryResult
{
  PlanStatus status = PlanStatus::SolverFailed;
  std::string message;
  double energy_J = 0.0;
  double solve_time_s = 0.0;  ///< wall clock of plan() [s]
  /// Wall clock of the RTA solve alone [s] (mesh refinements included): plan() minus the
  /// sub-problems it solved first (minimum-energy vertical descent, earliest arrival), which a
  /// long-lived planner caches.
  double rta_solve_time_s = 0.0;
  int mesh_refinements = 0;    ///< re-solves on a refined mesh (PlannerOptions::max_mesh_refinements)
  int iterations = 0;          ///< Ipopt iterations summed over all solves of this call
  double earliest_feasible_arrival_s = std::numeric_limits<double>::quiet_NaN();
  double latest_feasible_arrival_s = std::numeric_limits<double>::quiet_NaN();
  double tod_x_m = 0.0, tod_time_s = 0.0;  ///< top of descent
  std::vector<PhaseSummary> phases;         ///< in flight order (a kind may repeat)
  double max_defect = 0.0;
  /// Largest excursion of the collocation interpolant beyond a state, control or algebraic bound between
  /// collocation points, as a fraction of that variable's bound range (upper - lower, or its scale when one
  /// side is open) [-]. The fixed-step samples of `profile` are clamped to the bounds, so every sample
  /// satisfies them; this says how far the interpolant itself strayed.
  double max_interpolant_bound_excursion = 0.0;
  double reintegration_error_distance_m = 0.0;  ///< |x_RK4(tf) - x_fix|
  double reintegration_error_altitude_m = 0.0;  ///< |h_RK4(tf) - h_fix|
  double reintegrated_energy_J = 0.0;
  double distance_m = 0.0, initial_altitude_m = 0.0, final_altitude_m = 0.0;  ///< resolved request
  double cruise_speed_mps = 0.0;  ///< resolved nominal / constant cruise speed
  std::vector<ProfilePoint> profile;  ///< fixed-step samples plus collocation points, increasing t
  /// Raw solution and problem (warm start of the next solve of the same vehicle and CONOP).
  std::shared_ptr<const OcpSolution> solution;
  std::string warm_start_key;  ///< vehicle/conop/variant the solution belongs to

  /// Energy of all phases of one kind [J].
  double phaseEnergy(FlightPhase phase) const;
  double phaseDuration(FlightPhase phase) const;
};

/// Builds and solves the arrival OCPs. Thread-safe: plan() may run concurrently.
class TrajectoryPlanner
{
public:
  explicit TrajectoryPlanner(PlannerOptions options = PlannerOptions());
  ~TrajectoryPlanner();
  const PlannerOptions& options() const { return options_; }

  /// Solve one request. warm_start: a previous result of the same vehicle/CONOP (ignored otherwise).
  TrajectoryResult plan(const TrajectoryRequest& request, const TrajectoryResult* warm_start = nullptr) const;

  /// docs/vehicle_models.md / NLopt outer problem: the constant cruise speed minimizing the energy of the
  /// fixed-duration mission (request.fixed_duration_mission is implied). Returns the result at
  /// that speed; speed_mps receives it.
  TrajectoryResult optimalMissionSpeed(const TrajectoryRequest& request, double& speed_mps) const;

  struct Impl;

private:
  PlannerOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// Nonsense check of a request at the boundary (shared by the node, the service and the CLI):
/// NaN/Inf in any float field, negative distance/altitude/speed/time, distance_to_go outside
/// [options.min_distance_to_go_m, options.max_distance_to_go_m] (0 = vehicle default), a CONOP
/// not in options.conops (the message lists the registered ones), unknown cruise mode, start_time_s + time_to_arrival_s outside [0, kMaxClockTime_s];
/// a route with a non-finite point, fewer than two distinct points, a last point more than kRouteEndTolerance_m from
/// the vertiport origin, a length outside the distance_to_go limits, a distance_to_go differing from its length by
/// more than kRouteLengthTolerance_m, or on a fixed-duration mission.
/// Empty when fine, else a message naming the field (and the limit).
std::string validateRequest(const TrajectoryRequest& request, const PlannerOptions& options = PlannerOptions());

}  // namespace uam_trajopt
