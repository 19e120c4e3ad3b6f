#include "uam_scheduler/scheduler_node.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <uam_vehicle_models/vehicle.h>

namespace uam_scheduler
{
namespace
{
const char* kLogger = "uam_scheduler";
constexpr double kSameTime_s = 1e-3;   // two times closer than this are the same slot [s]
constexpr size_t kRecentSlots = 8;     // slots remembered per aircraft

template <typename T>
T param(const ros::NodeHandle& nh, const std::string& name, const T& fallback)
{
  T value;
  nh.param(name, value, fallback);
  return value;
}

double positiveOrZero(const ros::NodeHandle& nh, const std::string& name, double fallback)
{
  const double v = param(nh, name, fallback);
  if (!std::isfinite(v) || v < 0.0)
    throw std::runtime_error("parameter ~" + name + " must be a finite number >= 0 (got " + std::to_string(v) + ")");
  return v;
}
}  // namespace

SchedulerNodeParams loadSchedulerNodeParams(const ros::NodeHandle& nh)
{
  SchedulerNodeParams p;
  try
  {
    p.rules.mode = parseOperationsMode(param<std::string>(nh, "operations", "emergent"));
    p.solver.method = parseMethod(param<std::string>(nh, "method", "ils-ta"));
    p.solver.objective = parseObjective(param<std::string>(nh, "objective", "makespan"));
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(std::string("parameter: ") + e.what());
  }
  p.rules.num_pads = param(nh, "num_pads", 1);
  if (p.rules.num_pads < 1 || p.rules.num_pads > 64)
    throw std::runtime_error("parameter ~num_pads must be in 1..64");
  p.solver.window_k = param(nh, "window_k", 3);
  if (p.solver.window_k < 1 || p.solver.window_k > 10)
    throw std::runtime_error("parameter ~window_k must be in 1..10");
  p.solver.exact_time_limit_s = positiveOrZero(nh, "exact_time_limit_s", 2.0);
  p.rules.descent_time_s[static_cast<int>(VehicleClass::Wingless)] = positiveOrZero(nh, "descent_time_wingless_s", 173.0);
  p.rules.descent_time_s[static_cast<int>(VehicleClass::Winged)] = positiveOrZero(nh, "descent_time_winged_s", 151.0);
  p.rules.min_separation_s = positiveOrZero(nh, "min_separation_s", 45.0);
  p.rules.pad_clear_time_s = positiveOrZero(nh, "pad_clear_time_s", 0.0);
  std::vector<double> matrix;
  if (nh.getParam("separation_matrix_s", matrix))
  {
    if (matrix.size() != 4)
      throw std::runtime_error("parameter ~separation_matrix_s must have 4 entries: leader x trailer "
                               "[wingless>wingless, wingless>winged, winged>wingless, winged>winged]");
    for (int k = 0; k < 4; ++k)
    {
      if (!std::isfinite(matrix[k]) || matrix[k] < 0)
        throw std::runtime_error("parameter ~separation_matrix_s entries must be >= 0");
      p.rules.matrix_s[k / 2][k % 2] = matrix[k];
    }
  }
  else if (p.rules.mode == OperationsMode::Matrix)
    throw std::runtime_error("parameter ~separation_matrix_s is required for operations: matrix");

  if (param(nh, "derive_descent_times", false))
  {
    // t_v from the vehicle model's fastest VRS-safe descent, cruise/VMO ratio from its speeds.
    const std::pair<VehicleClass, std::string> vehicles[] = {
      { VehicleClass::Wingless, param<std::string>(nh, "descent_vehicle_wingless", "ehang184") },
      { VehicleClass::Winged, param<std::string>(nh, "descent_vehicle_winged", "vahana") }
    };
    for (const auto& v : vehicles)
    {
      const uam_vehicle_models::VehicleConfig cfg = uam_vehicle_models::loadVehicleConfig(v.second);
      const uam_vehicle_models::MissionDefaults md = uam_vehicle_models::missionDefaults(cfg);
      const int c = static_cast<int>(v.first);
      p.rules.descent_time_s[c] = uam_vehicle_models::verticalDescentTime_s(cfg, md.cruise_altitude_m, md.final_altitude_m);
      p.windows.cruise_to_vmo_ratio[c] = uam_vehicle_models::cruiseSpeed_mps(cfg) / uam_vehicle_models::vmo_mps(cfg);
      ROS_INFO_NAMED(kLogger, "%s t_v = %.1f s (vehicle %s, %.0f m -> %.0f m), V_cruise/VMO = %.3f",
                     toString(v.first).c_str(), p.rules.descent_time_s[c], v.second.c_str(), md.cruise_altitude_m,
                     md.final_altitude_m, p.windows.cruise_to_vmo_ratio[c]);
    }
  }
  else
  {
    p.windows.cruise_to_vmo_ratio[0] = positiveOrZero(nh, "cruise_to_vmo_ratio_wingless", 100.0 / 120.0);
    p.windows.cruise_to_vmo_ratio[1] = positiveOrZero(nh, "cruise_to_vmo_ratio_winged", 0.625);
  }
  p.windows.latest_margin_min_s = positiveOrZero(nh, "latest_margin_min_s", 900.0);
  p.windows.latest_margin_max_s = positiveOrZero(nh, "latest_margin_max_s", 1200.0);
  if (p.windows.latest_margin_max_s < p.windows.latest_margin_min_s)
    throw std::runtime_error("parameter ~latest_margin_max_s must be >= ~latest_margin_min_s");
  p.windows.seed = static_cast<uint32_t>(param(nh, "seed", 1));
  p.freeze_horizon_s = positiveOrZero(nh, "freeze_horizon_s", 120.0);
  p.timer_period_s = positiveOrZero(nh, "timer_period_s", 5.0);
  p.retire_after_s = positiveOrZero(nh, "retire_after_s", 60.0);
  p.rta_change_tolerance_s = positiveOrZero(nh, "rta_change_tolerance_s", 1e-3);
  p.hysteresis.threshold_s = positiveOrZero(nh, "rta_hysteresis_s", p.hysteresis.threshold_s);
  p.sequence_by_earliest_eta = param(nh, "sequence_by_earliest_eta", p.sequence_by_earliest_eta);
  return p;
}

SchedulerNode::SchedulerNode(ros::NodeHandle nh, ros::NodeHandle nh_private) : nh_(nh), nh_private_(nh_private)
{
  params_ = loadSchedulerNodeParams(nh_private_);
  rta_pub_ = nh_.advertise<uam_msgs::RtaAssignment>("/uam/rta", 100);
  schedule_pub_ = nh_.advertise<uam_msgs::Schedule>("/uam/schedule", 1, true);
  request_sub_ = nh_.subscribe("/uam/eta_requests", 100, &SchedulerNode::onRequest, this);
  if (params_.timer_period_s > 0.0)
    timer_ = nh_.createTimer(ros::Duration(params_.timer_period_s), &SchedulerNode::onTimer, this);
  ROS_INFO_NAMED(kLogger,
                 "uam_scheduler: %s ops, %d pad(s), method %s k=%d, objective %s, freeze %.0f s, RTA hysteresis %.0f s",
                 toString(params_.rules.mode).c_str(), params_.rules.num_pads, toString(params_.solver.method).c_str(),
                 params_.solver.window_k, toString(params_.solver.objective).c_str(), params_.freeze_horizon_s,
                 params_.hysteresis.threshold_s);
}

std::string SchedulerNode::validate(const uam_msgs::EtaRequest& msg) const
{
  if (msg.aircraft_id.empty())
    return "empty aircraft_id";
  if (msg.action != uam_msgs::EtaRequest::ACTION_UPDATE && msg.action != uam_msgs::EtaRequest::ACTION_WITHDRAW)
    return "unknown action " + std::to_string(msg.action);
  if (msg.action == uam_msgs::EtaRequest::ACTION_WITHDRAW)
    return tracked_.count(msg.aircraft_id) ? "" : "withdraw of unknown aircraft '" + msg.aircraft_id + "'";
  if (msg.vehicle_class != uam_msgs::EtaRequest::CLASS_WINGLESS && msg.vehicle_class != uam_msgs::EtaRequest::CLASS_WINGED)
    return "unknown vehicle_class " + std::to_string(msg.vehicle_class);
  if (msg.eta.isZero())
    return "eta is zero (required)";
  if (!msg.earliest.isZero() && !msg.latest.isZero() && msg.earliest > msg.latest)
    return "earliest > latest";
  return "";
}

void SchedulerNode::reject(const uam_msgs::EtaRequest& msg, const std::string& reason)
{
  ROS_WARN_THROTTLE_NAMED(1.0, kLogger, "rejected ETA request '%s': %s", msg.aircraft_id.c_str(), reason.c_str());
  uam_msgs::RtaAssignment a;
  a.header.stamp = ros::Time::now();
  a.header.frame_id = "vertiport";
  a.aircraft_id = msg.aircraft_id;
  a.vehicle_type = msg.vehicle_type;
  a.status = uam_msgs::RtaAssignment::STATUS_REJECTED;
  a.message = reason;
  a.eta = msg.eta;
  a.earliest = msg.earliest;
  a.latest = msg.latest;
  a.state = msg.state;
  rta_pub_.publish(a);
}

void SchedulerNode::onRequest(const uam_msgs::EtaRequest::ConstPtr& msg)
{
  const std::string reason = validate(*msg);
  if (!reason.empty())
  {
    reject(*msg, reason);
    return;
  }
  if (msg->action == uam_msgs::EtaRequest::ACTION_WITHDRAW)
  {
    Tracked t = tracked_[msg->aircraft_id];
    tracked_.erase(msg->aircraft_id);
    uam_msgs::RtaAssignment a = t.assignment;
    a.header.stamp = ros::Time::now();
    a.aircraft_id = msg->aircraft_id;
    a.status = uam_msgs::RtaAssignment::STATUS_WITHDRAWN;
    a.message = "withdrawn";
    a.revision = t.assignment.revision + 1;
    rta_pub_.publish(a);
    reschedule("");
    return;
  }
  const double now = ros::Time::now().toSec();
  Arrival arr;
  arr.id = msg->aircraft_id;
  arr.vehicle_class = static_cast<VehicleClass>(msg->vehicle_class);
  arr.eta_s = msg->eta.toSec();
  arr.earliest_s = msg->earliest.isZero() ? std::numeric_limits<double>::quiet_NaN() : msg->earliest.toSec();
  arr.latest_s = msg->latest.isZero() ? std::numeric_limits<double>::quiet_NaN() : msg->latest.toSec();
  arr.priority = msg->priority;
  TimeWindowSettings windows = params_.windows;
  windows.scheduling_time_s = std::min(now, arr.eta_s);  // E = t0 + (V_cruise/VMO)(ETA - t0)
  std::vector<Arrival> one{ arr };
  computeMissingTimeWindows(one, windows);
  arr = one.front();
  if (arr.earliest_s > arr.latest_s)
  {
    reject(*msg, "earliest (" + std::to_string(arr.earliest_s) + ") > latest (" + std::to_string(arr.latest_s) + ")");
    return;
  }
  const bool known = tracked_.count(msg->aircraft_id) > 0;
  Tracked& t = tracked_[msg->aircraft_id];
  const bool was_frozen = t.assigned && t.assignment.frozen;
  if (known && params_.sequence_by_earliest_eta)
    arr.eta_s = std::min(arr.eta_s, t.arrival.eta_s);  // FCFS key; the windows above use the requested ETA
  t.request = *msg;
  t.arrival = arr;
  // A window pinned to one instant (earliest == latest) says the aircraft is committed to that slot
  // (uam_sim: its descent has begun): fixed there, on the pad it was given with that slot.
  const bool pinned = !msg->earliest.isZero() && !msg->latest.isZero() &&
                      std::fabs((msg->latest - msg->earliest).toSec()) <= kSameTime_s;
  int pinned_pad = -1;
  if (pinned)
    for (auto it = t.recent_slots.rbegin(); it != t.recent_slots.rend() && pinned_pad < 0; ++it)
      if (std::fabs(it->first - arr.earliest_s) <= kSameTime_s)
        pinned_pad = static_cast<int>(it->second);
  if (pinned_pad >= 0)
  {
    t.arrival.fixed = true;
    t.arrival.fixed_rta_s = arr.earliest_s;
    t.arrival.fixed_pad = pinned_pad;
  }
  else if (was_frozen && t.assignment.rta.toSec() >= arr.earliest_s - kSameTime_s)
  {  // inside the frozen horizon: RTA and pad stay (unless the aircraft can no longer make that RTA)
    t.arrival.fixed = true;
    t.arrival.fixed_rta_s = t.assignment.rta.toSec();
    t.arrival.fixed_pad = static_cast<int>(t.assignment.pad);
  }
  reschedule(msg->aircraft_id);
}

void SchedulerNode::onTimer(const ros::TimerEvent&)
{
  const double now = ros::Time::now().toSec();
  for (auto it = tracked_.begin(); it != tracked_.end();)
  {
    if (it->second.assigned && it->second.assignment.landing_time.toSec() + params_.retire_after_s < now)
      it = tracked_.erase(it);
    else
      ++it;
  }
  reschedule("");
}

void SchedulerNode::reschedule(const std::string& answer_id)
{
  const ros::Time stamp = ros::Time::now();
  const double now = stamp.toSec();
  std::vector<std::string> ids;
  std::vector<Arrival> arrivals;
  std::vector<CurrentSlot> current;  // the slots of the last schedule, for the RTA hysteresis
  double epoch = now;
  for (auto& kv : tracked_)
  {
    Tracked& t = kv.second;
    Arrival a = t.arrival;
    const double current_rta = t.assignment.rta.toSec();
    if (t.assigned && !a.fixed && current_rta - now < params_.freeze_horizon_s &&
        current_rta >= a.earliest_s - kSameTime_s)
    {
      // Frozen horizon: RTA and pad no longer change.
      a.fixed = true;
      a.fixed_rta_s = current_rta;
      a.fixed_pad = static_cast<int>(t.assignment.pad);
      t.arrival = a;
    }
    if (!a.fixed && a.earliest_s < now)
    {
      // An earliest time reported a while ago may lie in the past: nobody reaches MF1 before now.
      if (now <= a.latest_s)
        a.earliest_s = now;
      else if (t.assigned && current_rta >= now)
      {  // LATE and its latest time has passed: it keeps the slot it holds
        a.fixed = true;
        a.fixed_rta_s = current_rta;
        a.fixed_pad = static_cast<int>(t.assignment.pad);
      }
      else
        a.earliest_s = a.latest_s = now;
    }
    epoch = std::min({ epoch, a.eta_s, a.earliest_s, a.fixed ? a.fixed_rta_s : epoch });
    ids.push_back(kv.first);
    arrivals.push_back(a);
    CurrentSlot slot;
    slot.assigned = t.assigned;
    slot.rta_s = t.assignment.rta.toSec();
    slot.pad = static_cast<int>(t.assignment.pad);
    slot.status = t.assignment.status == uam_msgs::RtaAssignment::STATUS_SCHEDULED ? Status::Scheduled : Status::Late;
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
  Schedule schedule;
  Problem problem;
  const auto t0 = ros::WallTime::now();
  try
  {
    problem = buildProblem(arrivals, params_.rules);
    RtaHysteresisReport kept;
    schedule = solveWithRtaHysteresis(problem, params_.solver, current, params_.hysteresis, &kept);
    ROS_DEBUG_NAMED(kLogger, "reschedule: %d of %zu slots kept by the hysteresis (%s), %d moved", kept.candidates_kept,
                    arrivals.size(), kept.kept ? "used" : "not used", kept.moved);
  }
  catch (const std::exception& e)
  {
    ROS_ERROR_NAMED(kLogger, "scheduling failed: %s", e.what());
    return;
  }
  uam_msgs::Schedule out;
  out.header.stamp = stamp;
  out.header.frame_id = "vertiport";
  out.method = toString(params_.solver.method);
  out.objective = toString(params_.solver.objective);
  out.operations = toString(params_.rules.mode);
  out.num_pads = static_cast<uint32_t>(params_.rules.num_pads);
  out.cost = params_.solver.objective == Objective::Makespan ? schedule.makespan_s + epoch - now : schedule.cost;
  out.solve_time = (ros::WallTime::now() - t0).toSec();
  out.num_late = static_cast<uint32_t>(schedule.num_late);
  out.makespan = ros::Time(std::max(0.0, schedule.makespan_s + epoch));
  for (const Assignment& as : schedule.assignments)
  {
    Tracked& t = tracked_[ids[as.arrival_index]];
    const Arrival& a = problem.arrivals[as.arrival_index];
    uam_msgs::RtaAssignment m;
    m.header.stamp = stamp;
    m.header.frame_id = "vertiport";
    m.aircraft_id = a.id;
    m.vehicle_type = t.request.vehicle_type;
    m.status = as.status == Status::Late ? uam_msgs::RtaAssignment::STATUS_LATE : uam_msgs::RtaAssignment::STATUS_SCHEDULED;
    m.message = as.status == Status::Late ? "latest time cannot be met by " + std::to_string(as.lateness_s) +
                                                " s: hold or divert"
                                          : "";
    m.eta = t.request.eta;  // as requested (the FCFS key may be an earlier announced ETA)
    m.earliest = ros::Time(a.earliest_s + epoch);
    m.latest = ros::Time(a.latest_s + epoch);
    m.rta = ros::Time(as.rta_s + epoch);
    m.landing_time = ros::Time(as.landing_time_s + epoch);
    m.sequence_position = static_cast<uint32_t>(as.position);
    m.pad = static_cast<uint32_t>(as.pad);
    m.delay = (m.rta - m.eta).toSec();
    m.lateness = as.lateness_s;
    m.frozen = a.fixed;
    m.state = t.request.state;
    const bool changed = !t.assigned || std::fabs((m.rta - t.assignment.rta).toSec()) > params_.rta_change_tolerance_s ||
                         m.pad != t.assignment.pad || m.status != t.assignment.status ||
                         m.frozen != t.assignment.frozen;
    m.revision = t.assigned ? t.assignment.revision + (changed ? 1 : 0) : 1;
    t.assignment = m;
    t.assigned = true;
    if (t.recent_slots.empty() || std::fabs(t.recent_slots.back().first - m.rta.toSec()) > kSameTime_s ||
        t.recent_slots.back().second != m.pad)
    {
      t.recent_slots.emplace_back(m.rta.toSec(), m.pad);
      if (t.recent_slots.size() > kRecentSlots)
        t.recent_slots.pop_front();
    }
    if (changed || a.id == answer_id)
      rta_pub_.publish(m);
    out.assignments.push_back(m);
  }
  schedule_pub_.publish(out);
  if (schedule.num_late > 0)
    ROS_WARN_THROTTLE_NAMED(10.0, kLogger, "%d of %zu aircraft LATE", schedule.num_late, schedule.assignments.size());
}

}  // namespace uam_scheduler
