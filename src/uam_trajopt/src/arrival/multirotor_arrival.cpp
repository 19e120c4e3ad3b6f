// Multirotor (EHang 184) arrival model: the request resolved into a MultirotorMission, the CONOP's
// builder from the registry (src/conops/), the minimum-energy vertical descent sub-problem of
// docs/conops.md; fixed-duration missions go to src/arrival/multirotor_mission.cpp.
#include "multirotor_mission.h"

#include <uam_trajopt/arrival_model.h>
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>
#include <uam_vehicle_models/atmosphere.h>


#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;
namespace
{
class MultirotorArrival : public ArrivalProblem
{
public:
  MultirotorArrival(const um::VehicleConfig& cfg, const TrajectoryRequest& r, const PlannerOptions& o,
                    const ConopBuilder& conop)
    : params_(cfg.multirotor()), model_(std::make_shared<um::MultirotorModel>(params_)), conop_(conop),
      request_(r)
  {
    const um::MultirotorParams& p = params_;
    MultirotorMission& m = mission_;
    m.distance_m = requestOrDefault(r.distance_m, p.default_distance_m);
    m.initial_altitude_m = requestOrDefault(r.initial_altitude_m, p.default_cruise_altitude_m);
    m.final_altitude_m = requestOrDefault(r.final_altitude_m, p.default_final_altitude_m);
    m.pitch_max_rad = (r.fixed_pitch ? p.pitch_max_fixed_deg : p.pitch_max_deg) * M_PI / 180.0;
    m.tod_glide_angle_rad = o.tod_glide_angle_deg * M_PI / 180.0;
    double nominal = p.cruise_speed_mps;
    if (r.fixed_pitch)
      nominal = std::min(nominal, o.fixed_pitch_speed_margin * model_->maxLevelSpeed(m.pitch_max_rad, m.initial_altitude_m));
    // in wind the nominal cruise is flown at the nominal airspeed: its ground speed is V + W(h0) (docs/conops.md
    // "Wind"), within the ground speed bounds
    m.wind = r.route_m.empty() ? alongTrackWindOf(r.wind, r.approach_bearing_rad, m.distance_m)
                               : alongTrackWindOfRoute(r.wind, r.route_m);
    m.nominal_speed_mps =
        std::clamp(nominal + m.wind.at(m.initial_altitude_m), 1.0, std::min(p.ground_speed_max_mps, p.vmo_mps));
    m.initial_speed_mps = r.initial_speed_mps > 0 ? r.initial_speed_mps : m.nominal_speed_mps;
    m.transition_s = o.transition_time_factor * m.initial_speed_mps / std::max(1e-3, decelerationMax());
  }

  void describe(TrajectoryResult& res) const override
  {
    describeArrival(res, mission_.distance_m, mission_.initial_altitude_m, mission_.final_altitude_m,
                    mission_.nominal_speed_mps);
  }

  std::string badRequest() const override
  {
    const um::MultirotorParams& p = params_;
    const MultirotorMission& m = mission_;
    const double vmax = p.vmo_mps;  // above the max ground speed only to slow down from it
    if (m.initial_altitude_m > p.altitude_max_m || m.initial_altitude_m < p.altitude_min_m)
      return "initial_altitude " + std::to_string(m.initial_altitude_m) + " m outside the vehicle's altitude bounds";
    if (m.final_altitude_m > m.initial_altitude_m)
      return "final_altitude above initial_altitude (an arrival descends)";
    if (m.initial_speed_mps > vmax * (1.0 + 1e-9))
      return "initial_speed " + std::to_string(m.initial_speed_mps) + " m/s above the vehicle's VMO " +
             std::to_string(vmax);
    const std::string conop_bad = conop_.badRequest(MultirotorConopCheck{*model_, m, request_.fixed_pitch});
    if (!conop_bad.empty())
      return conop_bad;
    const double stopping_m = m.initial_speed_mps * m.initial_speed_mps / (2.0 * std::max(1e-3, decelerationMax()));
    if (m.distance_m < stopping_m)
      return "distance_to_go " + std::to_string(m.distance_m) + " m shorter than the " + std::to_string(stopping_m) +
             " m needed to stop from initial_speed " + std::to_string(m.initial_speed_mps) + " m/s at the pitch bound";
    return "";
  }

  std::string prepare(SubproblemSolver& solver) override
  {
    std::string error;
    if (conop_.needsVerticalDescent())
    {
      mission_.vertical_descent_s = minimumEnergyVerticalDescent(solver, error);
      if (mission_.vertical_descent_s < 0)
        return error;
    }
    if (conop_.needsFastestTodDescent())
    {
      mission_.fastest_tod_descent_s = fastestTodDescent(solver, error);
      if (mission_.fastest_tod_descent_s < 0)
        return error;
    }
    return "";
  }

  std::string cacheKey() const override
  {
    const MultirotorMission& m = mission_;
    return geometryKey(request_.vehicle_type + m.wind.key, {static_cast<double>(request_.conop), request_.fixed_pitch ? 1.0 : 0.0,
                                               m.distance_m, m.initial_altitude_m, m.final_altitude_m,
                                               m.initial_speed_mps});
  }
  bool modelsWind() const override { return true; }
  double arrivalLowerBound_s() const override { return mission_.distance_m / topSpeed(); }
  /// The CONOP's early RTAs are typically infeasible, and this one is below 1.02 times its nominal-time estimate
  /// of the earliest arrival (or it has none). On the EHang grid geometry the computed earliest arrival is within
  /// 0.07 % of the estimate (CONOPs 2 and 5, collective and fixed pitch: 1307.4 and 1308.2 s against 1308.2 s,
  /// 1693.4 and 1692.8 s against 1693.8 s).
  bool earliestArrivalFirst(double rta_s) const override
  {
    if (!conop_.earliestArrivalFirst())
      return false;
    const double estimate = conop_.earliestArrivalEstimate_s(mission_);
    return !std::isfinite(estimate) || rta_s < 1.02 * estimate;
  }
  /// Within 25 % of the time at the fastest level speed (far below VMO with fixed pitch) an RTA may be
  /// infeasible, and Ipopt takes seconds to find that out in its restoration phase (fixed pitch, CONOP
  /// 0 at 21 min: 6 s).
  bool maybeInfeasible(double rta_s) const override
  {
    const double level_speed =
        std::min(topSpeed(), model_->maxLevelSpeed(mission_.pitch_max_rad, mission_.initial_altitude_m));
    return rta_s < 1.25 * mission_.distance_m / std::max(1.0, level_speed);
  }
  bool meshContinuation() const override { return true; }
  FlightOcp build(OcpObjective objective, double time_s, const MeshSizes& mesh) const override
  {
    return buildMultirotorConop(model_, mission_, conop_, objective, time_s, mesh);
  }
  double fixAlongTrack_m() const override { return mission_.distance_m; }
  double fixAltitude_m() const override { return mission_.final_altitude_m; }

private:
  double decelerationMax() const { return um::kGravity_mps2 * std::tan(mission_.pitch_max_rad); }
  /// Top ground speed [m/s]: the vehicle's, or the initial speed if faster (up to VMO).
  double topSpeed() const
  {
    return std::max(std::min(params_.ground_speed_max_mps, params_.vmo_mps), mission_.initial_speed_mps);
  }

  /// Minimum-energy vertical descent duration h0 -> hf (docs/conops.md, CONOPs 3 and 4): Ipopt gives
  /// the fastest feasible descent T_min, then one minimum-energy solve with the duration free in
  /// [1.02 T_min, 3 T_min], started from the fastest descent. Cached per planner.
  double minimumEnergyVerticalDescent(SubproblemSolver& solver, std::string& error) const
  {
    const std::string key = geometryKey("vertical-descent|" + request_.vehicle_type + mission_.wind.key,
                                        {mission_.initial_altitude_m, mission_.final_altitude_m});
    double cached = 0.0;
    if (solver.cached(key, cached))
      return cached;
    const MeshSizes intervals = solver.mesh();
    const FlightOcp fastest = buildVerticalDescent(model_, mission_, OcpObjective::MinimumTime, 0.0, intervals);
    const OcpSolution tmin = solver.solve(fastest.problem);
    if (!tmin.ok())
    {
      error = std::string("fastest vertical descent: ") + tmin.message;
      return -1.0;
    }
    const double t_min = tmin.phases[0].duration;
    MeshSizes energy_mesh = intervals;  // the minimum-time mesh, so the solve starts from its solution
    for (const PhaseSolution& ps : tmin.phases)
      energy_mesh.fixed.push_back(static_cast<int>(ps.node_tau.size()) - 1);
    const FlightOcp e = buildMinimumEnergyVerticalDescent(model_, mission_, 1.02 * t_min, 3.0 * t_min, energy_mesh);
    const OcpSolution sol = solver.solve(e.problem, &tmin);
    if (!sol.ok())
    {
      error = std::string("minimum-energy vertical descent: ") + sol.message;
      return -1.0;
    }
    const double duration = sol.phases[0].duration;
    solver.store(key, duration);
    return duration;
  }

  /// Fastest feasible descent from the 3 deg TOD to the fix [s]: the minimum-time problem of the fixed-TOD
  /// descent alone (CONOP 2's descent, from the TOD at the initial speed). Cached per planner.
  double fastestTodDescent(SubproblemSolver& solver, std::string& error) const
  {
    const MultirotorMission& m = mission_;
    const std::string key = geometryKey("tod-descent|" + request_.vehicle_type + (request_.fixed_pitch ? "|fp" : "") +
                                            m.wind.key,
                                        {m.initial_altitude_m, m.final_altitude_m, m.fixedTodDistance(),
                                         m.initial_speed_mps});
    double cached = 0.0;
    if (solver.cached(key, cached))
      return cached;
    const OcpSolution sol = solver.solve(buildFixedTodDescent(model_, m, OcpObjective::MinimumTime, 0.0,
                                                              solver.mesh()).problem);
    if (!sol.ok())
    {
      error = std::string("fastest descent from the 3 deg top of descent: ") + sol.message;
      return -1.0;
    }
    double duration = 0.0;
    for (const PhaseSolution& ps : sol.phases)
      duration += ps.duration;
    solver.store(key, duration);
    return duration;
  }

  um::MultirotorParams params_;
  std::shared_ptr<const um::MultirotorModel> model_;
  const ConopBuilder& conop_;
  TrajectoryRequest request_;
  MultirotorMission mission_;
};

class MultirotorArrivalModel : public ArrivalModel
{
public:
  std::string type() const override { return "multirotor"; }
  std::unique_ptr<ArrivalProblem> resolve(const um::VehicleConfig& vehicle, const TrajectoryRequest& request,
                                          const PlannerOptions& options) const override
  {
    if (request.fixed_duration_mission)
      return resolveMultirotorMission(vehicle, request);
    const ConopBuilder* conop = options.conops ? options.conops->find(request.conop) : nullptr;
    if (!conop)
      throw std::invalid_argument("conop " + std::to_string(request.conop) + " is not registered");
    return std::make_unique<MultirotorArrival>(vehicle, request, options, *conop);
  }
};
}  // namespace

std::shared_ptr<const ArrivalModel> multirotorArrivalModel() { return std::make_shared<MultirotorArrivalModel>(); }
}  // namespace uam_trajopt
