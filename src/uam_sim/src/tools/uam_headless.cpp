// uam_headless: one scenario end to end in one process, without a roscore and without ROS communication
// (src/uam_sim/README.md "Headless runs"). The ROS-free cores run in simulated time: traffic and the
// simulator (uam_sim), the arrival manager (uam_scheduler), the trajectory planner and the battery assessor
// (uam_trajopt). They exchange the same uam_msgs messages the nodes exchange, converted by the nodes' own
// functions; the messages the pipeline would record go into a bag, which analyze_bag turns into the same
// <stem>_aircraft.csv, <stem>_summary.json, ... as `make run`.
//
//   rosrun uam_sim uam_headless --scenario emergent [--seed N] [--set KEY=VALUE ...] [--out DIR]
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <uam_msgs/EtaRequest.h>
#include <uam_msgs/RtaAssignment.h>
#include <uam_msgs/Trajectory4D.h>
#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/vehicle.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "uam_scheduler/scenario_config.h"
#include "uam_scheduler/scheduler_node.h"
#include "uam_sim/ros_conversions.h"
#include "uam_sim/run_setup.h"
#include "uam_sim/scenario.h"
#include "uam_sim/scenario_overrides.h"
#include "uam_sim/simulator.h"
#include "uam_sim/traffic.h"
#include "uam_trajopt/arrival_assessment.h"
#include "uam_trajopt/ros_conversions.h"
#include "uam_trajopt/route_arrival.h"
#include "uam_trajopt/rta_planning.h"
#include "uam_trajopt/trajectory_planner.h"

namespace fs = std::filesystem;

namespace uam_sim {
namespace {

/// A usage error: printed with exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Settings of the headless run (command line and `sim.*` keys).
struct HeadlessSettings {
  SimSettings sim;                           ///< sim.rta_wait_timeout_s, sim.divert_late, ... (uam_sim node params)
  double fallback_min_speed_fraction = 0.5;  ///< sim.fallback_min_speed_fraction [-]
  double tick_rate_hz = 50.0;                ///< sim.tick_rate_hz: the node's rate; step = time_factor / rate [s]
  double state_period_s = 1.0;               ///< sim.state_period_s: VehicleState period [s]
  double max_time_offset_s = 86400.0;        ///< sim.max_time_offset_s: incoming times further away are rejected [s]
  double planning_latency_s = 0.0;           ///< a trajectory is flown this long after its RTA was issued [s]
  bool use_trajopt = true;                   ///< false: the sim flies its kinematic fallback
  int threads = 2;                           ///< concurrent trajectory solves (the trajopt node's num_threads)
};

void setSimKey(HeadlessSettings* h, const std::string& key, const std::string& value) {
  const YAML::Node v = YAML::Load(value);
  const std::map<std::string, double*> numbers = {
      {"rta_wait_timeout_s", &h->sim.rta_wait_timeout_s},     {"eta_update_threshold_s", &h->sim.eta_update_threshold_s},
      {"eta_update_period_s", &h->sim.eta_update_period_s},   {"rta_match_tolerance_s", &h->sim.rta_match_tolerance_s},
      {"fallback_min_speed_fraction", &h->fallback_min_speed_fraction}, {"tick_rate_hz", &h->tick_rate_hz},
      {"state_period_s", &h->state_period_s},                 {"max_time_offset_s", &h->max_time_offset_s}};
  const std::map<std::string, bool*> flags = {{"divert_late", &h->sim.divert_late},
                                              {"divert_battery_late", &h->sim.divert_battery_late}};
  try {
    if (const auto n = numbers.find(key); n != numbers.end()) {
      *n->second = v.as<double>();
      if (!std::isfinite(*n->second) || *n->second < 0.0) throw UsageError("sim." + key + " must be a number >= 0");
      return;
    }
    if (const auto f = flags.find(key); f != flags.end()) {
      *f->second = v.as<bool>();
      return;
    }
  } catch (const YAML::Exception&) {
    throw UsageError("sim." + key + ": bad value '" + value + "'");
  }
  std::string known;
  for (const auto& n : numbers) known += (known.empty() ? "" : ", ") + n.first;
  for (const auto& f : flags) known += ", " + f.first;
  throw UsageError("unknown key 'sim." + key + "' (sim keys: " + known + ")");
}

/// A bag connection header of `topic` published by `callerid` (what rosbag record stores).
template <class M>
boost::shared_ptr<ros::M_string> connectionHeader(const std::string& topic, const std::string& callerid) {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["topic"] = topic;
  (*h)["callerid"] = callerid;
  (*h)["type"] = ros::message_traits::datatype<M>();
  (*h)["md5sum"] = ros::message_traits::md5sum<M>();
  (*h)["message_definition"] = ros::message_traits::definition<M>();
  (*h)["latching"] = "0";
  return h;
}

/// The messages the pipeline publishes, written to a bag with their publisher and header.seq.
class Recorder {
 public:
  explicit Recorder(const std::string& path) { bag_.open(path, rosbag::bagmode::Write); }
  template <class M>
  void write(const std::string& topic, const std::string& callerid, M msg, double time_s) {
    auto& seq = seq_[topic + " " + callerid];
    msg.header.seq = seq++;
    writeRaw(topic, callerid, msg, time_s);
  }
  template <class M>
  void writeRaw(const std::string& topic, const std::string& callerid, const M& msg, double time_s) {
    const std::string key = topic + " " + callerid;
    auto it = headers_.find(key);
    if (it == headers_.end()) it = headers_.emplace(key, connectionHeader<M>(topic, callerid)).first;
    const ros::Time stamp = safeRosTime(time_s);
    bag_.write(topic, stamp.isZero() ? ros::Time(1, 0) : stamp, msg, it->second);
    ++count_[topic];
  }
  long count(const std::string& topic) const {
    const auto it = count_.find(topic);
    return it == count_.end() ? 0 : it->second;
  }
  void close() { bag_.close(); }

 private:
  rosbag::Bag bag_;
  std::map<std::string, boost::shared_ptr<ros::M_string>> headers_;
  std::map<std::string, uint32_t> seq_;
  std::map<std::string, long> count_;
};

const char* kSim = "/uam_sim";
const char* kScheduler = "/uam_scheduler";
const char* kTrajopt = "/uam_trajopt";

/// The pipeline in one process (file comment).
class HeadlessRun {
 public:
  HeadlessRun(const ScenarioConfig& scenario, std::vector<Arrival> traffic, const std::string& config_dir,
              const uam_scheduler::SchedulerNodeParams& scheduler, const HeadlessSettings& settings,
              const std::string& bag_path)
      : scenario_(scenario), settings_(settings), scheduler_params_(scheduler), recorder_(bag_path),
        assess_cache_(scheduler.assess_cache) {
    auto vehicles = loadVehiclePerformances(traffic, config_dir, scenario.vertiport.meter_fix_altitude_m,
                                            settings.fallback_min_speed_fraction);
    for (const Arrival& a : traffic) entries_.insert(a.entry_time_s + scenario.start_time_s);
    sim_ = std::make_unique<TrafficSimulator>(scenario, std::move(traffic), std::move(vehicles), settings.sim);
    manager_ = std::make_unique<uam_scheduler::ArrivalManager>(scheduler.manager, kEpoch);
    uam_trajopt::PlannerOptions options;
    options.config_dir = config_dir;
    planner_ = std::make_unique<uam_trajopt::TrajectoryPlanner>(options);
    // the trajopt workers' wind_file, route_planner and no_fly_file (launch/trajopt_scenario_params.launch)
    route_.planner = scenario.route_planner;
    route_.wind = scenario.wind.forecast;
    route_.zones = uam_trajopt::requestNoFlyZones(scenario.no_fly_file);
    route_.straight_without_route_model = true;
    uam_trajopt::ArrivalAssessorParams assessor;
    assessor.threads = 2;  // the trajopt node's default
    assessor_ = std::make_unique<uam_trajopt::ArrivalAssessor>(*planner_, assessor);
  }

  /// Runs to the end; returns false when max_duration_s stopped it.
  bool run() {
    const auto wall_start = std::chrono::steady_clock::now();
    const double dt = scenario_.time_factor / settings_.tick_rate_hz;
    const double t_end = scenario_.start_time_s + scenario_.max_duration_s;
    double t = sim_->now();
    long tick = 0;
    double next_state = t;
    const double timer = scheduler_params_.timer_period_s;
    double next_timer = timer > 0.0 ? t + timer : std::numeric_limits<double>::infinity();
    bool timed_out = false;
    while (!sim_->finished()) {
      // Nothing flying and nothing due: jump, on the node's tick grid, to the tick before the next entry.
      const auto& records = sim_->records();
      const bool flying = std::any_of(records.begin(), records.end(),
                                      [](const AircraftRecord& r) { return r.status == AircraftStatus::Flying; });
      if (!flying && ready_.empty() && manager_->queueLength() == 0) {
        const auto next = entries_.upper_bound(t);
        if (next != entries_.end()) {
          const long skip = static_cast<long>(std::floor((*next - scenario_.start_time_s) / dt)) - 1;
          if (skip > tick) tick = skip;
        }
      }
      ++tick;
      t = scenario_.start_time_s + tick * dt;
      if (t > t_end) {
        timed_out = true;
        std::cerr << "[headless] max_duration_s (" << scenario_.max_duration_s
                  << " s) reached with aircraft still flying: ending the run\n";
        break;
      }
      handle(sim_->advance(t));
      recordTelemetry();
      if (manager_->queueLength() > 0) schedulerStep(t);
      while (t >= next_timer) {
        schedulerStep(t);
        next_timer += timer;
      }
      flyReadyTrajectories(t);
      if (t >= next_state) {
        recordStates(t);
        next_state += settings_.state_period_s;
      }
    }
    recordStates(t);
    wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    end_time_s_ = t;
    timed_out_ = timed_out;
    return !timed_out;
  }

  /// Writes the sim summary into the bag and closes it; returns the summary.
  nlohmann::json finish() {
    nlohmann::json j = runSummaryJson(*sim_, end_time_s_, wall_s_, timed_out_);
    j["published"] = {{"/uam/eta_requests", recorder_.count("/uam/eta_requests")},
                      {"/uam/vehicle_states", recorder_.count("/uam/vehicle_states")},
                      {"/uam/landings", recorder_.count("/uam/landings")},
                      {"/uam/sim_summary", 1},
                      {"/uam/battery_states", recorder_.count("/uam/battery_states")},
                      {"/uam/sim/battery_truth", recorder_.count("/uam/sim/battery_truth")}};
    j["commits_sent"] = commits_;
    j["received"] = {{"/uam/rta", recorder_.count("/uam/rta")},
                     {"/uam/trajectories", recorder_.count("/uam/trajectories")},
                     {"trajectories_flown", trajectories_flown_},
                     {"trajectories_rejected", trajectories_rejected_},
                     {"stale_assignments", stale_},
                     {"invalid_messages", invalid_}};
    const long rta = recorder_.count("/uam/rta"), traj = recorder_.count("/uam/trajectories");
    j["upstream"] = {{"/uam/rta", {{kScheduler, {{"received", rta}, {"published", rta}}}}},
                     {"/uam/trajectories", {{kTrajopt, {{"received", traj}, {"published", traj}}}}}};
    j["headless"] = {{"step_s", scenario_.time_factor / settings_.tick_rate_hz},
                     {"planning_latency_s", settings_.planning_latency_s},
                     {"use_trajopt", settings_.use_trajopt},
                     {"scheduler_epoch", kEpoch},
                     {"scheduler_steps", manager_->counters().steps},
                     {"trajectory_solves", solves_},
                     {"trajectory_solves_failed", solves_failed_},
                     {"trajectory_solve_wall_s", solve_wall_s_},
                     {"battery_assessments", assessments_},
                     {"battery_assessment_wall_s", assess_wall_s_}};
    std_msgs::String msg;
    msg.data = j.dump();
    recorder_.writeRaw("/uam/sim_summary", kSim, msg, end_time_s_);
    recorder_.close();
    return j;
  }

 private:
  static constexpr uint64_t kEpoch = 1;  ///< the one scheduler instance (fixed: runs are deterministic)

  void handle(const std::vector<SimEvent>& events) {
    for (const SimEvent& e : events) {
      const AircraftRecord* rec = sim_->find(e.aircraft_id);
      if (!rec) continue;
      switch (e.type) {
        case SimEvent::Type::EtaRequest:
        case SimEvent::Type::Withdraw:
        case SimEvent::Type::Commit: {
          uam_msgs::EtaRequest r = toEtaRequest(*sim_, *rec, e);
          if (e.type == SimEvent::Type::Withdraw) withdrawn_.insert(rec->arrival.id);
          commits_ += e.type == SimEvent::Type::Commit;
          recorder_.write("/uam/eta_requests", kSim, r, e.time_s);
          intake(r);
          break;
        }
        case SimEvent::Type::Landed:
        case SimEvent::Type::Diverted:
          recorder_.write("/uam/landings", kSim, toLandingMessage(*sim_, *rec, e), e.time_s);
          break;
        case SimEvent::Type::EndOfDischarge:
          break;
      }
    }
  }

  /// The scheduler node's intake: convert, attach the battery assessment, submit; a rejection is answered at once.
  void intake(const uam_msgs::EtaRequest& msg) {
    using uam_scheduler::RequestAction;
    uam_scheduler::ArrivalRequest request = uam_scheduler::toArrivalRequest(msg);
    attachAssessment(msg, request);
    const double now = sim_->now();
    const std::optional<uam_scheduler::AssignmentOutput> rejected = manager_->submit(request, now);
    if (rejected) {
      answer(uam_scheduler::toRtaAssignment(*rejected, safeRosTime(now), msg.state), now);
      return;
    }
    states_[request.aircraft_id] = msg.state;
    ros::Time& newest = queued_stamps_[request.aircraft_id];
    newest = std::max(newest, msg.header.stamp);
  }

  /// The scheduler node's battery path, synchronous: an update uses the cached assessment of the same state,
  /// else the aircraft's newest one (and refreshes it once it is assess_refresh_s old), else asks the assessor
  /// now; a commit or withdrawal takes the newest.
  void attachAssessment(const uam_msgs::EtaRequest& msg, uam_scheduler::ArrivalRequest& request) {
    const uam_scheduler::BatteryPolicy& policy = scheduler_params_.manager.battery;
    // without the trajectory optimizer there is no assessment service: the latest time stays nominal
    if (!settings_.use_trajopt || !policy.battery_aware || !uam_scheduler::needsBatteryAssessment(request, policy))
      return;
    const std::string& id = request.aircraft_id;
    if (request.action != uam_scheduler::RequestAction::Update) {
      request.battery = assess_cache_.newest(id);
      return;
    }
    const uam_scheduler::AssessedState state = uam_scheduler::assessedState(msg);
    request.battery = assess_cache_.find(id, state);
    if (request.battery) return;
    const double now = sim_->now();
    request.battery = assess_cache_.newest(id);
    const auto asked = assess_asked_at_s_.find(id);
    if (request.battery && asked != assess_asked_at_s_.end() && now - asked->second < scheduler_params_.assess_refresh_s)
      return;
    assess_asked_at_s_[id] = now;
    const std::optional<uam_scheduler::BatteryAssessment> fresh = assess(msg);
    if (fresh) assess_cache_.store(id, state, *fresh);
    if (!request.battery) request.battery = fresh;  // a refresh serves the aircraft's later requests
  }

  std::optional<uam_scheduler::BatteryAssessment> assess(const uam_msgs::EtaRequest& msg) {
    const auto start = std::chrono::steady_clock::now();
    uam_msgs::AssessArrival::Request req =
        uam_scheduler::toAssessRequest(msg, static_cast<uint8_t>(scheduler_params_.assess_conop));
    uam_msgs::AssessArrival::Response res;
    const ros::Time now = safeRosTime(sim_->now());
    const ros::Time start_time = req.start_time.isZero() ? now : req.start_time;
    try {
      const uam_trajopt::ArrivalAssessment a = uam_trajopt::assessRoutedArrival(
          *assessor_, uam_trajopt::requestFromService(req, now), route_, planner_->options().config_dir);
      uam_trajopt::fillResponse(a, start_time, res);
    } catch (const std::exception& e) {
      std::cerr << "[headless] battery assessment of " << msg.aircraft_id << " failed: " << e.what() << "\n";
      return std::nullopt;
    }
    ++assessments_;
    assess_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& rules = scheduler_params_.manager.rules;
    const double descent_s = msg.vehicle_class < uam_scheduler::kNumVehicleClasses
                                 ? rules.descent_time_s[msg.vehicle_class]
                                 : 0.0;
    std::string problem;
    auto assessment = uam_scheduler::fromAssessResponse(res, sim_->now(), descent_s, &problem);
    if (!assessment) std::cerr << "[headless] battery assessment of " << msg.aircraft_id << ": " << problem << "\n";
    return assessment;
  }

  /// The scheduler node's step: outputs as RtaAssignments (request_stamp exact), unknown aircraft forgotten.
  void schedulerStep(double now) {
    const uam_scheduler::StepResult result = manager_->step(now);
    const std::vector<uam_msgs::RtaAssignment> rtas =
        uam_scheduler::toRtaAssignments(result, safeRosTime(now), states_, queued_stamps_);
    queued_stamps_.clear();
    for (auto it = states_.begin(); it != states_.end();)
      it = manager_->knows(it->first) ? std::next(it) : states_.erase(it);
    const auto tracked = [this](const std::string& id) { return manager_->knows(id); };
    assess_cache_.retain(tracked);
    for (auto it = assess_asked_at_s_.begin(); it != assess_asked_at_s_.end();)
      it = tracked(it->first) ? std::next(it) : assess_asked_at_s_.erase(it);
    std::vector<uam_msgs::RtaAssignment> to_plan;
    for (const uam_msgs::RtaAssignment& m : rtas)
      if (answer(m, now)) to_plan.push_back(m);
    plan(to_plan, now);
  }

  /// One /uam/rta message: recorded, applied by the sim (the sim node's apply()); true if the planner takes it.
  bool answer(const uam_msgs::RtaAssignment& m, double now) {
    recorder_.write("/uam/rta", kScheduler, m, now);
    Assignment a;
    const std::string bad = toAssignment(m, sim_->now(), settings_.max_time_offset_s, &a);
    if (!bad.empty()) {
      ++invalid_;
      std::cerr << "[headless] RTA for " << m.aircraft_id << " ignored: " << bad << "\n";
      return false;
    }
    const bool planner_takes = !a.withdrawn;
    if (a.withdrawn && withdrawn_.count(m.aircraft_id)) return planner_takes;  // the answer to its own withdrawal
    std::vector<SimEvent> events;
    std::string why;
    if (!sim_->assign(m.aircraft_id, a, &events, &why) && why.rfind("stale", 0) == 0) ++stale_;
    handle(events);
    return planner_takes;
  }

  /// The trajopt node's planRta() for each assignment of one step (solved concurrently, at most `threads` at
  /// a time): an unchanged arrival is not planned again; the trajectory is ready planning_latency_s later.
  void plan(const std::vector<uam_msgs::RtaAssignment>& assignments, double now) {
    if (!settings_.use_trajopt) return;
    std::vector<std::pair<uam_msgs::RtaAssignment, uam_trajopt::TrajectoryRequest>> jobs;
    for (const uam_msgs::RtaAssignment& a : assignments) {
      const ros::Time arrival = a.landing_time.isZero() ? a.rta : a.landing_time;
      if (!memory_.claim(a.aircraft_id, arrival.toSec())) continue;  // arrival unchanged: already planned
      jobs.emplace_back(a, uam_trajopt::requestFromRta(a, kDefaultConop, false));
    }
    std::vector<std::future<uam_trajopt::TrajectoryResult>> running(jobs.size());
    std::vector<uam_trajopt::TrajectoryResult> results(jobs.size());
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < jobs.size(); k += static_cast<std::size_t>(settings_.threads)) {
      const std::size_t end = std::min(jobs.size(), k + static_cast<std::size_t>(settings_.threads));
      for (std::size_t i = k; i < end; ++i) {
        running[i] = std::async(std::launch::async, [this, &jobs, i] {
          const auto warm_start = memory_.warmStart(jobs[i].first.aircraft_id);
          return uam_trajopt::planRoutedArrival(*planner_, jobs[i].second, route_, warm_start.get()).result;
        });
      }
      for (std::size_t i = k; i < end; ++i)
        results[i] = running[i].get();
    }
    solve_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const uam_msgs::RtaAssignment& a = jobs[i].first;
      ++solves_;
      const uam_trajopt::TrajectoryResult& result = results[i];
      if (result.status != uam_trajopt::PlanStatus::Optimal) {
        ++solves_failed_;
        const ros::Time arrival = a.landing_time.isZero() ? a.rta : a.landing_time;
        std::printf("[headless] t = %.1f s: no trajectory for %s (arrival in %.1f s): %s: %s\n",
                    now - scenario_.start_time_s, a.aircraft_id.c_str(), arrival.toSec() - now,
                    uam_trajopt::toString(result.status), result.message.c_str());
        memory_.release(a.aircraft_id, arrival.toSec());  // a later update (new state) may succeed
        continue;
      }
      memory_.remember(a.aircraft_id, result);
      uam_msgs::Trajectory4D traj =
          uam_trajopt::toTrajectory4D(result, jobs[i].second, a.state.header.stamp, a.aircraft_id, "vertiport");
      traj.rta_revision = a.revision;
      traj.scheduler_epoch = a.scheduler_epoch;
      traj.planner = kTrajopt;
      ready_.emplace(now + settings_.planning_latency_s, traj);
    }
    flyReadyTrajectories(now);
  }

  /// Trajectories whose time has come: recorded and flown (the sim node's onTrajectory()).
  void flyReadyTrajectories(double now) {
    while (!ready_.empty() && ready_.begin()->first <= now + 1e-9) {
      uam_msgs::Trajectory4D m = std::move(ready_.begin()->second);
      ready_.erase(ready_.begin());
      recorder_.write("/uam/trajectories", kTrajopt, m, now);
      const std::string bad = checkTrajectory(m, sim_->now(), settings_.max_time_offset_s);
      std::string why = bad;
      if (bad.empty()) {
        std::vector<ProfileSample> samples = trajectorySamples(m);
        if (samples.size() < 2)
          why = "fewer than two points";
        else if (sim_->setTrajectory(m.aircraft_id, FlightProfile(std::move(samples), "trajectory " + m.aircraft_id),
                                     m.rta.toSec(), &why))
          ++trajectories_flown_;
      }
      if (!why.empty()) ++trajectories_rejected_;
    }
  }

  void recordTelemetry() {
    for (const BatteryTelemetry& m : sim_->takeTelemetry()) {
      recorder_.write("/uam/battery_states", kSim, toBatteryState(m, false), m.time_s);
      recorder_.write("/uam/sim/battery_truth", kSim, toBatteryState(m, true), m.time_s);
    }
  }

  void recordStates(double t) {
    for (const AircraftSnapshot& s : sim_->flyingSnapshots())
      recorder_.write("/uam/vehicle_states", kSim, toVehicleState(s), t);
  }

  static constexpr int kDefaultConop = 1;         ///< the trajopt node's default_conop (config/solver/trajopt.yaml)

  ScenarioConfig scenario_;
  HeadlessSettings settings_;
  uam_scheduler::SchedulerNodeParams scheduler_params_;
  Recorder recorder_;
  std::unique_ptr<TrafficSimulator> sim_;
  std::unique_ptr<uam_scheduler::ArrivalManager> manager_;
  std::unique_ptr<uam_trajopt::TrajectoryPlanner> planner_;
  uam_trajopt::ArrivalRouteInputs route_;  ///< route planner, forecast wind and no-fly zones of the scenario
  std::unique_ptr<uam_trajopt::ArrivalAssessor> assessor_;
  uam_scheduler::BatteryAssessmentCache assess_cache_;
  std::map<std::string, double> assess_asked_at_s_;
  std::unordered_map<std::string, uam_msgs::VehicleState> states_;  ///< newest accepted state per aircraft
  std::unordered_map<std::string, ros::Time> queued_stamps_;  ///< newest stamp of the queued requests per aircraft
  uam_trajopt::RtaPlanningMemory memory_;
  std::multimap<double, uam_msgs::Trajectory4D> ready_;  ///< trajectories by the time they are flown
  std::set<std::string> withdrawn_;
  std::set<double> entries_;  ///< entry times [s, ROS time]
  long commits_ = 0, stale_ = 0, invalid_ = 0, trajectories_flown_ = 0, trajectories_rejected_ = 0;
  long solves_ = 0, solves_failed_ = 0, assessments_ = 0;
  double solve_wall_s_ = 0.0, assess_wall_s_ = 0.0;
  double wall_s_ = 0.0, end_time_s_ = 0.0;
  bool timed_out_ = false;
};

std::string utcStamp() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof(text), "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  return text;
}

/// Runs analyze_bag (its table and summary code) on the bag; returns its exit code.
int analyzeBag(const std::string& bag, const std::string& prefix, bool plots) {
  const std::string script = UAM_SIM_ANALYZE_BAG;
  std::vector<std::string> args = {"/usr/bin/python3", script, bag, "--out-prefix", prefix};
  if (!plots) args.push_back("--no-plots");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

int run(int argc, char** argv) {
  CLI::App app{"One scenario end to end in one process, no roscore: traffic -> scheduler -> trajectory planner -> "
               "sim in simulated time; writes the same <stem>_aircraft.csv and <stem>_summary.json as make run"};
  std::string scenario_arg, out_dir = "runs", config_dir = uam_vehicle_models::defaultConfigDir(), stem;
  std::optional<std::uint32_t> seed;
  std::vector<std::string> sets;
  HeadlessSettings settings;
  bool plots = false, battery_blind = false;
  namespace cli = uam_vehicle_models::cli;
  app.add_option("--scenario", scenario_arg, "config/scenarios/NAME.yaml name, or a scenario file path")->required();
  app.add_option("--seed", seed, "traffic seed replacing the scenario's [integer in 0..4294967295]")
      ->check(cli::integerRange(0, 4294967295LL));
  app.add_option("--set", sets, "KEY=VALUE: override a scenario key by its dotted path (README \"Headless runs\")")
      ->take_all();
  app.add_option("--out", out_dir, "output directory")->capture_default_str();
  app.add_option("--name", stem, "file stem (default <scenario>-headless-<UTC time>-<pid>)");
  app.add_option("--config-dir", config_dir, "the repository's config/ directory")->capture_default_str();
  app.add_option("--planning-latency-s", settings.planning_latency_s,
                 "simulated time from an RTA to its trajectory being flown [s] (0: at once)")
      ->capture_default_str()
      ->check(cli::finiteRange(0.0, 3600.0, "s"));
  app.add_option("--threads", settings.threads, "concurrent trajectory solves")
      ->capture_default_str()
      ->check(cli::integerRange(1, 64));
  app.add_flag("--no-trajopt",
               "no trajectory optimizer (use_trajopt:=false): the sim flies its kinematic fallback and the "
               "scheduler gets no battery assessment");
  app.add_flag("--battery-blind", battery_blind, "scheduler without the battery (battery_aware:=false)");
  app.add_flag("--plots", plots, "also write analyze_bag's plots");
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  settings.use_trajopt = app.count("--no-trajopt") == 0;

  const bool is_path = scenario_arg.find('/') != std::string::npos || fs::path(scenario_arg).extension() == ".yaml";
  const std::string scenario_path = is_path ? scenario_arg : config_dir + "/scenarios/" + scenario_arg + ".yaml";
  if (!fs::exists(scenario_path)) throw UsageError("no scenario file '" + scenario_path + "'");
  if (!is_path && !fs::exists(config_dir)) throw UsageError("no config directory '" + config_dir + "'");
  const std::string scenario_name = fs::path(scenario_path).stem().string();
  if (stem.empty()) stem = scenario_name + "-headless-" + utcStamp() + "-" + std::to_string(getpid());
  fs::create_directories(out_dir);
  const std::string prefix = (fs::absolute(out_dir) / stem).string();

  std::vector<std::pair<std::string, std::string>> overrides;
  if (seed) overrides.emplace_back("seed", std::to_string(*seed));
  if (battery_blind) overrides.emplace_back("scheduler.battery_aware", "false");
  for (const std::string& s : sets) overrides.push_back(parseOverride(s));
  EffectiveScenario effective;
  try {
    effective = writeEffectiveScenario(scenario_path, config_dir, overrides, {"scheduler.", "sim."}, prefix + "_config");
  } catch (const ScenarioError& e) {
    throw UsageError(e.what());
  }
  // Scheduler: the node's loader on the profile with the scheduler.* overrides; the pad count from the vertiport.
  const uam_scheduler::ScenarioSchedulerConfig sched_cfg =
      uam_scheduler::loadScenarioSchedulerConfig(effective.scenario_path, effective.config_dir);
  uam_scheduler::YamlParameters params(YAML::LoadFile(sched_cfg.profile_path), sched_cfg.profile_path);
  std::vector<std::string> scheduler_keys;
  for (const auto& [key, value] : effective.rest) {
    if (key.rfind("sim.", 0) == 0) {
      setSimKey(&settings, key.substr(4), value);
    } else {
      scheduler_keys.push_back(key.substr(10));
      params.set(key.substr(10), value);
    }
  }
  const uam_scheduler::SchedulerNodeParams scheduler =
      uam_scheduler::loadSchedulerNodeParams(params, sched_cfg.num_pads, sched_cfg.vertiport_path);
  for (const std::string& key : scheduler_keys)
    if (!params.queried().count(key)) {
      std::string known;
      for (const std::string& k : params.queried()) known += (known.empty() ? "" : ", ") + k;
      throw UsageError("unknown key 'scheduler." + key + "' (scheduler keys: " + known + ")");
    }

  ScenarioConfig scenario = loadScenarioFile(effective.scenario_path, effective.config_dir);
  std::vector<Arrival> traffic = generateTraffic(scenario);
  if (traffic.empty()) throw UsageError("scenario '" + scenario.name + "' produced no traffic");
  const std::string bag = prefix + ".bag";
  std::cout << "[headless] scenario " << scenario.name << " (" << operationsName(scenario.operations) << ", "
            << scenario.vertiport.num_pads << " pad(s)), seed " << scenario.seed << ", " << traffic.size()
            << " aircraft, step " << scenario.time_factor / settings.tick_rate_hz << " s, planning latency "
            << settings.planning_latency_s << " s" << (settings.use_trajopt ? "" : ", no trajectory planner")
            << (scheduler.manager.battery.battery_aware ? "" : ", battery-blind") << std::endl;
  HeadlessRun pipeline(scenario, std::move(traffic), effective.config_dir, scheduler, settings, bag);
  bool finished = false;
  nlohmann::json sim_summary;
  try {
    finished = pipeline.run();
    sim_summary = pipeline.finish();
  } catch (const std::exception& e) {  // the configuration was fine: a failure of the run itself
    std::cerr << "uam_headless: error: the run failed: " << uam_vehicle_models::cli::oneLine(e.what()) << std::endl;
    return 1;
  }
  std::cout << "[headless] simulated " << sim_summary["end_time"].get<double>() - scenario.start_time_s << " s in "
            << sim_summary["wall_time_s"].get<double>() << " s wall; analysing " << bag << std::endl;
  const int analysis = analyzeBag(bag, prefix, plots);
  if (analysis != 0) {
    std::cerr << "[headless] analyze_bag failed (exit code " << analysis << ")\n";
    return 1;
  }
  std::cout << "[headless] bag:       " << bag << "\n"
            << "[headless] aircraft:  " << prefix << "_aircraft.csv\n"
            << "[headless] summary:   " << prefix << "_summary.json\n"
            << "[headless] traffic:   " << prefix << "_traffic.csv\n"
            << "[headless] config:    " << effective.config_dir << "   (the scenario with its --set overrides)\n";
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(prefix + "_summary.json"));
  nlohmann::json line;
  for (const char* key : {"aircraft", "landed", "diverted", "late", "not_finished", "separation_violations",
                          "makespan_s", "throughput_per_hour", "mean_delay_s", "max_delay_s", "total_energy_kWh",
                          "landings_below_reserve", "landed_on_optimized_trajectory", "landed_on_fallback"})
    line[key] = s.value(key, nlohmann::json());
  line["scenario"] = scenario.name;
  line["seed"] = scenario.seed;
  line["wall_time_s"] = sim_summary["wall_time_s"];
  line["timed_out"] = !finished;
  line["summary_file"] = prefix + "_summary.json";
  line["aircraft_file"] = prefix + "_aircraft.csv";
  std::cout << line.dump() << std::endl;
  return finished ? 0 : 1;
}

}  // namespace
}  // namespace uam_sim

/// Exit codes: 0 done, 1 the run failed or hit max_duration_s or its analysis failed, 2 bad arguments, scenario,
/// override or parameter (one line on stderr, nothing simulated).
int main(int argc, char** argv) {
  try {
    return uam_sim::run(argc, argv);
  } catch (const std::exception& e) {
    return uam_vehicle_models::cli::reportError("uam_headless", e.what());
  }
}
