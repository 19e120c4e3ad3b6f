// TrajectoryPlanner: result bookkeeping, request validation at the boundary and the NLopt outer
// problem of the fixed-duration mission; plan() itself is src/planner_pipeline.cpp.
#include <uam_trajopt/route_geometry.h>
#include <uam_trajopt/trajectory_planner.h>

#include <uam_vehicle_models/vehicle.h>

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;

const char* toString(PlanStatus status)
{
  switch (status)
  {
    case PlanStatus::Optimal: return "OPTIMAL";
    case PlanStatus::InfeasibleRta: return "INFEASIBLE_RTA";
    case PlanStatus::SolverFailed: return "SOLVER_FAILED";
    case PlanStatus::BadRequest: return "BAD_REQUEST";
    case PlanStatus::UnknownVehicle: return "UNKNOWN_VEHICLE";
    case PlanStatus::TimeLimit: return "TIME_LIMIT";
  }
  return "SOLVER_FAILED";
}

double TrajectoryResult::phaseEnergy(FlightPhase phase) const
{
  double e = 0.0;
  for (const auto& p : phases)
    if (p.phase == phase)
      e += p.energy_J;
  return e;
}

double TrajectoryResult::phaseDuration(FlightPhase phase) const
{
  double d = 0.0;
  for (const auto& p : phases)
    if (p.phase == phase)
      d += p.duration_s;
  return d;
}

namespace
{
std::string validateRoute(const TrajectoryRequest& r, const PlannerOptions& o)
{
  if (r.route_m.empty())
    return "";
  if (r.fixed_duration_mission)
    return "route: a fixed-duration mission has no route (it flies its range along approach_bearing)";
  for (std::size_t k = 0; k < r.route_m.size(); ++k)
    if (!r.route_m[k].allFinite())
      return "route point " + std::to_string(k) + " is not finite";
  double length = 0.0;
  try
  {
    length = RoutePolyline(r.route_m).length_m();
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  if (r.route_m.back().norm() > kRouteEndTolerance_m)
    return "route ends " + std::to_string(r.route_m.back().norm()) +
           " m from the vertiport origin (it ends at the meter fix above it, within " +
           std::to_string(kRouteEndTolerance_m) + " m)";
  if (length > o.max_distance_to_go_m || length < o.min_distance_to_go_m)
    return "route length " + std::to_string(length) + " m outside [min_distance_to_go_m, max_distance_to_go_m] = [" +
           std::to_string(o.min_distance_to_go_m) + ", " + std::to_string(o.max_distance_to_go_m) + "] m";
  if (r.distance_m > 0.0 && std::fabs(r.distance_m - length) > kRouteLengthTolerance_m)
    return "distance_to_go " + std::to_string(r.distance_m) + " m disagrees with the route length " +
           std::to_string(length) + " m (by more than " + std::to_string(kRouteLengthTolerance_m) +
           " m; 0 = the route's length)";
  return "";
}
}  // namespace

std::string validateRequest(const TrajectoryRequest& r, const PlannerOptions& o)
{
  if (r.vehicle_type.empty())
    return "vehicle_type is empty";
  const std::pair<const char*, double> fields[] = {{"distance_to_go", r.distance_m},
                                                   {"initial_altitude", r.initial_altitude_m},
                                                   {"initial_speed", r.initial_speed_mps},
                                                   {"final_altitude", r.final_altitude_m},
                                                   {"time_to_arrival", r.time_to_arrival_s},
                                                   {"cruise_speed", r.cruise_speed_mps},
                                                   {"mission_cruise_altitude", r.mission_cruise_altitude_m},
                                                   {"start_time", r.start_time_s}};
  for (const auto& f : fields)
  {
    if (!std::isfinite(f.second))
      return std::string(f.first) + " is not a finite number";
    if (f.second < 0.0)
      return std::string(f.first) + " is negative (" + std::to_string(f.second) + ")";
  }
  if (!std::isfinite(r.approach_bearing_rad))
    return "approach_bearing is not a finite number";
  if (!(r.time_to_arrival_s > 0.0))
    return "time_to_arrival must be positive";
  if (r.distance_m > o.max_distance_to_go_m)
    return "distance_to_go " + std::to_string(r.distance_m) + " m beyond max_distance_to_go_m " +
           std::to_string(o.max_distance_to_go_m) + " m";
  if (r.distance_m > 0.0 && r.distance_m < o.min_distance_to_go_m)
    return "distance_to_go " + std::to_string(r.distance_m) + " m below min_distance_to_go_m " +
           std::to_string(o.min_distance_to_go_m) + " m";
  if (r.start_time_s + r.time_to_arrival_s > kMaxClockTime_s)
    return "start_time + time_to_arrival (" + std::to_string(r.start_time_s + r.time_to_arrival_s) +
           " s) beyond the largest ROS time " + std::to_string(kMaxClockTime_s) + " s";
  const std::string bad_route = validateRoute(r, o);
  if (!bad_route.empty())
    return bad_route;
  if (!o.conops)
    return "no CONOP registry (PlannerOptions::conops is empty)";
  if (!o.conops->find(r.conop))
    return "conop " + std::to_string(r.conop) + " is not one of the registered CONOPs (" + o.conops->listing() + ")";
  if (r.cruise_mode != static_cast<int>(CruiseMode::ConstantSpeed) &&
      r.cruise_mode != static_cast<int>(CruiseMode::FreeSpeed))
    return "cruise_mode " + std::to_string(r.cruise_mode) + " is not 0 (constant speed) or 1 (free speed)";
  return "";
}

TrajectoryResult TrajectoryPlanner::optimalMissionSpeed(const TrajectoryRequest& request, double& speed_mps) const
{
  TrajectoryRequest r = request;
  r.fixed_duration_mission = true;
  double lo = 1.0, hi = 20.0;
  try
  {
    const um::VehicleConfig cfg = options_.config_dir.empty() ? um::loadVehicleConfig(r.vehicle_type)
                                                              : um::loadVehicleConfig(r.vehicle_type, options_.config_dir);
    if (cfg.isMultirotor())
      hi = std::min(cfg.multirotor().ground_speed_max_mps, cfg.multirotor().vmo_mps);
  }
  catch (const std::exception&)
  {
    return plan(r);  // reports UNKNOWN_VEHICLE
  }
  int iterations = 0;
  const auto start = std::chrono::steady_clock::now();
  auto energy = [&](double v) {
    r.cruise_speed_mps = v;
    const TrajectoryResult res = plan(r);
    iterations += res.iterations;
    return res.status == PlanStatus::Optimal ? res.energy_J : 1e30;
  };
  struct Data
  {
    std::function<double(double)> f;
  } data{energy};
  // NLopt bounded derivative-free 1D search (COBYLA) over the constant cruise ground speed
  nlopt::opt opt(nlopt::LN_COBYLA, 1);
  opt.set_lower_bounds(std::vector<double>{lo});
  opt.set_upper_bounds(std::vector<double>{hi});
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* d) { return static_cast<Data*>(d)->f(x[0]); },
      &data);
  opt.set_xtol_abs(1e-3);
  opt.set_maxeval(60);
  opt.set_initial_step(2.0);
  std::vector<double> x{0.5 * (lo + hi)};
  double best = 0.0;
  try
  {
    opt.optimize(x, best);
  }
  catch (const std::exception&)
  {
  }
  speed_mps = x[0];
  r.cruise_speed_mps = x[0];
  TrajectoryResult res = plan(r);
  res.iterations += iterations;
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace uam_trajopt
