// The fixed-duration multirotor mission (src/arrival/multirotor_mission.cpp), resolved by the
// multirotor arrival model for requests with fixed_duration_mission.
#pragma once

#include <uam_trajopt/arrival_model.h>

#include <memory>

namespace uam_trajopt
{
/// DJI Phantom mission of docs/vehicle_models.md for the request's time_to_arrival, range free: climb from the end
/// altitude (request initial_altitude, else default_cruise_altitude_m) to the cruise altitude (request
/// mission_cruise_altitude_m, else the vehicle's mission_cruise_altitude_m, else the end altitude), level cruise at
/// a constant ground speed, descent to the end altitude.
std::unique_ptr<ArrivalProblem> resolveMultirotorMission(const uam_vehicle_models::VehicleConfig& vehicle,
                                                         const TrajectoryRequest& request);
}  // namespace uam_trajopt
