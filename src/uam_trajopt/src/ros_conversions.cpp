// uam_msgs conversions of the planner's requests and results (4D placement along the approach bearing).
#include <uam_trajopt/ros_conversions.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace uam_trajopt
{
ros::Time rosTimeFromSec(double seconds)
{
  if (!(seconds > 0.0))
    return ros::Time(0, 0);
  if (seconds >= kMaxClockTime_s)
    return ros::Time(static_cast<uint32_t>(kMaxClockTime_s), 0);
  return ros::Time(seconds);
}

ros::Time addSecondsClamped(const ros::Time& time, double seconds)
{
  const double sum = time.toSec() + seconds;
  if (!(sum > 0.0) || sum >= kMaxClockTime_s || !(std::fabs(seconds) < 2.0e9))
    return rosTimeFromSec(sum);
  return time + ros::Duration(seconds);  // exact in nanoseconds where it can be
}

namespace
{
/// The trajectory fields OptimizeTrajectory and AssessArrival requests share (same names and units).
template <class ServiceRequest>
TrajectoryRequest trajectoryFieldsOf(const ServiceRequest& req, const ros::Time& now)
{
  TrajectoryRequest r;
  r.start_time_s = req.start_time.isZero() ? now.toSec() : req.start_time.toSec();
  r.vehicle_type = req.vehicle_type;
  r.conop = req.conop;
  r.distance_m = req.distance_to_go;
  r.initial_altitude_m = req.initial_altitude;
  r.initial_speed_mps = req.initial_speed;
  r.final_altitude_m = req.final_altitude;
  r.time_to_arrival_s = req.time_to_arrival;
  r.fixed_pitch = req.fixed_pitch;
  r.cruise_mode = req.cruise_mode;
  r.cruise_speed_mps = req.cruise_speed;
  return r;
}
}  // namespace

TrajectoryRequest requestFromService(const uam_msgs::OptimizeTrajectory::Request& req, const ros::Time& now)
{
  TrajectoryRequest r = trajectoryFieldsOf(req, now);
  r.approach_bearing_rad = req.approach_bearing;
  return r;
}

TrajectoryRequest requestFromRta(const uam_msgs::RtaAssignment& a, int conop, bool fixed_pitch)
{
  TrajectoryRequest r;
  r.vehicle_type = a.vehicle_type.empty() ? a.state.vehicle_type : a.vehicle_type;
  r.conop = conop;
  r.distance_m = a.state.distance_to_go;
  r.initial_altitude_m = a.state.altitude;
  r.initial_speed_mps = a.state.ground_speed;
  // The trajectory ends at the final fix above the pad: that is the scheduler's landing time
  // (RTA at MF1 plus the vertical descent); older schedulers leave it zero.
  const ros::Time arrival = a.landing_time.isZero() ? a.rta : a.landing_time;
  // in integer nanoseconds: a ros::Duration of the difference may overflow (and throw)
  const std::int64_t arrival_ns = static_cast<std::int64_t>(arrival.toNSec());
  const std::int64_t start_ns = static_cast<std::int64_t>(a.state.header.stamp.toNSec());
  r.time_to_arrival_s = static_cast<double>(arrival_ns - start_ns) * 1e-9;
  r.start_time_s = a.state.header.stamp.toSec();
  r.approach_bearing_rad = a.state.approach_bearing;
  r.fixed_pitch = fixed_pitch;
  return r;
}

uam_msgs::Trajectory4D toTrajectory4D(const TrajectoryResult& result, const TrajectoryRequest& request,
                                      const ros::Time& start_time, const std::string& aircraft_id,
                                      const std::string& frame_id)
{
  const double approach_bearing_rad = request.approach_bearing_rad;
  uam_msgs::Trajectory4D t;
  t.header.stamp = start_time;
  t.header.frame_id = frame_id;
  t.aircraft_id = aircraft_id;
  t.vehicle_type = request.vehicle_type;
  t.conop = static_cast<uint8_t>(request.conop);
  t.rta = addSecondsClamped(start_time, request.time_to_arrival_s);
  t.approach_bearing = approach_bearing_rad;
  t.energy = result.energy_J;
  t.tod_along_track = result.tod_x_m;
  t.tod_time = ros::Duration(result.tod_time_s);
  const TrackPlacement track(request, result.distance_m);
  t.points.reserve(result.profile.size());
  for (const ProfilePoint& p : result.profile)
  {
    uam_msgs::Trajectory4DPoint q;
    q.time_from_start = ros::Duration(p.t);
    Eigen::Vector2d direction;
    const Eigen::Vector2d position = track.at(p.x, &direction);
    q.position.x = position.x();
    q.position.y = position.y();
    q.position.z = p.h;
    q.velocity.x = p.vx * direction.x();
    q.velocity.y = p.vx * direction.y();
    q.velocity.z = p.vh;
    q.along_track = p.x;
    q.altitude = p.h;
    q.ground_speed = p.vx;
    q.vertical_speed = p.vh;
    q.pitch = p.pitch;
    q.thrust = p.thrust;
    q.power = p.power;
    q.energy = p.energy;
    q.phase = static_cast<uint8_t>(p.phase);
    t.points.push_back(q);
  }
  return t;
}

nav_msgs::Path toPath(const uam_msgs::Trajectory4D& trajectory)
{
  nav_msgs::Path path;
  path.header = trajectory.header;
  for (const auto& p : trajectory.points)
  {
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = trajectory.header.frame_id;
    pose.header.stamp = addSecondsClamped(trajectory.header.stamp, p.time_from_start.toSec());
    pose.pose.position = p.position;
    pose.pose.orientation.w = 1.0;
    path.poses.push_back(pose);
  }
  return path;
}

void fillResponse(const TrajectoryResult& r, uam_msgs::OptimizeTrajectory::Response& res)
{
  res.status = static_cast<uint8_t>(r.status);
  res.message = r.message;
  res.energy = r.energy_J;
  res.solve_time = r.solve_time_s;
  res.iterations = r.iterations;
  res.earliest_feasible_arrival = std::isfinite(r.earliest_feasible_arrival_s) ? r.earliest_feasible_arrival_s : 0.0;
  res.latest_feasible_arrival = std::isfinite(r.latest_feasible_arrival_s) ? r.latest_feasible_arrival_s : 0.0;
  res.tod_along_track = r.tod_x_m;
  res.tod_time = r.tod_time_s;
  res.phase_names.clear();
  res.phase_energy.clear();
  res.phase_duration.clear();
  for (const auto& p : r.phases)
  {
    res.phase_names.push_back(phaseName(p.phase));
    res.phase_energy.push_back(p.energy_J);
    res.phase_duration.push_back(p.duration_s);
  }
  res.max_defect = r.max_defect;
  res.reintegration_error_distance = r.reintegration_error_distance_m;
  res.reintegration_error_altitude = r.reintegration_error_altitude_m;
  res.p_success = std::numeric_limits<double>::quiet_NaN();
  res.soc_landing_mean = std::numeric_limits<double>::quiet_NaN();
}

ArrivalRouteInputs routeInputsFromService(const uam_msgs::OptimizeTrajectory::Request& req, const std::string& config_dir,
                                          std::string& error)
{
  ArrivalRouteInputs inputs;
  error.clear();
  using Req = uam_msgs::OptimizeTrajectory::Request;
  switch (req.route_planner)
  {
    case Req::ROUTE_STRAIGHT: inputs.planner = toString(RoutePlanner::Straight); break;
    case Req::ROUTE_MDP: inputs.planner = toString(RoutePlanner::Mdp); break;
    case Req::ROUTE_OCP: inputs.planner = toString(RoutePlanner::Ocp); break;
    default:
      error = "route_planner " + std::to_string(static_cast<int>(req.route_planner)) +
              " is not ROUTE_STRAIGHT (0), ROUTE_MDP (1) or ROUTE_OCP (2)";
      return inputs;
  }
  try
  {
    inputs.wind = requestWind(req.wind_file, req.wind_speed, req.wind_from_deg, config_dir);
    inputs.zones = requestNoFlyZones(req.no_fly_file);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  return inputs;
}

void fillRouteResponse(const RouteArrivalResult& route, uam_msgs::OptimizeTrajectory::Response& res)
{
  res.route.clear();
  for (const Eigen::Vector2d& p : route.route_m)
  {
    geometry_msgs::Point q;
    q.x = p.x();
    q.y = p.y();
    q.z = route.altitude_m;
    res.route.push_back(q);
  }
  res.route_length = route.length_m;
}

AssessmentRequest batteryRequestFromService(const uam_msgs::OptimizeTrajectory::Request& req,
                                            const TrajectoryRequest& trajectory)
{
  AssessmentRequest a;
  a.trajectory = trajectory;
  a.state_of_charge = req.state_of_charge;
  a.state_of_charge_std = req.state_of_charge_std;
  return a;
}

void fillBatteryResponse(const BatteryCheck& check, uam_msgs::OptimizeTrajectory::Response& res)
{
  res.p_success = check.checked ? check.p_success : std::numeric_limits<double>::quiet_NaN();
  res.soc_landing_mean = check.checked ? check.soc_landing_mean : std::numeric_limits<double>::quiet_NaN();
}

AssessmentRequest requestFromService(const uam_msgs::AssessArrival::Request& req, const ros::Time& now)
{
  AssessmentRequest a;
  a.trajectory = trajectoryFieldsOf(req, now);
  a.trajectory.approach_bearing_rad = req.approach_bearing;
  a.state_of_charge = req.state_of_charge;
  a.state_of_charge_std = req.state_of_charge_std;
  a.initial_cell.mean.assign(req.cell_state.begin(), req.cell_state.end());
  a.initial_cell.covariance.assign(req.cell_state_covariance.begin(), req.cell_state_covariance.end());
  a.reserve_soc = req.reserve_soc;
  a.required_probability = req.required_probability;
  a.seed = req.seed;
  return a;
}

void fillResponse(const ArrivalAssessment& a, const ros::Time& start_time, uam_msgs::AssessArrival::Response& res)
{
  res.status = static_cast<uint8_t>(a.status);
  res.message = a.message;
  res.time_to_arrival_grid = a.time_to_arrival_grid_s;
  res.energy_grid = a.energy_grid_J;
  res.p_success_grid = a.p_success_grid;
  res.earliest_feasible_arrival = a.earliest_feasible_arrival_s;
  res.latest_feasible_arrival = a.latest_feasible_arrival_s;
  res.latest_battery_arrival = a.latest_battery_arrival_s;
  res.latest_arrival = std::isfinite(a.latest_battery_arrival_s)
                           ? addSecondsClamped(start_time, a.latest_battery_arrival_s)
                           : ros::Time(0, 0);
  res.p_success = a.p_success;
  res.go = a.go;
  res.margin = a.margin_s;
  res.soc_landing_mean = a.soc_landing_mean;
  res.soc_landing_p05 = a.soc_landing_p05;
  res.reserve_soc = a.reserve_soc;
  res.required_probability = a.required_probability;
  res.solve_time = a.solve_time_s;
  res.cached_profiles = a.cached_profiles;
}

}  // namespace uam_trajopt
