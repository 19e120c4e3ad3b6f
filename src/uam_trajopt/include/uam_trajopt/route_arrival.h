/// @file route_arrival.h
/// @brief Routed arrivals (docs/lateral_route.md "Routed arrivals"): the lateral route of an arrival request planned
/// by one of the route planners (straight line, MDP, lateral OCP) in the request's wind and around no-fly zones, the
/// request filled with it (TrajectoryRequest::route_m, distance_m, wind), and the placement of the planned 2D
/// profile on the route. ROS-free; the node, the service and uam_trajopt_cli call these.
#pragma once

#include <uam_trajopt/arrival_assessment.h>
#include <uam_trajopt/lateral_ocp.h>
#include <uam_trajopt/route_geometry.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/vehicle.h>
#include <uam_vehicle_models/wind.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace uam_trajopt
{
/// Lateral route planners; values equal uam_msgs/OptimizeTrajectory ROUTE_* constants.
enum class RoutePlanner : std::uint8_t
{
  Straight = 0,  ///< the direct line from the start to the vertiport
  Mdp = 1,       ///< decision-step planner in wind (route_mdp.h)
  Ocp = 2        ///< minimum-energy lateral route OCP (lateral_ocp.h)
};

/// "straight", "mdp" or "ocp".
const char* toString(RoutePlanner planner);
/// The valid planner names, "straight|mdp|ocp".
std::string routePlannerNames();
/// The planner of a name; empty for an unknown one.
std::optional<RoutePlanner> routePlannerOf(const std::string& name);
/// The planner of a name. @throws std::invalid_argument "route planner 'NAME' is not one of straight|mdp|ocp".
RoutePlanner routePlannerFromName(const std::string& name);

/// Outcome of planArrivalRoute().
struct RouteArrivalResult
{
  /// Optimal when planned; BadRequest (unknown planner, start or end in a no-fly zone, a straight line through a
  /// zone, a planner that needs a multirotor), SolverFailed (the planner did not reach the vertiport, or its route
  /// enters a zone), UnknownVehicle (routeRequest() only).
  PlanStatus status = PlanStatus::Optimal;
  std::string message;
  RoutePlanner planner = RoutePlanner::Straight;
  /// The route flown, ENU [m] from the start to the vertiport origin (the straight planner: the two end points).
  std::vector<Eigen::Vector2d> route_m;
  double length_m = 0.0;    ///< its length [m]
  double altitude_m = 0.0;  ///< the altitude it was planned at (the request's initial altitude) [m]
  /// Smallest distance outside a no-fly zone along the route, sampled every 5 m [m]; +inf without zones.
  double min_no_fly_clearance_m = std::numeric_limits<double>::infinity();
  double planning_time_s = 0.0;  ///< wall clock of the planning [s]
  bool ok() const { return status == PlanStatus::Optimal; }
};

/// The start point of a request: distance_m (0: the vehicle's default_distance_m) out from the vertiport along
/// approach_bearing_rad, ENU [m].
Eigen::Vector2d requestStart_m(const TrajectoryRequest& request, const uam_vehicle_models::VehicleConfig& vehicle);

/// Plans the lateral route of @p request with the planner named @p planner (straight|mdp|ocp) from @p start_m to the
/// meter fix above the vertiport origin at the request's initial altitude (0: the vehicle's default cruise
/// altitude), in @p wind (null: calm) and outside @p zones, and fills the request: request.wind = @p wind; mdp and
/// ocp set request.route_m to the planned polyline (first point the start, last the origin) and request.distance_m
/// to its length; straight from a start on the request's own straight track (within kRouteEndTolerance_m) leaves
/// route_m empty (that track is the route), from any other start sets the two-point route. A failure (status not
/// Optimal, with a message) leaves the request unchanged; nothing throws for bad input.
/// @param options the lateral planners' options (their altitude_m is replaced by the request's altitude)
RouteArrivalResult planArrivalRoute(const std::string& planner, const Eigen::Vector2d& start_m,
                                    uam_vehicle_models::WindFieldPtr wind, const NoFlyZones& zones,
                                    const uam_vehicle_models::VehicleConfig& vehicle, TrajectoryRequest& request,
                                    const LateralRouteOptions& options = LateralRouteOptions());

/// What a request's route is planned with (read once from a node's parameters or a command line, per call from the
/// service's fields).
struct ArrivalRouteInputs
{
  std::string planner = "straight";        ///< straight|mdp|ocp
  uam_vehicle_models::WindFieldPtr wind;   ///< null: calm
  NoFlyZones zones;                        ///< empty: none
  /// A vehicle without a lateral route model (not a multirotor, docs/lateral_route.md) flies the straight route
  /// when @c planner is mdp or ocp, instead of the request being refused (BAD_REQUEST): a fleet-wide planner
  /// setting (the nodes' ~route_planner, a scenario's route_planner) applies to the multirotors only.
  bool straight_without_route_model = false;
};

/// planArrivalRoute() of @p inputs from requestStart_m(), with the vehicle request.vehicle_type of @p config_dir
/// ("" = the default config directory); status UnknownVehicle when it does not load. Nothing throws for bad input.
RouteArrivalResult routeRequest(TrajectoryRequest& request, const ArrivalRouteInputs& inputs,
                                const std::string& config_dir = "");

/// A routed plan: the route stage's answer and the planner's.
struct RoutedPlan
{
  RouteArrivalResult route;  ///< the route flown (empty when the request was refused before it)
  TrajectoryResult result;   ///< the planner's result, or the refusal (status and message) of an earlier stage
  bool planned = false;      ///< TrajectoryPlanner::plan() ran (the request and its route were fine)
};

/// validateRequest(), routeRequest() and TrajectoryPlanner::plan() in turn on @p request (filled with the route);
/// the first stage that fails answers with its status and message.
RoutedPlan planRoutedArrival(const TrajectoryPlanner& planner, TrajectoryRequest& request,
                             const ArrivalRouteInputs& inputs, const TrajectoryResult* warm_start = nullptr);

/// ArrivalAssessor::assess() of @p request with its trajectory routed first (routeRequest() with @p inputs): the
/// energy grid, the earliest arrival and the battery's latest arrival are those of the route's length in the forecast
/// wind. A route that cannot be planned answers with its reason (BadRequest, UnknownVehicle or SolverFailed) and
/// the message "route: ...". Nothing throws for bad input.
ArrivalAssessment assessRoutedArrival(const ArrivalAssessor& assessor, AssessmentRequest request,
                                      const ArrivalRouteInputs& inputs, const std::string& config_dir = "");

/// A wind file argument: @p name_or_path if it names an existing file, else <config_dir>/wind/NAME.yaml
/// (config_dir "" = the default config directory); "" stays "".
std::string windFilePath(const std::string& name_or_path, const std::string& config_dir = "");

/// The wind of a request's fields: the file @p wind_file (windFilePath()), or a uniform meteorological wind of
/// @p wind_speed_mps [m/s] blowing from @p wind_from_deg [deg clockwise from north] when the speed is > 0, or null
/// (calm) when neither is given.
/// @throws std::invalid_argument naming the field: both given, a non-finite or negative speed, a non-finite
/// direction, a speed above 60 m/s, an unreadable or malformed file.
uam_vehicle_models::WindFieldPtr requestWind(const std::string& wind_file, double wind_speed_mps, double wind_from_deg,
                                             const std::string& config_dir = "");

/// The no-fly zones of an airspace file ("" = none): loadNoFlyZones(). @throws std::invalid_argument naming the
/// file.
NoFlyZones requestNoFlyZones(const std::string& no_fly_file);

/// Places the along-track distance of a planned profile in the vertiport's ENU frame: on request.route_m at arc
/// length x, or, without a route, at (D - x)(cos b, sin b) with D = the planned distance and b the approach bearing.
class TrackPlacement
{
public:
  /// @param distance_m the planned distance to go (TrajectoryResult::distance_m) [m]
  /// @throws std::invalid_argument for a route RoutePolyline refuses (validateRequest() refuses it too).
  TrackPlacement(const TrajectoryRequest& request, double distance_m);
  /// Horizontal position [m] at along-track distance @p x_m [m]; @p direction receives the unit direction of travel.
  Eigen::Vector2d at(double x_m, Eigen::Vector2d* direction = nullptr) const;

private:
  std::optional<RoutePolyline> route_;
  double distance_m_ = 0.0, cos_b_ = 1.0, sin_b_ = 0.0;
};
}  // namespace uam_trajopt
