/// @file ros_conversions.h
/// @brief uam_msgs <-> TrajectoryPlanner types, and placing the 2D profile in the vertiport ENU
/// frame along the approach bearing. Needs message headers, no master. No function here throws
/// on an out-of-range time: the requests carry the times, validateRequest() judges them.
#pragma once

#include <uam_msgs/AssessArrival.h>
#include <uam_msgs/OptimizeTrajectory.h>
#include <uam_msgs/RtaAssignment.h>
#include <uam_msgs/Trajectory4D.h>
#include <uam_trajopt/arrival_assessment.h>
#include <uam_trajopt/route_arrival.h>
#include <uam_trajopt/trajectory_planner.h>

#include <nav_msgs/Path.h>
#include <ros/time.h>

#include <string>

namespace uam_trajopt
{
/// ROS time of `seconds`, clamped to the representable range [0, kMaxClockTime_s] (NaN -> 0);
/// never throws (ros::Time(double) does outside that range).
ros::Time rosTimeFromSec(double seconds);

/// time + seconds, clamped like rosTimeFromSec (exact ros::Time arithmetic inside the range).
ros::Time addSecondsClamped(const ros::Time& time, double seconds);

/// Service request -> planner request (field by field, same units); start_time_s is
/// req.start_time, or `now` when that is zero.
TrajectoryRequest requestFromService(const uam_msgs::OptimizeTrajectory::Request& req, const ros::Time& now);

/// Planner request for an RTA assignment: start state from a.state, time to arrival
/// (landing_time, or rta when that is zero) - a.state.header.stamp in double seconds, CONOP and
/// pitch variant from the node's parameters.
TrajectoryRequest requestFromRta(const uam_msgs::RtaAssignment& a, int conop, bool fixed_pitch);

/// Trajectory4D of a planned profile, placed by TrackPlacement (route_arrival.h): on request.route_m at arc length x
/// (velocity: ground speed times the route segment's unit direction), or without a route from `result.distance_m`
/// out along request.approach_bearing_rad (ENU, 0 = east, CCW), position (D - x) (cos b, sin b); altitude to z,
/// vertical speed to velocity z. start_time: ROS time of t = 0. rta_revision, scheduler_epoch and planner stay
/// zero / empty (the caller knows them).
uam_msgs::Trajectory4D toTrajectory4D(const TrajectoryResult& result, const TrajectoryRequest& request,
                                      const ros::Time& start_time, const std::string& aircraft_id,
                                      const std::string& frame_id);

/// nav_msgs/Path of a Trajectory4D (rviz).
nav_msgs::Path toPath(const uam_msgs::Trajectory4D& trajectory);

/// The route inputs of a service request (route_planner, wind_file or wind_speed / wind_from_deg, no_fly_file;
/// wind names resolve under config_dir/wind, "" = the default config directory). Never throws: a bad field (unknown
/// planner, NaN, both winds, unreadable file) leaves @p error naming it, else empty.
ArrivalRouteInputs routeInputsFromService(const uam_msgs::OptimizeTrajectory::Request& req, const std::string& config_dir,
                                          std::string& error);

/// route (z = the route's altitude) and route_length of the response.
void fillRouteResponse(const RouteArrivalResult& route, uam_msgs::OptimizeTrajectory::Response& res);

/// Fill the service response from a planner result (p_success and soc_landing_mean NaN: not checked).
void fillResponse(const TrajectoryResult& result, uam_msgs::OptimizeTrajectory::Response& res);

/// Battery fields of an OptimizeTrajectory request (SoC, its std; reserve and probability at the pack defaults)
/// around the planner request @p trajectory.
AssessmentRequest batteryRequestFromService(const uam_msgs::OptimizeTrajectory::Request& req,
                                            const TrajectoryRequest& trajectory);

/// p_success and soc_landing_mean of a battery check (NaN when unchecked).
void fillBatteryResponse(const BatteryCheck& check, uam_msgs::OptimizeTrajectory::Response& res);

/// AssessArrival request -> assessment request (field by field, same units); start_time_s is
/// req.start_time, or `now` when that is zero. Never throws (assess() validates).
AssessmentRequest requestFromService(const uam_msgs::AssessArrival::Request& req, const ros::Time& now);

/// Fill the AssessArrival response; latest_arrival = start_time + latest_battery_arrival (zero when none,
/// clamped to the ROS time range, never throws).
void fillResponse(const ArrivalAssessment& assessment, const ros::Time& start_time,
                  uam_msgs::AssessArrival::Response& res);

}  // namespace uam_trajopt
