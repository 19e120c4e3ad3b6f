// Tilt-wing (Vahana) arrival model of docs/vehicle_models.md: constant or free cruise speed, the hover
// above the vertiport absorbs the remaining delay; the request's CONOP number does not apply. In a forecast
// wind (docs/conops.md "Wind") the cruise speed is an airspeed: the nominal and the constant-speed cruise fly it,
// over the ground at that airspeed plus the tailwind at cruise altitude.
#include <uam_trajopt/arrival_model.h>
#include <uam_trajopt/tiltwing_ocp.h>

#include <algorithm>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;
namespace
{
class TiltWingArrival : public ArrivalProblem
{
public:
  TiltWingArrival(const um::VehicleConfig& cfg, const TrajectoryRequest& r)
    : params_(cfg.tiltWing()), model_(std::make_shared<um::TiltWingModel>(params_)), vehicle_(r.vehicle_type),
      cruise_mode_(r.cruise_mode)
  {
    const um::TiltWingParams& p = params_;
    m_.distance_m = requestOrDefault(r.distance_m, p.default_distance_m);
    m_.initial_altitude_m = requestOrDefault(r.initial_altitude_m, p.default_cruise_altitude_m);
    m_.final_altitude_m = requestOrDefault(r.final_altitude_m, p.default_final_altitude_m);
    m_.constant_speed = r.cruise_mode == static_cast<int>(CruiseMode::ConstantSpeed);
    m_.wind = alongTrackWindOf(r.wind, r.approach_bearing_rad, m_.distance_m);
    // cruise_speed and the nominal speed are airspeeds; initial_speed is the ground speed at the start
    const double tailwind = m_.wind.at(m_.initial_altitude_m);
    const double cruise_airspeed = requestOrDefault(m_.constant_speed ? r.cruise_speed_mps : 0.0, p.cruise_speed_mps);
    m_.initial_speed_mps = !m_.constant_speed && r.initial_speed_mps > 0 ? r.initial_speed_mps : cruise_airspeed + tailwind;
  }

  void describe(TrajectoryResult& res) const override
  {
    describeArrival(res, m_.distance_m, m_.initial_altitude_m, m_.final_altitude_m, m_.initial_speed_mps);
  }

  std::string badRequest() const override
  {
    const um::TiltWingParams& p = params_;
    const double airspeed = m_.initialAirspeed_mps();
    if (airspeed < p.cruise_speed_min_mps - 1e-9 || airspeed > topSpeed() + 1e-9)
      return (m_.constant_speed ? "cruise_speed " : "initial_speed ") + std::to_string(airspeed) +
             " m/s" + (m_.wind.calm() ? "" : " of airspeed") + " outside the cruise speed bounds [" +
             std::to_string(p.cruise_speed_min_mps) + ", " + std::to_string(topSpeed()) + "]";
    if (m_.initial_speed_mps <= 0.0)
      return "wind: the headwind " + std::to_string(-m_.wind.at(m_.initial_altitude_m)) +
             " m/s at the initial altitude leaves no ground speed at the cruise airspeed " + std::to_string(airspeed) +
             " m/s";
    if (m_.final_altitude_m > m_.initial_altitude_m)
      return "final_altitude above initial_altitude (an arrival descends)";
    if (m_.initial_altitude_m > p.altitude_max_m)
      return "initial_altitude above the vehicle's altitude bound";
    if (m_.distance_m <= transition().distance_m)
      return "distance_to_go shorter than the transition distance";
    return "";
  }

  std::string cacheKey() const override
  {
    return geometryKey(vehicle_ + m_.wind.key, {static_cast<double>(cruise_mode_), m_.distance_m, m_.initial_altitude_m,
                                                m_.final_altitude_m, m_.initial_speed_mps});
  }
  bool modelsWind() const override { return true; }
  /// The distance at the top airspeed plus the tailwind at cruise altitude.
  double arrivalLowerBound_s() const override
  {
    return m_.distance_m / (topSpeed() + m_.wind.at(m_.initial_altitude_m));
  }
  FlightOcp build(OcpObjective objective, double time_s, const MeshSizes& mesh) const override
  {
    return buildTiltWingArrival(model_, m_, objective, time_s, mesh);
  }
  double fixAlongTrack_m() const override { return m_.distance_m; }
  double fixAltitude_m() const override { return m_.final_altitude_m; }

private:
  /// Top cruise airspeed [m/s].
  double topSpeed() const { return std::min(params_.cruise_speed_max_mps, params_.vmo_mps); }
  TiltWingTransition transition() const
  {
    return tiltWingTransition(*model_, m_.initial_speed_mps, m_.initial_altitude_m, m_.wind.at(m_.initial_altitude_m));
  }

  um::TiltWingParams params_;
  std::shared_ptr<const um::TiltWingModel> model_;
  std::string vehicle_;
  int cruise_mode_;
  TiltWingMission m_;
};

class TiltWingArrivalModel : public ArrivalModel
{
public:
  std::string type() const override { return "tiltwing"; }
  std::unique_ptr<ArrivalProblem> resolve(const um::VehicleConfig& vehicle, const TrajectoryRequest& request,
                                          const PlannerOptions&) const override
  {
    return std::make_unique<TiltWingArrival>(vehicle, request);
  }
};
}  // namespace

std::shared_ptr<const ArrivalModel> tiltWingArrivalModel() { return std::make_shared<TiltWingArrivalModel>(); }
}  // namespace uam_trajopt
