// The fixed-duration multirotor mission (src/arrival/multirotor_mission.cpp), resolved by the
// multirotor arrival model for requests with fixed_duration_mission.
#pragma once

#include <uam_trajopt/arrival_model.h>

#include <memory>

namespace uam_trajopt
{
/// DJI Phantom mission of docs/vehicle_models.md: accelerate, level cruise at a constant ground speed,
/// decelerate, for the request's time_to_arrival; the range is free.
std::unique_ptr<ArrivalProblem> resolveMultirotorMission(const uam_vehicle_models::VehicleConfig& vehicle,
                                                         const TrajectoryRequest& request);
}  // namespace uam_trajopt
