// Battery feasibility of an arrival: planned power profiles (cached) through the pack's Monte Carlo.
#include <uam_trajopt/arrival_assessment.h>
#include <uam_trajopt/along_track_wind.h>
#include <uam_trajopt/route_geometry.h>

#include <uam_vehicle_models/feasibility.h>
#include <uam_vehicle_models/vehicle.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;

namespace
{
void require(bool ok, const char* field, const std::string& rule, double value)
{
  if (!ok)
  {
    std::ostringstream s;
    s << "ArrivalAssessorParams::" << field << " must be " << rule << " (got " << value << ")";
    throw std::invalid_argument(s.str());
  }
}

bool positiveFinite(double v)
{
  return std::isfinite(v) && v > 0.0;
}

double roundTo(double value, double step)
{
  return std::round(value / step) * step;
}

std::string number(double v)
{
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string fixed(double v, int digits)
{
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}
}  // namespace

const char* toString(AssessmentStatus status)
{
  switch (status)
  {
    case AssessmentStatus::Ok:
      return "OK";
    case AssessmentStatus::NoFeasibleArrival:
      return "NO_FEASIBLE_ARRIVAL";
    case AssessmentStatus::SolverFailed:
      return "SOLVER_FAILED";
    case AssessmentStatus::BadRequest:
      return "BAD_REQUEST";
    case AssessmentStatus::UnknownVehicle:
      return "UNKNOWN_VEHICLE";
    case AssessmentStatus::NoPack:
      return "NO_PACK";
  }
  return "UNKNOWN";
}

AssessmentStatus assessmentStatusOf(PlanStatus plan_status)
{
  return plan_status == PlanStatus::BadRequest       ? AssessmentStatus::BadRequest
         : plan_status == PlanStatus::UnknownVehicle ? AssessmentStatus::UnknownVehicle
                                                     : AssessmentStatus::SolverFailed;
}

void ArrivalAssessorParams::validate() const
{
  require(positiveFinite(grid_step_s), "grid_step_s", "positive and finite", grid_step_s);
  require(positiveFinite(latest_tolerance_s), "latest_tolerance_s", "positive and finite", latest_tolerance_s);
  require(max_grid_points >= 2, "max_grid_points", ">= 2", max_grid_points);
  require(positiveFinite(distance_rounding_m), "distance_rounding_m", "positive and finite", distance_rounding_m);
  require(positiveFinite(altitude_rounding_m), "altitude_rounding_m", "positive and finite", altitude_rounding_m);
  require(positiveFinite(speed_rounding_mps), "speed_rounding_mps", "positive and finite", speed_rounding_mps);
  require(positiveFinite(time_rounding_s), "time_rounding_s", "positive and finite", time_rounding_s);
  require(max_cached_trajectories >= 1, "max_cached_trajectories", ">= 1",
          static_cast<double>(max_cached_trajectories));
  require(std::isfinite(monte_carlo_dt_s) && monte_carlo_dt_s > 0.0 && monte_carlo_dt_s <= 1.0, "monte_carlo_dt_s",
          "in (0, 1] s", monte_carlo_dt_s);
  require(positiveFinite(max_margin_s), "max_margin_s", "positive and finite", max_margin_s);
  require(threads >= 1 && threads <= 64, "threads", "in [1, 64]", threads);
}

/// Per-request state: the pack, the Monte Carlo parameters and the optimizer calls made.
struct ArrivalAssessor::Context
{
  std::shared_ptr<const um::BatteryPack> pack;
  um::FeasibilityParams feasibility;
  std::uint64_t seed = 1;
  std::atomic<int> optimizer_calls{0};
  std::atomic<int> monte_carlo_runs{0};
};

ArrivalAssessor::ArrivalAssessor(const TrajectoryPlanner& planner, ArrivalAssessorParams params)
  : planner_(planner), params_(std::move(params))
{
  params_.validate();
}

std::string ArrivalAssessor::validateBatteryInput(const AssessmentRequest& r, bool require_soc)
{
  const std::pair<const char*, double> fields[] = {{"state_of_charge", r.state_of_charge},
                                                   {"state_of_charge_std", r.state_of_charge_std},
                                                   {"reserve_soc", r.reserve_soc},
                                                   {"required_probability", r.required_probability}};
  for (const auto& f : fields)
    if (!std::isfinite(f.second))
      return std::string(f.first) + " is not a finite number";
  if (require_soc || r.state_of_charge != 0.0)
    if (!(r.state_of_charge > 0.0 && r.state_of_charge <= 1.0))
      return "state_of_charge must be in (0, 1], got " + number(r.state_of_charge);
  if (!(r.state_of_charge_std >= 0.0 && r.state_of_charge_std < 0.5))
    return "state_of_charge_std must be in [0, 0.5) (0 = pack default), got " + number(r.state_of_charge_std);
  if (!(r.reserve_soc >= 0.0 && r.reserve_soc < 1.0))
    return "reserve_soc must be in [0, 1) (0 = pack default), got " + number(r.reserve_soc);
  if (!(r.required_probability >= 0.0 && r.required_probability <= 1.0))
    return "required_probability must be in [0, 1] (0 = pack default), got " + number(r.required_probability);
  try
  {
    um::validateInitialCellDistribution(r.initial_cell);
  }
  catch (const std::invalid_argument& e)
  {
    return std::string("cell_state: ") + e.what();
  }
  return "";
}

um::FeasibilityParams ArrivalAssessor::feasibilityFor(const um::BatteryPack& pack, const AssessmentRequest& request)
{
  um::FeasibilityParams f = pack.params().feasibility;
  f.initial_charge_mean = request.state_of_charge;
  if (request.state_of_charge_std > 0.0)
    f.initial_charge_std = request.state_of_charge_std;
  if (request.reserve_soc > 0.0)
    f.reserve_soc = request.reserve_soc;
  if (request.required_probability > 0.0)
    f.required_probability = request.required_probability;
  return f;
}

um::LoadProfile ArrivalAssessor::powerProfile(const std::vector<ProfilePoint>& profile)
{
  um::LoadProfile load;
  load.kind = um::LoadKind::Power;
  for (std::size_t k = 0; k < profile.size(); ++k)
  {
    if (!load.time_s.empty() && !(profile[k].t > load.time_s.back()))
      continue;  // a collocation point on a sample time
    if (!load.value.empty())
      load.value.back() = 0.5 * (load.value.back() + profile[k].power);
    load.time_s.push_back(profile[k].t);
    load.value.push_back(profile[k].power);
  }
  return load;
}

std::shared_ptr<const um::BatteryPack> ArrivalAssessor::pack(const std::string& vehicle, AssessmentStatus& status,
                                                             std::string& message, um::MissionDefaults* defaults) const
{
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    auto it = packs_.find(vehicle);
    if (it != packs_.end())
    {
      if (defaults)
        *defaults = mission_defaults_.at(vehicle);
      return it->second;
    }
  }
  um::VehicleConfig config;
  try
  {
    const std::string& dir = planner_.options().config_dir;
    config = dir.empty() ? um::loadVehicleConfig(vehicle) : um::loadVehicleConfig(vehicle, dir);
  }
  catch (const std::exception& e)
  {
    status = AssessmentStatus::UnknownVehicle;
    message = e.what();
    return nullptr;
  }
  if (!config.pack)
  {
    status = AssessmentStatus::NoPack;
    message = "vehicle '" + vehicle + "' has no pack_* block (" + config.source + ")";
    return nullptr;
  }
  auto built = std::make_shared<const um::BatteryPack>(*config.pack);
  if (defaults)
    *defaults = um::missionDefaults(config);
  std::lock_guard<std::mutex> lock(cache_mutex_);
  mission_defaults_.emplace(vehicle, um::missionDefaults(config));
  return packs_.emplace(vehicle, built).first->second;
}

TrajectoryRequest ArrivalAssessor::rounded(const TrajectoryRequest& request, const um::MissionDefaults& defaults) const
{
  TrajectoryRequest r = request;
  if (r.distance_m == 0.0)
    r.distance_m = defaults.distance_m;
  if (r.initial_altitude_m == 0.0)
    r.initial_altitude_m = defaults.cruise_altitude_m;
  if (r.final_altitude_m == 0.0)
    r.final_altitude_m = defaults.final_altitude_m;
  if (r.route_m.empty())  // a route's length is its distance (validateRequest)
    r.distance_m = roundTo(r.distance_m, params_.distance_rounding_m);
  r.initial_altitude_m = roundTo(r.initial_altitude_m, params_.altitude_rounding_m);
  r.final_altitude_m = roundTo(r.final_altitude_m, params_.altitude_rounding_m);
  r.initial_speed_mps = roundTo(r.initial_speed_mps, params_.speed_rounding_mps);
  r.cruise_speed_mps = roundTo(r.cruise_speed_mps, params_.speed_rounding_mps);
  r.approach_bearing_rad = 0.0;  // placement only
  r.start_time_s = 0.0;          // the profile is relative to the start
  return r;
}

std::string ArrivalAssessor::geometryKey(const TrajectoryRequest& r) const
{
  std::ostringstream key;
  key.precision(12);
  key << r.vehicle_type << '|' << r.conop << '|' << r.fixed_pitch << '|' << r.cruise_mode << '|'
      << r.cruise_speed_mps << '|' << r.distance_m << '|' << r.initial_altitude_m << '|' << r.initial_speed_mps << '|'
      << r.final_altitude_m;
  if (!r.route_m.empty())
    key << '|' << routeKey(r.route_m);
  if (r.wind)  // the tailwind profile along the track flown (along_track_wind.h)
    key << '|'
        << (r.route_m.empty() ? alongTrackWindOf(r.wind, r.approach_bearing_rad, r.distance_m)
                              : alongTrackWindOfRoute(r.wind, r.route_m))
               .key;
  return key.str();
}

ArrivalAssessor::Window ArrivalAssessor::window(const TrajectoryRequest& rounded_request, Context& context) const
{
  const std::string key = geometryKey(rounded_request);
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    auto it = windows_.find(key);
    if (it != windows_.end())
      return it->second;
  }
  // An RTA below every lower bound: the planner answers InfeasibleRta with the earliest feasible arrival.
  TrajectoryRequest probe = rounded_request;
  probe.time_to_arrival_s = params_.time_rounding_s;
  const TrajectoryResult res = planner_.plan(probe);
  ++context.optimizer_calls;
  Window w;
  w.status = res.status;
  w.message = res.message;
  w.earliest_s = res.earliest_feasible_arrival_s;
  w.latest_s = res.latest_feasible_arrival_s;
  const bool known = res.status == PlanStatus::InfeasibleRta && std::isfinite(w.earliest_s) &&
                     std::isfinite(w.latest_s) && w.latest_s >= w.earliest_s;
  if (!known)
  {
    if (res.status == PlanStatus::Optimal || res.status == PlanStatus::InfeasibleRta)
    {
      w.status = PlanStatus::SolverFailed;
      w.message = "no earliest feasible arrival for this vehicle and CONOP (" + std::string(toString(res.status)) +
                  ": " + res.message + ")";
    }
    return w;  // failures are not cached: a later call may succeed
  }
  std::lock_guard<std::mutex> lock(cache_mutex_);
  windows_[key] = w;
  return w;
}

std::shared_ptr<const ArrivalAssessor::PlannedProfile>
ArrivalAssessor::planned(const TrajectoryRequest& rounded_request, double time_to_arrival_s, Context& context) const
{
  TrajectoryRequest r = rounded_request;
  r.time_to_arrival_s = time_to_arrival_s;
  const std::string key = geometryKey(r) + '|' + number(time_to_arrival_s);
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    auto it = profiles_.find(key);
    if (it != profiles_.end())
      return it->second;
  }
  const TrajectoryResult res = planner_.plan(r);
  ++context.optimizer_calls;
  auto p = std::make_shared<PlannedProfile>();
  p->status = res.status;
  p->message = res.message;
  if (res.status == PlanStatus::Optimal && !res.profile.empty())
  {
    p->energy_J = res.energy_J;
    p->load = powerProfile(res.profile);
  }
  std::lock_guard<std::mutex> lock(cache_mutex_);
  auto inserted = profiles_.emplace(key, p);
  if (inserted.second)
  {
    profile_order_.push_back(key);
    while (profiles_.size() > params_.max_cached_trajectories)
    {
      profiles_.erase(profile_order_.front());
      profile_order_.pop_front();
    }
  }
  return inserted.first->second;
}

std::size_t ArrivalAssessor::cachedTrajectories() const
{
  std::lock_guard<std::mutex> lock(cache_mutex_);
  return profiles_.size();
}

ArrivalAssessment ArrivalAssessor::assess(const AssessmentRequest& request) const
{
  return run(request, true);
}

ArrivalAssessment ArrivalAssessor::run(const AssessmentRequest& request, bool evaluate) const
{
  const auto wall_start = std::chrono::steady_clock::now();
  ArrivalAssessment out;
  auto finish = [&](AssessmentStatus status, const std::string& message) {
    out.status = status;
    out.message = message;
    out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return out;
  };
  std::string bad = validateBatteryInput(request, true);
  if (bad.empty() && request.trajectory.fixed_duration_mission)
    bad = "fixed_duration_mission: a mission has no arrival to assess";
  if (bad.empty() && !(std::isfinite(request.trajectory.time_to_arrival_s) && request.trajectory.time_to_arrival_s >= 0))
    bad = "time_to_arrival must be >= 0 (0 = none), got " + number(request.trajectory.time_to_arrival_s);
  if (bad.empty())
  {
    TrajectoryRequest probe = request.trajectory;
    probe.time_to_arrival_s = std::max(probe.time_to_arrival_s, params_.time_rounding_s);
    bad = validateRequest(probe, planner_.options());
  }
  if (!bad.empty())
    return finish(AssessmentStatus::BadRequest, bad);

  Context context;
  AssessmentStatus pack_status = AssessmentStatus::Ok;
  std::string pack_message;
  um::MissionDefaults defaults;
  context.pack = pack(request.trajectory.vehicle_type, pack_status, pack_message, &defaults);
  if (!context.pack)
    return finish(pack_status, pack_message);
  if (!request.initial_cell.empty() && context.pack->params().cell_model != "electrochem")
    return finish(AssessmentStatus::BadRequest, "cell_state given, but the pack of " + request.trajectory.vehicle_type +
                                                    " has the " + context.pack->params().cell_model + " cell model");
  context.feasibility = feasibilityFor(*context.pack, request);
  context.seed = request.seed != 0 ? request.seed : params_.default_seed;
  out.reserve_soc = context.feasibility.reserve_soc;
  out.required_probability = context.feasibility.required_probability;
  const double required = context.feasibility.required_probability;

  const TrajectoryRequest geometry = rounded(request.trajectory, defaults);
  const Window w = window(geometry, context);
  out.optimizer_calls = context.optimizer_calls;
  if (!std::isfinite(w.earliest_s))
  {
    return finish(assessmentStatusOf(w.status), "feasible window: " + w.message);
  }
  out.earliest_feasible_arrival_s = w.earliest_s;
  out.latest_feasible_arrival_s = w.latest_s;

  um::FeasibilityOptions grid_options;
  grid_options.dt_s = params_.monte_carlo_dt_s;
  grid_options.compute_margin = false;
  grid_options.initial_cell = request.initial_cell;
  struct Point
  {
    double t_s, energy_J, p_success;
  };
  auto evaluate_at = [&](double t_s) {
    const auto profile = planned(geometry, t_s, context);
    if (profile->status != PlanStatus::Optimal)
      return Point{t_s, std::numeric_limits<double>::quiet_NaN(), 0.0};
    const um::FeasibilityResult f =
        um::assessFeasibility(*context.pack, profile->load, context.feasibility, context.seed, grid_options);
    ++context.monte_carlo_runs;
    return Point{t_s, profile->energy_J, f.p_success};
  };

  // Grid on multiples of time_rounding_s inside [earliest, latest], both ends included.
  const double step = params_.time_rounding_s;
  const double first = std::ceil(w.earliest_s / step - 1e-9) * step;
  const double last = std::max(first, std::floor(w.latest_s / step + 1e-9) * step);
  std::vector<double> times;
  for (double t = first;; t = std::min(last, roundTo(t + params_.grid_step_s, step)))
  {
    times.push_back(t);
    if (t >= last || static_cast<int>(times.size()) >= params_.max_grid_points)
      break;
  }
  std::vector<Point> grid;
  Point earliest_point = evaluate_at(first);
  if (!std::isfinite(earliest_point.energy_J))
  {
    // the earliest itself may sit on the boundary the solver cannot reach: one step later
    const double retry = std::min(last, first + step);
    if (retry > first)
      earliest_point = evaluate_at(retry);
    if (!std::isfinite(earliest_point.energy_J))
    {
      out.optimizer_calls = context.optimizer_calls;
      return finish(AssessmentStatus::SolverFailed, "the optimizer failed at the earliest time to arrival (" +
                                                        fixed(first, 1) + " s): " +
                                                        planned(geometry, first, context)->message);
    }
  }
  grid.push_back(earliest_point);
  // the rest in batches of `threads` points; the grid ends at its first point without a surviving sample
  // Stop only past the energy minimum: from the earliest (faster than nominal: CONOP 0 and 3 cruise faster)
  // the energy first falls, and P_success may rise, until the nominal time.
  bool stopped = false;
  for (std::size_t next = 1; next < times.size() && !stopped;)
  {
    const std::size_t count = std::min<std::size_t>(params_.threads, times.size() - next);
    std::vector<Point> batch(count);
    std::vector<std::string> errors(count);
    auto work = [&](std::size_t k) {
      try
      {
        batch[k] = evaluate_at(times[next + k]);
      }
      catch (const std::exception& e)
      {
        errors[k] = e.what();
      }
    };
    std::vector<std::thread> workers;
    for (std::size_t k = 1; k < count; ++k)
      workers.emplace_back(work, k);
    work(0);
    for (auto& w : workers)
      w.join();
    for (std::size_t k = 0; k < count && !stopped; ++k)
    {
      if (!errors[k].empty())
        throw std::runtime_error(errors[k]);
      const Point& before = grid.back();
      stopped = params_.stop_at_zero_probability && batch[k].p_success <= 0.0 && std::isfinite(batch[k].energy_J) &&
                std::isfinite(before.energy_J) && batch[k].energy_J > before.energy_J;
      grid.push_back(batch[k]);
    }
    next += count;
  }
  for (const Point& p : grid)
  {
    out.time_to_arrival_grid_s.push_back(p.t_s);
    out.energy_grid_J.push_back(p.energy_J);
    out.p_success_grid.push_back(p.p_success);
  }

  // Latest battery arrival: the last grid point with P_success >= required brackets it with the next one;
  // bisection with re-planning on multiples of time_rounding_s down to latest_tolerance_s.
  std::size_t go_points = 0, last_go = 0;
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (grid[k].p_success >= required)
    {
      ++go_points;
      last_go = k;
    }
  if (go_points == 0)
  {
    out.latest_battery_arrival_s = std::numeric_limits<double>::quiet_NaN();
  }
  else if (last_go + 1 == grid.size())
  {
    out.latest_battery_arrival_s = grid.back().t_s;  // go up to the end of the grid
  }
  else
  {
    double go_s = grid[last_go].t_s, hold_s = grid[last_go + 1].t_s;
    const double tolerance = std::max(params_.latest_tolerance_s, step);
    while (hold_s - go_s > tolerance)
    {
      const double mid = roundTo(0.5 * (go_s + hold_s), step);
      if (mid <= go_s || mid >= hold_s)
        break;
      (evaluate_at(mid).p_success >= required ? go_s : hold_s) = mid;
    }
    out.latest_battery_arrival_s = go_s;
  }
  std::string first_go_note;
  if (go_points > 0 && grid.front().p_success < required)
  {
    std::size_t first_go = 0;
    while (grid[first_go].p_success < required)
      ++first_go;
    first_go_note = "; hold before " + fixed(grid[first_go].t_s, 1) + " s (faster than nominal costs more energy)";
  }

  // go / margin / SoC at the requested time (at the earliest when none)
  const double asked = request.trajectory.time_to_arrival_s;
  const double at = asked > 0.0 ? roundTo(asked, step) : grid.front().t_s;
  out.evaluated_time_to_arrival_s = asked > 0.0 ? asked : at;
  std::string note;
  if (evaluate)
  {
    if (asked > 0.0 && (asked < w.earliest_s || asked > w.latest_s))
    {
      note = "; time_to_arrival " + fixed(asked, 1) + " s outside the feasible window [" + fixed(w.earliest_s, 1) +
             ", " + fixed(w.latest_s, 1) + "] s";
    }
    else
    {
      const auto profile = planned(geometry, std::max(at, grid.front().t_s), context);
      if (profile->status == PlanStatus::Optimal)
      {
        um::FeasibilityOptions options = grid_options;
        options.compute_margin = true;
        options.max_margin_s = params_.max_margin_s;
        const um::FeasibilityResult f =
            um::assessFeasibility(*context.pack, profile->load, context.feasibility, context.seed, options);
        ++context.monte_carlo_runs;
        out.p_success = f.p_success;
        out.go = f.go;
        out.margin_s = f.margin_s;
        out.soc_landing_mean = f.soc_mean;
        out.soc_landing_p05 = f.soc_p05;
      }
      else
      {
        note = "; no trajectory at " + fixed(at, 1) + " s: " + profile->message;
      }
    }
  }
  out.optimizer_calls = context.optimizer_calls;
  out.monte_carlo_runs = context.monte_carlo_runs;
  out.cached_profiles = context.optimizer_calls == 0;
  if (go_points == 0)
  {
    double best = 0.0;
    for (const Point& p : grid)
      best = std::max(best, p.p_success);
    return finish(AssessmentStatus::NoFeasibleArrival,
                  "P_success below the required " + fixed(required, 3) + " at every time to arrival from " +
                      fixed(grid.front().t_s, 1) + " s (at most " + fixed(best, 3) + ", reserve SoC " +
                      fixed(out.reserve_soc, 2) + ")" + note);
  }
  return finish(AssessmentStatus::Ok, "latest battery arrival " + fixed(out.latest_battery_arrival_s, 1) +
                                          " s (P_success >= " + fixed(required, 3) + ", reserve SoC " +
                                          fixed(out.reserve_soc, 2) + ")" + first_go_note + note);
}

BatteryCheck ArrivalAssessor::checkPlanned(const AssessmentRequest& request, const TrajectoryResult& result) const
{
  BatteryCheck check;
  if (request.state_of_charge == 0.0)
    return check;
  const std::string bad = validateBatteryInput(request, true);
  if (!bad.empty())
    throw std::invalid_argument(bad);
  if (result.status != PlanStatus::Optimal)
    return check;
  AssessmentStatus status = AssessmentStatus::Ok;
  std::string message;
  const auto battery = pack(request.trajectory.vehicle_type, status, message);
  if (!battery)
    throw std::invalid_argument("state_of_charge given but " + message);
  const um::FeasibilityParams feasibility = feasibilityFor(*battery, request);
  um::FeasibilityOptions options;
  options.dt_s = params_.monte_carlo_dt_s;
  options.compute_margin = false;
  options.initial_cell = request.initial_cell;
  const um::FeasibilityResult f = um::assessFeasibility(*battery, powerProfile(result.profile), feasibility,
                                                        request.seed != 0 ? request.seed : params_.default_seed, options);
  check.checked = true;
  check.p_success = f.p_success;
  check.soc_landing_mean = f.soc_mean;
  check.reserve_soc = feasibility.reserve_soc;
  check.required_probability = feasibility.required_probability;
  AssessmentRequest latest = request;
  latest.trajectory.time_to_arrival_s = 0.0;
  const ArrivalAssessment a = run(latest, false);
  check.latest_battery_arrival_s = a.latest_battery_arrival_s;
  return check;
}

void ArrivalAssessor::applyBatteryCheck(const BatteryCheck& check, TrajectoryResult& result)
{
  if (!check.checked)
    return;
  const double battery_latest = check.latest_battery_arrival_s;
  if (std::isfinite(battery_latest))
    result.latest_feasible_arrival_s = std::isfinite(result.latest_feasible_arrival_s)
                                           ? std::min(result.latest_feasible_arrival_s, battery_latest)
                                           : battery_latest;
  if (result.status != PlanStatus::Optimal || check.p_success >= check.required_probability)
    return;
  result.status = PlanStatus::InfeasibleRta;
  result.message = "battery: P_success " + fixed(check.p_success, 3) + " < required " +
                   fixed(check.required_probability, 3) + " at this RTA (reserve SoC " + fixed(check.reserve_soc, 2) +
                   ", mean SoC at the fix " + fixed(check.soc_landing_mean, 3) + "); latest battery arrival " +
                   (std::isfinite(battery_latest) ? fixed(battery_latest, 1) + " s" : std::string("none"));
}

}  // namespace uam_trajopt
