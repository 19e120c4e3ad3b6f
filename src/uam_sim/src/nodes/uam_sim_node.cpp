// uam_sim node: publishes /clock faster than real time, EtaRequests as aircraft enter the planning
// horizon, per-aircraft state, tf and markers; flies the latest Trajectory4D of each aircraft
// (kinematic fallback until one arrives); announces landings; re-announces every flying aircraft to a
// restarted scheduler; ends when every aircraft has landed or diverted and prints a summary (also
// latched on /uam/sim_summary as JSON). Topics and parameters: the package README.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/BatteryState.h>
#include <std_msgs/String.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <uam_msgs/EtaRequest.h>
#include <uam_msgs/RtaAssignment.h>
#include <uam_msgs/Schedule.h>
#include <uam_msgs/SchedulerEpoch.h>
#include <uam_msgs/Trajectory4D.h>
#include <uam_msgs/VehicleState.h>
#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "uam_sim/ros_conversions.h"
#include "uam_sim/run_setup.h"
#include "uam_sim/simulator.h"

namespace uam_sim {

namespace {
const char* kLog = "uam_sim";

/// Node names in a list separated by spaces or commas, resolved ("uam_trajopt" -> "/uam_trajopt");
/// an entry ending in '*' stands for every registered node whose name begins with it
/// ("uam_trajopt*" -> /uam_trajopt, /uam_trajopt_1, ...).
std::vector<std::string> nodeNames(const std::string& list) {
  std::vector<std::string> out, registered;
  bool listed = false;
  std::string name;
  std::istringstream in(list);
  while (in >> name) {
    std::stringstream parts(name);
    std::string part;
    while (std::getline(parts, part, ',')) {
      if (part.empty()) continue;
      if (part.back() != '*') {
        out.push_back(ros::names::resolve(part));
        continue;
      }
      if (!listed) listed = ros::master::getNodes(registered);
      const std::string prefix = ros::names::resolve(part.substr(0, part.size() - 1));
      for (const std::string& node : registered)
        if (node.compare(0, prefix.size(), prefix) == 0 &&
            std::find(out.begin(), out.end(), node) == out.end())
          out.push_back(node);
    }
  }
  return out;
}

/// Messages from one publisher instance on one topic: how many arrived here, and how many that
/// instance published (its own sequence counter: roscpp writes header.seq = 0, 1, 2, ... per publication).
struct PublisherCount {
  long received = 0;
  long published = 0;  ///< header.seq of the last message + 1
  uint32_t last_seq = 0;
};

/// Publisher instances of one node name on one topic, in order of appearance: a restarted node
/// publishes under the same name with header.seq starting at 0 again, which starts a new instance.
struct PublisherInstances {
  std::vector<PublisherCount> instances;
  void count(uint32_t seq) {
    if (instances.empty() || seq <= instances.back().last_seq) instances.emplace_back();
    PublisherCount& c = instances.back();
    ++c.received;
    c.published = std::max(c.published, static_cast<long>(seq) + 1);
    c.last_seq = seq;
  }
  long received() const {
    long n = 0;
    for (const PublisherCount& c : instances) n += c.received;
    return n;
  }
  long published() const {
    long n = 0;
    for (const PublisherCount& c : instances) n += c.published;
    return n;
  }
};

}  // namespace

/// Node parameters (private namespace); see launch/ and the package README for documentation.
struct SimNodeParams {
  std::string config_dir;          ///< repository config/ directory (required)
  std::string scenario;            ///< scenario name: <config_dir>/scenarios/<scenario>.yaml
  std::string scenario_file;       ///< explicit scenario path (overrides scenario)
  std::string traffic_file;        ///< replay this traffic CSV instead of generating traffic
  std::string traffic_out;         ///< write the traffic actually flown to this CSV
  std::string summary_file;        ///< write the summary JSON here
  double time_factor = 0.0;        ///< > 0 overrides the scenario's time_factor [-]
  double tick_rate_hz = 50.0;      ///< wall-clock update rate [Hz]
  double state_period_s = 1.0;     ///< simulated period of state / tf messages [s]
  double marker_period_s = 2.0;    ///< simulated period of rviz markers [s]
  double fallback_min_speed_fraction = 0.5;  ///< multirotor fallback: slowest cruise = fraction * nominal
  int min_eta_subscribers = 0;     ///< wait until /uam/eta_requests has this many subscribers
  bool wait_for_recorder = false;  ///< wait until every own topic has a subscriber (rosbag record)
  std::string wait_for_service;    ///< wait for this service (e.g. the trajectory optimizer)
  double startup_timeout_s = 20.0; ///< wall time to wait for the above [s]
  double settle_time_s = 1.0;      ///< extra wall time after the above before the clock starts [s]
  double shutdown_delay_s = 1.0;   ///< wall time to keep spinning after the summary [s]
  /// Upstream nodes (scheduler, optimizer) asked to shut down when the run is over, before the
  /// summary counts are taken, so that nothing reaches /uam after them (space/comma separated).
  std::string stop_nodes_at_end;
  double stop_timeout_s = 10.0;    ///< wall time to wait for them to leave the ROS graph [s]
  int rta_queue_size = 10000;         ///< /uam/rta subscriber queue [messages]
  int trajectory_queue_size = 10000;  ///< /uam/trajectories subscriber queue [messages]
  int schedule_queue_size = 10000;    ///< /uam/schedule subscriber queue [messages]
  int eta_queue_size = 10000;         ///< /uam/eta_requests publisher queue [messages]
  /// A new scheduler epoch: wait up to this long for the new scheduler to subscribe to
  /// /uam/eta_requests (min_eta_subscribers) before re-announcing [s, wall].
  double reannounce_wait_s = 3.0;
  int reannounce_attempts = 3;  ///< re-announcements to one epoch at most (the later ones only while unanswered)
  /// Incoming times (RTA, landing, trajectory stamps) further than this from the current time are
  /// rejected as out of range [s].
  double max_time_offset_s = 86400.0;
  SimSettings sim;
};

class UamSimNode {
 public:
  UamSimNode(ros::NodeHandle nh, ros::NodeHandle nh_private) : nh_(nh), pnh_(nh_private), diag_(nh, nh_private) {
    loadParams();
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    eta_pub_ = nh_.advertise<uam_msgs::EtaRequest>("/uam/eta_requests", params_.eta_queue_size);
    state_pub_ = nh_.advertise<uam_msgs::VehicleState>("/uam/vehicle_states", 1000);
    landing_pub_ = nh_.advertise<uam_msgs::VehicleState>("/uam/landings", 100, true);
    marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("/uam/markers", 10);
    wind_marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("/uam/wind_markers", 1, true);
    route_marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("/uam/route_markers", 100);
    summary_pub_ = nh_.advertise<std_msgs::String>("/uam/sim_summary", 1, true);
    battery_pub_ = nh_.advertise<sensor_msgs::BatteryState>("/uam/battery_states", 1000);
    battery_truth_pub_ = nh_.advertise<sensor_msgs::BatteryState>("/uam/sim/battery_truth", 1000);
    rta_sub_ = nh_.subscribe("/uam/rta", params_.rta_queue_size, &UamSimNode::onRta, this);
    traj_sub_ = nh_.subscribe("/uam/trajectories", params_.trajectory_queue_size, &UamSimNode::onTrajectory, this);
    schedule_sub_ = nh_.subscribe("/uam/schedule", params_.schedule_queue_size, &UamSimNode::onSchedule, this);
    epoch_sub_ = nh_.subscribe("/uam/scheduler_epoch", 10, &UamSimNode::onEpoch, this);
    diag_.setHardwareID("uam_sim");
    diag_.add("simulation", this, &UamSimNode::diagnose);
  }

  bool ok() const { return ok_; }

  /// Runs the scenario to the end; returns the process exit code.
  int run() {
    publishClock(sim_->now());
    publishStaticTf();
    waitForPeers();
    publishWindMarkers();
    const double dt = scenario_.time_factor / params_.tick_rate_hz;
    ros::WallRate rate(params_.tick_rate_hz);
    const auto wall_start = std::chrono::steady_clock::now();
    ROS_INFO_NAMED(kLog, "scenario '%s': %zu aircraft, %s ops, %d pad(s), time factor %.1f",
                   scenario_.name.c_str(), sim_->records().size(), operationsName(scenario_.operations).c_str(),
                   scenario_.vertiport.num_pads, scenario_.time_factor);
    double t = sim_->now();
    double next_state = t, next_marker = t;
    bool timed_out = false;
    while (ros::ok() && !sim_->finished()) {
      t += dt;
      if (t > scenario_.start_time_s + scenario_.max_duration_s) {
        timed_out = true;
        ROS_ERROR_NAMED(kLog, "max_duration_s (%.0f s) reached with aircraft still flying: ending the run",
                        scenario_.max_duration_s);
        break;
      }
      publishClock(t);
      try {
        handle(sim_->advance(t));
        publishTelemetry();
        ros::spinOnce();  // RTAs and trajectories, applied at the current simulated time
        reannounceIfDue();
      } catch (const ScenarioError& e) {  // e.g. an aircraft that cannot make headway in the forecast wind
        ROS_ERROR_NAMED(kLog, "the simulation cannot go on: %s", e.what());
        sim_error_ = e.what();
        break;
      }
      if (ros::WallTime::now() >= next_diagnostics_) {
        diag_.force_update();
        next_diagnostics_ = ros::WallTime::now() + ros::WallDuration(1.0);
      }
      if (t >= next_state) {
        publishStates(t);
        next_state += params_.state_period_s;
      }
      if (t >= next_marker) {
        publishMarkers(t);
        next_marker += params_.marker_period_s;
      }
      rate.sleep();
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    publishStates(t);
    publishMarkers(t);
    run_over_ = true;
    stopUpstreamNodes(t);
    finish(t, wall_s, timed_out);
    // Keep the clock alive a little so the recorder receives everything before the launch ends.
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(params_.shutdown_delay_s);
    ros::WallRate tail(20.0);
    while (ros::ok() && ros::WallTime::now() < until) {
      publishClock(t);
      ros::spinOnce();
      tail.sleep();
    }
    return timed_out || !sim_error_.empty() ? 1 : 0;
  }

 private:
  template <typename T>
  void param(const std::string& name, T* value) {
    pnh_.param(name, *value, *value);
  }

  void loadParams() {
    SimNodeParams& p = params_;
    if (!pnh_.getParam("config_dir", p.config_dir)) {
      ROS_ERROR_NAMED(kLog, "required parameter ~config_dir is missing (the repository's config/ directory)");
      return;
    }
    param("scenario", &p.scenario);
    param("scenario_file", &p.scenario_file);
    param("traffic_file", &p.traffic_file);
    param("traffic_out", &p.traffic_out);
    param("summary_file", &p.summary_file);
    param("time_factor", &p.time_factor);
    param("tick_rate_hz", &p.tick_rate_hz);
    param("state_period_s", &p.state_period_s);
    param("marker_period_s", &p.marker_period_s);
    param("fallback_min_speed_fraction", &p.fallback_min_speed_fraction);
    param("min_eta_subscribers", &p.min_eta_subscribers);
    param("wait_for_recorder", &p.wait_for_recorder);
    param("wait_for_service", &p.wait_for_service);
    param("startup_timeout_s", &p.startup_timeout_s);
    param("settle_time_s", &p.settle_time_s);
    param("shutdown_delay_s", &p.shutdown_delay_s);
    param("stop_nodes_at_end", &p.stop_nodes_at_end);
    param("stop_timeout_s", &p.stop_timeout_s);
    param("rta_wait_timeout_s", &p.sim.rta_wait_timeout_s);
    param("divert_late", &p.sim.divert_late);
    param("divert_battery_late", &p.sim.divert_battery_late);
    param("eta_update_threshold_s", &p.sim.eta_update_threshold_s);
    param("eta_update_period_s", &p.sim.eta_update_period_s);
    param("rta_match_tolerance_s", &p.sim.rta_match_tolerance_s);
    param("rta_queue_size", &p.rta_queue_size);
    param("trajectory_queue_size", &p.trajectory_queue_size);
    param("schedule_queue_size", &p.schedule_queue_size);
    param("eta_queue_size", &p.eta_queue_size);
    param("reannounce_wait_s", &p.reannounce_wait_s);
    param("reannounce_attempts", &p.reannounce_attempts);
    param("max_time_offset_s", &p.max_time_offset_s);
    for (const auto& [name, value] : {std::pair<const char*, int>{"rta_queue_size", p.rta_queue_size},
                                      {"trajectory_queue_size", p.trajectory_queue_size},
                                      {"schedule_queue_size", p.schedule_queue_size},
                                      {"eta_queue_size", p.eta_queue_size},
                                      {"reannounce_attempts", p.reannounce_attempts}})
      if (value < 1) {
        ROS_ERROR_NAMED(kLog, "~%s must be >= 1 (got %d)", name, value);
        return;
      }
    if (!(p.reannounce_wait_s >= 0.0) || !(p.max_time_offset_s > 0.0)) {
      ROS_ERROR_NAMED(kLog, "~reannounce_wait_s must be >= 0 and ~max_time_offset_s > 0");
      return;
    }
    if (p.scenario_file.empty() && p.scenario.empty()) {
      ROS_ERROR_NAMED(kLog, "set ~scenario (name under config/scenarios/) or ~scenario_file");
      return;
    }
    if (p.tick_rate_hz <= 0.0 || p.state_period_s <= 0.0 || p.marker_period_s <= 0.0) {
      ROS_ERROR_NAMED(kLog, "~tick_rate_hz, ~state_period_s and ~marker_period_s must be > 0");
      return;
    }
    const std::string path =
        p.scenario_file.empty() ? p.config_dir + "/scenarios/" + p.scenario + ".yaml" : p.scenario_file;
    try {
      scenario_ = loadScenarioFile(path, p.config_dir);
      if (p.time_factor > 0.0) scenario_.time_factor = p.time_factor;
      std::vector<Arrival> traffic =
          p.traffic_file.empty() ? generateTraffic(scenario_) : readTrafficCsv(p.traffic_file, scenario_);
      if (traffic.empty()) {
        ROS_ERROR_NAMED(kLog, "scenario '%s' produced no traffic", scenario_.name.c_str());
        return;
      }
      if (!p.traffic_out.empty()) writeTrafficCsv(p.traffic_out, traffic);
      std::map<std::string, VehiclePerformance> vehicles = loadVehiclePerformances(
          traffic, p.config_dir, scenario_.vertiport.meter_fix_altitude_m, p.fallback_min_speed_fraction);
      for (const auto& [type, v] : vehicles)
        ROS_INFO_NAMED(kLog, "%s: cruise %.2f m/s, VMO %.2f, fallback min %.2f m/s, descent %.1f s, hover %.1f kW",
                       type.c_str(), v.cruise_speed_mps, v.vmo_mps, v.min_speed_mps, v.descent_time_s,
                       v.hover_power_W / 1e3);
      const ScenarioWind& w = scenario_.wind;
      ROS_INFO_NAMED(kLog, "wind: forecast %s, truth %s, turbulence %s; route planner %s, no-fly zones %s",
                     w.forecast_file.empty() ? "calm" : w.forecast_file.c_str(),
                     w.truth_file.empty() ? "calm" : w.truth_file.c_str(),
                     w.turbulence ? ("seed " + std::to_string(w.turbulence->seed)).c_str() : "none",
                     scenario_.route_planner.c_str(), scenario_.no_fly_file.empty() ? "none" : scenario_.no_fly_file.c_str());
      sim_ = std::make_unique<TrafficSimulator>(scenario_, std::move(traffic), std::move(vehicles), p.sim);
      ok_ = true;
    } catch (const std::exception& e) {
      ROS_ERROR_NAMED(kLog, "cannot set up the scenario: %s", e.what());
    }
  }

  void waitForPeers() {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(params_.startup_timeout_s);
    auto waiting = [&]() {
      if (eta_pub_.getNumSubscribers() < static_cast<uint32_t>(params_.min_eta_subscribers)) return true;
      if (params_.wait_for_recorder)
        for (const ros::Publisher* pub : {&eta_pub_, &state_pub_, &landing_pub_, &marker_pub_, &summary_pub_,
                                          &battery_pub_, &battery_truth_pub_})
          if (pub->getNumSubscribers() == 0) return true;
      if (!params_.wait_for_service.empty() && !ros::service::exists(params_.wait_for_service, false)) return true;
      return false;
    };
    ros::WallRate r(20.0);
    while (ros::ok() && waiting()) {
      if (ros::WallTime::now() > deadline) {
        ROS_WARN_NAMED(kLog, "startup: peers not all present after %.0f s (eta subscribers %u of %d%s%s): starting anyway",
                       params_.startup_timeout_s, eta_pub_.getNumSubscribers(), params_.min_eta_subscribers,
                       params_.wait_for_recorder ? ", recorder" : "",
                       params_.wait_for_service.empty() ? "" : (", service " + params_.wait_for_service).c_str());
        break;
      }
      publishClock(sim_->now());
      ros::spinOnce();
      r.sleep();
    }
    const ros::WallTime settle = ros::WallTime::now() + ros::WallDuration(params_.settle_time_s);
    while (ros::ok() && ros::WallTime::now() < settle) {
      publishClock(sim_->now());
      ros::spinOnce();
      r.sleep();
    }
  }

  void publishClock(double t) {
    rosgraph_msgs::Clock c;
    c.clock = safeRosTime(t);
    clock_pub_.publish(c);
  }

  void publishStaticTf() {
    geometry_msgs::TransformStamped tf;
    tf.header.stamp = safeRosTime(sim_->now());
    tf.header.frame_id = "map";
    tf.child_frame_id = "vertiport";
    tf.transform.translation.x = scenario_.vertiport.map_x_m;
    tf.transform.translation.y = scenario_.vertiport.map_y_m;
    tf.transform.translation.z = scenario_.vertiport.map_z_m;
    tf.transform.rotation.w = 1.0;
    static_tf_.sendTransform(tf);
  }

  /// Asks `node` to shut down through its ROS slave API (what `rosnode kill` does).
  bool requestNodeShutdown(const std::string& node, std::string* why) {
    XmlRpc::XmlRpcValue request, response, payload;
    request[0] = ros::this_node::getName();
    request[1] = node;
    if (!ros::master::execute("lookupNode", request, response, payload, false)) {
      *why = "not registered with the master";
      return false;
    }
    std::string host;
    uint32_t port = 0;
    if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) {
      *why = "bad slave URI " + static_cast<std::string>(payload);
      return false;
    }
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    XmlRpc::XmlRpcValue args, result;
    args[0] = ros::this_node::getName();
    args[1] = std::string("uam_sim: the run is over");
    const bool ok = client.execute("shutdown", args, result) && !client.isFault();
    client.close();
    if (!ok) *why = "the shutdown call failed";
    return ok;
  }

  /// True once each of `nodes` has been seen unregistered (a respawned instance may register again
  /// later) and our subscriptions hold no link to a publisher the master no longer lists (so
  /// everything they sent us has been read and queued).
  bool upstreamGone(const std::vector<std::string>& nodes, std::set<std::string>* seen_gone) {
    bool all_gone = true;
    for (const std::string& node : nodes) {
      if (seen_gone->count(node)) continue;
      XmlRpc::XmlRpcValue request, response, payload;
      request[0] = ros::this_node::getName();
      request[1] = node;
      if (ros::master::execute("lookupNode", request, response, payload, false))
        all_gone = false;
      else
        seen_gone->insert(node);
    }
    if (!all_gone) return false;
    XmlRpc::XmlRpcValue request, response, state;
    request[0] = ros::this_node::getName();
    if (!ros::master::execute("getSystemState", request, response, state, false)) return false;
    std::map<std::string, int> publishers;
    for (int i = 0; i < state[0].size(); ++i)
      publishers[static_cast<std::string>(state[0][i][0])] = state[0][i][1].size();
    return static_cast<int>(rta_sub_.getNumPublishers()) <= publishers["/uam/rta"] &&
           static_cast<int>(traj_sub_.getNumPublishers()) <= publishers["/uam/trajectories"];
  }

  /// End-of-run handshake: the upstream nodes (~stop_nodes_at_end) are shut down and we wait until
  /// they have left the graph, then handle what they sent before, so the counts in the summary
  /// include every /uam message anybody published (nothing can follow them). The clock stays at t.
  void stopUpstreamNodes(double t) {
    const std::vector<std::string> nodes = nodeNames(params_.stop_nodes_at_end);
    if (nodes.empty()) return;
    const auto start = std::chrono::steady_clock::now();
    for (const std::string& node : nodes) {
      std::string why;
      if (requestNodeShutdown(node, &why))
        stopped_nodes_.push_back(node);
      else
        ROS_WARN_NAMED(kLog, "end of run: cannot stop %s: %s", node.c_str(), why.c_str());
    }
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(params_.stop_timeout_s);
    ros::WallRate r(50.0);
    upstream_stopped_ = false;
    std::set<std::string> seen_gone;
    while (ros::ok() && ros::WallTime::now() < deadline) {
      publishClock(t);
      ros::spinOnce();
      if (upstreamGone(stopped_nodes_, &seen_gone)) {
        upstream_stopped_ = true;
        break;
      }
      r.sleep();
    }
    ros::spinOnce();  // callbacks queued while the last links closed
    stop_wait_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (upstream_stopped_)
      ROS_INFO_NAMED(kLog, "end of run: stopped %s in %.2f s wall", nlohmann::json(stopped_nodes_).dump().c_str(), stop_wait_s_);
    else
      ROS_ERROR_NAMED(kLog, "end of run: %s still in the ROS graph after %.1f s wall: message counts may be incomplete",
                      nlohmann::json(stopped_nodes_).dump().c_str(), params_.stop_timeout_s);
  }

  void handle(const std::vector<SimEvent>& events) {
    for (const SimEvent& e : events) {
      const AircraftRecord* rec = sim_->find(e.aircraft_id);
      if (!rec) continue;
      switch (e.type) {
        case SimEvent::Type::EtaRequest:
        case SimEvent::Type::Withdraw:
        case SimEvent::Type::Commit: {
          const uam_msgs::EtaRequest r = toEtaRequest(*sim_, *rec, e);
          const bool withdraw = e.type == SimEvent::Type::Withdraw;
          if (e.type == SimEvent::Type::Commit) ++count_commits_;
          if (withdraw) withdrawn_.insert(rec->arrival.id);
          eta_pub_.publish(r);
          ++count_eta_;
          ROS_DEBUG_NAMED(kLog, "%s %s ETA %.1f", withdraw ? "withdraw" : e.reason.c_str(), r.aircraft_id.c_str(),
                          e.eta_s);
          break;
        }
        case SimEvent::Type::Landed:
        case SimEvent::Type::Diverted: {
          landing_pub_.publish(toLandingMessage(*sim_, *rec, e));
          ++count_landings_;
          deleteRoute(rec->arrival.id);
          if (e.type == SimEvent::Type::Landed)
            ROS_INFO_NAMED(kLog, "%s landed at t = %.1f s (pad %d, %s)", rec->arrival.id.c_str(),
                           e.time_s - scenario_.start_time_s, rec->assignment.pad,
                           rec->source == ProfileSource::Optimized ? "optimized trajectory" : "kinematic fallback");
          else
            ROS_WARN_NAMED(kLog, "%s diverted: %s", rec->arrival.id.c_str(), e.reason.c_str());
          break;
        }
        case SimEvent::Type::EndOfDischarge:
          ++count_end_of_discharge_;
          ROS_WARN_NAMED(kLog, "%s: battery end of discharge at t = %.1f s (%s); it keeps flying, drawing no charge",
                         rec->arrival.id.c_str(), e.time_s - scenario_.start_time_s, e.reason.c_str());
          break;
      }
    }
  }

  /// Runs one callback body: an exception is caught, counted and logged (throttled, named).
  template <typename F>
  void guarded(const char* callback, F&& body) {
    try {
      body();
    } catch (const std::exception& e) {
      ++callback_errors_;
      last_error_ = std::string(callback) + ": " + e.what();
      ROS_ERROR_THROTTLE_NAMED(10.0, kLog, "%s callback failed: %s (%ld callback errors so far)", callback, e.what(),
                               callback_errors_);
    } catch (...) {
      ++callback_errors_;
      last_error_ = std::string(callback) + ": unknown exception";
      ROS_ERROR_THROTTLE_NAMED(10.0, kLog, "%s callback failed with an unknown exception", callback);
    }
  }

  /// Counts one message of `topic` from the event's publisher instance (the messages carry a Header).
  void countFrom(const std::string& topic, const std::string& publisher, uint32_t seq) {
    upstream_[topic][publisher].count(seq);
  }

  void rejectInput(const char* what, const std::string& id, const std::string& why) {
    ++count_invalid_;
    ROS_WARN_THROTTLE_NAMED(10.0, kLog, "%s for '%s' ignored: %s (%ld invalid messages so far)", what, id.c_str(),
                            why.c_str(), count_invalid_);
  }

  /// Applies an assignment from /uam/rta (@p from_schedule false) or /uam/schedule; true if applied.
  bool apply(const uam_msgs::RtaAssignment& m, bool from_schedule) {
    Assignment a;
    const std::string bad = toAssignment(m, sim_->now(), params_.max_time_offset_s, &a);
    if (!bad.empty()) {
      rejectInput(from_schedule ? "/uam/schedule entry" : "RTA", m.aircraft_id, bad);
      return false;
    }
    if (a.withdrawn && withdrawn_.count(m.aircraft_id)) return false;  // the answer to our own withdrawal
    if (from_schedule && !sim_->isNewer(m.aircraft_id, a)) return false;
    if (m.pad >= static_cast<uint32_t>(scenario_.vertiport.num_pads))
      ROS_WARN_THROTTLE_NAMED(10.0, kLog, "%s: pad %u does not exist (vertiport has %d): using pad 0",
                              m.aircraft_id.c_str(), m.pad, scenario_.vertiport.num_pads);
    std::vector<SimEvent> events;
    std::string why;
    const bool applied = sim_->assign(m.aircraft_id, a, &events, &why);
    if (!applied) {
      if (why.rfind("stale", 0) == 0) {
        ++count_stale_;
        ROS_DEBUG_NAMED(kLog, "RTA for %s ignored: %s", m.aircraft_id.c_str(), why.c_str());
      } else {
        ROS_WARN_THROTTLE_NAMED(10.0, kLog, "RTA for %s ignored: %s", m.aircraft_id.c_str(), why.c_str());
      }
    }
    handle(events);
    return applied;
  }

  /// Revision gaps on /uam/rta: per aircraft within one scheduler epoch, every revision is published.
  void checkRevision(const uam_msgs::RtaAssignment& m) {
    auto& [epoch, revision] = last_rta_version_[m.aircraft_id];
    if (epoch == m.scheduler_epoch && m.revision > revision + 1) {
      ++revision_gaps_;
      ROS_WARN_THROTTLE_NAMED(10.0, kLog, "/uam/rta: %s jumped from revision %u to %u (%ld gaps so far)",
                              m.aircraft_id.c_str(), revision, m.revision, revision_gaps_);
    }
    if (epoch != m.scheduler_epoch || m.revision > revision) {
      epoch = m.scheduler_epoch;
      revision = m.revision;
    }
  }

  void onRta(const ros::MessageEvent<uam_msgs::RtaAssignment const>& event) {
    guarded("/uam/rta", [&]() {
      const uam_msgs::RtaAssignment& m = *event.getConstMessage();
      ++count_rta_;
      countFrom("/uam/rta", event.getPublisherName(), m.header.seq);
      if (m.scheduler_epoch == last_epoch_) epoch_answered_ = true;
      checkRevision(m);
      apply(m, false);
    });
  }

  void onSchedule(const uam_msgs::Schedule::ConstPtr& msg) {
    guarded("/uam/schedule", [&]() {
      ++count_schedules_;
      for (const uam_msgs::RtaAssignment& m : msg->assignments)
        if (apply(m, true)) {
          ++recovered_from_schedule_;
          ROS_INFO_THROTTLE_NAMED(10.0, kLog, "%s: assignment revision %u taken from /uam/schedule",
                                  m.aircraft_id.c_str(), m.revision);
        }
    });
  }

  void onEpoch(const uam_msgs::SchedulerEpoch::ConstPtr& msg) {
    guarded("/uam/scheduler_epoch", [&]() {
      if (epochs_seen_ > 0 && msg->epoch == last_epoch_) return;
      if (run_over_) {  // a scheduler respawned after the end-of-run stop: nothing to announce
        ROS_INFO_NAMED(kLog, "scheduler epoch %lu from %s after the end of the run: ignored",
                       static_cast<unsigned long>(msg->epoch), msg->node.c_str());
        return;
      }
      const bool flying = !sim_->flyingSnapshots().empty();
      ++epochs_seen_;
      last_epoch_ = msg->epoch;
      ROS_INFO_NAMED(kLog, "scheduler epoch %lu from %s (epoch %ld seen)%s", static_cast<unsigned long>(msg->epoch),
                     msg->node.c_str(), epochs_seen_, epochs_seen_ > 1 || flying ? ": re-announcing" : "");
      if (epochs_seen_ > 1 || flying) {
        reannounce_pending_ = true;
        reannounce_attempt_ = 0;
        awaiting_epoch_answer_ = false;
        epoch_answered_ = false;
        reannounce_deadline_ = ros::WallTime::now() + ros::WallDuration(params_.reannounce_wait_s);
      }
    });
  }

  /// Re-announces every flying aircraft once the new scheduler listens (or the wait is over). A
  /// re-announcement that no assignment of the new epoch answers within reannounce_wait_s (it may have
  /// left before the new scheduler's subscription was connected) is sent again, up to
  /// reannounce_attempts times.
  void reannounceIfDue() {
    if (awaiting_epoch_answer_ && !epoch_answered_ && ros::WallTime::now() >= reannounce_deadline_ &&
        reannounce_attempt_ < params_.reannounce_attempts && !sim_->flyingSnapshots().empty()) {
      ROS_WARN_NAMED(kLog, "no answer of scheduler epoch %lu to the re-announcement: sending it again",
                     static_cast<unsigned long>(last_epoch_));
      reannounce_pending_ = true;
    }
    if (!reannounce_pending_) return;
    const bool listening = eta_pub_.getNumSubscribers() >= static_cast<uint32_t>(params_.min_eta_subscribers);
    if (!listening && ros::WallTime::now() < reannounce_deadline_) return;
    reannounce_pending_ = false;
    ++reannounce_attempt_;
    awaiting_epoch_answer_ = true;
    reannounce_deadline_ = ros::WallTime::now() + ros::WallDuration(params_.reannounce_wait_s);
    const std::vector<SimEvent> events = sim_->reannounce(sim_->now());
    long commits = 0;
    for (const SimEvent& e : events) commits += e.type == SimEvent::Type::Commit;
    ++reannouncements_;
    reannounced_ += static_cast<long>(events.size());
    ROS_INFO_NAMED(kLog, "re-announced %zu flying aircraft to scheduler epoch %lu (%ld commits)%s", events.size(),
                   static_cast<unsigned long>(last_epoch_), commits,
                   listening ? "" : ": the new scheduler is not subscribed yet");
    handle(events);
  }

  void onTrajectory(const ros::MessageEvent<uam_msgs::Trajectory4D const>& event) {
    guarded("/uam/trajectories", [&]() {
      const uam_msgs::Trajectory4D& m = *event.getConstMessage();
      ++count_traj_;
      countFrom("/uam/trajectories", event.getPublisherName(), m.header.seq);
      const std::string bad = checkTrajectory(m, sim_->now(), params_.max_time_offset_s);
      if (!bad.empty()) {
        ++count_traj_rejected_;
        rejectInput("trajectory", m.aircraft_id, bad);
        return;
      }
      std::vector<ProfileSample> samples = trajectorySamples(m);
      std::string why;
      try {
        if (samples.size() < 2) throw ScenarioError("fewer than two points");
        if (!sim_->setTrajectory(m.aircraft_id, FlightProfile(std::move(samples), "trajectory " + m.aircraft_id),
                                 m.rta.toSec(), &why))
          throw ScenarioError(why);
        ++count_traj_used_;
        publishRoute(m);
      } catch (const std::exception& e) {
        ++count_traj_rejected_;
        ROS_WARN_THROTTLE_NAMED(10.0, kLog, "trajectory for %s not flown: %s", m.aircraft_id.c_str(), e.what());
      }
    });
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    int flying = 0, pending = 0, landed = 0, diverted = 0;
    for (const AircraftRecord& r : sim_->records()) {
      flying += r.status == AircraftStatus::Flying;
      pending += r.status == AircraftStatus::Pending;
      landed += r.status == AircraftStatus::Landed;
      diverted += r.status == AircraftStatus::Diverted;
    }
    if (callback_errors_ > 0 || count_invalid_ > 0 || revision_gaps_ > 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "callback errors, invalid messages or revision gaps");
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    stat.add("flying", flying);
    stat.add("pending", pending);
    stat.add("landed", landed);
    stat.add("diverted", diverted);
    stat.add("RTAs received", count_rta_);
    stat.add("recovered from schedule", recovered_from_schedule_);
    stat.add("revision gaps", revision_gaps_);
    stat.add("trajectories flown", count_traj_used_);
    stat.add("trajectories rejected", count_traj_rejected_);
    stat.add("scheduler epochs seen", epochs_seen_);
    stat.add("invalid messages", count_invalid_);
    stat.add("battery end of discharge", count_end_of_discharge_);
    stat.add("battery telemetry samples", count_telemetry_);
    stat.add("onboard SoC filters stopped", stopped_filters_.size());
    stat.add("callback errors", callback_errors_);
    stat.add("last error", last_error_);
  }

  void publishTelemetry() {
    for (const BatteryTelemetry& m : sim_->takeTelemetry()) {
      const AircraftRecord* rec = sim_->find(m.aircraft_id);
      if (rec && rec->monitor && !rec->monitor->filterFailure().empty() && stopped_filters_.insert(m.aircraft_id).second)
        ROS_WARN_NAMED(kLog, "%s: onboard SoC filter stopped (%s); it reports its SoC as unknown from now on",
                       m.aircraft_id.c_str(), rec->monitor->filterFailure().c_str());
      battery_pub_.publish(toBatteryState(m, false));
      battery_truth_pub_.publish(toBatteryState(m, true));
      ++count_telemetry_;
    }
  }

  void publishStates(double t) {
    std::vector<geometry_msgs::TransformStamped> transforms;  // one tf message per tick, not one per aircraft
    for (const AircraftSnapshot& s : sim_->flyingSnapshots()) {
      state_pub_.publish(toVehicleState(s));
      ++count_states_;
      geometry_msgs::TransformStamped tf;
      tf.header.stamp = safeRosTime(t);
      tf.header.frame_id = "vertiport";
      tf.child_frame_id = s.record->arrival.id;
      tf.transform.translation.x = s.sample.x_m;
      tf.transform.translation.y = s.sample.y_m;
      tf.transform.translation.z = s.sample.z_m;
      const double yaw = s.ground_speed_mps > 0.1 ? std::atan2(s.sample.vy_mps, s.sample.vx_mps) : s.bearing_rad + M_PI;
      tf2::Quaternion q;
      q.setRPY(0.0, 0.0, yaw);
      tf.transform.rotation.x = q.x();
      tf.transform.rotation.y = q.y();
      tf.transform.rotation.z = q.z();
      tf.transform.rotation.w = q.w();
      transforms.push_back(tf);
      ++count_tf_;
    }
    if (!transforms.empty()) tf_.sendTransform(transforms);
  }

  void publishMarkers(double t) {
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    arr.markers.push_back(clear);
    auto base = [t](const std::string& ns, int id, int type) { return vertiportMarker(ns, id, type, t); };
    for (int i = 0; i < scenario_.vertiport.num_pads; ++i) {
      auto m = base("pads", i, visualization_msgs::Marker::CYLINDER);
      m.pose.position.x = scenario_.vertiport.pad_x_m[i];
      m.pose.position.y = scenario_.vertiport.pad_y_m[i];
      m.scale.x = m.scale.y = 20.0;
      m.scale.z = 0.5;
      m.color.g = 0.8;
      arr.markers.push_back(m);
    }
    int id = 0;
    for (const AircraftSnapshot& s : sim_->flyingSnapshots()) {
      const bool winged = s.record->arrival.vehicle_class == AircraftClass::Winged;
      auto m = base("aircraft", id, visualization_msgs::Marker::SPHERE);
      m.pose.position.x = s.sample.x_m;
      m.pose.position.y = s.sample.y_m;
      m.pose.position.z = s.sample.z_m;
      m.scale.x = m.scale.y = m.scale.z = 150.0;
      m.color.r = winged ? 0.2 : 1.0;
      m.color.g = winged ? 0.4 : 0.6;
      m.color.b = winged ? 1.0 : 0.1;
      if (s.record->has_assignment && s.record->assignment.late) m.color.r = 1.0, m.color.g = 0.0, m.color.b = 0.0;
      if (s.record->battery && s.record->battery->endOfDischarge()) m.color.r = 1.0, m.color.g = 0.0, m.color.b = 1.0;
      arr.markers.push_back(m);
      auto label = base("labels", id, visualization_msgs::Marker::TEXT_VIEW_FACING);
      label.pose.position = m.pose.position;
      label.pose.position.z += 200.0;
      label.scale.z = 150.0;
      label.color.r = label.color.g = label.color.b = 1.0;
      label.text = s.record->arrival.id;
      arr.markers.push_back(label);
      ++id;
    }
    marker_pub_.publish(arr);
    ++count_markers_;
  }

  /// A marker of namespace @p ns in the vertiport frame at time @p t_s.
  static visualization_msgs::Marker vertiportMarker(const std::string& ns, int id, int type, double t_s) {
    visualization_msgs::Marker m;
    m.header.stamp = safeRosTime(t_s);
    m.header.frame_id = "vertiport";
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.color.a = 1.0;
    return m;
  }

  /// The forecast wind as arrows on a grid over the traffic area at the highest cruise altitude, latched: arrow
  /// length wind_arrow_m_per_mps_ per m/s of horizontal wind, the longest arrow 0.8 grid spacings.
  void publishWindMarkers() {
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    arr.markers.push_back(clear);
    const uam_vehicle_models::WindField* field = scenario_.wind.forecast.get();
    double extent = 0.0, altitude = 0.0;
    for (const AirwayConfig& a : scenario_.airways) {
      extent = std::max(extent, a.start_distance_m);
      altitude = std::max(altitude, a.cruise_altitude_m);
    }
    constexpr int kHalfCells = 8;
    const double spacing = extent / kHalfCells, t = sim_->now();
    if (field) {
      std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> arrows;
      double max_speed = 0.0;
      for (int i = -kHalfCells; i <= kHalfCells; ++i)
        for (int j = -kHalfCells; j <= kHalfCells; ++j) {
          const Eigen::Vector2d at(i * spacing, j * spacing);
          const Eigen::Vector3d w = field->windAt(at.x(), at.y(), altitude, t);
          if (!w.allFinite()) continue;
          arrows.emplace_back(at, w.head<2>());
          max_speed = std::max(max_speed, w.head<2>().norm());
        }
      wind_arrow_m_per_mps_ = max_speed > 0.0 ? 0.8 * spacing / max_speed : 0.0;
      int id = 0;
      for (const auto& [at, w] : arrows) {
        if (w.norm() <= 0.0) continue;
        auto m = vertiportMarker("forecast_wind", id++, visualization_msgs::Marker::ARROW, t);
        geometry_msgs::Point tail, head;
        tail.x = at.x();
        tail.y = at.y();
        tail.z = head.z = altitude;
        head.x = at.x() + wind_arrow_m_per_mps_ * w.x();
        head.y = at.y() + wind_arrow_m_per_mps_ * w.y();
        m.points = {tail, head};
        m.scale.x = 0.02 * spacing;  // shaft diameter
        m.scale.y = 0.06 * spacing;  // head diameter
        m.scale.z = 0.1 * spacing;   // head length
        m.color.r = 0.3;
        m.color.g = 0.8;
        m.color.b = 1.0;
        m.color.a = 0.8;
        arr.markers.push_back(m);
      }
    }
    wind_marker_pub_.publish(arr);
    ++count_wind_markers_;
  }

  /// Stable marker id of an aircraft (its index in the traffic).
  int aircraftIndex(const std::string& id) const {
    const auto& records = sim_->records();
    for (std::size_t i = 0; i < records.size(); ++i)
      if (records[i].arrival.id == id) return static_cast<int>(i);
    return -1;
  }

  /// The planned path of a trajectory that is flown (its Trajectory4D positions) as a LINE_STRIP.
  void publishRoute(const uam_msgs::Trajectory4D& traj) {
    const int index = aircraftIndex(traj.aircraft_id);
    if (index < 0) return;
    visualization_msgs::MarkerArray arr;
    auto m = vertiportMarker("planned_routes", index, visualization_msgs::Marker::LINE_STRIP, sim_->now());
    for (const auto& p : traj.points) m.points.push_back(p.position);
    m.scale.x = 40.0;  // line width [m]
    m.color.r = 1.0;
    m.color.g = 0.9;
    m.color.b = 0.2;
    m.text = traj.aircraft_id;
    arr.markers.push_back(m);
    route_marker_pub_.publish(arr);
    ++count_route_markers_;
  }

  void deleteRoute(const std::string& id) {
    const int index = aircraftIndex(id);
    if (index < 0) return;
    visualization_msgs::MarkerArray arr;
    auto m = vertiportMarker("planned_routes", index, visualization_msgs::Marker::LINE_STRIP, sim_->now());
    m.action = visualization_msgs::Marker::DELETE;
    arr.markers.push_back(m);
    route_marker_pub_.publish(arr);
    ++count_route_markers_;
  }

  void finish(double t, double wall_s, bool timed_out) {
    const SimSummary s = sim_->summary();
    const int fallback_only = s.landed_on_fallback;
    nlohmann::json j = runSummaryJson(*sim_, t, wall_s, timed_out);
    j["error"] = sim_error_;
    j["wind"]["arrow_m_per_mps"] = wind_arrow_m_per_mps_;
    j["markers_published"] = {{"/uam/wind_markers", count_wind_markers_}, {"/uam/route_markers", count_route_markers_}};
    j["published"] = {{"/uam/eta_requests", count_eta_}, {"/uam/vehicle_states", count_states_},
                      {"/uam/landings", count_landings_},  {"/uam/markers", count_markers_},
                      {"/uam/sim_summary", 1},             {"tf_transforms", count_tf_},
                      {"/uam/battery_states", count_telemetry_}, {"/uam/sim/battery_truth", count_telemetry_}};
    j["commits_sent"] = count_commits_;
    j["received"] = {{"/uam/rta", count_rta_},
                     {"/uam/trajectories", count_traj_},
                     {"/uam/schedule", count_schedules_},
                     {"trajectories_flown", count_traj_used_},
                     {"trajectories_rejected", count_traj_rejected_},
                     {"stale_assignments", count_stale_},
                     {"invalid_messages", count_invalid_}};
    // per topic and publisher name: received here, and published by that node (its header.seq counter),
    // summed over its instances; per instance (a restarted node is a new instance) in upstream_instances
    nlohmann::json upstream = nlohmann::json::object(), instances = nlohmann::json::object();
    for (const auto& [topic, by_node] : upstream_)
      for (const auto& [node, c] : by_node) {
        upstream[topic][node] = {{"received", c.received()}, {"published", c.published()}};
        nlohmann::json list = nlohmann::json::array();
        for (const PublisherCount& i : c.instances) list.push_back({{"received", i.received}, {"published", i.published}});
        instances[topic][node] = list;
      }
    j["upstream"] = upstream;
    j["upstream_instances"] = instances;
    j["scheduler_epochs_seen"] = epochs_seen_;
    j["reannouncements"] = reannouncements_;
    j["reannounced"] = reannounced_;
    j["recovered_from_schedule"] = recovered_from_schedule_;
    j["revision_gaps"] = revision_gaps_;
    j["callback_errors"] = callback_errors_;
    j["end_of_run"] = {{"stopped_nodes", stopped_nodes_}, {"all_stopped", upstream_stopped_}, {"wait_s", stop_wait_s_}};
    std_msgs::String msg;
    msg.data = j.dump();  // NaN and Inf are written as null
    summary_pub_.publish(msg);
    if (!params_.summary_file.empty()) std::ofstream(params_.summary_file) << msg.data << "\n";
    std::ostringstream text;
    text << std::fixed << std::setprecision(1) << "\n=== uam_sim summary: scenario " << scenario_.name << " ("
         << operationsName(scenario_.operations) << ", " << scenario_.vertiport.num_pads << " pad(s)) ===\n"
         << "aircraft " << s.aircraft << ": landed " << s.landed << ", diverted " << s.diverted << ", late "
         << s.late << (s.pending ? ", NOT FINISHED " + std::to_string(s.pending) : "") << "\n"
         << "landed on optimized trajectory " << s.optimized << ", on kinematic fallback " << fallback_only
         << " (flew fallback at some point: " << s.flew_fallback << "), go-arounds " << s.go_arounds << "\n"
         << "makespan " << s.makespan_s << " s, mean delay " << s.mean_delay_s << " s, max delay " << s.max_delay_s
         << " s, total energy " << s.total_energy_J / 3.6e6 << " kWh\n"
         << "battery: landed below reserve " << s.landings_below_reserve << ", end of discharge " << s.end_of_discharge
         << ", priority landings " << s.priority_landings << ", min SoC at landing "
         << (std::isfinite(s.min_soc_landing) ? std::to_string(s.min_soc_landing) : std::string("n/a")) << "\n"
         << "wind: mean |MF1 arrival error| " << s.mean_abs_mf1_arrival_error_s << " s (max "
         << s.max_abs_mf1_arrival_error_s << " s), mean |energy flown - planned| " << s.mean_abs_energy_error_J / 1e6
         << " MJ (max " << s.max_abs_energy_error_J / 1e6 << " MJ)\n"
         << "simulated " << t - scenario_.start_time_s << " s in " << wall_s << " s wall (factor "
         << scenario_.time_factor << ")\n"
         << "messages: " << count_eta_ << " ETA requests (" << count_commits_ << " commits), " << count_rta_
         << " RTAs, " << count_traj_ << " trajectories (" << count_traj_used_ << " flown), " << count_landings_
         << " landings/diversions\n"
         << "scheduler epochs " << epochs_seen_ << " (re-announced " << reannounced_ << " aircraft), recovered from "
         << "/uam/schedule " << recovered_from_schedule_ << ", revision gaps " << revision_gaps_
         << ", callback errors " << callback_errors_ << "\n";
    ROS_INFO_STREAM_NAMED(kLog, text.str());
  }

  ros::NodeHandle nh_, pnh_;
  SimNodeParams params_;
  ScenarioConfig scenario_;
  std::unique_ptr<TrafficSimulator> sim_;
  bool ok_ = false;
  ros::Publisher clock_pub_, eta_pub_, state_pub_, landing_pub_, marker_pub_, summary_pub_;
  ros::Publisher battery_pub_, battery_truth_pub_, wind_marker_pub_, route_marker_pub_;
  long count_wind_markers_ = 0, count_route_markers_ = 0;
  double wind_arrow_m_per_mps_ = 0.0;  ///< length of a forecast wind arrow per m/s [m]
  std::string sim_error_;              ///< why the simulation stopped early ("" = it did not)
  long count_telemetry_ = 0;
  std::set<std::string> stopped_filters_;  ///< aircraft whose onboard filter stopped (warned once each)
  ros::Subscriber rta_sub_, traj_sub_, schedule_sub_, epoch_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  diagnostic_updater::Updater diag_;
  ros::WallTime next_diagnostics_;
  std::set<std::string> withdrawn_;
  std::map<std::string, std::map<std::string, PublisherInstances>> upstream_;  ///< topic -> publisher -> counts
  std::map<std::string, std::pair<uint64_t, uint32_t>> last_rta_version_;     ///< aircraft -> (epoch, revision)
  std::vector<std::string> stopped_nodes_;
  bool upstream_stopped_ = true;  ///< nothing to stop counts as stopped
  double stop_wait_s_ = 0.0;
  uint64_t last_epoch_ = 0;
  bool run_over_ = false;  ///< the simulation loop has ended (end-of-run handshake and summary)
  bool reannounce_pending_ = false;
  bool awaiting_epoch_answer_ = false;  ///< a re-announcement went out to the current epoch
  bool epoch_answered_ = false;         ///< an assignment of the current epoch arrived since
  int reannounce_attempt_ = 0;
  ros::WallTime reannounce_deadline_;
  std::string last_error_;
  long count_eta_ = 0, count_states_ = 0, count_landings_ = 0, count_markers_ = 0, count_tf_ = 0, count_commits_ = 0;
  long count_rta_ = 0, count_traj_ = 0, count_traj_used_ = 0, count_traj_rejected_ = 0, count_schedules_ = 0;
  long count_stale_ = 0, count_invalid_ = 0, callback_errors_ = 0;
  long count_end_of_discharge_ = 0;
  long epochs_seen_ = 0, reannouncements_ = 0, reannounced_ = 0, recovered_from_schedule_ = 0, revision_gaps_ = 0;
};

}  // namespace uam_sim

int main(int argc, char** argv) {
  ros::init(argc, argv, "uam_sim");
  uam_sim::UamSimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
  if (!node.ok()) return 2;
  return node.run();
}
