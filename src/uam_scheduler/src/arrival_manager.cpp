#include "uam_scheduler/arrival_manager.h"

#include "detail.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uam_scheduler
{
namespace
{
constexpr double kSameTime_s = 1e-3;  // two times closer than this are the same slot [s]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wallNow_s()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

using detail::requireFiniteNonNegative;
std::string number(double v) { return detail::formatNumber(v); }

/// The value if it is a valid ROS time, else 0 (outputs never carry a time outside the range).
double rosTimeOrZero(double t_s) { return insideRosTimeRange(t_s) ? t_s : 0.0; }
}  // namespace

void ArrivalManagerParams::validate() const
{
  if (rules.num_pads < 1 || rules.num_pads > 64)
    throw std::invalid_argument("num_pads must be in 1..64 (got " + std::to_string(rules.num_pads) + ")");
  if (solver.window_k < 1 || solver.window_k > 10)
    throw std::invalid_argument("window_k must be in 1..10 (got " + std::to_string(solver.window_k) + ")");
  requireFiniteNonNegative(freeze_horizon_s, "freeze_horizon_s");
  requireFiniteNonNegative(retire_after_s, "retire_after_s");
  requireFiniteNonNegative(rta_change_tolerance_s, "rta_change_tolerance_s");
  requireFiniteNonNegative(hysteresis.threshold_s, "rta_hysteresis_s");
  requireFiniteNonNegative(max_past_s, "max_past_s");
  requireFiniteNonNegative(max_future_s, "max_future_s");
  battery.validate();
  requireFiniteNonNegative(windows.latest_margin_min_s, "latest_margin_min_s");
  requireFiniteNonNegative(windows.latest_margin_max_s, "latest_margin_max_s");
  if (windows.latest_margin_max_s < windows.latest_margin_min_s)
    throw std::invalid_argument("latest_margin_max_s must be >= latest_margin_min_s");
  for (int c = 0; c < kNumVehicleClasses; ++c)
    requireFiniteNonNegative(windows.cruise_to_vmo_ratio[c], "cruise_to_vmo_ratio");
  if (max_tracked_aircraft < 1)
    throw std::invalid_argument("max_tracked_aircraft must be >= 1");
  for (const std::string& name : known_vehicle_types)
    if (name.empty())
      throw std::invalid_argument("known_vehicle_types must not contain an empty name");
}

ArrivalManager::ArrivalManager(const ArrivalManagerParams& params, uint64_t scheduler_epoch)
  : params_(params), epoch_(scheduler_epoch)
{
  params_.validate();
  for (int leader = 0; leader < kNumVehicleClasses; ++leader)
    for (int trailer = 0; trailer < kNumVehicleClasses; ++trailer)
    {
      Arrival a;
      a.id = "leader";
      a.vehicle_class = static_cast<VehicleClass>(leader);
      a.eta_s = a.earliest_s = 0.0;
      a.latest_s = 1.0;
      Arrival b = a;
      b.id = "trailer";
      b.vehicle_class = static_cast<VehicleClass>(trailer);
      const Problem pair = buildProblem({ a, b }, params_.rules);
      sep_any_s_[leader][trailer] = pair.sepAny(0, 1);
      sep_same_pad_s_[leader][trailer] = std::max(pair.sepAny(0, 1), pair.sepSamePad(0, 1));
    }
}

bool ArrivalManager::knows(const std::string& aircraft_id) const
{
  return tracks_.count(aircraft_id) > 0 || queued_ids_.count(aircraft_id) > 0;
}

bool ArrivalManager::requestWindow(const ArrivalRequest& r, double now_s, Window* window, std::string* reason) const
{
  Arrival a;
  a.id = r.aircraft_id;
  a.vehicle_class = static_cast<VehicleClass>(r.vehicle_class);
  a.eta_s = std::isnan(r.eta_s) && r.action == RequestAction::Commit ? r.slot_rta_s : r.eta_s;
  a.earliest_s = r.earliest_s;
  a.latest_s = kNaN;  // the nominal latest; decideLatest() chooses L(i)
  TimeWindowSettings windows = params_.windows;
  windows.scheduling_time_s = std::min(now_s, a.eta_s);  // E = t0 + (V_cruise/VMO)(ETA - t0)
  std::vector<Arrival> one{ a };
  computeMissingTimeWindows(one, windows);
  a = one.front();
  LatestDecision latest = decideLatest(params_.battery, r.latest_s, a.latest_s, r.battery);
  if (params_.battery.battery_aware && std::isfinite(r.state_of_charge) && r.state_of_charge != 0.0 &&
      !hasKnownStateOfCharge(r.state_of_charge))
    latest.note += std::string(latest.note.empty() ? "" : "; ") + "state_of_charge " + number(r.state_of_charge) +
                   " outside (0, 1]: not assessed";
  if (!insideRosTimeRange(a.earliest_s))
  {
    *reason = "earliest (" + number(a.earliest_s) + " s) outside the ROS time range";
    return false;
  }
  if (!insideRosTimeRange(latest.latest_s))
  {
    *reason = "latest (" + std::string(latest.source == LatestSource::Nominal ? "eta + margin = " : "") +
              number(latest.latest_s) + " s) outside the ROS time range [0, 4294967295] s";
    return false;
  }
  const bool battery = latest.source == LatestSource::Battery;
  if (a.earliest_s > latest.latest_s && !battery)  // a battery latest before E: LATE at once, not rejected
  {
    *reason = "earliest (" + number(a.earliest_s) + " s) > latest (" + number(latest.latest_s) + " s)";
    return false;
  }
  window->eta_s = a.eta_s;
  window->earliest_s = a.earliest_s;
  window->latest_s = battery ? std::max(a.earliest_s, latest.latest_s) : latest.latest_s;
  window->latest = latest;
  return true;
}

std::string ArrivalManager::validateRequest(const ArrivalRequest& r, double now_s) const
{
  if (!insideRosTimeRange(now_s))
    return "scheduler clock " + number(now_s) + " s outside the ROS time range";
  if (r.aircraft_id.empty())
    return "empty aircraft_id";
  if (!r.boundary_error.empty())
    return r.boundary_error;
  if (r.action != RequestAction::Update && r.action != RequestAction::Withdraw && r.action != RequestAction::Commit)
    return "unknown action " + std::to_string(static_cast<int>(r.action));
  if (r.action == RequestAction::Withdraw)
    return knows(r.aircraft_id) ? "" : "withdraw of unknown aircraft '" + r.aircraft_id + "'";
  if (r.vehicle_type.empty())
    return "empty vehicle_type";
  if (!params_.known_vehicle_types.count(r.vehicle_type))
  {
    std::string known;
    for (const std::string& name : params_.known_vehicle_types)
      known += (known.empty() ? "" : ", ") + name;
    return "unknown vehicle_type '" + r.vehicle_type + "' (known: " + known + ")";
  }
  if (r.vehicle_class != static_cast<int>(VehicleClass::Wingless) &&
      r.vehicle_class != static_cast<int>(VehicleClass::Winged))
    return "unknown vehicle_class " + std::to_string(r.vehicle_class);
  const auto checkTime = [&](const char* name, double t_s, bool required) -> std::string {
    if (std::isnan(t_s) && !required)
      return "";
    if (!std::isfinite(t_s))
      return std::string(name) + " is not a finite number (" + number(t_s) + ")";
    if (!insideRosTimeRange(t_s))
      return std::string(name) + " (" + number(t_s) + " s) outside the ROS time range [0, 4294967295] s";
    if (t_s < now_s - params_.max_past_s)
      return std::string(name) + " (" + number(t_s) + " s) is more than max_past_s = " + number(params_.max_past_s) +
             " s before now (" + number(now_s) + " s)";
    if (t_s > now_s + params_.max_future_s)
      return std::string(name) + " (" + number(t_s) + " s) is more than max_future_s = " +
             number(params_.max_future_s) + " s after now (" + number(now_s) + " s)";
    return "";
  };
  const bool commit = r.action == RequestAction::Commit;
  std::string reason;
  if (!(reason = checkTime("eta", r.eta_s, !commit)).empty() ||
      !(reason = checkTime("earliest", r.earliest_s, false)).empty() ||
      !(reason = checkTime("latest", r.latest_s, false)).empty() ||
      (commit && !(reason = checkTime("slot_rta", r.slot_rta_s, true)).empty()))
    return reason;
  if (!std::isfinite(r.stamp_s) || !insideRosTimeRange(r.stamp_s))
    return "stamp (" + number(r.stamp_s) + " s) outside the ROS time range";
  if (std::isinf(r.state_of_charge))
    return "state_of_charge is infinite (NaN means unknown)";
  Window window;
  if (!requestWindow(r, now_s, &window, &reason))
    return reason;
  return "";
}

AssignmentOutput ArrivalManager::rejection(const ArrivalRequest& r, const std::string& reason) const
{
  AssignmentOutput out;
  out.aircraft_id = r.aircraft_id;
  out.vehicle_type = r.vehicle_type;
  out.status = AnswerStatus::Rejected;
  out.message = reason;
  out.eta_s = rosTimeOrZero(r.eta_s);
  out.earliest_s = rosTimeOrZero(r.earliest_s);
  out.latest_s = rosTimeOrZero(r.latest_s);
  out.latest_source = std::isnan(r.latest_s) ? LatestSource::Nominal : LatestSource::Given;
  out.priority = r.priority > 0;
  const auto it = tracks_.find(r.aircraft_id);
  out.revision = it != tracks_.end() ? it->second.assignment.revision : r.last_revision;
  out.scheduler_epoch = epoch_;
  out.request_stamp_s = rosTimeOrZero(r.stamp_s);
  out.requests_answered = 1;
  return out;
}

std::optional<AssignmentOutput> ArrivalManager::submit(const ArrivalRequest& request, double now_s)
{
  ++counters_.requests_submitted;
  std::string reason;
  try
  {
    reason = validateRequest(request, now_s);
  }
  catch (const std::exception& e)
  {
    reason = std::string("invalid request: ") + e.what();
  }
  if (!reason.empty())
  {
    ++counters_.requests_answered;
    ++counters_.requests_rejected;
    return rejection(request, reason);
  }
  queue_.emplace_back(request.aircraft_id, request);
  queued_ids_.insert(request.aircraft_id);
  return std::nullopt;
}

void ArrivalManager::answer(AssignmentOutput& out, const Pending& pending) const
{
  out.requests_answered = pending.count;
  out.request_stamp_s = rosTimeOrZero(pending.newest_stamp_s);
  if (!pending.note.empty())
    out.message = out.message.empty() ? pending.note : out.message + "; " + pending.note;
}

void ArrivalManager::applyWithdraw(const std::string& id, Pending& pending, StepResult& result)
{
  AssignmentOutput out;
  const auto it = tracks_.find(id);
  if (it != tracks_.end())
  {
    out = it->second.assignment;
    out.revision = (it->second.assigned ? it->second.assignment.revision : it->second.base_revision) + 1;
    tracks_.erase(it);
  }
  else
  {
    out.aircraft_id = id;
    out.vehicle_type = pending.last.vehicle_type;
    out.revision = pending.last.last_revision + 1;
  }
  out.aircraft_id = id;
  out.status = AnswerStatus::Withdrawn;
  out.advisory = Advisory::None;
  out.message = "withdrawn";
  out.frozen = out.committed = false;
  out.scheduler_epoch = epoch_;
  answer(out, pending);
  pending.answered = true;
  result.outputs.push_back(out);
}

void ArrivalManager::applyRequest(const std::string& id, Pending& pending, double now_s, StepResult& result)
{
  const ArrivalRequest& r = pending.last;
  auto it = tracks_.find(id);
  const auto reject = [&](const std::string& reason) {
    AssignmentOutput out = rejection(r, reason);
    answer(out, pending);
    ++counters_.requests_rejected;
    pending.answered = true;
    result.outputs.push_back(out);
  };
  if (it == tracks_.end() && tracks_.size() >= params_.max_tracked_aircraft)
  {
    ++counters_.requests_shed;
    reject("capacity: " + std::to_string(tracks_.size()) + " aircraft tracked (max_tracked_aircraft = " +
           std::to_string(params_.max_tracked_aircraft) + "): request shed");
    return;
  }
  Window window;
  std::string reason;
  if (!requestWindow(r, now_s, &window, &reason))
  {
    reject(reason);
    return;
  }
  const double eta = window.eta_s, earliest = window.earliest_s;
  const bool is_new = it == tracks_.end();
  Track& t = tracks_[id];
  if (is_new)
  {
    t.base_revision = r.last_revision;
    t.fcfs_key_s = eta;
  }
  t.vehicle_type = r.vehicle_type;
  t.vehicle_class = static_cast<VehicleClass>(r.vehicle_class);
  t.priority = r.priority;
  t.requested_eta_s = eta;
  t.fcfs_key_s = params_.sequence_by_earliest_eta ? std::min(t.fcfs_key_s, eta) : eta;
  t.earliest_s = earliest;
  t.latest_s = window.latest_s;
  t.latest = window.latest;
  if (t.frozen && t.assignment.rta_s < earliest - kSameTime_s)
    t.frozen = false;  // it can no longer make its frozen RTA
  if (pending.commit && pending.commit->slot_pad >= static_cast<uint32_t>(params_.rules.num_pads))
  {
    pending.note = "commit to pad " + std::to_string(pending.commit->slot_pad) + " (only " +
                   std::to_string(params_.rules.num_pads) + " pads): treated as an update";
    pending.commit.reset();
  }
}

bool ArrivalManager::conflicts(const Slot& a, const Slot& b) const
{
  const Slot& leader = a.rta_s <= b.rta_s ? a : b;
  const Slot& trailer = a.rta_s <= b.rta_s ? b : a;
  const int l = static_cast<int>(leader.vehicle_class), t = static_cast<int>(trailer.vehicle_class);
  const double need = leader.pad == trailer.pad ? sep_same_pad_s_[l][t] : sep_any_s_[l][t];
  return trailer.rta_s - leader.rta_s < need - 1e-6;
}

std::map<std::string, ArrivalManager::Slot> ArrivalManager::fixedSlots(double now_s, Batch& batch)
{
  std::map<std::string, Slot> fixed;
  std::vector<Slot> committed;  // accepted commits, oldest commit first
  std::vector<std::pair<uint64_t, std::string>> by_order;
  for (const auto& kv : tracks_)
    if (kv.second.committed)
      by_order.emplace_back(kv.second.commit_order, kv.first);
  std::sort(by_order.begin(), by_order.end());
  const auto slotOf = [&](const std::string& id, double rta_s, int pad) {
    Slot s;
    s.id = id;
    s.vehicle_class = tracks_.at(id).vehicle_class;
    s.rta_s = rta_s;
    s.pad = pad;
    return s;
  };
  for (const auto& o : by_order)
  {
    const Track& t = tracks_.at(o.second);
    committed.push_back(slotOf(o.second, t.commit_rta_s, t.commit_pad));
  }
  // New commits of this batch, in submission order: the first commit beats a later one.
  std::vector<std::pair<size_t, std::string>> new_commits;
  for (const auto& kv : batch)
    if (kv.second.commit && !kv.second.answered && tracks_.count(kv.first))
      new_commits.emplace_back(kv.second.commit_index, kv.first);
  std::sort(new_commits.begin(), new_commits.end());
  for (const auto& nc : new_commits)
  {
    const ArrivalRequest& c = *batch[nc.second].commit;
    Track& t = tracks_.at(nc.second);
    if (t.committed && std::fabs(t.commit_rta_s - c.slot_rta_s) <= kSameTime_s &&
        t.commit_pad == static_cast<int>(c.slot_pad))
      continue;  // the slot it is committed to already
    Slot wanted = slotOf(nc.second, c.slot_rta_s, static_cast<int>(c.slot_pad));
    if (t.assigned && static_cast<int>(t.assignment.pad) == wanted.pad &&
        std::fabs(t.assignment.rta_s - wanted.rta_s) <= kSameTime_s)
      wanted.rta_s = t.assignment.rta_s;  // its current slot (the commit's time went through a message)
    const Slot* holder = nullptr;
    for (const Slot& s : committed)
      if (s.id != wanted.id && conflicts(s, wanted))
      {
        holder = &s;
        break;
      }
    if (holder)
    {
      ++counters_.commits_refused;
      advisories_[wanted.id] = { Advisory::CommitRefused, "commit refused: slot held by committed " + holder->id };
      continue;  // keeps what it held (an earlier commit, a frozen slot) or is re-sequenced
    }
    committed.erase(std::remove_if(committed.begin(), committed.end(), [&](const Slot& s) { return s.id == wanted.id; }),
                    committed.end());
    committed.push_back(wanted);
    t.committed = true;
    t.commit_rta_s = wanted.rta_s;
    t.commit_pad = wanted.pad;
    t.commit_order = next_commit_order_++;
    t.frozen = false;
  }
  for (const Slot& s : committed)
    fixed[s.id] = s;

  // Frozen horizon and LATE aircraft holding their slot, nearest first, around the commits.
  std::vector<Slot> others;
  for (auto& kv : tracks_)
  {
    Track& t = kv.second;
    if (t.committed || !t.assigned)
      continue;
    const double current_rta = t.assignment.rta_s;
    if (!t.frozen && current_rta - now_s < params_.freeze_horizon_s && current_rta >= t.earliest_s - kSameTime_s)
      t.frozen = true;
    const bool late_hold = t.earliest_s < now_s && now_s > t.latest_s && current_rta >= now_s;
    if (t.frozen || late_hold)
      others.push_back(slotOf(kv.first, current_rta, static_cast<int>(t.assignment.pad)));
  }
  std::sort(others.begin(), others.end(), [](const Slot& a, const Slot& b) { return a.rta_s < b.rta_s; });
  std::vector<Slot> kept;
  for (const Slot& s : others)
  {
    const Slot* by = nullptr;
    for (const Slot& c : committed)
      if (conflicts(c, s))
      {
        by = &c;
        break;
      }
    if (by)
    {
      ++counters_.displaced;
      advisories_[s.id] = { Advisory::Displaced, "displaced by committed " + by->id };
      tracks_.at(s.id).frozen = false;
      continue;
    }
    for (const Slot& k : kept)
      if (conflicts(k, s))
      {
        by = &k;
        break;
      }
    if (by)
    {  // two fixed slots from one valid schedule never conflict; re-sequence rather than double-book
      advisories_[s.id] = { Advisory::Displaced, "re-sequenced: fixed slot conflicts with " + by->id };
      tracks_.at(s.id).frozen = false;
      continue;
    }
    kept.push_back(s);
    fixed[s.id] = s;
  }
  return fixed;
}

void ArrivalManager::reschedule(double now_s, Batch& batch, StepResult& result)
{
  const std::map<std::string, Slot> fixed = fixedSlots(now_s, batch);
  std::vector<std::string> ids;
  std::vector<Arrival> arrivals;
  std::vector<CurrentSlot> current;
  ids.reserve(tracks_.size());
  arrivals.reserve(tracks_.size());
  current.reserve(tracks_.size());
  double epoch = now_s;
  for (const auto& kv : tracks_)
  {
    const Track& t = kv.second;
    Arrival a;
    a.id = kv.first;
    a.vehicle_class = t.vehicle_class;
    a.eta_s = t.fcfs_key_s;
    a.earliest_s = t.earliest_s;
    a.latest_s = t.latest_s;
    a.priority = t.latest.priority ? std::max(t.priority, 1) : t.priority;
    const auto f = fixed.find(kv.first);
    if (f != fixed.end())
    {
      a.fixed = true;
      a.fixed_rta_s = f->second.rta_s;
      a.fixed_pad = f->second.pad;
    }
    else if (a.earliest_s < now_s)
    {  // an earliest time reported a while ago may lie in the past: nobody reaches MF1 before now
      if (now_s <= a.latest_s)
        a.earliest_s = now_s;
      else
        a.earliest_s = a.latest_s = now_s;
    }
    epoch = std::min({ epoch, a.eta_s, a.earliest_s, a.fixed ? a.fixed_rta_s : epoch });
    ids.push_back(kv.first);
    arrivals.push_back(a);
    CurrentSlot slot;
    slot.assigned = t.assigned;
    slot.rta_s = t.assignment.rta_s;
    slot.pad = static_cast<int>(t.assignment.pad);
    slot.status = t.assignment.status == AnswerStatus::Scheduled ? Status::Scheduled : Status::Late;
    current.push_back(slot);
  }
  // Times relative to an epoch keep the solver's tolerances meaningful (seconds, not 1.7e9 s).
  epoch = std::floor(epoch) - 1.0;
  for (Arrival& a : arrivals)
  {
    a.eta_s -= epoch;
    a.earliest_s -= epoch;
    a.latest_s -= epoch;
    a.fixed_rta_s -= epoch;
  }
  for (CurrentSlot& slot : current)
    slot.rta_s -= epoch;

  const double t0 = wallNow_s();
  Problem problem;
  Schedule schedule;
  bool solved = false;
  try
  {
    problem = buildProblem(arrivals, params_.rules);
    schedule = solveWithRtaHysteresis(problem, params_.solver, current, params_.hysteresis);
    solved = true;
  }
  catch (const std::exception& e)
  {
    ++counters_.scheduling_failures;
    counters_.last_error = std::string("scheduling failed: ") + e.what();
  }
  if (!solved && problem.size() == static_cast<int>(arrivals.size()))
  {
    try
    {  // fall back to the simplest method, without hysteresis
      schedule = solveFcfs(problem, params_.solver.objective);
      solved = true;
    }
    catch (const std::exception& e)
    {
      counters_.last_error += std::string("; FCFS fallback failed: ") + e.what();
    }
  }
  result.solve_time_s = wallNow_s() - t0;
  if (!solved)
  {  // keep every current slot; answer the requests with them
    for (auto& kv : batch)
    {
      if (kv.second.answered)
        continue;
      const auto it = tracks_.find(kv.first);
      if (it == tracks_.end())
        continue;
      AssignmentOutput out = it->second.assigned ? it->second.assignment : rejection(kv.second.last, "");
      if (!it->second.assigned)
      {
        out.status = AnswerStatus::Rejected;
        tracks_.erase(it);
      }
      out.message = counters_.last_error;
      answer(out, kv.second);
      kv.second.answered = true;
      result.outputs.push_back(out);
    }
    for (const auto& kv : tracks_)
      result.schedule.push_back(kv.second.assignment);
    return;
  }

  result.makespan_s = schedule.assignments.empty() ? 0.0 : rosTimeOrZero(schedule.makespan_s + epoch);
  result.cost = params_.solver.objective == Objective::Makespan ? schedule.makespan_s + epoch - now_s : schedule.cost;
  int late_count = 0;
  std::vector<std::string> out_of_range;
  for (const Assignment& as : schedule.assignments)
  {
    const std::string& id = ids[as.arrival_index];
    Track& t = tracks_.at(id);
    const Arrival& a = problem.arrivals[as.arrival_index];
    const double rta_s = as.rta_s + epoch, landing_s = as.landing_time_s + epoch;
    if (!insideRosTimeRange(rta_s) || !insideRosTimeRange(landing_s))
    {
      out_of_range.push_back(id);
      continue;
    }
    // A battery latest is reported as it is (the solver's may be raised to the earliest time or to now).
    const bool battery = t.latest.source == LatestSource::Battery;
    const double latest_s = battery ? t.latest.latest_s : a.latest_s + epoch;
    const bool late = as.status == Status::Late || (battery && rta_s - latest_s > kSameTime_s);
    const double lateness_s = !late ? 0.0 : battery ? std::max(rta_s - latest_s, as.lateness_s) : as.lateness_s;
    late_count += late ? 1 : 0;
    AssignmentOutput m;
    m.aircraft_id = id;
    m.vehicle_type = t.vehicle_type;
    m.status = late ? AnswerStatus::Late : AnswerStatus::Scheduled;
    if (late && battery)
      m.message = std::string(t.latest.battery_feasible ? "battery: the latest arrival it allows cannot be met by " +
                                                              number(lateness_s) + " s"
                                                        : "battery: no feasible arrival") +
                  ": hold or divert";
    else if (late)
      m.message = "latest time cannot be met by " + number(lateness_s) + " s: hold or divert";
    if (!t.latest.note.empty())
      m.message = m.message.empty() ? t.latest.note : m.message + "; " + t.latest.note;
    m.advisory = late ? Advisory::HoldOrDivert : Advisory::None;
    const auto adv = advisories_.find(id);
    if (adv != advisories_.end())
    {
      m.advisory = adv->second.first;
      m.message = m.message.empty() ? adv->second.second : adv->second.second + "; " + m.message;
    }
    m.eta_s = t.requested_eta_s;  // as requested (the FCFS key may be an earlier announced ETA)
    m.earliest_s = rosTimeOrZero(a.earliest_s + epoch);
    m.latest_s = rosTimeOrZero(latest_s);
    m.latest_source = t.latest.source;
    m.priority = a.priority > 0;
    m.battery_margin_s = t.latest.battery_margin_s;
    m.rta_s = rta_s;
    m.landing_time_s = landing_s;
    m.sequence_position = static_cast<uint32_t>(as.position);
    m.pad = static_cast<uint32_t>(as.pad);
    m.delay_s = m.rta_s - m.eta_s;
    m.lateness_s = lateness_s;
    m.frozen = a.fixed;
    m.committed = t.committed;
    m.scheduler_epoch = epoch_;
    const bool changed = !t.assigned || std::fabs(m.rta_s - t.assignment.rta_s) > params_.rta_change_tolerance_s ||
                         m.pad != t.assignment.pad || m.status != t.assignment.status ||
                         m.frozen != t.assignment.frozen || m.advisory != t.assignment.advisory ||
                         m.latest_source != t.assignment.latest_source || m.priority != t.assignment.priority;
    m.revision = t.assigned ? t.assignment.revision + (changed ? 1 : 0) : t.base_revision + 1;
    const auto p = batch.find(id);
    const bool answered = p != batch.end() && !p->second.answered;
    if (answered)
    {
      answer(m, p->second);
      p->second.answered = true;
    }
    AssignmentOutput stored = m;
    stored.request_stamp_s = answered ? m.request_stamp_s : t.assignment.request_stamp_s;
    stored.requests_answered = answered ? m.requests_answered : t.assignment.requests_answered;
    t.assignment = stored;
    t.assigned = true;
    if (changed || answered)
      result.outputs.push_back(m);
    result.schedule.push_back(stored);
  }
  result.num_late = late_count;
  num_late_ = late_count;
  for (const std::string& id : out_of_range)
  {
    Track& t = tracks_.at(id);
    AssignmentOutput out;
    out.aircraft_id = id;
    out.vehicle_type = t.vehicle_type;
    out.status = AnswerStatus::Rejected;
    out.message = "scheduled time outside the ROS time range: aircraft dropped";
    out.revision = (t.assigned ? t.assignment.revision : t.base_revision) + 1;
    out.scheduler_epoch = epoch_;
    const auto p = batch.find(id);
    if (p != batch.end() && !p->second.answered)
    {
      answer(out, p->second);
      p->second.answered = true;
    }
    ++counters_.requests_rejected;
    result.outputs.push_back(out);
    tracks_.erase(id);
  }
}

StepResult ArrivalManager::step(double now_s)
{
  const double started = wallNow_s();
  StepResult result;
  advisories_.clear();
  try
  {
    if (!insideRosTimeRange(now_s))
      throw std::invalid_argument("step: now " + number(now_s) + " s outside the ROS time range");
    for (auto it = tracks_.begin(); it != tracks_.end();)
    {
      if (it->second.assigned && it->second.assignment.landing_time_s + params_.retire_after_s < now_s)
      {
        result.retired.push_back(it->first);
        it = tracks_.erase(it);
      }
      else
        ++it;
    }
    Batch batch;
    for (auto& q : queue_)
    {
      Pending& p = batch[q.first];
      const ArrivalRequest& r = q.second;
      ++p.count;
      p.newest_stamp_s = p.count == 1 ? r.stamp_s : std::max(p.newest_stamp_s, r.stamp_s);
      if (r.action == RequestAction::Commit)
      {
        p.commit = r;
        p.commit_index = submission_counter_;
      }
      if (r.action == RequestAction::Withdraw)
        p.commit.reset();
      p.last = r;
      ++submission_counter_;
    }
    queue_.clear();
    queued_ids_.clear();
    // Commits first, then withdrawals, then updates.
    for (auto& kv : batch)
      if (kv.second.commit && kv.second.last.action != RequestAction::Withdraw)
        applyRequest(kv.first, kv.second, now_s, result);
    for (auto& kv : batch)
      if (kv.second.last.action == RequestAction::Withdraw)
        applyWithdraw(kv.first, kv.second, result);
    for (auto& kv : batch)
      if (!kv.second.commit && !kv.second.answered && kv.second.last.action == RequestAction::Update)
        applyRequest(kv.first, kv.second, now_s, result);
    if (!tracks_.empty())
      reschedule(now_s, batch, result);
    else
      num_late_ = 0;
  }
  catch (const std::exception& e)
  {
    ++counters_.scheduling_failures;
    counters_.last_error = std::string("step failed: ") + e.what();
  }
  for (const AssignmentOutput& out : result.outputs)
    counters_.requests_answered += out.requests_answered;
  result.changed = !result.outputs.empty() || !result.retired.empty();
  ++counters_.steps;
  counters_.last_step_s = wallNow_s() - started;
  counters_.largest_step_s = std::max(counters_.largest_step_s, counters_.last_step_s);
  return result;
}

}  // namespace uam_scheduler
