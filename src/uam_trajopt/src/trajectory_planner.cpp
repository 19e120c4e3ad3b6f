// TrajectoryPlanner: request validation, vehicle loading, CONOP problem set-up, sub-problems
// (NLopt outer problems of docs/conops.md), Ipopt solve, feasibility window, post-processing.
#include <uam_trajopt/trajectory_planner.h>

#include <uam_trajopt/multirotor_ocp.h>
#include <uam_trajopt/tiltwing_ocp.h>
#include <uam_vehicle_models/atmosphere.h>
#include <uam_vehicle_models/vehicle.h>

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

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

const char* phaseName(FlightPhase phase)
{
  switch (phase)
  {
    case FlightPhase::Cruise: return "cruise";
    case FlightPhase::Transition: return "transition";
    case FlightPhase::Hover: return "hover";
    case FlightPhase::Descent: return "descent";
  }
  return "cruise";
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
  if (r.conop < 0 || r.conop >= kNumConops)
    return "conop " + std::to_string(r.conop) + " is not one of 0..5";
  if (r.cruise_mode != static_cast<int>(CruiseMode::ConstantSpeed) &&
      r.cruise_mode != static_cast<int>(CruiseMode::FreeSpeed))
    return "cruise_mode " + std::to_string(r.cruise_mode) + " is not 0 (constant speed) or 1 (free speed)";
  return "";
}

struct TrajectoryPlanner::Impl
{
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const um::VehicleConfig>> vehicles;
  std::map<std::string, double> vertical_descent_s;  // min-energy vertical descent durations
  std::map<std::string, double> earliest_s;          // earliest feasible arrivals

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

std::string keyOf(const std::vector<double>& values, const std::string& prefix)
{
  std::ostringstream s;
  s.precision(12);
  s << prefix;
  for (double v : values)
    s << '|' << v;
  return s.str();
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

}  // namespace

/// Everything that depends on the vehicle kind.
class PlanContext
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
  OcpSolution solve(const OcpProblem& p, const OcpSolution* warm = nullptr, bool warm_from_coarser_mesh = false,
                    int total_restoration_limit = 0)
  {
    SolverOptions so = opt.solver;
    if (total_restoration_limit > 0)
      so.max_total_restoration_iterations = total_restoration_limit;
    so.warm_start = warm;
    so.warm_start_from_coarser_mesh = warm_from_coarser_mesh;
    OcpSolution s = solveOcp(p, so);
    iterations += s.iterations;
    return s;
  }

  /// Answers INFEASIBLE_RTA (with the earliest arrival) for an RTA beyond max_time_to_arrival_s, the
  /// latest feasible arrival; true if it did.
  template <class Earliest>
  bool refuseTooLate(double rta_s, const Earliest& earliest)
  {
    if (rta_s <= opt.max_time_to_arrival_s)
      return false;
    res.status = PlanStatus::InfeasibleRta;
    res.message = "time_to_arrival beyond the latest feasible arrival (max_time_to_arrival_s)";
    res.earliest_feasible_arrival_s = earliest();
    return true;
  }

  /// Earliest feasible arrival [s] of the request with cache key `key`: the objective of the
  /// minimum-time problem build_minimum_time(mesh) (cached per planner), NaN if that solve fails.
  template <class BuildMinimumTime>
  double earliestArrival(const std::string& key, const BuildMinimumTime& build_minimum_time)
  {
    double e = 0.0;
    if (impl.lookup(impl.earliest_s, key, e))
      return e;
    const MeshSizes mesh = meshOf(opt);
    OcpSolution sol = solve(build_minimum_time(mesh).problem);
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
      const OcpSolution resized = solve(build_minimum_time(sized).problem);
      if (!resized.ok())
        return std::numeric_limits<double>::quiet_NaN();
      sol = resized;
    }
    impl.store(impl.earliest_s, key, sol.objective);
    return sol.objective;
  }
};

namespace
{
/// Fill the result from a solved flight problem.
void postProcess(const FlightOcp& f, const OcpSolution& sol, double x_fix_m, double h_fix_m, double step_s,
                 TrajectoryResult& res)
{
  res.phases.clear();
  res.profile.clear();
  res.energy_J = 0.0;
  res.reintegrated_energy_J = 0.0;
  double e0 = 0.0;
  for (size_t i = 0; i < sol.phases.size(); ++i)
  {
    const PhaseSolution& ps = sol.phases[i];
    const PhaseDynamics& dyn = *f.problem.phases[i].dynamics;
    const int nx = dyn.numStates(), nu = dyn.numControls(), nz = dyn.numAlgebraic();
    std::vector<double> out(dyn.numOutputs()), L(ps.states.rows());
    Eigen::VectorXd w(nx + nu + nz);
    const ProfileMapper* mapper = dynamic_cast<const ProfileMapper*>(&dyn);
    auto pointAt = [&](double tau, Eigen::VectorXd& ww) {
      ww.head(nx) = ps.stateAt(tau);
      ww.segment(nx, nu) = ps.controlAt(tau);
      ww.tail(nz) = ps.algebraicAt(tau);
    };
    for (int j = 0; j < ps.states.rows(); ++j)
    {
      w.head(nx) = ps.states.row(j).transpose();
      w.segment(nx, nu) = ps.controls.row(j).transpose();
      w.tail(nz) = ps.algebraic.row(j).transpose();
      dyn.evaluate(w.data(), out.data(), nullptr);
      ProfilePoint pt;
      if (mapper)
        mapper->toProfile(w.data(), out.data(), pt);
      L[j] = mapper ? pt.power : out.back();  // energy = integral of power (without regularization)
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
        const Eigen::VectorXd y = ww.head(nx);
        if (mapper)
          mapper->toProfile(ww.data(), out.data(), pt);
        else
        {
          pt.x = y(0);
          pt.h = y(1);
          pt.vx = y(2);
          pt.vh = y(3);
          pt.pitch = ww(nx);
          pt.thrust = ww(nx + 1);
          pt.power = out.back();
        }
        pt.energy = e0 + energyWithin(ps, L, tau);
        pt.phase = f.kinds[i];
        pt.collocation = colloc;
        res.profile.push_back(pt);
      };
      for (int j = 0; j < ps.states.rows(); ++j)
      {
        w.head(nx) = ps.states.row(j).transpose();
        w.segment(nx, nu) = ps.controls.row(j).transpose();
        w.tail(nz) = ps.algebraic.row(j).transpose();
        emit((ps.time[j] - ps.start_time) / ps.duration, true, w);
      }
      if (step_s > 0.0)
        for (double t = std::ceil(ps.start_time / step_s) * step_s; t < ps.start_time + ps.duration; t += step_s)
        {
          const double tau = (t - ps.start_time) / ps.duration;
          pointAt(tau, w);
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
    const ProfileMapper* mapper = dynamic_cast<const ProfileMapper*>(f.problem.phases[f.tod_phase].dynamics.get());
    res.tod_x_m = mapper ? mapper->alongTrack(sol.phases[f.tod_phase], 0) : sol.phases[f.tod_phase].states(0, 0);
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
    const ProfileMapper* mapper = dynamic_cast<const ProfileMapper*>(f.problem.phases[i].dynamics.get());
    double x = 0.0, h = 0.0;
    const Eigen::VectorXd& y = sol.phases[i].reintegrated_final_state;
    if (mapper)
      mapper->alongTrackAltitude(y, x, h);
    else
    {
      x = y(0);
      h = y.size() > 1 ? y(1) : 0.0;
    }
    if (!mapper || mapper->carriesAlongTrack())
      x_end = x;
    if (!mapper || mapper->carriesAltitude())
      h_end = h;
  }
  res.reintegration_error_distance_m = std::isfinite(x_fix_m) ? std::fabs(x_end - x_fix_m) : 0.0;
  res.reintegration_error_altitude_m = std::fabs(h_end - h_fix_m);
  res.solution = std::make_shared<OcpSolution>(sol);
}

PlanStatus statusOf(const OcpSolution& s)
{
  if (s.ok())
    return PlanStatus::Optimal;
  if (s.status == SolveStatus::TimeLimit)
    return PlanStatus::TimeLimit;
  return PlanStatus::SolverFailed;
}

/// build(mesh), or, with a warm start, build on the warm start's mesh (its intervals per phase and,
/// refined, their lengths): the structure is the same, so Ipopt's primal-dual warm start applies.
template <class Build>
FlightOcp onMeshOf(const OcpSolution* warm_start, MeshSizes mesh, const Build& build)
{
  if (warm_start)
    mesh.fixed = intervalsOf(*warm_start);
  FlightOcp f = build(mesh);
  if (warm_start)
    inheritMesh(f.problem, *warm_start);
  return f;
}

/// Mesh refinement of a solved RTA problem (PlannerOptions::max_mesh_refinements): re-solves on
/// refineMesh() while the re-integrated arrival misses the fix; keeps the last successful solve.
void refineUntilReintegrationHolds(PlanContext& ctx, const FlightOcp& f, double x_fix_m, double h_fix_m)
{
  TrajectoryResult& res = ctx.res;
  const PlannerOptions& o = ctx.opt;
  auto misses = [&] {
    const double x_tol = std::isfinite(x_fix_m) ? o.reintegration_distance_tolerance * std::fabs(x_fix_m) : HUGE_VAL;
    return res.reintegration_error_altitude_m > o.reintegration_altitude_tolerance_m ||
           res.reintegration_error_distance_m > x_tol;
  };
  FlightOcp current = f;
  for (int pass = 0; pass < o.max_mesh_refinements && misses() && res.solution; ++pass)
  {
    FlightOcp refined = current;
    refined.problem = refineMesh(current.problem, *res.solution, o.refine_split_fraction);
    const OcpSolution sol = ctx.solve(refined.problem, res.solution.get(), true);
    res.rta_solve_time_s += sol.solve_time_s;
    if (!sol.ok())
      break;  // the previous, coarser solution stands
    postProcess(refined, sol, x_fix_m, h_fix_m, o.sample_step_s, res);
    ++res.mesh_refinements;
    current = refined;
  }
}

/// Restoration iterations (in all) that end a tentative RTA solve (solveRta, maybe_infeasible).
/// Infeasible fixed-pitch requests went in and out of restoration for 195-245 iterations before
/// they first stayed there 5 in a row (CONOP 0 at 21-23 min; 18-44 restoration iterations in all);
/// no feasible grid request enters restoration.
constexpr int kTentativeRestorationIterations = 5;

/// The RTA solve and its answer: the post-processed trajectory when Ipopt succeeds; otherwise
/// INFEASIBLE_RTA if the RTA is before the earliest feasible arrival (computed now if needed),
/// else Ipopt's status and text.
template <class Earliest>
void solveRta(PlanContext& ctx, const FlightOcp& f, const OcpSolution* warm, double x_fix_m, double h_fix_m,
              double rta_s, const Earliest& earliest, bool maybe_infeasible = false)
{
  TrajectoryResult& res = ctx.res;
  auto beforeEarliest = [&] {
    res.earliest_feasible_arrival_s = earliest();
    return std::isfinite(res.earliest_feasible_arrival_s) && rta_s < res.earliest_feasible_arrival_s * (1.0 + 1e-4);
  };
  // An RTA that may be infeasible is tried first with a short leash in Ipopt's feasibility
  // restoration (where infeasible requests end up and feasible grid requests never go): a
  // feasible one is solved at once, without first solving its earliest arrival; one that fails
  // is judged by the earliest arrival, and solved again in full if that says it is feasible.
  OcpSolution sol = ctx.solve(f.problem, warm, false, maybe_infeasible ? kTentativeRestorationIterations : 0);
  if (maybe_infeasible && !sol.ok() && !beforeEarliest())
    sol = ctx.solve(f.problem, warm);
  res.rta_solve_time_s = sol.solve_time_s;
  res.status = statusOf(sol);
  res.message = sol.message;
  if (sol.ok())
  {
    postProcess(f, sol, x_fix_m, h_fix_m, ctx.opt.sample_step_s, res);
    refineUntilReintegrationHolds(ctx, f, x_fix_m, h_fix_m);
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

// ---------------------------------------------------------------------------------- multirotor
struct MultirotorSetup
{
  std::shared_ptr<const um::MultirotorModel> model;
  MultirotorMission mission;
  std::string bad;  // BAD_REQUEST reason
};

MultirotorSetup setupMultirotor(const um::VehicleConfig& cfg, const TrajectoryRequest& r, const PlannerOptions& o)
{
  MultirotorSetup s;
  const um::MultirotorParams& p = cfg.multirotor();
  s.model = std::make_shared<um::MultirotorModel>(p);
  MultirotorMission& m = s.mission;
  m.distance_m = r.distance_m > 0 ? r.distance_m : p.default_distance_m;
  m.initial_altitude_m = r.initial_altitude_m > 0 ? r.initial_altitude_m : p.default_cruise_altitude_m;
  m.final_altitude_m = r.final_altitude_m > 0 ? r.final_altitude_m : p.default_final_altitude_m;
  m.pitch_max_rad = (r.fixed_pitch ? p.pitch_max_fixed_deg : p.pitch_max_deg) * M_PI / 180.0;
  m.tod_glide_angle_rad = o.tod_glide_angle_deg * M_PI / 180.0;
  double nominal = p.cruise_speed_mps;
  if (r.fixed_pitch)
    nominal = std::min(nominal, o.fixed_pitch_speed_margin * s.model->maxLevelSpeed(m.pitch_max_rad, m.initial_altitude_m));
  m.nominal_speed_mps = nominal;
  m.initial_speed_mps = r.initial_speed_mps > 0 ? r.initial_speed_mps : nominal;
  const double vmax = p.vmo_mps;  // above the max ground speed only to slow down from it
  if (m.initial_altitude_m > p.altitude_max_m || m.initial_altitude_m < p.altitude_min_m)
    s.bad = "initial_altitude " + std::to_string(m.initial_altitude_m) + " m outside the vehicle's altitude bounds";
  else if (m.final_altitude_m > m.initial_altitude_m)
    s.bad = "final_altitude above initial_altitude (an arrival descends)";
  else if (m.initial_speed_mps > vmax * (1.0 + 1e-9))
    s.bad = "initial_speed " + std::to_string(m.initial_speed_mps) + " m/s above the vehicle's VMO " +
            std::to_string(vmax);
  else if (r.fixed_pitch && m.initial_speed_mps > s.model->maxLevelSpeed(m.pitch_max_rad, m.initial_altitude_m) &&
           r.conop != static_cast<int>(Conop::Free))
    s.bad = "initial_speed above the maximum level speed with the fixed-pitch bound";
  else if ((r.conop == static_cast<int>(Conop::FixedTod) || r.conop == static_cast<int>(Conop::Split)) &&
           m.distance_m <= m.fixedTodDistance())
    s.bad = "distance_to_go shorter than the 3 deg TOD distance " + std::to_string(m.fixedTodDistance()) + " m";
  const double a_dec = um::kGravity_mps2 * std::tan(m.pitch_max_rad);
  const double stopping_m = m.initial_speed_mps * m.initial_speed_mps / (2.0 * std::max(1e-3, a_dec));
  if (s.bad.empty() && m.distance_m < stopping_m)
    s.bad = "distance_to_go " + std::to_string(m.distance_m) + " m shorter than the " + std::to_string(stopping_m) +
            " m needed to stop from initial_speed " + std::to_string(m.initial_speed_mps) + " m/s at the pitch bound";
  m.transition_s = o.transition_time_factor * m.initial_speed_mps / std::max(1e-3, a_dec);
  return s;
}

/// Minimum-energy vertical descent duration h0 -> hf (docs/conops.md, CONOPs 3 and 4): Ipopt gives the
/// fastest feasible descent T_min; NLopt (COBYLA, bounded) minimizes E(T) over
/// [1.02 T_min, 3 T_min], E(T) an Ipopt solve with fixed duration T.
double minimumEnergyVerticalDescent(PlanContext& ctx, const MultirotorSetup& s, const std::string& vehicle,
                                    std::string& error)
{
  const std::string key = keyOf({s.mission.initial_altitude_m, s.mission.final_altitude_m}, vehicle);
  double cached = 0.0;
  if (ctx.impl.lookup(ctx.impl.vertical_descent_s, key, cached))
    return cached;
  const MeshSizes intervals = meshOf(ctx.opt);
  const FlightOcp fastest = buildVerticalDescent(s.model, s.mission, OcpObjective::MinimumTime, 0.0, intervals);
  const OcpSolution tmin = ctx.solve(fastest.problem);
  if (!tmin.ok())
  {
    error = std::string("fastest vertical descent: ") + tmin.message;
    return -1.0;
  }
  const double t_min = tmin.phases[0].duration;
  // the minimum-time mesh for every duration tried: each solve warm-starts from the one before
  // directly (primal-dual), the first from the minimum-time solution
  MeshSizes energy_mesh = intervals;
  energy_mesh.fixed = intervalsOf(tmin);
  std::shared_ptr<OcpSolution> last = std::make_shared<OcpSolution>(tmin);
  auto energyOf = [&](double T) -> double {
    const FlightOcp e = buildVerticalDescent(s.model, s.mission, OcpObjective::Energy, T, energy_mesh);
    const OcpSolution sol = ctx.solve(e.problem, last ? last.get() : nullptr);
    if (!sol.ok())
      return 1e30;
    last = std::make_shared<OcpSolution>(sol);
    return sol.objective;
  };
  struct Data
  {
    std::function<double(double)>* f;
  };
  std::function<double(double)> fun = energyOf;
  Data data{&fun};
  nlopt::opt opt(nlopt::LN_COBYLA, 1);
  opt.set_lower_bounds(std::vector<double>{1.02 * t_min});
  opt.set_upper_bounds(std::vector<double>{3.0 * t_min});
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* d) -> double {
        return (*static_cast<Data*>(d)->f)(x[0]);
      },
      &data);
  opt.set_xtol_abs(0.5);
  opt.set_maxeval(25);
  // from the fastest allowed descent: E(T) rises with T for the EHang (hover power dominates), so
  // COBYLA stops after three solves (113 -> 91 Ipopt iterations with the fastest descent included)
  opt.set_initial_step(0.05 * t_min);
  std::vector<double> x{1.02 * t_min};
  double best = 0.0;
  try
  {
    opt.optimize(x, best);
  }
  catch (const std::exception& e)
  {
    error = std::string("NLopt (vertical descent duration): ") + e.what();
    return -1.0;
  }
  ctx.impl.store(ctx.impl.vertical_descent_s, key, x[0]);
  return x[0];
}

std::string multirotorKey(const TrajectoryRequest& r, const MultirotorMission& m)
{
  return keyOf({static_cast<double>(r.conop), r.fixed_pitch ? 1.0 : 0.0, m.distance_m, m.initial_altitude_m,
                m.final_altitude_m, m.initial_speed_mps},
               r.vehicle_type);
}

void planMultirotor(PlanContext& ctx, const um::VehicleConfig& cfg, const TrajectoryRequest& r,
                    const TrajectoryResult* warm)
{
  TrajectoryResult& res = ctx.res;
  MultirotorSetup s = setupMultirotor(cfg, r, ctx.opt);
  res.distance_m = s.mission.distance_m;
  res.initial_altitude_m = s.mission.initial_altitude_m;
  res.final_altitude_m = s.mission.final_altitude_m;
  res.cruise_speed_mps = s.mission.nominal_speed_mps;
  if (!s.bad.empty())
  {
    res.status = PlanStatus::BadRequest;
    res.message = s.bad;
    return;
  }
  const Conop conop = static_cast<Conop>(r.conop);
  if (conop == Conop::CruiseAbsorbs || conop == Conop::HoverAbsorbs)
  {
    std::string error;
    s.mission.vertical_descent_s = minimumEnergyVerticalDescent(ctx, s, r.vehicle_type, error);
    if (s.mission.vertical_descent_s < 0)
    {
      res.status = PlanStatus::SolverFailed;
      res.message = error;
      return;
    }
  }
  res.latest_feasible_arrival_s = ctx.opt.max_time_to_arrival_s;
  const MeshSizes mesh = meshOf(ctx.opt);
  const std::string key = multirotorKey(r, s.mission);
  auto earliest = [&]() {
    return ctx.earliestArrival(
        key, [&](const MeshSizes& m) {
          return buildMultirotorConop(s.model, s.mission, conop, OcpObjective::MinimumTime, 0.0, m);
        });
  };
  const double rta = r.time_to_arrival_s;
  if (ctx.refuseTooLate(rta, earliest))
    return;
  const double vmax = std::max(std::min(cfg.multirotor().ground_speed_max_mps, cfg.multirotor().vmo_mps),
                               s.mission.initial_speed_mps);
  const double lower_bound = s.mission.distance_m / vmax;
  // A fixed TOD (CONOPs 2, 5) leaves the descent a fixed distance and altitude: in the descent
  // flow state (V sin(alpha) <= 0) gravity must pay the drag, -V_h >= D_x V_x / (m g), so a fast
  // descent needs more altitude than there is and early RTAs are infeasible. The earliest arrival
  // (one min-time solve, cached per geometry) answers those at once instead of Ipopt failing slowly.
  const bool fixed_tod = conop == Conop::FixedTod || conop == Conop::Split;
  // Within 25 % of the time at the fastest level speed (far below VMO with fixed pitch) an RTA may be
  // infeasible, and Ipopt takes seconds to find that out in its restoration phase (fixed pitch, CONOP
  // 0 at 21 min: 6 s): such an RTA is solved tentatively (solveRta), the earliest arrival only if
  // that fails.
  const double level_speed =
      std::min(vmax, s.model->maxLevelSpeed(s.mission.pitch_max_rad, s.mission.initial_altitude_m));
  const bool near_fastest = rta < 1.25 * s.mission.distance_m / std::max(1.0, level_speed);
  if (ctx.opt.always_compute_earliest || fixed_tod || rta < lower_bound)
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
  const FlightOcp f = onMeshOf(ws, mesh, [&](const MeshSizes& m) {
    return buildMultirotorConop(s.model, s.mission, conop, OcpObjective::Energy, rta, m);
  });
  OcpSolution coarse;
  if (!ws && ctx.opt.coarse_mesh_factor > 1.0)
  {
    // mesh continuation: a solve on a coarser mesh, interpolated, starts the fine solve
    MeshSizes coarse_mesh = mesh;
    coarse_mesh.target_interval_s *= ctx.opt.coarse_mesh_factor;
    coarse_mesh.min_intervals = std::max(3, static_cast<int>(mesh.min_intervals / ctx.opt.coarse_mesh_factor));
    coarse = ctx.solve(buildMultirotorConop(s.model, s.mission, conop, OcpObjective::Energy, rta, coarse_mesh).problem);
    if (coarse.ok())
      ws = &coarse;
  }
  solveRta(ctx, f, ws, s.mission.distance_m, s.mission.final_altitude_m, rta, earliest,
           near_fastest && !std::isfinite(res.earliest_feasible_arrival_s));
}

}  // namespace

namespace
{
/// Phantom mission (docs/vehicle_models.md): accelerate, level cruise at constant ground speed, decelerate.
void planMission(PlanContext& ctx, const um::VehicleConfig& cfg, const TrajectoryRequest& r)
{
  TrajectoryResult& res = ctx.res;
  const um::MultirotorParams& p = cfg.multirotor();
  auto model = std::make_shared<um::MultirotorModel>(p);
  const double h = r.initial_altitude_m > 0 ? r.initial_altitude_m : p.default_cruise_altitude_m;
  const double v = r.cruise_speed_mps > 0 ? r.cruise_speed_mps : p.cruise_speed_mps;
  const double end_speed = 0.1;
  const double vmax = std::min(p.ground_speed_max_mps, p.vmo_mps);
  res.initial_altitude_m = res.final_altitude_m = h;
  res.cruise_speed_mps = v;
  if (v <= end_speed || v > vmax)
  {
    res.status = PlanStatus::BadRequest;
    res.message = "cruise_speed " + std::to_string(v) + " m/s outside (0.1, " + std::to_string(vmax) + "]";
    return;
  }
  if (h > p.altitude_max_m)
  {
    res.status = PlanStatus::BadRequest;
    res.message = "initial_altitude above the vehicle's altitude bound";
    return;
  }
  const FlightOcp f = buildConstantSpeedMission(model, h, end_speed, v, r.time_to_arrival_s, meshOf(ctx.opt));
  const OcpSolution sol = ctx.solve(f.problem);
  res.rta_solve_time_s = sol.solve_time_s;
  res.status = statusOf(sol);
  res.message = sol.ok() ? sol.message : "Ipopt: " + sol.message;
  if (sol.ok())
  {
    const double range = sol.phases.back().states(sol.phases.back().states.rows() - 1, 0);
    res.distance_m = range;
    postProcess(f, sol, range, h, ctx.opt.sample_step_s, res);
  }
}

/// Vahana arrival (docs/vehicle_models.md): constant or free cruise speed, hover absorbs the remaining delay.
void planTiltWing(PlanContext& ctx, const um::VehicleConfig& cfg, const TrajectoryRequest& r,
                  const TrajectoryResult* warm)
{
  TrajectoryResult& res = ctx.res;
  const um::TiltWingParams& p = cfg.tiltWing();
  auto model = std::make_shared<um::TiltWingModel>(p);
  TiltWingMission m;
  m.distance_m = r.distance_m > 0 ? r.distance_m : p.default_distance_m;
  m.initial_altitude_m = r.initial_altitude_m > 0 ? r.initial_altitude_m : p.default_cruise_altitude_m;
  m.final_altitude_m = r.final_altitude_m > 0 ? r.final_altitude_m : p.default_final_altitude_m;
  m.constant_speed = r.cruise_mode == static_cast<int>(CruiseMode::ConstantSpeed);
  const double speed = m.constant_speed ? r.cruise_speed_mps : r.initial_speed_mps;
  m.initial_speed_mps = speed > 0 ? speed : p.cruise_speed_mps;
  res.distance_m = m.distance_m;
  res.initial_altitude_m = m.initial_altitude_m;
  res.final_altitude_m = m.final_altitude_m;
  res.cruise_speed_mps = m.initial_speed_mps;
  const double vmax = std::min(p.cruise_speed_max_mps, p.vmo_mps);
  std::string bad;
  if (m.initial_speed_mps < p.cruise_speed_min_mps - 1e-9 || m.initial_speed_mps > vmax + 1e-9)
    bad = (m.constant_speed ? "cruise_speed " : "initial_speed ") + std::to_string(m.initial_speed_mps) +
          " m/s outside the cruise speed bounds [" + std::to_string(p.cruise_speed_min_mps) + ", " +
          std::to_string(vmax) + "]";
  else if (m.final_altitude_m > m.initial_altitude_m)
    bad = "final_altitude above initial_altitude (an arrival descends)";
  else if (m.initial_altitude_m > p.altitude_max_m)
    bad = "initial_altitude above the vehicle's altitude bound";
  else if (m.distance_m <= model->transitionDistance_m(m.initial_speed_mps, m.initial_altitude_m))
    bad = "distance_to_go shorter than the transition distance";
  if (!bad.empty())
  {
    res.status = PlanStatus::BadRequest;
    res.message = bad;
    return;
  }
  res.latest_feasible_arrival_s = ctx.opt.max_time_to_arrival_s;
  const MeshSizes mesh = meshOf(ctx.opt);
  const std::string key = keyOf({static_cast<double>(r.cruise_mode), m.distance_m, m.initial_altitude_m,
                                 m.final_altitude_m, m.initial_speed_mps},
                                r.vehicle_type);
  auto earliest = [&]() {
    return ctx.earliestArrival(key,
                               [&](const MeshSizes& sizes) {
                                 return buildTiltWingArrival(model, m, OcpObjective::MinimumTime, 0.0, sizes);
                               });
  };
  const double rta = r.time_to_arrival_s;
  if (ctx.refuseTooLate(rta, earliest))
    return;
  if (ctx.opt.always_compute_earliest || rta < m.distance_m / vmax)
  {
    res.earliest_feasible_arrival_s = earliest();
    if (rta < m.distance_m / vmax ||
        (std::isfinite(res.earliest_feasible_arrival_s) && rta < res.earliest_feasible_arrival_s))
    {
      res.status = PlanStatus::InfeasibleRta;
      res.message = "time_to_arrival earlier than the earliest feasible arrival";
      return;
    }
  }
  res.warm_start_key = key;
  const OcpSolution* ws = (warm && warm->solution && warm->warm_start_key == key) ? warm->solution.get() : nullptr;
  const FlightOcp f = onMeshOf(ws, mesh, [&](const MeshSizes& sizes) {
    return buildTiltWingArrival(model, m, OcpObjective::Energy, rta, sizes);
  });
  solveRta(ctx, f, ws, m.distance_m, m.final_altitude_m, rta, earliest);
}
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
    if (cfg)
    {
      try
      {
        if (cfg->isMultirotor() && request.fixed_duration_mission)
          planMission(ctx, *cfg, request);
        else if (cfg->isMultirotor())
          planMultirotor(ctx, *cfg, request, warm_start);
        else
          planTiltWing(ctx, *cfg, request, warm_start);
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
