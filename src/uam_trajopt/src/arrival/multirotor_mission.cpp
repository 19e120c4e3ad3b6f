// Fixed-duration multirotor mission (docs/vehicle_models.md): a mission, not an arrival: no RTA, so no
// feasibility window, warm start or mesh refinement; the planner solves it once.
#include "multirotor_mission.h"

#include <uam_trajopt/multirotor_ocp.h>

#include <algorithm>
#include <limits>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;
namespace
{
/// Speed at both ends of the mission [m/s].
constexpr double kMissionEndSpeed_mps = 0.1;

class MultirotorMissionProblem : public ArrivalProblem
{
public:
  MultirotorMissionProblem(const um::VehicleConfig& cfg, const TrajectoryRequest& r)
    : params_(cfg.multirotor()), model_(std::make_shared<um::MultirotorModel>(params_))
  {
    mission_.end_altitude_m = r.initial_altitude_m > 0 ? r.initial_altitude_m : params_.default_cruise_altitude_m;
    mission_.cruise_altitude_m = r.mission_cruise_altitude_m > 0 ? r.mission_cruise_altitude_m
                                                                 : cfg.mission_cruise_altitude_m.value_or(0.0);
    if (!(mission_.cruise_altitude_m > 0))  // no mission cruise altitude configured: level
      mission_.cruise_altitude_m = mission_.end_altitude_m;
    mission_.end_speed_mps = kMissionEndSpeed_mps;
    mission_.cruise_speed_mps = r.cruise_speed_mps > 0 ? r.cruise_speed_mps : params_.cruise_speed_mps;
  }

  void describe(TrajectoryResult& res) const override
  {
    res.initial_altitude_m = res.final_altitude_m = mission_.end_altitude_m;
    res.cruise_speed_mps = mission_.cruise_speed_mps;
  }
  std::string badRequest() const override
  {
    const double vmax = std::min(params_.ground_speed_max_mps, params_.vmo_mps);
    const double speed = mission_.cruise_speed_mps;
    if (speed <= kMissionEndSpeed_mps || speed > vmax)
      return "cruise_speed " + std::to_string(speed) + " m/s outside (0.1, " + std::to_string(vmax) + "]";
    if (mission_.end_altitude_m > params_.altitude_max_m)
      return "initial_altitude above the vehicle's altitude bound";
    if (mission_.cruise_altitude_m < mission_.end_altitude_m || mission_.cruise_altitude_m > params_.altitude_max_m)
      return "mission_cruise_altitude " + std::to_string(mission_.cruise_altitude_m) + " m outside [initial_altitude " +
             std::to_string(mission_.end_altitude_m) + ", " + std::to_string(params_.altitude_max_m) + "] m";
    return "";
  }
  std::string cacheKey() const override { return ""; }
  bool hasArrivalTime() const override { return false; }
  double arrivalLowerBound_s() const override { return 0.0; }
  FlightOcp build(OcpObjective, double duration_s, const MeshSizes& mesh) const override
  {
    ConstantSpeedMission mission = mission_;
    mission.duration_s = duration_s;
    return buildConstantSpeedMission(model_, mission, mesh);
  }
  double fixAlongTrack_m() const override { return std::numeric_limits<double>::quiet_NaN(); }
  double fixAltitude_m() const override { return mission_.end_altitude_m; }

private:
  um::MultirotorParams params_;
  std::shared_ptr<const um::MultirotorModel> model_;
  ConstantSpeedMission mission_;
};
}  // namespace

std::unique_ptr<ArrivalProblem> resolveMultirotorMission(const um::VehicleConfig& vehicle,
                                                         const TrajectoryRequest& request)
{
  return std::make_unique<MultirotorMissionProblem>(vehicle, request);
}
}  // namespace uam_trajopt
