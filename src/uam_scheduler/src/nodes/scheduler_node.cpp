#include "uam_scheduler/scheduler_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <uam_msgs/OptimizeTrajectory.h>
#include <uam_msgs/SchedulerEpoch.h>
#include <uam_vehicle_models/vehicle.h>
#include <uam_vehicle_models/yaml_util.h>
#include <yaml-cpp/yaml.h>

#include "uam_scheduler/scenario_config.h"

namespace uam_scheduler
{
namespace
{
const char* kLogger = "uam_scheduler";
constexpr double kLogPeriod_s = 5.0;  // throttle of repeated warnings [s]

template <typename T, class Source>
T param(const Source& nh, const std::string& name, const T& fallback)
{
  T value;
  nh.param(name, value, fallback);
  return value;
}

template <class Source>
double positiveOrZero(const Source& nh, const std::string& name, double fallback)
{
  const double v = param(nh, name, fallback);
  if (!std::isfinite(v) || v < 0.0)
    throw std::runtime_error("parameter ~" + name + " must be a finite number >= 0 (got " + std::to_string(v) + ")");
  return v;
}

template <class Source>
int intInRange(const Source& nh, const std::string& name, int fallback, int low, int high)
{
  const int v = param(nh, name, fallback);
  if (v < low || v > high)
    throw std::runtime_error("parameter ~" + name + " must be in " + std::to_string(low) + ".." + std::to_string(high) +
                             " (got " + std::to_string(v) + ")");
  return v;
}

ros::Time safeRosTime(double t_s)
{
  ros::Time t;
  return toRosTime(t_s, &t) ? t : ros::Time(0);
}

/// A YAML scalar as the rosparam type YAML gives it (bool, int, double, else string), as `rosparam load` does.
XmlRpc::XmlRpcValue toXmlRpc(const YAML::Node& node, const std::string& where)
{
  if (node.IsSequence())
  {
    XmlRpc::XmlRpcValue list;
    list.setSize(static_cast<int>(node.size()));
    for (std::size_t i = 0; i < node.size(); ++i)
      list[static_cast<int>(i)] = toXmlRpc(node[i], where);
    return list;
  }
  if (!node.IsScalar())
    throw std::runtime_error(where + ": only scalars and lists are scheduler parameters");
  const std::string& text = node.Scalar();
  if (node.Tag() != "!")  // unquoted: typed like rosparam
  {
    bool b;
    int i;
    double d;
    if (YAML::convert<bool>::decode(node, b))
      return XmlRpc::XmlRpcValue(b);
    if (YAML::convert<int>::decode(node, i))
      return XmlRpc::XmlRpcValue(i);
    if (YAML::convert<double>::decode(node, d))
      return XmlRpc::XmlRpcValue(d);
  }
  return XmlRpc::XmlRpcValue(text);
}

/// Sets every key of the profile file on `nh` that is not set yet (launch-file overrides win).
void loadProfileIntoParams(const ros::NodeHandle& nh, const std::string& profile_path)
{
  const YAML::Node profile = uam_vehicle_models::loadYamlFileStrict(profile_path);
  if (!profile.IsMap())
    throw std::runtime_error(profile_path + ": a scheduler profile is a mapping of parameter names");
  for (const auto& entry : profile)
  {
    const std::string key = entry.first.as<std::string>();
    if (!nh.hasParam(key))
      nh.setParam(key, toXmlRpc(entry.second, profile_path + ": " + key));
  }
}

/// Pad count from ~scenario_file (its vertiport; its profile is loaded first) or ~vertiport_file;
/// 0 when neither is set. `source` names the vertiport file.
int padsFromScenarioOrVertiport(const ros::NodeHandle& nh, std::string* source)
{
  std::string scenario_file, vertiport_file, config_dir;
  nh.getParam("scenario_file", scenario_file);
  nh.getParam("vertiport_file", vertiport_file);
  if (!scenario_file.empty() && !vertiport_file.empty())
    throw std::runtime_error("parameters ~scenario_file and ~vertiport_file: set one (the scenario names its vertiport)");
  if (!scenario_file.empty())
  {
    if (!nh.getParam("config_dir", config_dir) || config_dir.empty())
      config_dir = scenario_file.substr(0, scenario_file.find_last_of('/')) + "/..";
    const ScenarioSchedulerConfig c = loadScenarioSchedulerConfig(scenario_file, config_dir);
    loadProfileIntoParams(nh, c.profile_path);
    *source = c.vertiport_path;
    return c.num_pads;
  }
  if (!vertiport_file.empty())
  {
    *source = vertiport_file;
    return readVertiportPadCount(vertiport_file);
  }
  return 0;
}

}  // namespace

bool toRosTime(double t_s, ros::Time* out)
{
  if (!insideRosTimeRange(t_s))
    return false;
  double whole = std::floor(t_s);
  uint64_t nsec = static_cast<uint64_t>(std::llround((t_s - whole) * 1e9));
  if (nsec >= 1000000000ull)
  {
    whole += 1.0;
    nsec -= 1000000000ull;
  }
  if (whole > kRosTimeMax_s)
    return false;
  *out = ros::Time(static_cast<uint32_t>(whole), static_cast<uint32_t>(nsec));
  return true;
}

std::string validateVehicleState(const uam_msgs::VehicleState& s)
{
  const std::pair<const char*, double> fields[] = {
    { "distance_to_go", s.distance_to_go }, { "along_track", s.along_track },
    { "altitude", s.altitude },             { "ground_speed", s.ground_speed },
    { "vertical_speed", s.vertical_speed }, { "approach_bearing", s.approach_bearing },
    { "position.x", s.position.x },         { "position.y", s.position.y },
    { "position.z", s.position.z },         { "velocity.x", s.velocity.x },
    { "velocity.y", s.velocity.y },         { "velocity.z", s.velocity.z },
    { "power", s.power },                   { "energy_used", s.energy_used },
  };
  for (const auto& f : fields)
    if (!std::isfinite(f.second))
      return std::string("state.") + f.first + " is not a finite number (" + std::to_string(f.second) + ")";
  if (std::isinf(s.state_of_charge))
    return "state.state_of_charge is infinite (NaN means unknown)";
  if (std::isinf(s.state_of_charge_std) || s.state_of_charge_std < 0.0)
    return "state.state_of_charge_std must be a finite number >= 0 (got " + std::to_string(s.state_of_charge_std) +
           "; 0 or NaN: not given)";
  const std::size_t n = s.battery_cell_state.size(), nc = s.battery_cell_state_covariance.size();
  if (!((n == 0 && nc == 0) || (n == 8 && nc == 64)))
    return "state.battery_cell_state needs 8 entries and battery_cell_state_covariance 64, or both none (got " +
           std::to_string(n) + " and " + std::to_string(nc) + ")";
  for (double v : s.battery_cell_state)
    if (!std::isfinite(v))
      return "state.battery_cell_state has a non-finite entry";
  for (double v : s.battery_cell_state_covariance)
    if (!std::isfinite(v))
      return "state.battery_cell_state_covariance has a non-finite entry";
  return "";
}

ArrivalRequest toArrivalRequest(const uam_msgs::EtaRequest& msg)
{
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ArrivalRequest r;
  r.aircraft_id = msg.aircraft_id;
  r.vehicle_type = msg.vehicle_type;
  r.vehicle_class = msg.vehicle_class;
  r.priority = msg.priority;
  r.slot_pad = msg.slot_pad;
  r.last_revision = msg.last_revision;
  r.stamp_s = msg.header.stamp.toSec();
  r.state_of_charge = msg.state.state_of_charge;
  r.state_of_charge_std = msg.state.state_of_charge_std;
  const bool commit = msg.action == uam_msgs::EtaRequest::ACTION_COMMIT;
  const auto time = [&](const char* name, const ros::Time& t, double if_zero) {
    if (t.nsec >= 1000000000u && r.boundary_error.empty())
      r.boundary_error = std::string(name) + ".nsecs must be < 1e9 (got " + std::to_string(t.nsec) + ")";
    return t.isZero() ? if_zero : t.toSec();
  };
  r.eta_s = time("eta", msg.eta, commit ? kNaN : 0.0);
  r.earliest_s = time("earliest", msg.earliest, kNaN);
  r.latest_s = time("latest", msg.latest, kNaN);
  r.slot_rta_s = commit ? time("slot_rta", msg.slot_rta, 0.0) : kNaN;
  time("header.stamp", msg.header.stamp, 0.0);
  switch (msg.action)
  {
    case uam_msgs::EtaRequest::ACTION_UPDATE:
      r.action = RequestAction::Update;
      break;
    case uam_msgs::EtaRequest::ACTION_WITHDRAW:
      r.action = RequestAction::Withdraw;
      break;
    case uam_msgs::EtaRequest::ACTION_COMMIT:
      r.action = RequestAction::Commit;
      break;
    default:
      r.boundary_error = "unknown action " + std::to_string(msg.action);
  }
  if (r.boundary_error.empty() && r.action == RequestAction::Update && msg.eta.isZero())
    r.boundary_error = "eta is zero (required)";
  if (r.boundary_error.empty() && r.action != RequestAction::Withdraw)
    r.boundary_error = validateVehicleState(msg.state);
  return r;
}

uam_msgs::RtaAssignment toRtaAssignment(const AssignmentOutput& out, const ros::Time& stamp,
                                        const uam_msgs::VehicleState& state)
{
  uam_msgs::RtaAssignment m;
  m.header.stamp = stamp;
  m.header.frame_id = "vertiport";
  m.aircraft_id = out.aircraft_id;
  m.vehicle_type = out.vehicle_type;
  m.status = static_cast<uint8_t>(out.status);
  m.message = out.message;
  m.advisory = static_cast<uint8_t>(out.advisory);
  m.eta = safeRosTime(out.eta_s);
  m.earliest = safeRosTime(out.earliest_s);
  m.latest = safeRosTime(out.latest_s);
  m.latest_source = static_cast<uint8_t>(out.latest_source);
  m.priority = out.priority;
  m.battery_margin = out.battery_margin_s;
  m.rta = safeRosTime(out.rta_s);
  m.landing_time = safeRosTime(out.landing_time_s);
  m.sequence_position = out.sequence_position;
  m.pad = out.pad;
  m.delay = out.delay_s;
  m.lateness = out.lateness_s;
  m.frozen = out.frozen;
  m.revision = out.revision;
  m.scheduler_epoch = out.scheduler_epoch;
  m.request_stamp = safeRosTime(out.request_stamp_s);
  m.requests_answered = out.requests_answered;
  m.state = state;
  return m;
}

std::vector<uam_msgs::RtaAssignment>
toRtaAssignments(const StepResult& result, const ros::Time& stamp,
                 const std::unordered_map<std::string, uam_msgs::VehicleState>& states,
                 const std::unordered_map<std::string, ros::Time>& queued_stamps)
{
  const uam_msgs::VehicleState no_state;
  std::vector<uam_msgs::RtaAssignment> rtas;
  rtas.reserve(result.outputs.size());
  for (const AssignmentOutput& out : result.outputs)
  {
    const auto state = states.find(out.aircraft_id);
    rtas.push_back(toRtaAssignment(out, stamp, state != states.end() ? state->second : no_state));
    const auto queued = queued_stamps.find(out.aircraft_id);
    if (out.requests_answered > 0 && queued != queued_stamps.end())
      rtas.back().request_stamp = queued->second;  // exact, not through double seconds
  }
  return rtas;
}

uam_msgs::AssessArrival::Request toAssessRequest(const uam_msgs::EtaRequest& msg, uint8_t conop)
{
  uam_msgs::AssessArrival::Request q;
  const uam_msgs::VehicleState& s = msg.state;
  q.vehicle_type = msg.vehicle_type;
  q.conop = conop;
  q.distance_to_go = s.distance_to_go;
  q.approach_bearing = s.approach_bearing;
  q.initial_altitude = s.altitude;
  q.initial_speed = s.ground_speed;
  q.state_of_charge = s.state_of_charge;
  q.state_of_charge_std = std::isfinite(s.state_of_charge_std) ? s.state_of_charge_std : 0.0;
  q.cell_state = s.battery_cell_state;
  q.cell_state_covariance = s.battery_cell_state_covariance;
  q.aircraft_id = msg.aircraft_id;
  q.start_time = s.header.stamp.isZero() ? msg.header.stamp : s.header.stamp;
  return q;
}

std::optional<BatteryAssessment> fromAssessResponse(const uam_msgs::AssessArrival::Response& response, double now_s,
                                                    double descent_time_s, std::string* problem)
{
  BatteryAssessment a;
  a.message = response.message;
  a.margin_s = response.margin;
  switch (response.status)
  {
    case uam_msgs::AssessArrival::Response::OK:
      if (response.latest_arrival.isZero() || response.latest_arrival.nsec >= 1000000000u)
      {
        *problem = "answer OK without a latest arrival (" + response.message + ")";
        return std::nullopt;
      }
      a.latest_arrival_s = response.latest_arrival.toSec() - descent_time_s;  // landing -> RTA at MF1
      return a;
    case uam_msgs::AssessArrival::Response::NO_FEASIBLE_ARRIVAL:
      a.latest_arrival_s = now_s;
      a.margin_s = 0.0;
      a.feasible = false;
      return a;
    default:
      *problem = "answer status " + std::to_string(response.status) + ": " + response.message;
      return std::nullopt;
  }
}

namespace
{
/// The parameters from `nh` (a ros::NodeHandle or a YamlParameters: param(), getParam(), hasParam()) with the
/// pad count of the vertiport (0: none; `pads_source` names its file).
template <class Source>
SchedulerNodeParams schedulerParamsFrom(const Source& nh, int vertiport_pads, const std::string& pads_source)
{
  SchedulerNodeParams node;
  ArrivalManagerParams& p = node.manager;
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
  p.rules.num_pads = intInRange(nh, "num_pads", vertiport_pads > 0 ? vertiport_pads : 1, 1, 64);
  if (vertiport_pads > 0 && p.rules.num_pads != vertiport_pads)
    throw std::runtime_error("parameter ~num_pads (" + std::to_string(p.rules.num_pads) + ") disagrees with " +
                             pads_source + " (" + std::to_string(vertiport_pads) +
                             " pads): the pad count belongs in the vertiport file only");
  try
  {
    checkPadCount(p.rules.mode, p.rules.num_pads,
                  "parameters ~operations / pad count" + (pads_source.empty() ? std::string(" (~num_pads)") :
                                                                                " (" + pads_source + ")"));
  }
  catch (const InputError& e)
  {
    throw std::runtime_error(e.what());
  }
  p.solver.window_k = intInRange(nh, "window_k", 3, 1, 10);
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
  p.retire_after_s = positiveOrZero(nh, "retire_after_s", 60.0);
  p.rta_change_tolerance_s = positiveOrZero(nh, "rta_change_tolerance_s", 1e-3);
  p.hysteresis.threshold_s = positiveOrZero(nh, "rta_hysteresis_s", p.hysteresis.threshold_s);
  p.sequence_by_earliest_eta = param(nh, "sequence_by_earliest_eta", p.sequence_by_earliest_eta);
  std::vector<std::string> types;
  if (nh.getParam("known_vehicle_types", types))
  {
    p.known_vehicle_types.clear();
    for (const std::string& t : types)
    {
      if (t.empty())
        throw std::runtime_error("parameter ~known_vehicle_types must not contain an empty name");
      p.known_vehicle_types.insert(t);
    }
    if (p.known_vehicle_types.empty())
      throw std::runtime_error("parameter ~known_vehicle_types must name at least one vehicle type");
  }
  else if (nh.hasParam("known_vehicle_types"))
    throw std::runtime_error("parameter ~known_vehicle_types must be a list of vehicle type names");
  p.max_past_s = positiveOrZero(nh, "max_past_s", p.max_past_s);
  p.max_future_s = positiveOrZero(nh, "max_future_s", p.max_future_s);
  p.max_tracked_aircraft = static_cast<size_t>(intInRange(nh, "max_tracked_aircraft", 10000, 1, 1000000));
  node.timer_period_s = positiveOrZero(nh, "timer_period_s", node.timer_period_s);
  node.batch_period_s = positiveOrZero(nh, "batch_period_s", node.batch_period_s);
  if (node.batch_period_s <= 0.0)
    throw std::runtime_error("parameter ~batch_period_s must be > 0");
  node.startup_collect_s = positiveOrZero(nh, "startup_collect_s", node.startup_collect_s);
  node.request_queue_size = intInRange(nh, "request_queue_size", node.request_queue_size, 1, 10000000);
  node.rta_queue_size = intInRange(nh, "rta_queue_size", node.rta_queue_size, 1, 10000000);
  p.battery.battery_aware = param(nh, "battery_aware", p.battery.battery_aware);
  p.battery.priority_margin_s = positiveOrZero(nh, "priority_margin_s", p.battery.priority_margin_s);
  node.assess_service = param(nh, "assess_service", node.assess_service);
  if (p.battery.battery_aware && node.assess_service.empty())
    throw std::runtime_error("parameter ~assess_service must name the AssessArrival service (~battery_aware is true)");
  node.assess_conop = intInRange(nh, "assess_conop", node.assess_conop, uam_msgs::OptimizeTrajectory::Request::CONOP_FREE,
                                 uam_msgs::OptimizeTrajectory::Request::CONOP_SPLIT);
  node.assess_timeout_s = positiveOrZero(nh, "assess_timeout_s", node.assess_timeout_s);
  if (node.assess_timeout_s <= 0.0)
    throw std::runtime_error("parameter ~assess_timeout_s must be > 0");
  node.assess_retry_s = positiveOrZero(nh, "assess_retry_s", node.assess_retry_s);
  node.assess_cache.soc_tolerance = positiveOrZero(nh, "assess_cache_soc_tolerance", node.assess_cache.soc_tolerance);
  node.assess_cache.distance_tolerance_m = positiveOrZero(nh, "assess_cache_distance_m", node.assess_cache.distance_tolerance_m);
  node.assess_refresh_s = positiveOrZero(nh, "assess_refresh_s", node.assess_refresh_s);
  node.assess_max_wait_s = positiveOrZero(nh, "assess_max_wait_s", node.assess_max_wait_s);
  try
  {
    p.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(std::string("parameter ~") + e.what());
  }
  return node;
}
}  // namespace

SchedulerNodeParams loadSchedulerNodeParams(const ros::NodeHandle& nh)
{
  std::string pads_source;
  int vertiport_pads = 0;
  try
  {
    vertiport_pads = padsFromScenarioOrVertiport(nh, &pads_source);
  }
  catch (const std::exception& e)
  {
    throw std::runtime_error(std::string("configuration: ") + e.what());
  }
  return schedulerParamsFrom(nh, vertiport_pads, pads_source);
}

SchedulerNodeParams loadSchedulerNodeParams(const YamlParameters& params, int vertiport_pads,
                                            const std::string& pads_source)
{
  return schedulerParamsFrom(params, vertiport_pads, pads_source);
}

SchedulerNode::SchedulerNode(ros::NodeHandle nh, ros::NodeHandle nh_private)
  : nh_(nh), nh_private_(nh_private), updater_(nh, nh_private)
{
  params_ = loadSchedulerNodeParams(nh_private_);
  assess_cache_ = BatteryAssessmentCache(params_.assess_cache);
  epoch_ns_ = static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  manager_ = std::make_unique<ArrivalManager>(params_.manager, epoch_ns_);
  start_wall_ = ros::WallTime::now();

  rta_pub_ = nh_.advertise<uam_msgs::RtaAssignment>("/uam/rta", params_.rta_queue_size);
  schedule_pub_ = nh_.advertise<uam_msgs::Schedule>("/uam/schedule", 1, true);
  epoch_pub_ = nh_.advertise<uam_msgs::SchedulerEpoch>("/uam/scheduler_epoch", 1, true);
  uam_msgs::SchedulerEpoch epoch;
  epoch.header.stamp = ros::Time::now();
  epoch.header.frame_id = "vertiport";
  epoch.epoch = epoch_ns_;
  epoch.node = ros::this_node::getName();
  epoch_pub_.publish(epoch);

  updater_.setHardwareID("uam_scheduler");
  updater_.add("arrival manager", this, &SchedulerNode::diagnose);
  diagnostics_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &SchedulerNode::onDiagnosticsTimer, this);

  ros::SubscribeOptions ops;
  ops.initByFullCallbackType<const ros::MessageEvent<uam_msgs::EtaRequest const>&>(
      "/uam/eta_requests", static_cast<uint32_t>(params_.request_queue_size),
      [this](const ros::MessageEvent<uam_msgs::EtaRequest const>& event) { onRequest(event); });
  ops.callback_queue = &intake_queue_;
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  request_sub_ = nh_.subscribe(ops);
  intake_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &intake_queue_);
  intake_spinner_->start();

  batch_timer_ = nh_.createWallTimer(ros::WallDuration(params_.batch_period_s), &SchedulerNode::onBatchTimer, this);
  if (params_.timer_period_s > 0.0)
    timer_ = nh_.createTimer(ros::Duration(params_.timer_period_s), &SchedulerNode::onTimer, this);
  const ArrivalManagerParams& p = params_.manager;
  ROS_INFO_NAMED(kLogger,
                 "uam_scheduler: epoch %llu, %s ops, %d pad(s), method %s k=%d, objective %s, freeze %.0f s, RTA "
                 "hysteresis %.0f s, batch %.3f s, collecting re-announcements for %.1f s; battery %s%s, priority "
                 "below a margin of %.0f s",
                 static_cast<unsigned long long>(epoch_ns_), toString(p.rules.mode).c_str(), p.rules.num_pads,
                 toString(p.solver.method).c_str(), p.solver.window_k, toString(p.solver.objective).c_str(),
                 p.freeze_horizon_s, p.hysteresis.threshold_s, params_.batch_period_s, params_.startup_collect_s,
                 p.battery.battery_aware ? "aware: " : "blind", p.battery.battery_aware ? params_.assess_service.c_str() : "",
                 p.battery.priority_margin_s);
  if (p.battery.battery_aware)  // last: nothing after it throws (a joinable thread must not be destroyed)
    assess_thread_ = std::thread(&SchedulerNode::assessmentLoop, this);
}

SchedulerNode::~SchedulerNode()
{
  if (intake_spinner_)
    intake_spinner_->stop();
  request_sub_.shutdown();
  {
    std::lock_guard<std::mutex> lock(assess_mutex_);
    assess_stop_ = true;
  }
  assess_cv_.notify_all();
  if (assess_thread_.joinable())
    assess_thread_.join();
}

void SchedulerNode::countCallbackError(const char* where, const std::string& what)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++callback_errors_;
    last_callback_error_ = std::string(where) + ": " + what;
  }
  ROS_ERROR_THROTTLE_NAMED(kLogPeriod_s, kLogger, "%s failed: %s", where, what.c_str());
}

void SchedulerNode::onRequest(const ros::MessageEvent<uam_msgs::EtaRequest const>& event)
{
  try
  {
    const uam_msgs::EtaRequest::ConstPtr msg_ptr = event.getConstMessage();
    const uam_msgs::EtaRequest& msg = *msg_ptr;
    ArrivalRequest request = toArrivalRequest(msg);
    uint64_t gap = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++requests_received_;
      const std::string& publisher = event.getPublisherName();
      const auto seq = last_seq_.find(publisher);
      if (seq != last_seq_.end() && msg.header.seq > seq->second + 1)
        gap = msg.header.seq - seq->second - 1;
      transport_gaps_ += gap;
      last_seq_[publisher] = msg.header.seq;
    }
    if (gap > 0)
      ROS_WARN_THROTTLE_NAMED(kLogPeriod_s, kLogger, "%llu ETA request(s) lost in transport from %s (header.seq gap)",
                              static_cast<unsigned long long>(gap), event.getPublisherName().c_str());
    if (!routeToAssessment(msg_ptr, request))
    {
      std::lock_guard<std::mutex> order(submit_order_mutex_);
      if (request.action != RequestAction::Update)
        flushAssessments(request.aircraft_id);
      submitRequest(msg, request);
    }
  }
  catch (const std::exception& e)
  {
    countCallbackError("ETA request callback", e.what());
  }
  catch (...)
  {
    countCallbackError("ETA request callback", "unknown exception");
  }
}

void SchedulerNode::submitRequest(const uam_msgs::EtaRequest& msg, const ArrivalRequest& request)
{
  std::optional<AssignmentOutput> rejected;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rejected = manager_->submit(request, ros::Time::now().toSec());
    if (!rejected)
    {
      states_[request.aircraft_id] = msg.state;
      ros::Time& newest = queued_stamps_[request.aircraft_id];
      newest = std::max(newest, msg.header.stamp);
    }
  }
  if (rejected)
  {
    ROS_WARN_THROTTLE_NAMED(kLogPeriod_s, kLogger, "rejected ETA request '%s': %s", request.aircraft_id.c_str(),
                            rejected->message.c_str());
    rta_pub_.publish(toRtaAssignment(*rejected, ros::Time::now(), msg.state));
  }
}

AssessedState assessedState(const uam_msgs::EtaRequest& msg)
{
  AssessedState s;
  s.vehicle_type = msg.vehicle_type;
  s.state_of_charge = msg.state.state_of_charge;
  s.distance_to_go_m = msg.state.distance_to_go;
  s.state_of_charge_std = std::isfinite(msg.state.state_of_charge_std) ? msg.state.state_of_charge_std : 0.0;
  return s;
}

bool SchedulerNode::routeToAssessment(const uam_msgs::EtaRequest::ConstPtr& msg, ArrivalRequest& request)
{
  const BatteryPolicy& policy = params_.manager.battery;
  if (!policy.battery_aware)
    return false;
  const bool needs = needsBatteryAssessment(request, policy);
  const std::string& id = request.aircraft_id;
  std::lock_guard<std::mutex> lock(assess_mutex_);
  if (request.action != RequestAction::Update)
  {
    // a commit or withdrawal never waits (the caller flushes what waits before it); a commit keeps the
    // battery's latest time of the aircraft's newest assessment
    if (needs)
      request.battery = assess_cache_.newest(id);
    return false;
  }
  const auto enqueue = [&] {
    assess_queue_.push_back({ msg, request, false, ros::WallTime::now() });
    ++assess_pending_[id];
    assess_cv_.notify_one();
    return true;
  };
  if (assess_pending_.count(id) > 0)
    return enqueue();  // behind the aircraft's request that waits for its first assessment
  if (!needs)
    return false;
  request.battery = assess_cache_.find(id, assessedState(*msg));
  if (request.battery)
  {
    ++assess_cache_hits_;
    return false;
  }
  const double now_s = ros::Time::now().toSec();
  request.battery = assess_cache_.newest(id);
  if (request.battery)
  {
    // submitted at once with the newest assessment; a refresh in the background serves later requests
    ++assess_cache_hits_;
    const auto asked = assess_asked_at_s_.find(id);
    if (asked == assess_asked_at_s_.end() || now_s - asked->second >= params_.assess_refresh_s)
    {
      assess_asked_at_s_[id] = now_s;
      ++assess_refreshes_;
      const auto queued = std::find_if(assess_refresh_.begin(), assess_refresh_.end(),
                                       [&](const QueuedAssessment& q) { return q.request.aircraft_id == id; });
      if (queued != assess_refresh_.end())
        *queued = { msg, request, true, ros::WallTime::now() };
      else
        assess_refresh_.push_back({ msg, request, true, ros::WallTime::now() });
      assess_cv_.notify_one();
    }
    return false;
  }
  assess_asked_at_s_[id] = now_s;
  return enqueue();  // the first assessment of the aircraft: its request waits for it
}

void SchedulerNode::flushAssessments(const std::string& aircraft_id)
{
  std::vector<QueuedAssessment> waiting;
  {
    std::lock_guard<std::mutex> lock(assess_mutex_);
    const auto release = [&] {
      const auto pending = assess_pending_.find(aircraft_id);
      if (pending != assess_pending_.end() && --pending->second <= 0)
        assess_pending_.erase(pending);
    };
    if (assess_in_flight_ && assess_in_flight_->request.aircraft_id == aircraft_id && !assess_in_flight_flushed_)
    {
      waiting.push_back(*assess_in_flight_);
      assess_in_flight_flushed_ = true;
      release();
    }
    for (auto it = assess_queue_.begin(); it != assess_queue_.end();)
    {
      if (it->request.aircraft_id != aircraft_id)
      {
        ++it;
        continue;
      }
      waiting.push_back(std::move(*it));
      it = assess_queue_.erase(it);
      release();
    }
  }
  for (QueuedAssessment& q : waiting)
  {
    q.request.battery.reset();  // no assessment yet: the latest time is nominal
    submitRequest(*q.msg, q.request);
  }
}

void SchedulerNode::assessmentLoop()
{
  const BatteryPolicy& policy = params_.manager.battery;
  while (true)
  {
    QueuedAssessment item;
    {
      std::unique_lock<std::mutex> lock(assess_mutex_);
      assess_cv_.wait(lock, [this] { return assess_stop_ || !assess_queue_.empty() || !assess_refresh_.empty(); });
      if (assess_stop_)
        return;
      std::deque<QueuedAssessment>& from = assess_queue_.empty() ? assess_refresh_ : assess_queue_;
      item = std::move(from.front());
      from.pop_front();
      if (!item.refresh_only)
      {
        assess_in_flight_ = item;
        assess_in_flight_flushed_ = false;
      }
    }
    ArrivalRequest& r = item.request;
    // Waited too long behind other calls: submit it now without an assessment, and ask in the background
    // for the aircraft's next request, so that a burst of first requests never holds answers for long.
    const bool overdue =
        !item.refresh_only && (ros::WallTime::now() - item.queued_at).toSec() > params_.assess_max_wait_s;
    if (overdue)
    {
      std::lock_guard<std::mutex> lock(assess_mutex_);
      ++assess_overdue_;
      const auto queued = std::find_if(assess_refresh_.begin(), assess_refresh_.end(), [&](const QueuedAssessment& q) {
        return q.request.aircraft_id == r.aircraft_id;
      });
      if (queued == assess_refresh_.end())
        assess_refresh_.push_back({ item.msg, r, true, ros::WallTime::now() });
    }
    try
    {
      if (!overdue && needsBatteryAssessment(r, policy) && (item.refresh_only || !r.battery))
      {
        const AssessedState state = assessedState(*item.msg);
        {
          std::lock_guard<std::mutex> lock(assess_mutex_);
          r.battery = assess_cache_.find(r.aircraft_id, state);  // an earlier request of the aircraft may have filled it
          if (!r.battery && !item.refresh_only)
            r.battery = assess_cache_.newest(r.aircraft_id);  // a later update queued behind the aircraft's first
          assess_cache_hits_ += r.battery && !item.refresh_only ? 1 : 0;
        }
        if (!r.battery)
        {
          r.battery = callAssessService(*item.msg);
          if (r.battery)
          {
            std::lock_guard<std::mutex> lock(assess_mutex_);
            assess_cache_.store(r.aircraft_id, state, *r.battery);
          }
        }
      }
    }
    catch (const std::exception& e)
    {
      r.battery.reset();
      countCallbackError("battery assessment", e.what());
    }
    if (item.refresh_only)
      continue;
    try
    {
      std::lock_guard<std::mutex> order(submit_order_mutex_);
      bool flushed = false;
      {
        std::lock_guard<std::mutex> lock(assess_mutex_);
        flushed = assess_in_flight_flushed_;
        assess_in_flight_.reset();
        assess_in_flight_flushed_ = false;
        if (!flushed)
        {
          const auto pending = assess_pending_.find(r.aircraft_id);
          if (pending != assess_pending_.end() && --pending->second <= 0)
            assess_pending_.erase(pending);
        }
      }
      if (!flushed)
        submitRequest(*item.msg, r);
    }
    catch (const std::exception& e)
    {
      countCallbackError("submit after battery assessment", e.what());
    }
  }
}

double SchedulerNode::descentTimeOf(uint8_t vehicle_class) const
{
  const SeparationRules& rules = params_.manager.rules;
  return vehicle_class < kNumVehicleClasses ? rules.descent_time_s[vehicle_class] : 0.0;
}

std::optional<BatteryAssessment> SchedulerNode::callAssessService(const uam_msgs::EtaRequest& msg)
{
  const auto unavailable = [this](const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(assess_mutex_);
      ++assess_unavailable_;
      assess_last_problem_ = why;
    }
    ROS_WARN_THROTTLE_NAMED(kLogPeriod_s, kLogger, "battery assessment unavailable (%s): latest time nominal", why.c_str());
    return std::optional<BatteryAssessment>();
  };
  const auto failed = [this](const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(assess_mutex_);
      ++assess_failures_;
      assess_last_problem_ = why;
    }
    ROS_WARN_THROTTLE_NAMED(kLogPeriod_s, kLogger, "battery assessment failed (%s): latest time nominal", why.c_str());
    return std::optional<BatteryAssessment>();
  };
  if (assess_hung_call_.valid())
  {
    if (assess_hung_call_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
      return unavailable("a call to " + params_.assess_service + " still runs after assess_timeout_s");
    assess_hung_call_ = std::future<bool>();
    assess_client_ = ros::ServiceClient();
  }
  if (!assess_client_.isValid())
  {
    const ros::WallTime now = ros::WallTime::now();
    if (!assess_absent_since_.isZero() && (now - assess_absent_since_).toSec() < params_.assess_retry_s)
      return unavailable("service " + params_.assess_service + " absent");
    if (!ros::service::exists(params_.assess_service, false))
    {
      assess_absent_since_ = now;
      return unavailable("service " + params_.assess_service + " absent");
    }
    assess_absent_since_ = ros::WallTime();
    assess_client_ = nh_.serviceClient<uam_msgs::AssessArrival>(params_.assess_service, true);
  }
  auto service = std::make_shared<uam_msgs::AssessArrival>();
  service->request = toAssessRequest(msg, static_cast<uint8_t>(params_.assess_conop));
  ros::ServiceClient client = assess_client_;
  const ros::WallTime started = ros::WallTime::now();
  std::future<bool> call = std::async(std::launch::async, [client, service]() mutable {
    try
    {
      return client.call(*service);
    }
    catch (...)
    {
      return false;
    }
  });
  if (call.wait_for(std::chrono::duration<double>(params_.assess_timeout_s)) != std::future_status::ready)
  {
    assess_hung_call_ = std::move(call);
    return failed("call to " + params_.assess_service + " longer than assess_timeout_s = " +
                  std::to_string(params_.assess_timeout_s) + " s");
  }
  const bool called = call.get();
  const double elapsed_s = (ros::WallTime::now() - started).toSec();
  {
    std::lock_guard<std::mutex> lock(assess_mutex_);
    ++assess_calls_;
    assess_last_call_s_ = elapsed_s;
    assess_largest_call_s_ = std::max(assess_largest_call_s_, elapsed_s);
  }
  if (!called)
  {
    assess_client_ = ros::ServiceClient();
    return failed("call to " + params_.assess_service + " failed");
  }
  std::string problem;
  std::optional<BatteryAssessment> assessment =
      fromAssessResponse(service->response, ros::Time::now().toSec(), descentTimeOf(msg.vehicle_class), &problem);
  if (!assessment)
    return failed(params_.assess_service + ": " + problem);
  if (!assessment->feasible)
  {
    std::lock_guard<std::mutex> lock(assess_mutex_);
    ++assess_no_feasible_;
  }
  return assessment;
}

void SchedulerNode::onBatchTimer(const ros::WallTimerEvent&)
{
  try
  {
    runStep(true);
  }
  catch (const std::exception& e)
  {
    countCallbackError("batch step", e.what());
  }
  catch (...)
  {
    countCallbackError("batch step", "unknown exception");
  }
}

void SchedulerNode::onTimer(const ros::TimerEvent&)
{
  try
  {
    runStep(false);
  }
  catch (const std::exception& e)
  {
    countCallbackError("periodic step", e.what());
  }
  catch (...)
  {
    countCallbackError("periodic step", "unknown exception");
  }
}

void SchedulerNode::onDiagnosticsTimer(const ros::WallTimerEvent&)
{
  try
  {
    updater_.update();
  }
  catch (const std::exception& e)
  {
    countCallbackError("diagnostics", e.what());
  }
}

void SchedulerNode::runStep(bool only_if_queued)
{
  if ((ros::WallTime::now() - start_wall_).toSec() < params_.startup_collect_s)
    return;  // collecting the re-announcement after a (re)start
  const ros::Time stamp = ros::Time::now();
  std::vector<uam_msgs::RtaAssignment> rtas;
  uam_msgs::Schedule schedule;
  bool publish_schedule = false;
  size_t shed = 0, late = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (only_if_queued && manager_->queueLength() == 0)
      return;
    const uint64_t shed_before = manager_->counters().requests_shed;
    const StepResult result = manager_->step(stamp.toSec());
    const uam_msgs::VehicleState no_state;
    const auto stateOf = [&](const std::string& id) -> const uam_msgs::VehicleState& {
      const auto it = states_.find(id);
      return it != states_.end() ? it->second : no_state;
    };
    rtas = toRtaAssignments(result, stamp, states_, queued_stamps_);
    queued_stamps_.clear();
    if (result.changed)
    {
      publish_schedule = true;
      schedule.header.stamp = stamp;
      schedule.header.frame_id = "vertiport";
      const ArrivalManagerParams& p = params_.manager;
      schedule.method = toString(p.solver.method);
      schedule.objective = toString(p.solver.objective);
      schedule.operations = toString(p.rules.mode);
      schedule.num_pads = static_cast<uint32_t>(p.rules.num_pads);
      schedule.makespan = ros::Time(0);
      toRosTime(result.makespan_s, &schedule.makespan);
      schedule.cost = result.cost;
      schedule.solve_time = result.solve_time_s;
      schedule.num_late = static_cast<uint32_t>(result.num_late);
      schedule.scheduler_epoch = epoch_ns_;
      schedule.sequence = ++schedule_sequence_;
      schedule.assignments.reserve(result.schedule.size());
      for (const AssignmentOutput& a : result.schedule)
        schedule.assignments.push_back(toRtaAssignment(a, stamp, stateOf(a.aircraft_id)));
    }
    for (auto it = states_.begin(); it != states_.end();)
      it = manager_->knows(it->first) ? std::next(it) : states_.erase(it);
    std::lock_guard<std::mutex> assess_lock(assess_mutex_);
    const auto tracked = [this](const std::string& id) { return manager_->knows(id) || assess_pending_.count(id) > 0; };
    assess_cache_.retain(tracked);
    for (auto it = assess_asked_at_s_.begin(); it != assess_asked_at_s_.end();)
      it = tracked(it->first) ? std::next(it) : assess_asked_at_s_.erase(it);
    shed = manager_->counters().requests_shed - shed_before;
    late = static_cast<size_t>(result.num_late);
  }
  for (const uam_msgs::RtaAssignment& m : rtas)
    rta_pub_.publish(m);
  if (publish_schedule)
    schedule_pub_.publish(schedule);
  if (shed > 0)
    ROS_WARN_THROTTLE_NAMED(kLogPeriod_s, kLogger, "%zu request(s) shed: more than %zu aircraft tracked", shed,
                            params_.manager.max_tracked_aircraft);
  if (late > 0)
    ROS_WARN_THROTTLE_NAMED(kLogPeriod_s * 2, kLogger, "%zu aircraft LATE", late);
}

void SchedulerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const ArrivalManagerCounters& c = manager_->counters();
  status.add("scheduler epoch", epoch_ns_);
  status.add("queue length", manager_->queueLength());
  status.add("tracked aircraft", manager_->trackedCount());
  status.add("requests received", requests_received_);
  status.add("requests answered", c.requests_answered);
  status.add("requests rejected", c.requests_rejected);
  status.add("requests shed", c.requests_shed);
  status.add("transport gaps", transport_gaps_);
  status.add("LATE aircraft", manager_->lateCount());
  status.add("displaced by commits", c.displaced);
  status.add("commits refused", c.commits_refused);
  status.add("steps", c.steps);
  status.addf("last step [s]", "%.4f", c.last_step_s);
  status.addf("largest step [s]", "%.4f", c.largest_step_s);
  status.add("scheduling failures", c.scheduling_failures);
  status.add("callback errors", callback_errors_);
  const std::string last_error = !last_callback_error_.empty() ? last_callback_error_ : c.last_error;
  status.add("last error", last_error.empty() ? "none" : last_error);
  uint64_t assess_problems = 0;
  {
    std::lock_guard<std::mutex> assess_lock(assess_mutex_);
    status.add("battery aware", params_.manager.battery.battery_aware);
    status.add("battery assessment queue", assess_queue_.size());
    status.add("battery assessments called", assess_calls_);
    status.add("battery assessments from cache", assess_cache_hits_);
    status.add("battery assessment refreshes", assess_refreshes_);
    status.add("requests submitted without their first assessment", assess_overdue_);
    status.add("battery assessment unavailable", assess_unavailable_);
    status.add("battery assessment failures", assess_failures_);
    status.add("battery no feasible arrival", assess_no_feasible_);
    status.addf("last battery assessment call [s]", "%.4f", assess_last_call_s_);
    status.addf("largest battery assessment call [s]", "%.4f", assess_largest_call_s_);
    status.add("last battery assessment problem", assess_last_problem_.empty() ? "none" : assess_last_problem_);
    assess_problems = assess_unavailable_ + assess_failures_;
  }
  if (c.scheduling_failures > 0 || callback_errors_ > 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "errors: " + last_error);
  else if (c.requests_shed > 0 || transport_gaps_ > 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "requests shed or lost in transport");
  else if (manager_->lateCount() > 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, std::to_string(manager_->lateCount()) + " aircraft LATE");
  else if (assess_problems > 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "battery assessment unavailable or failed: latest nominal");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
}

}  // namespace uam_scheduler
