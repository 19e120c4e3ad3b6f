/// @file arrival_model.h
/// @brief Arrival models by vehicle type: an ArrivalModel per uam_vehicle_models::VehicleConfig::type
/// resolves a request against a vehicle into an ArrivalProblem (parameters, BAD_REQUEST rules, cache
/// key, the flight OCP), which the one planner pipeline (TrajectoryPlanner::plan) validates, bounds
/// (earliest/latest arrival), solves, refines and post-processes.
#pragma once

#include <uam_trajopt/flight_types.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/vehicle.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace uam_trajopt
{
/// What an ArrivalProblem may ask of the planner while it is prepared: Ipopt solves (their iterations
/// count in the result) and a per-planner cache of sub-problem values.
class SubproblemSolver
{
public:
  virtual ~SubproblemSolver() = default;
  /// One Ipopt solve with the planner's solver options, without the RK4 re-integration check (a sub-problem
  /// gives a number or a warm start); warm_start: a solution on the same mesh.
  virtual OcpSolution solve(const OcpProblem& problem, const OcpSolution* warm_start = nullptr) = 0;
  /// Value stored under `key` by an earlier request to this planner; false if none.
  virtual bool cached(const std::string& key, double& value) = 0;
  virtual void store(const std::string& key, double value) = 0;
  /// Mesh sizes of PlannerOptions (mesh_factor applied).
  virtual MeshSizes mesh() const = 0;
};

/// One request resolved against one vehicle: what the planner pipeline needs of it.
class ArrivalProblem
{
public:
  virtual ~ArrivalProblem() = default;
  /// Write the resolved request (distance, altitudes, cruise speed) to the result.
  virtual void describe(TrajectoryResult& result) const = 0;
  /// BAD_REQUEST reason, empty when the vehicle can fly the request.
  virtual std::string badRequest() const = 0;
  /// True if the problem flies TrajectoryRequest::wind (docs/conops.md "Wind"); a request with a wind for a
  /// problem that does not is BAD_REQUEST.
  virtual bool modelsWind() const { return false; }
  /// Solve the sub-problems build() depends on; an error text (SOLVER_FAILED) or empty.
  virtual std::string prepare(SubproblemSolver& /*solver*/) { return ""; }
  /// Key of the geometry: requests with the same key differ only in the RTA (warm starts, the
  /// earliest-arrival cache).
  virtual std::string cacheKey() const = 0;
  /// False for a fixed-duration mission: no RTA, so no feasibility window, warm start, mesh
  /// continuation or mesh refinement.
  virtual bool hasArrivalTime() const { return true; }
  /// No arrival before this [s] (the distance at the top speed): earlier RTAs are INFEASIBLE_RTA.
  virtual double arrivalLowerBound_s() const = 0;
  /// True if this RTA is likely infeasible (before or near the earliest arrival of a problem whose early RTAs
  /// typically are): the earliest arrival is computed before the RTA solve.
  virtual bool earliestArrivalFirst(double /*rta_s*/) const { return false; }
  /// True if an RTA this early may be infeasible: solved tentatively (short restoration leash) first.
  virtual bool maybeInfeasible(double /*rta_s*/) const { return false; }
  /// True if a cold solve starts from a solve on a coarser mesh (PlannerOptions::coarse_mesh_factor).
  virtual bool meshContinuation() const { return false; }
  /// The flight OCP: minimum energy for time_s (Energy) or the earliest arrival (MinimumTime).
  virtual FlightOcp build(OcpObjective objective, double time_s, const MeshSizes& mesh) const = 0;
  /// Along-track position of the fix [m] (a mission flies a free range: the planner takes the end of its solution).
  virtual double fixAlongTrack_m() const = 0;
  /// Altitude of the fix [m].
  virtual double fixAltitude_m() const = 0;
};

/// The arrival problems of one vehicle type.
class ArrivalModel
{
public:
  virtual ~ArrivalModel() = default;
  /// uam_vehicle_models::VehicleConfig::type this model flies ("multirotor", "tiltwing").
  virtual std::string type() const = 0;
  /// Resolve a (validated) request against a vehicle of this type.
  virtual std::unique_ptr<ArrivalProblem> resolve(const uam_vehicle_models::VehicleConfig& vehicle,
                                                  const TrajectoryRequest& request,
                                                  const PlannerOptions& options) const = 0;
};

/// Arrival models by vehicle type. Not thread-safe while being filled; share it as `const` once filled.
class ArrivalModelRegistry
{
public:
  /// Register a model. @throws std::invalid_argument if the pointer is null or the type is taken.
  void add(std::shared_ptr<const ArrivalModel> model);
  /// The model of this vehicle type, nullptr if none.
  const ArrivalModel* find(const std::string& type) const;
  /// "multirotor, tiltwing" (for messages).
  std::string listing() const;

private:
  std::map<std::string, std::shared_ptr<const ArrivalModel>> models_;
};

/// `value` if the request sets it (> 0), else the vehicle's default.
inline double requestOrDefault(double value, double vehicle_default) { return value > 0 ? value : vehicle_default; }

/// Write the resolved geometry of an arrival (ArrivalProblem::describe) to the result.
void describeArrival(TrajectoryResult& result, double distance_m, double initial_altitude_m, double final_altitude_m,
                     double cruise_speed_mps);

/// Cache key "prefix|v1|v2|..." of a resolved geometry (12 significant digits per value).
std::string geometryKey(const std::string& prefix, const std::vector<double>& values);

/// Registers the multirotor (src/arrival/multirotor_arrival.cpp) and tilt-wing
/// (src/arrival/tiltwing_arrival.cpp) models, one line each.
void registerBuiltinArrivalModels(ArrivalModelRegistry& registry);

}  // namespace uam_trajopt
