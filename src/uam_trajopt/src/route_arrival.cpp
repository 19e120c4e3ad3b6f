// Routed arrivals: a request's lateral route from one of the route planners, the request filled with it, and the
// placement of a planned profile on the route (docs/lateral_route.md "Routed arrivals").
#include <uam_trajopt/route_arrival.h>
#include <uam_trajopt/route_mdp.h>

#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/wind_config.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;

const char* toString(RoutePlanner planner)
{
  switch (planner)
  {
    case RoutePlanner::Straight: return "straight";
    case RoutePlanner::Mdp: return "mdp";
    case RoutePlanner::Ocp: return "ocp";
  }
  return "straight";
}

std::string routePlannerNames() { return "straight|mdp|ocp"; }

std::optional<RoutePlanner> routePlannerOf(const std::string& name)
{
  for (RoutePlanner p : { RoutePlanner::Straight, RoutePlanner::Mdp, RoutePlanner::Ocp })
    if (name == toString(p))
      return p;
  return std::nullopt;
}

RoutePlanner routePlannerFromName(const std::string& name)
{
  const std::optional<RoutePlanner> p = routePlannerOf(name);
  if (!p)
    throw std::invalid_argument("route planner '" + name + "' is not one of " + routePlannerNames());
  return *p;
}

namespace
{
struct VehicleDefaults
{
  double distance_m, cruise_altitude_m;
};

VehicleDefaults defaultsOf(const um::VehicleConfig& vehicle)
{
  if (vehicle.isMultirotor())
    return { vehicle.multirotor().default_distance_m, vehicle.multirotor().default_cruise_altitude_m };
  return { vehicle.tiltWing().default_distance_m, vehicle.tiltWing().default_cruise_altitude_m };
}

/// Smallest clearance outside the zones along the polyline, sampled at most every step_m [m].
double polylineClearance_m(const std::vector<Eigen::Vector2d>& points, const NoFlyZones& zones, double step_m = 5.0)
{
  double clearance = std::numeric_limits<double>::infinity();
  if (zones.circles.empty() && zones.polygons.empty())
    return clearance;
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
  {
    const Eigen::Vector2d a = points[k], b = points[k + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
    for (int i = 0; i <= n; ++i)
      clearance = std::min(clearance, noFlyClearanceOfCheckedZones_m(a + (b - a) * (double(i) / n), zones.circles,
                                                                     zones.polygons));
  }
  return clearance;
}

/// The polyline of a planner's samples from the start to the origin (end points exact).
std::vector<Eigen::Vector2d> polylineOf(const std::vector<LateralRoutePoint>& samples, const Eigen::Vector2d& start_m)
{
  std::vector<Eigen::Vector2d> points{ start_m };
  for (const LateralRoutePoint& s : samples)
    points.emplace_back(s.x, s.y);
  points.emplace_back(Eigen::Vector2d::Zero());
  return RoutePolyline(points).points();
}

RouteArrivalResult failure(RouteArrivalResult r, PlanStatus status, const std::string& message)
{
  r.status = status;
  r.message = "route planner " + std::string(toString(r.planner)) + ": " + message;
  r.route_m.clear();
  r.length_m = 0.0;
  return r;
}
}  // namespace

Eigen::Vector2d requestStart_m(const TrajectoryRequest& request, const um::VehicleConfig& vehicle)
{
  const double d = request.distance_m > 0.0 ? request.distance_m : defaultsOf(vehicle).distance_m;
  return d * Eigen::Vector2d(std::cos(request.approach_bearing_rad), std::sin(request.approach_bearing_rad));
}

RouteArrivalResult planArrivalRoute(const std::string& planner, const Eigen::Vector2d& start_m, um::WindFieldPtr wind,
                                    const NoFlyZones& zones, const um::VehicleConfig& vehicle,
                                    TrajectoryRequest& request, const LateralRouteOptions& options)
{
  const auto started = std::chrono::steady_clock::now();
  RouteArrivalResult r;
  const std::optional<RoutePlanner> which = routePlannerOf(planner);
  if (!which)
  {
    r.status = PlanStatus::BadRequest;
    r.message = "route planner '" + planner + "' is not one of " + routePlannerNames();
    return r;
  }
  r.planner = *which;
  if (!start_m.allFinite())
    return failure(r, PlanStatus::BadRequest, "the start point is not finite");
  if (start_m.norm() < 1.0)
    return failure(r, PlanStatus::BadRequest, "the start point is at the vertiport");
  if (!std::isfinite(request.initial_altitude_m) || request.initial_altitude_m < 0.0)
    return failure(r, PlanStatus::BadRequest, "initial_altitude is not a finite non-negative number");
  r.altitude_m = request.initial_altitude_m > 0.0 ? request.initial_altitude_m : defaultsOf(vehicle).cruise_altitude_m;
  LateralRouteOptions o = options;
  o.altitude_m = r.altitude_m;
  try
  {
    if (noFlyClearance_m(start_m, zones.circles, zones.polygons) <= 0.0)
      return failure(r, PlanStatus::BadRequest, "the start point lies in a no-fly zone");
    if (noFlyClearance_m(Eigen::Vector2d::Zero(), zones.circles, zones.polygons) <= 0.0)
      return failure(r, PlanStatus::BadRequest, "the vertiport lies in a no-fly zone");
    if (r.planner == RoutePlanner::Straight)
      r.route_m = { start_m, Eigen::Vector2d::Zero() };
    else
    {
      if (!vehicle.isMultirotor())
        return failure(r, PlanStatus::BadRequest,
                       "vehicle " + vehicle.name + " is not a multirotor (the lateral route model is the multirotor's, "
                       "docs/lateral_route.md); use straight");
      const um::MultirotorModel model(vehicle.multirotor());
      const HorizontalWindField horizontal = wind ? horizontalWindAt(wind, o.altitude_m) : HorizontalWindField();
      if (r.planner == RoutePlanner::Mdp)
      {
        const MdpRoute m = planMdpRoute(model, start_m, Eigen::Vector2d::Zero(), horizontal, zones, {}, o);
        if (!m.reached)
          return failure(r, PlanStatus::SolverFailed, "did not reach the vertiport: " + m.message);
        r.route_m = polylineOf(m.samples, start_m);
      }
      else
      {
        const LateralRouteResult l =
            planLateralRoute(model, start_m, Eigen::Vector2d::Zero(), horizontal, zones.circles, zones.polygons, o);
        if (!l.ok())
          return failure(r, PlanStatus::SolverFailed, std::string(toString(l.status)) + ": " + l.message);
        r.route_m = polylineOf(l.samples, start_m);
      }
    }
  }
  catch (const std::invalid_argument& e)
  {
    return failure(r, PlanStatus::BadRequest, e.what());
  }
  catch (const std::exception& e)
  {
    return failure(r, PlanStatus::SolverFailed, e.what());
  }
  r.length_m = routeLength_m(r.route_m);
  r.min_no_fly_clearance_m = polylineClearance_m(r.route_m, zones);
  r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (r.min_no_fly_clearance_m < 0.0)
  {
    char text[160];
    std::snprintf(text, sizeof text, "the route enters a no-fly zone (clearance %.1f m)%s", r.min_no_fly_clearance_m,
                  r.planner == RoutePlanner::Straight ? "; mdp or ocp plan around the zones" : "");
    return failure(r, r.planner == RoutePlanner::Straight ? PlanStatus::BadRequest : PlanStatus::SolverFailed, text);
  }
  request.wind = std::move(wind);
  const bool on_own_track =
      r.planner == RoutePlanner::Straight && (requestStart_m(request, vehicle) - start_m).norm() <= kRouteEndTolerance_m;
  if (on_own_track)
    request.route_m.clear();
  else
  {
    request.route_m = r.route_m;
    request.distance_m = r.length_m;
  }
  return r;
}

RouteArrivalResult routeRequest(TrajectoryRequest& request, const ArrivalRouteInputs& inputs,
                                const std::string& config_dir)
{
  um::VehicleConfig vehicle;
  try
  {
    vehicle = config_dir.empty() ? um::loadVehicleConfig(request.vehicle_type)
                                 : um::loadVehicleConfig(request.vehicle_type, config_dir);
  }
  catch (const std::exception& e)
  {
    RouteArrivalResult r;
    r.status = PlanStatus::UnknownVehicle;
    r.message = e.what();
    return r;
  }
  if (!std::isfinite(request.distance_m) || request.distance_m < 0.0 || !std::isfinite(request.approach_bearing_rad))
  {
    RouteArrivalResult r;
    r.status = PlanStatus::BadRequest;
    r.message = "route: distance_to_go and approach_bearing must be finite (distance_to_go >= 0)";
    return r;
  }
  const bool straight = inputs.straight_without_route_model && !vehicle.isMultirotor();
  return planArrivalRoute(straight ? std::string("straight") : inputs.planner, requestStart_m(request, vehicle),
                          inputs.wind, inputs.zones, vehicle, request);
}

RoutedPlan planRoutedArrival(const TrajectoryPlanner& planner, TrajectoryRequest& request,
                             const ArrivalRouteInputs& inputs, const TrajectoryResult* warm_start)
{
  RoutedPlan p;
  const std::string bad = validateRequest(request, planner.options());
  if (!bad.empty())
  {
    p.result.status = PlanStatus::BadRequest;
    p.result.message = bad;
    return p;
  }
  p.route = routeRequest(request, inputs, planner.options().config_dir);
  if (!p.route.ok())
  {
    p.result.status = p.route.status;
    p.result.message = p.route.message;
    return p;
  }
  p.result = planner.plan(request, warm_start);
  p.planned = true;
  return p;
}

ArrivalAssessment assessRoutedArrival(const ArrivalAssessor& assessor, AssessmentRequest request,
                                      const ArrivalRouteInputs& inputs, const std::string& config_dir)
{
  const RouteArrivalResult route = routeRequest(request.trajectory, inputs, config_dir);
  if (!route.ok())
  {
    ArrivalAssessment refused;
    refused.status = assessmentStatusOf(route.status);
    refused.message = "route: " + route.message;
    return refused;
  }
  return assessor.assess(request);
}

std::string windFilePath(const std::string& name_or_path, const std::string& config_dir)
{
  namespace fs = std::filesystem;
  if (name_or_path.empty() || fs::exists(name_or_path))
    return name_or_path;
  const fs::path named = fs::path(config_dir.empty() ? um::defaultConfigDir() : config_dir) / "wind" /
                         (name_or_path + ".yaml");
  return fs::exists(named) ? named.string() : name_or_path;  // loading the missing name reports it
}

um::WindFieldPtr requestWind(const std::string& wind_file, double wind_speed_mps, double wind_from_deg,
                             const std::string& config_dir)
{
  if (!std::isfinite(wind_speed_mps) || wind_speed_mps < 0.0)
    throw std::invalid_argument("wind_speed must be a finite number >= 0 [m/s], got " + std::to_string(wind_speed_mps));
  if (!std::isfinite(wind_from_deg))
    throw std::invalid_argument("wind_from_deg is not a finite number");
  if (!wind_file.empty() && wind_speed_mps > 0.0)
    throw std::invalid_argument("wind_file and wind_speed are both set: give one wind");
  try
  {
    if (!wind_file.empty())
      return um::windFromOptions(windFilePath(wind_file, config_dir), "");
    if (wind_speed_mps > 0.0)
    {
      char uniform[80];
      std::snprintf(uniform, sizeof uniform, "%.17g,%.17g", wind_speed_mps, wind_from_deg);
      return um::windFromOptions("", uniform);
    }
  }
  catch (const std::exception& e)
  {
    throw std::invalid_argument(std::string(wind_file.empty() ? "wind_speed: " : "wind_file: ") + e.what());
  }
  return nullptr;
}

NoFlyZones requestNoFlyZones(const std::string& no_fly_file)
{
  if (no_fly_file.empty())
    return NoFlyZones();
  try
  {
    return loadNoFlyZones(no_fly_file);
  }
  catch (const std::exception& e)
  {
    throw std::invalid_argument(std::string("no_fly_file: ") + e.what());
  }
}

TrackPlacement::TrackPlacement(const TrajectoryRequest& request, double distance_m)
  : distance_m_(distance_m), cos_b_(std::cos(request.approach_bearing_rad)), sin_b_(std::sin(request.approach_bearing_rad))
{
  if (!request.route_m.empty())
    route_.emplace(request.route_m);
}

Eigen::Vector2d TrackPlacement::at(double x_m, Eigen::Vector2d* direction) const
{
  if (route_)
    return route_->pointAt(x_m, direction);
  if (direction)
    *direction = Eigen::Vector2d(-cos_b_, -sin_b_);  // flying toward the vertiport
  return Eigen::Vector2d((distance_m_ - x_m) * cos_b_, (distance_m_ - x_m) * sin_b_);
}
}  // namespace uam_trajopt
