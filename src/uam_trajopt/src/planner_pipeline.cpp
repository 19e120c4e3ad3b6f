// TrajectoryPlanner::plan(): the one pipeline every vehicle type goes through (validate -> resolve and
// build -> earliest/latest arrival -> solve -> refine -> post-process); the vehicle- and CONOP-specific
// parts come from the ArrivalModel of the vehicle's type (arrival_model.h).
#include <uam_trajopt/arrival_model.h>
#include <uam_trajopt/route_geometry.h>
#include <uam_trajopt/trajectory_planner.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;

struct TrajectoryPlanner::Impl
{
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const um::VehicleConfig>> vehicles;
  std::map<std::string, double> values;  // sub-problem results (SubproblemSolver) and earliest arrivals

  template <class Map>
  bool lookup(const Map& m, const std::string& key, typename Map::mapped_type& value)
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = m.find(key);
    if (it == m.end())
      return false;
    value = it->second;
    return true;
  }
  template <class Map>
  void store(Map& m, const std::string& key, const typename Map::mapped_type& value)
  {
    std::lock_guard<std::mutex> lock(mutex);
    m[key] = value;
  }
};

TrajectoryPlanner::TrajectoryPlanner(PlannerOptions options) : options_(std::move(options)), impl_(new Impl) {}
TrajectoryPlanner::~TrajectoryPlanner() = default;

namespace
{
int scaled(int n, double factor) { return std::max(1, static_cast<int>(std::lround(n * factor))); }

MeshSizes meshOf(const PlannerOptions& o)
{
  MeshSizes m;
  m.target_interval_s = o.target_interval_s / o.mesh_factor;
  m.min_intervals = scaled(o.min_intervals, o.mesh_factor);
  m.max_intervals = scaled(o.max_intervals, o.mesh_factor);
  return m;
}

/// Intervals per phase of a previous solution (from its node times).
std::vector<int> intervalsOf(const OcpSolution& s)
{
  std::vector<int> n;
  for (const PhaseSolution& ps : s.phases)
    n.push_back(static_cast<int>(ps.node_tau.size()) - 1);
  return n;
}

/// Energy at normalized time tau of a phase: Simpson-consistent integral of the quadratic
/// interpolant of L through node, midpoint, node.
double energyWithin(const PhaseSolution& ps, const std::vector<double>& L, double tau)
{
  double s = 0.0;
  const int last = ps.intervalAt(tau, s);
  double e = 0.0;
  for (int k = 0; k < last; ++k)
    e += ps.duration * (ps.node_tau[k + 1] - ps.node_tau[k]) / 6.0 * (L[2 * k] + 4.0 * L[2 * k + 1] + L[2 * k + 2]);
  const double h = ps.duration * (ps.node_tau[last + 1] - ps.node_tau[last]);
  const double wa = 2.0 * (s * s * s / 3.0 - 0.75 * s * s + 0.5 * s);
  const double wm = -4.0 * (s * s * s / 3.0 - 0.5 * s * s);
  const double wb = 2.0 * (s * s * s / 3.0 - 0.25 * s * s);
  e += h * (wa * L[2 * last] + wm * L[2 * last + 1] + wb * L[2 * last + 2]);
  return e;
}

PlanStatus statusOf(const OcpSolution& s)
{
  if (s.ok())
    return PlanStatus::Optimal;
  if (s.status == SolveStatus::TimeLimit)
    return PlanStatus::TimeLimit;
  return PlanStatus::SolverFailed;
}

/// Fill the result from a solved flight problem.
/// Clamps the point @p w (states, controls, algebraic variables) of @p phase to its path bounds; returns the
/// largest excursion beyond a bound as a fraction of that variable's bound range (its scale when a side is open).
double clampToBounds(const PhaseSpec& phase, int nx, int nu, Eigen::VectorXd& w)
{
  double worst = 0.0;
  auto clampPart = [&](int offset, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                       const Eigen::VectorXd& scale) {
    for (int k = 0; k < lower.size(); ++k)
    {
      double& v = w[offset + k];
      const double range = std::isfinite(upper[k] - lower[k]) && upper[k] > lower[k]
                               ? upper[k] - lower[k]
                               : (scale.size() > k ? std::fabs(scale[k]) : 1.0);
      const double excess = std::max(lower[k] - v, v - upper[k]);
      if (excess > 0.0)
      {
        worst = std::max(worst, excess / std::max(range, 1e-12));
        v = std::clamp(v, lower[k], upper[k]);
      }
    }
  };
  clampPart(0, phase.state_lower, phase.state_upper, phase.state_scale);
  clampPart(nx, phase.control_lower, phase.control_upper, phase.control_scale);
  clampPart(nx + nu, phase.algebraic_lower, phase.algebraic_upper, phase.algebraic_scale);
  return worst;
}

void postProcess(const FlightOcp& f, const OcpSolution& sol, double x_fix_m, double h_fix_m, double step_s,
                 TrajectoryResult& res)
{
  if (f.mappers.size() != f.problem.phases.size())
    throw std::logic_error("FlightOcp has " + std::to_string(f.mappers.size()) + " profile mappers for " +
                           std::to_string(f.problem.phases.size()) + " phases");
  res.phases.clear();
  res.profile.clear();
  res.max_interpolant_bound_excursion = 0.0;
  res.energy_J = 0.0;
  res.reintegrated_energy_J = 0.0;
  double e0 = 0.0;
  for (size_t i = 0; i < sol.phases.size(); ++i)
  {
    const PhaseSolution& ps = sol.phases[i];
    const PhaseDynamics& dyn = *f.problem.phases[i].dynamics;
    const ProfileMapper& mapper = *f.mappers[i];
    const int nx = dyn.numStates(), nu = dyn.numControls(), nz = dyn.numAlgebraic();
    std::vector<double> out(dyn.numOutputs()), L(ps.states.rows());
    Eigen::VectorXd w(nx + nu + nz);
    auto pointAt = [&](double tau, Eigen::VectorXd& ww) {
      ww.head(nx) = ps.stateAt(tau);
      ww.segment(nx, nu) = ps.controlAt(tau);
      ww.tail(nz) = ps.algebraicAt(tau);
    };
    auto collocationPoint = [&](int j) {
      w.head(nx) = ps.states.row(j).transpose();
      w.segment(nx, nu) = ps.controls.row(j).transpose();
      w.tail(nz) = ps.algebraic.row(j).transpose();
    };
    for (int j = 0; j < ps.states.rows(); ++j)
    {
      collocationPoint(j);
      dyn.evaluate(w.data(), out.data(), nullptr);
      ProfilePoint pt;
      mapper.toProfile(w.data(), out.data(), pt);
      L[j] = pt.power;  // energy = integral of power (without regularization)
    }
    PhaseSummary sum;
    sum.phase = f.kinds[i];
    sum.start_time_s = ps.start_time;
    sum.duration_s = ps.duration;
    sum.energy_J = ps.duration > 0 ? energyWithin(ps, L, 1.0) : 0.0;
    res.phases.push_back(sum);
    res.energy_J += sum.energy_J;
    res.reintegrated_energy_J += ps.reintegrated_cost;
    if (ps.duration > 1e-9)
    {
      auto emit = [&](double tau, bool colloc, const Eigen::VectorXd& ww) {
        dyn.evaluate(ww.data(), out.data(), nullptr);
        ProfilePoint pt;
        pt.t = ps.start_time + tau * ps.duration;
        mapper.toProfile(ww.data(), out.data(), pt);
        pt.energy = e0 + energyWithin(ps, L, tau);
        pt.phase = f.kinds[i];
        pt.collocation = colloc;
        res.profile.push_back(pt);
      };
      for (int j = 0; j < ps.states.rows(); ++j)
      {
        collocationPoint(j);
        emit((ps.time[j] - ps.start_time) / ps.duration, true, w);
      }
      if (step_s > 0.0)
        for (double t = std::ceil(ps.start_time / step_s) * step_s; t < ps.start_time + ps.duration; t += step_s)
        {
          const double tau = (t - ps.start_time) / ps.duration;
          pointAt(tau, w);
          // between collocation points the interpolant may cross a bound the points keep: clamp the sample
          res.max_interpolant_bound_excursion =
              std::max(res.max_interpolant_bound_excursion, clampToBounds(f.problem.phases[i], nx, nu, w));
          emit(tau, false, w);
        }
    }
    e0 += sum.energy_J;
  }
  std::stable_sort(res.profile.begin(), res.profile.end(),
                   [](const ProfilePoint& a, const ProfilePoint& b) { return a.t < b.t; });
  // drop fixed-step samples coinciding with a collocation point
  std::vector<ProfilePoint> merged;
  for (const auto& p : res.profile)
  {
    if (!merged.empty() && std::fabs(merged.back().t - p.t) < 1e-6)
    {
      if (p.collocation && !merged.back().collocation)
        merged.back() = p;
      continue;
    }
    merged.push_back(p);
  }
  res.profile.swap(merged);
  res.max_defect = sol.max_defect;
  if (f.tod_phase >= 0)
  {
    res.tod_time_s = sol.phases[f.tod_phase].start_time;
    res.tod_x_m = f.mappers[f.tod_phase]->alongTrack(sol.phases[f.tod_phase], 0);
  }
  else if (!res.profile.empty())
  {
    res.tod_time_s = res.profile.back().t;
    res.tod_x_m = res.profile.back().x;
  }
  // re-integration: the RK4 end state against the fix (altitude and along-track position each from
  // the last phase that carries it: a phase that holds one constant shows no error of its own)
  double x_end = 0.0, h_end = 0.0;
  for (size_t i = 0; i < sol.phases.size(); ++i)
  {
    const ProfileMapper& mapper = *f.mappers[i];
    double x = 0.0, h = 0.0;
    mapper.alongTrackAltitude(sol.phases[i].reintegrated_final_state, x, h);
    if (mapper.carriesAlongTrack())
      x_end = x;
    if (mapper.carriesAltitude())
      h_end = h;
  }
  res.reintegration_error_distance_m = std::isfinite(x_fix_m) ? std::fabs(x_end - x_fix_m) : 0.0;
  res.reintegration_error_altitude_m = std::fabs(h_end - h_fix_m);
  res.solution = std::make_shared<OcpSolution>(sol);
}

/// Restoration iterations (in all) that end a tentative RTA solve (maybe_infeasible).
/// Infeasible fixed-pitch requests went in and out of restoration for 195-245 iterations before
/// they first stayed there 5 in a row (CONOP 0 at 21-23 min; 18-44 restoration iterations in all);
/// no feasible grid request enters restoration.
constexpr int kTentativeRestorationIterations = 5;

/// One plan() call: its solves, the planner's caches and the result being filled.
class PlanContext : public SubproblemSolver
{
public:
  PlanContext(const PlannerOptions& o, TrajectoryPlanner::Impl& impl, TrajectoryResult& result)
    : opt(o), impl(impl), res(result)
  {
  }
  const PlannerOptions& opt;
  TrajectoryPlanner::Impl& impl;
  TrajectoryResult& res;
  int iterations = 0;

  /// One Ipopt solve; warm_from_coarser_mesh: `warm` solves this problem on a coarser mesh.
  /// total_restoration_limit > 0 sets SolverOptions::max_total_restoration_iterations.
  OcpSolution solveWith(const OcpProblem& p, const OcpSolution* warm, bool warm_from_coarser_mesh,
                        int total_restoration_limit, bool reintegrate = true)
  {
    SolverOptions so = opt.solver;
    so.reintegrate = reintegrate;
    if (total_restoration_limit > 0)
      so.max_total_restoration_iterations = total_restoration_limit;
    so.warm_start = warm;
    so.warm_start_from_coarser_mesh = warm_from_coarser_mesh;
    OcpSolution s = solveOcp(p, so);
    iterations += s.iterations;
    return s;
  }

  /// A sub-problem: only its objective, durations or iterate are used, so no re-integration.
  OcpSolution solve(const OcpProblem& p, const OcpSolution* warm = nullptr) override
  {
    return solveWith(p, warm, false, 0, false);
  }
  bool cached(const std::string& key, double& value) override { return impl.lookup(impl.values, key, value); }
  void store(const std::string& key, double value) override { impl.store(impl.values, key, value); }
  MeshSizes mesh() const override { return meshOf(opt); }

  /// The whole request against one vehicle's arrival problem.
  void plan(ArrivalProblem& problem, const TrajectoryRequest& r, const TrajectoryResult* warm)
  {
    problem.describe(res);
    const std::string bad = r.wind && !problem.modelsWind() ?
                                "wind: this problem does not model wind (multirotor and tilt-wing arrivals do; docs/conops.md \"Wind\")" :
                                problem.badRequest();
    if (!bad.empty())
    {
      res.status = PlanStatus::BadRequest;
      res.message = bad;
      return;
    }
    const std::string error = problem.prepare(*this);
    if (!error.empty())
    {
      res.status = PlanStatus::SolverFailed;
      res.message = error;
      return;
    }
    if (problem.hasArrivalTime())
      planArrival(problem, r.time_to_arrival_s, warm, routeKey(r.route_m));
    else
      planMission(problem, r.time_to_arrival_s);
  }

private:
  /// A fixed-duration mission: one solve, no feasibility window.
  void planMission(const ArrivalProblem& problem, double duration_s)
  {
    const FlightOcp f = problem.build(OcpObjective::Energy, duration_s, meshOf(opt));
    const OcpSolution sol = solveWith(f.problem, nullptr, false, 0);
    res.rta_solve_time_s = sol.solve_time_s;
    res.status = statusOf(sol);
    res.message = sol.ok() ? sol.message : "Ipopt: " + sol.message;
    if (sol.ok())
    {
      const PhaseSolution& last = sol.phases.back();
      res.distance_m = f.mappers.back()->alongTrack(last, static_cast<int>(last.states.rows()) - 1);  // range flown
      postProcess(f, sol, res.distance_m, problem.fixAltitude_m(), opt.sample_step_s, res);
    }
  }

  /// route_key: routeKey() of the request's route (part of the cache key)
  void planArrival(const ArrivalProblem& problem, double rta, const TrajectoryResult* warm, const std::string& route_key)
  {
    res.latest_feasible_arrival_s = opt.max_time_to_arrival_s;
    const MeshSizes mesh = meshOf(opt);
    const std::string key = problem.cacheKey() + route_key;
    auto earliest = [&]() { return earliestArrival(problem, key); };
    if (rta > opt.max_time_to_arrival_s)
    {
      res.status = PlanStatus::InfeasibleRta;
      res.message = "time_to_arrival beyond the latest feasible arrival (max_time_to_arrival_s)";
      res.earliest_feasible_arrival_s = earliest();
      return;
    }
    const double lower_bound = problem.arrivalLowerBound_s();
    if (opt.always_compute_earliest || problem.earliestArrivalFirst(rta) || rta < lower_bound)
    {
      res.earliest_feasible_arrival_s = earliest();
      if (rta < lower_bound || (std::isfinite(res.earliest_feasible_arrival_s) && rta < res.earliest_feasible_arrival_s))
      {
        res.status = PlanStatus::InfeasibleRta;
        res.message = "time_to_arrival earlier than the earliest feasible arrival";
        return;
      }
    }
    res.warm_start_key = key;  // same geometry: only the RTA differs
    const OcpSolution* ws = (warm && warm->solution && warm->warm_start_key == key) ? warm->solution.get() : nullptr;
    // build on the warm start's mesh (its intervals per phase and, refined, their lengths): the
    // structure is the same, so Ipopt's primal-dual warm start applies
    MeshSizes rta_mesh = mesh;
    if (ws)
      rta_mesh.fixed = intervalsOf(*ws);
    FlightOcp f = problem.build(OcpObjective::Energy, rta, rta_mesh);
    if (ws)
      inheritMesh(f.problem, *ws);
    OcpSolution coarse;
    if (!ws && problem.meshContinuation() && opt.coarse_mesh_factor > 1.0)
    {
      // mesh continuation: a solve on a coarser mesh, interpolated, starts the fine solve
      MeshSizes coarse_mesh = mesh;
      coarse_mesh.target_interval_s *= opt.coarse_mesh_factor;
      coarse_mesh.min_intervals = std::max(3, static_cast<int>(mesh.min_intervals / opt.coarse_mesh_factor));
      coarse = solve(problem.build(OcpObjective::Energy, rta, coarse_mesh).problem);
      if (coarse.ok())
        ws = &coarse;
    }
    solveRta(f, ws, problem.fixAlongTrack_m(), problem.fixAltitude_m(), rta, earliest,
             problem.maybeInfeasible(rta) && !std::isfinite(res.earliest_feasible_arrival_s));
  }

  /// Earliest feasible arrival [s] of the request with cache key `key`: the objective of the
  /// minimum-time problem (cached per planner), NaN if that solve fails.
  double earliestArrival(const ArrivalProblem& problem, const std::string& key)
  {
    const std::string cache_key = "earliest|" + key;
    double e = 0.0;
    if (cached(cache_key, e))
      return e;
    const MeshSizes mesh = meshOf(opt);
    OcpSolution sol = solve(problem.build(OcpObjective::MinimumTime, 0.0, mesh).problem);
    if (!sol.ok())
      return std::numeric_limits<double>::quiet_NaN();
    // That mesh was sized by the guessed phase durations, far shorter than the fastest feasible
    // ones near a boundary: the path constraints, held only at the collocation points, then leave
    // gaps and the boundary comes out early (EHang CONOP 5: 1785 s, on finer meshes 1910-1914 s).
    // Solve again on the mesh the solved durations ask for (one-interval phases, steady and exact,
    // keep theirs), as the RTA solves do; from the problem's own guess (started from the coarse
    // solution, interpolated, CONOP 2 stalled at the CPU limit). Not when every phase already had
    // at least the intervals its duration asks for (guessed durations too long: the fixed-pitch
    // CONOPs 0 and 1, whose fastest descent is short): that answer is as accurate, or more.
    MeshSizes sized = mesh;
    const std::vector<int> used = intervalsOf(sol);
    bool too_coarse = false;
    for (size_t i = 0; i < sol.phases.size(); ++i)
    {
      sized.fixed.push_back(used[i] == 1 ? 1 : mesh.intervalsFor(sol.phases[i].duration, i));
      too_coarse = too_coarse || used[i] < sized.fixed[i];
    }
    if (too_coarse)
    {
      const OcpSolution resized = solve(problem.build(OcpObjective::MinimumTime, 0.0, sized).problem);
      if (!resized.ok())
        return std::numeric_limits<double>::quiet_NaN();
      sol = resized;
    }
    store(cache_key, sol.objective);
    return sol.objective;
  }

  /// Mesh refinement of a solved RTA problem (PlannerOptions::max_mesh_refinements): re-solves on
  /// refineMesh() while the re-integrated arrival misses the fix; keeps the last successful solve.
  void refineUntilReintegrationHolds(const FlightOcp& f, double x_fix_m, double h_fix_m)
  {
    auto misses = [&] {
      const double x_tol =
          std::isfinite(x_fix_m) ? opt.reintegration_distance_tolerance * std::fabs(x_fix_m) : HUGE_VAL;
      return res.reintegration_error_altitude_m > opt.reintegration_altitude_tolerance_m ||
             res.reintegration_error_distance_m > x_tol;
    };
    FlightOcp current = f;
    for (int pass = 0; pass < opt.max_mesh_refinements && misses() && res.solution; ++pass)
    {
      FlightOcp refined = current;
      refined.problem = refineMesh(current.problem, *res.solution, opt.refine_split_fraction);
      const OcpSolution sol = solveWith(refined.problem, res.solution.get(), true, 0);
      res.rta_solve_time_s += sol.solve_time_s;
      if (!sol.ok())
        break;  // the previous, coarser solution stands
      postProcess(refined, sol, x_fix_m, h_fix_m, opt.sample_step_s, res);
      ++res.mesh_refinements;
      current = refined;
    }
  }

  /// The RTA solve and its answer: the post-processed trajectory when Ipopt succeeds; otherwise
  /// INFEASIBLE_RTA if the RTA is before the earliest feasible arrival (computed now if needed),
  /// else Ipopt's status and text.
  template <class Earliest>
  void solveRta(const FlightOcp& f, const OcpSolution* warm, double x_fix_m, double h_fix_m, double rta_s,
                const Earliest& earliest, bool maybe_infeasible)
  {
    auto beforeEarliest = [&] {
      res.earliest_feasible_arrival_s = earliest();
      return std::isfinite(res.earliest_feasible_arrival_s) && rta_s < res.earliest_feasible_arrival_s * (1.0 + 1e-4);
    };
    // An RTA that may be infeasible is tried first with a short leash in Ipopt's feasibility
    // restoration (where infeasible requests end up and feasible grid requests never go): a
    // feasible one is solved at once, without first solving its earliest arrival; one that fails
    // is judged by the earliest arrival, and solved again in full if that says it is feasible.
    OcpSolution sol = solveWith(f.problem, warm, false, maybe_infeasible ? kTentativeRestorationIterations : 0);
    if (maybe_infeasible && !sol.ok() && !beforeEarliest())
      sol = solveWith(f.problem, warm, false, 0);
    res.rta_solve_time_s = sol.solve_time_s;
    res.status = statusOf(sol);
    res.message = sol.message;
    if (sol.ok())
    {
      postProcess(f, sol, x_fix_m, h_fix_m, opt.sample_step_s, res);
      refineUntilReintegrationHolds(f, x_fix_m, h_fix_m);
      return;
    }
    if (beforeEarliest())
    {
      res.status = PlanStatus::InfeasibleRta;
      res.message = "time_to_arrival earlier than the earliest feasible arrival (Ipopt: " + sol.message + ")";
    }
    else
      res.message = "Ipopt: " + sol.message;
  }
};

}  // namespace

TrajectoryResult TrajectoryPlanner::plan(const TrajectoryRequest& request, const TrajectoryResult* warm_start) const
{
  const auto start = std::chrono::steady_clock::now();
  TrajectoryResult res;
  PlanContext ctx(options_, *impl_, res);
  const std::string bad = validateRequest(request, options_);
  if (!bad.empty())
  {
    res.status = PlanStatus::BadRequest;
    res.message = bad;
  }
  else
  {
    std::shared_ptr<const um::VehicleConfig> cfg;
    if (!impl_->lookup(impl_->vehicles, request.vehicle_type, cfg))
    {
      try
      {
        cfg = std::make_shared<um::VehicleConfig>(
            options_.config_dir.empty() ? um::loadVehicleConfig(request.vehicle_type)
                                        : um::loadVehicleConfig(request.vehicle_type, options_.config_dir));
        impl_->store(impl_->vehicles, request.vehicle_type, cfg);
      }
      catch (const std::exception& e)
      {
        res.status = PlanStatus::UnknownVehicle;
        res.message = e.what();
      }
    }
    const ArrivalModel* model = cfg && options_.arrival_models ? options_.arrival_models->find(cfg->type) : nullptr;
    if (cfg && !model)
    {
      res.status = PlanStatus::UnknownVehicle;
      res.message = "vehicle " + request.vehicle_type + " has type '" + cfg->type + "', which no arrival model flies (" +
                    (options_.arrival_models ? options_.arrival_models->listing() : std::string("none")) + ")";
    }
    else if (model)
    {
      try
      {
        // a routed request flies the route's length (validateRequest: distance_to_go 0 or within 1 m of it)
        TrajectoryRequest routed;
        if (!request.route_m.empty())
        {
          routed = request;
          routed.distance_m = routeLength_m(request.route_m);
        }
        const TrajectoryRequest& resolved = request.route_m.empty() ? request : routed;
        const std::unique_ptr<ArrivalProblem> problem = model->resolve(*cfg, resolved, options_);
        ctx.plan(*problem, resolved, warm_start);
      }
      catch (const std::exception& e)
      {
        res.status = PlanStatus::SolverFailed;
        res.message = std::string("exception: ") + e.what();
      }
    }
  }
  res.iterations = ctx.iterations;
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace uam_trajopt
