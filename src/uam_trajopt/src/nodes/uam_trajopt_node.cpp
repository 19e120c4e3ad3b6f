// uam_trajopt node: one trajectory-optimizer worker. Service ~optimize_trajectory; /uam/rta and the
// latched /uam/schedule -> Trajectory4D on /uam/trajectories plus nav_msgs/Path on ~path, for the
// aircraft this worker owns (uam_trajopt::WorkerPool over the heartbeats on /uam/trajopt_workers,
// docs/reliability.md). Owned RTAs go to a latest-wins mailbox per aircraft served by num_threads
// planning threads (an RTA replaced before its solve started is never solved); parameters:
// config/solver/trajopt.yaml. Service ~assess_arrival (battery feasibility against the time to arrival,
// uam_trajopt::ArrivalAssessor) runs on its own callback queue and thread.
#include <uam_trajopt/arrival_assessment.h>
#include <uam_trajopt/ros_conversions.h>
#include <uam_trajopt/rta_planning.h>
#include <uam_trajopt/route_arrival.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_trajopt/worker_pool.h>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <uam_msgs/Schedule.h>
#include <uam_msgs/WorkerHeartbeat.h>
#include <uam_vehicle_models/wind_config.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace uam_trajopt
{
namespace
{
/// Reads a numeric private parameter; throws std::invalid_argument naming it unless check(value).
template <class T, class Check>
T checkedParam(const ros::NodeHandle& nh, const std::string& name, T fallback, Check check, const char* rule)
{
  T value = fallback;
  nh.param(name, value, fallback);
  if (!check(value))
    throw std::invalid_argument("~" + name + " " + rule + ", got " + std::to_string(value));
  return value;
}

AssignmentKey keyOf(const uam_msgs::RtaAssignment& a)
{
  return AssignmentKey{a.scheduler_epoch, a.revision};
}

bool isWithdrawn(const uam_msgs::RtaAssignment& a)
{
  return a.status == uam_msgs::RtaAssignment::STATUS_WITHDRAWN || a.status == uam_msgs::RtaAssignment::STATUS_REJECTED;
}

double wallNow()
{
  return ros::WallTime::now().toSec();
}
}  // namespace

class TrajoptNode
{
public:
  TrajoptNode(ros::NodeHandle nh, ros::NodeHandle nh_private, int planning_threads)
    : nh_(nh), nh_private_(nh_private), worker_id_(ros::this_node::getName()),
      pool_(worker_id_, workerParams(nh_private)), diagnostics_(nh, nh_private)
  {
    planner_ = std::make_unique<TrajectoryPlanner>(plannerOptions());
    rta_route_ = rtaRouteInputs();
    assessor_ = std::make_unique<ArrivalAssessor>(*planner_, assessorParams());
    nh_private_.param("default_conop", default_conop_, kDefaultConop);
    nh_private_.param("fixed_pitch", fixed_pitch_, false);
    nh_private_.param("frame_id", frame_id_, std::string("vertiport"));
    const ConopRegistry& conops = *planner_->options().conops;
    if (!conops.find(default_conop_))
      throw std::invalid_argument("~default_conop must be one of the registered CONOPs (" + conops.listing() +
                                  "), got " + std::to_string(default_conop_));
    const int rta_queue =
        checkedParam(nh_private_, "rta_queue_size", 1000, [](int v) { return v >= 1; }, "must be >= 1");

    trajectory_pub_ = nh_.advertise<uam_msgs::Trajectory4D>("/uam/trajectories", 20);
    path_pub_ = nh_private_.advertise<nav_msgs::Path>("path", 20);
    heartbeat_pub_ = nh_.advertise<uam_msgs::WorkerHeartbeat>("/uam/trajopt_workers", 10);
    service_ = nh_private_.advertiseService("optimize_trajectory", &TrajoptNode::onService, this);
    for (int i = 0; i < std::max(1, planning_threads); ++i)
      planning_threads_.emplace_back([this] { planLoop(); });

    // Intake (heartbeats, assignments, trajectories, the heartbeat timer) runs on its own queue and
    // thread: long service calls on the global queue never delay a heartbeat.
    ros::NodeHandle intake(nh_);
    intake.setCallbackQueue(&intake_queue_);
    worker_sub_ = intake.subscribe("/uam/trajopt_workers", 100, &TrajoptNode::onHeartbeat, this);
    trajectory_sub_ = intake.subscribe("/uam/trajectories", 1000, &TrajoptNode::onTrajectory, this);
    schedule_sub_ = intake.subscribe("/uam/schedule", 5, &TrajoptNode::onSchedule, this);
    rta_sub_ = intake.subscribe("/uam/rta", static_cast<uint32_t>(rta_queue), &TrajoptNode::onRta, this);
    heartbeat_timer_ = intake.createWallTimer(ros::WallDuration(pool_.params().heartbeat_period_s),
                                              &TrajoptNode::onHeartbeatTimer, this);
    diagnostics_.setHardwareID(worker_id_);
    diagnostics_.add("trajectory worker", this, &TrajoptNode::diagnose);
    intake_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &intake_queue_);
    intake_spinner_->start();
    // Battery assessments on their own queue and thread: a busy optimizer never blocks them, and they
    // never block optimize_trajectory.
    ros::NodeHandle assess(nh_private_);
    assess.setCallbackQueue(&assess_queue_);
    assess_service_ = assess.advertiseService("assess_arrival", &TrajoptNode::onAssess, this);
    assess_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &assess_queue_);
    assess_spinner_->start();
    ROS_INFO_NAMED("uam_trajopt",
                   "%s ready (conop %d, frame %s, heartbeat %.2f s, worker timeout %.2f s, route %s, %s, %zu no-fly "
                   "zones)",
                   worker_id_.c_str(), default_conop_, frame_id_.c_str(), pool_.params().heartbeat_period_s,
                   pool_.params().worker_timeout_s, rta_route_.planner.c_str(), rta_route_.wind ? "wind" : "calm",
                   rta_route_.zones.circles.size() + rta_route_.zones.polygons.size());
  }

  ~TrajoptNode()
  {
    assess_spinner_->stop();
    intake_spinner_->stop();
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      stop_ = true;
    }
    queue_cv_.notify_all();
    for (auto& t : planning_threads_)
      t.join();
  }

private:
  static WorkerPoolParams workerParams(const ros::NodeHandle& nh)
  {
    WorkerPoolParams p;
    nh.param("heartbeat_period_s", p.heartbeat_period_s, p.heartbeat_period_s);
    nh.param("worker_timeout_s", p.worker_timeout_s, p.worker_timeout_s);
    try
    {
      p.validate();
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument(std::string("~") + e.what());
    }
    return p;
  }

  PlannerOptions plannerOptions() const
  {
    PlannerOptions o;
    std::string hessian;
    nh_private_.param("config_dir", o.config_dir, std::string());
    nh_private_.param("hessian", hessian, std::string("exact"));
    if (hessian != "exact" && hessian != "limited-memory")
      throw std::invalid_argument("~hessian must be exact or limited-memory, got '" + hessian + "'");
    o.solver.hessian = hessian == "exact" ? HessianMode::Exact : HessianMode::LimitedMemory;
    nh_private_.param("linear_solver", o.solver.linear_solver, o.solver.linear_solver);
    if (!knownLinearSolver(o.solver.linear_solver))
      throw std::invalid_argument("~linear_solver must be multifrontal or mumps, got '" + o.solver.linear_solver + "'");
    nh_private_.param("tolerance", o.solver.tolerance, o.solver.tolerance);
    nh_private_.param("acceptable_tolerance", o.solver.acceptable_tolerance, o.solver.acceptable_tolerance);
    nh_private_.param("max_iterations", o.solver.max_iterations, o.solver.max_iterations);
    nh_private_.param("max_cpu_time_s", o.solver.max_cpu_time_s, o.solver.max_cpu_time_s);
    nh_private_.param("mu_strategy", o.solver.mu_strategy, o.solver.mu_strategy);
    nh_private_.param("max_restoration_iterations", o.solver.max_restoration_iterations,
                      o.solver.max_restoration_iterations);
    nh_private_.param("target_interval_s", o.target_interval_s, o.target_interval_s);
    nh_private_.param("min_intervals", o.min_intervals, o.min_intervals);
    nh_private_.param("max_intervals", o.max_intervals, o.max_intervals);
    nh_private_.param("max_time_to_arrival_s", o.max_time_to_arrival_s, o.max_time_to_arrival_s);
    auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    o.max_distance_to_go_m =
        checkedParam(nh_private_, "max_distance_to_go_m", o.max_distance_to_go_m, positive, "must be positive");
    o.min_distance_to_go_m = checkedParam(
        nh_private_, "min_distance_to_go_m", o.min_distance_to_go_m,
        [&](double v) { return std::isfinite(v) && v >= 0.0 && v < o.max_distance_to_go_m; },
        "must be in [0, max_distance_to_go_m)");
    nh_private_.param("tod_glide_angle_deg", o.tod_glide_angle_deg, o.tod_glide_angle_deg);
    nh_private_.param("transition_time_factor", o.transition_time_factor, o.transition_time_factor);
    nh_private_.param("sample_step_s", o.sample_step_s, o.sample_step_s);
    nh_private_.param("always_compute_earliest", o.always_compute_earliest, o.always_compute_earliest);
    nh_private_.param("max_mesh_refinements", o.max_mesh_refinements, o.max_mesh_refinements);
    nh_private_.param("refine_split_fraction", o.refine_split_fraction, o.refine_split_fraction);
    nh_private_.param("reintegration_altitude_tolerance_m", o.reintegration_altitude_tolerance_m,
                      o.reintegration_altitude_tolerance_m);
    nh_private_.param("reintegration_distance_tolerance", o.reintegration_distance_tolerance,
                      o.reintegration_distance_tolerance);
    return o;
  }

  /// Route inputs of the /uam/rta-driven trajectories from ~wind_file, ~wind_uniform, ~route_planner, ~no_fly_file;
  /// a bad value throws std::invalid_argument naming the parameter.
  ArrivalRouteInputs rtaRouteInputs() const
  {
    ArrivalRouteInputs inputs;
    inputs.straight_without_route_model = true;  // ~route_planner applies to the multirotors of the fleet
    std::string wind_file, wind_uniform, no_fly_file;
    nh_private_.param("wind_file", wind_file, std::string());
    nh_private_.param("wind_uniform", wind_uniform, std::string());
    nh_private_.param("route_planner", inputs.planner, inputs.planner);
    nh_private_.param("no_fly_file", no_fly_file, std::string());
    if (!routePlannerOf(inputs.planner))
      throw std::invalid_argument("~route_planner must be one of " + routePlannerNames() + ", got '" + inputs.planner +
                                  "'");
    if (!wind_file.empty() && !wind_uniform.empty())
      throw std::invalid_argument("~wind_file and ~wind_uniform are both set: give one wind");
    try
    {
      inputs.wind = uam_vehicle_models::windFromOptions(windFilePath(wind_file, planner_->options().config_dir),
                                                        wind_uniform);
    }
    catch (const std::exception& e)
    {
      throw std::invalid_argument(std::string(wind_file.empty() ? "~wind_uniform: " : "~wind_file: ") + e.what());
    }
    try
    {
      inputs.zones = requestNoFlyZones(no_fly_file);
    }
    catch (const std::exception& e)
    {
      throw std::invalid_argument(std::string("~") + e.what());
    }
    return inputs;
  }

  /// ArrivalAssessor parameters from ~battery_* (defaults: ArrivalAssessorParams); bad values throw naming them.
  ArrivalAssessorParams assessorParams() const
  {
    ArrivalAssessorParams p;
    nh_private_.param("battery_grid_step_s", p.grid_step_s, p.grid_step_s);
    nh_private_.param("battery_latest_tolerance_s", p.latest_tolerance_s, p.latest_tolerance_s);
    nh_private_.param("battery_stop_at_zero_probability", p.stop_at_zero_probability, p.stop_at_zero_probability);
    nh_private_.param("battery_max_grid_points", p.max_grid_points, p.max_grid_points);
    p.threads = 2;  // the node's default: the grid points of an answer on two cores
    nh_private_.param("battery_threads", p.threads, p.threads);
    int seed = static_cast<int>(p.default_seed);
    nh_private_.param("battery_seed", seed, seed);
    if (seed < 1)
      throw std::invalid_argument("~battery_seed must be >= 1, got " + std::to_string(seed));
    p.default_seed = static_cast<std::uint64_t>(seed);
    try
    {
      p.validate();
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument(std::string("~battery_* parameter: ") + e.what());
    }
    return p;
  }

  /// Runs f; an exception is caught, counted and logged (named, throttled). False if f threw.
  template <class F>
  bool guarded(const char* where, F&& f)
  {
    try
    {
      f();
      return true;
    }
    catch (const std::exception& e)
    {
      noteError(where, e.what());
    }
    catch (...)
    {
      noteError(where, "unknown exception");
    }
    return false;
  }
  void noteError(const char* where, const std::string& what)
  {
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++callback_errors_;
      last_error_ = std::string(where) + ": " + what;
    }
    ROS_ERROR_THROTTLE_NAMED(5.0, "uam_trajopt", "%s: %s (callback errors are counted in the diagnostics)", where,
                             what.c_str());
  }

  bool onService(uam_msgs::OptimizeTrajectory::Request& req, uam_msgs::OptimizeTrajectory::Response& res)
  {
    const bool answered = guarded("optimize_trajectory", [&] {
      const ros::Time now = ros::Time::now();
      const ros::Time start = req.start_time.isZero() ? now : req.start_time;
      TrajectoryRequest r = requestFromService(req, now);
      std::string bad_route;
      const ArrivalRouteInputs inputs = routeInputsFromService(req, planner_->options().config_dir, bad_route);
      RoutedPlan plan;
      if (bad_route.empty())
        plan = planRoutedArrival(*planner_, r, inputs, warmStart(req.aircraft_id));
      else
      {
        plan.result.status = PlanStatus::BadRequest;
        plan.result.message = bad_route;
      }
      TrajectoryResult& result = plan.result;
      const AssessmentRequest battery_request = batteryRequestFromService(req, r);
      const std::string bad_battery = ArrivalAssessor::validateBatteryInput(battery_request, false);
      BatteryCheck check;
      if (plan.planned && !bad_battery.empty())
      {
        result = TrajectoryResult();
        result.status = PlanStatus::BadRequest;
        result.message = bad_battery;
      }
      else if (plan.planned)
      {
        try
        {
          check = assessor_->checkPlanned(battery_request, result);
          ArrivalAssessor::applyBatteryCheck(check, result);
        }
        catch (const std::invalid_argument& e)
        {
          result = TrajectoryResult();
          result.status = PlanStatus::BadRequest;
          result.message = e.what();
        }
      }
      fillResponse(result, res);
      fillBatteryResponse(check, res);
      if (result.status == PlanStatus::Optimal)
        fillRouteResponse(plan.route, res);
      countSolve(result);
      if (result.status == PlanStatus::Optimal)
      {
        res.trajectory = toTrajectory4D(result, r, start, req.aircraft_id, frame_id_);
        res.trajectory.planner = worker_id_;
        memory_.remember(req.aircraft_id, result);
      }
      ROS_INFO_NAMED("uam_trajopt", "service %s conop %d rta %.1f s route %s %.0f m: %s (%s) %.3f MJ in %.3f s",
                     r.vehicle_type.c_str(), r.conop, r.time_to_arrival_s, toString(plan.route.planner),
                     plan.route.length_m, toString(result.status), result.message.c_str(), result.energy_J * 1e-6,
                     result.solve_time_s);
    });
    if (!answered)
      answerInternalError(res);
    return true;  // the status field carries failures
  }

  /// A service answer after a callback failed (guarded() logged and counted it): SOLVER_FAILED with the error.
  template <class Response>
  void answerInternalError(Response& res)
  {
    res = Response();
    res.status = Response::SOLVER_FAILED;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    res.message = "internal error: " + last_error_;
  }

  bool onAssess(uam_msgs::AssessArrival::Request& req, uam_msgs::AssessArrival::Response& res)
  {
    const bool answered = guarded("assess_arrival", [&] {
      const ros::Time now = ros::Time::now();
      const ros::Time start = req.start_time.isZero() ? now : req.start_time;
      // in the route and wind of the /uam/rta-driven trajectories (~route_planner, ~wind_file, ~no_fly_file)
      const ArrivalAssessment a =
          assessRoutedArrival(*assessor_, requestFromService(req, now), rta_route_, planner_->options().config_dir);
      fillResponse(a, start, res);
      {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++assessments_;
        last_assess_s_ = a.solve_time_s;
      }
      ROS_INFO_NAMED("uam_trajopt", "assess %s %s conop %d soc %.3f: %s (%s) in %.3f s%s", req.aircraft_id.c_str(),
                     req.vehicle_type.c_str(), req.conop, req.state_of_charge, toString(a.status), a.message.c_str(),
                     a.solve_time_s, a.cached_profiles ? " (cached trajectories)" : "");
    });
    if (!answered)
      answerInternalError(res);
    return true;  // the status field carries failures
  }

  void onHeartbeat(const uam_msgs::WorkerHeartbeat::ConstPtr& hb)
  {
    guarded("heartbeat", [&] {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      pool_.heard(hb->worker_id, wallNow());
    });
  }

  void onTrajectory(const uam_msgs::Trajectory4D::ConstPtr& t)
  {
    guarded("trajectory", [&] {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      pool_.planned(t->aircraft_id, AssignmentKey{t->scheduler_epoch, t->rta_revision});
    });
  }

  void onRta(const uam_msgs::RtaAssignment::ConstPtr& a)
  {
    guarded("rta", [&] { intake(a, false); });
  }

  /// The latched schedule: every current assignment (a started or restarted worker learns them here).
  void onSchedule(const uam_msgs::Schedule::ConstPtr& s)
  {
    guarded("schedule", [&] {
      for (const auto& a : s->assignments)
        intake(boost::make_shared<const uam_msgs::RtaAssignment>(a), true);
    });
  }

  /// Records an assignment; files it in the mailbox if this worker owns the aircraft. only_if_newer:
  /// ignore an assignment whose (epoch, revision) is already known (the schedule repeats them).
  void intake(const uam_msgs::RtaAssignment::ConstPtr& a, bool only_if_newer)
  {
    const AssignmentKey key = keyOf(*a);
    const bool withdrawn = isWithdrawn(*a);
    bool owned = false;
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      AssignmentKey known;
      if (only_if_newer && pool_.latestAssignment(a->aircraft_id, known) && !(known < key))
        return;
      if (!pool_.assignment(a->aircraft_id, key, withdrawn))
        return;  // older than the assignment held
      latest_[a->aircraft_id] = a;
      owned = !withdrawn && membershipKnown() && pool_.owns(a->aircraft_id, wallNow());
      if (owned)
        pool_.attempted(a->aircraft_id, key);
    }
    if (withdrawn)
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      pending_.erase(a->aircraft_id);  // nothing to plan for any more
      return;
    }
    if (owned)
      enqueue(a);
  }

  /// Files the RTA in the aircraft's mailbox (replacing one whose solve has not started).
  void enqueue(const uam_msgs::RtaAssignment::ConstPtr& a)
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    auto it = pending_.find(a->aircraft_id);
    if (it != pending_.end())
    {
      it->second = a;
      ROS_DEBUG_NAMED("uam_trajopt", "%s: queued RTA superseded", a->aircraft_id.c_str());
      return;
    }
    pending_[a->aircraft_id] = a;
    if (!in_progress_.count(a->aircraft_id))
      order_.push_back(a->aircraft_id);
    queue_cv_.notify_one();
  }

  /// Heartbeat; on a membership change (and on every tick) queues the newly owned aircraft whose
  /// latest assignment has no trajectory yet; diagnostics.
  void onHeartbeatTimer(const ros::WallTimerEvent&)
  {
    guarded("heartbeat timer", [&] {
      uam_msgs::WorkerHeartbeat hb;
      hb.header.stamp = ros::Time::now();
      hb.worker_id = worker_id_;
      hb.period_s = pool_.params().heartbeat_period_s;
      {
        std::lock_guard<std::mutex> lock(queue_mutex_);
        hb.queued = static_cast<uint32_t>(order_.size());
        hb.in_progress = static_cast<uint32_t>(in_progress_.size());
      }
      std::vector<uam_msgs::RtaAssignment::ConstPtr> take;
      {
        std::lock_guard<std::mutex> lock(pool_mutex_);
        const double now = wallNow();
        if (pool_.membershipChanged(now))
        {
          const auto live = pool_.liveWorkers(now);
          std::string names;
          for (const auto& w : live)
            names += (names.empty() ? "" : " ") + w;
          ROS_INFO_NAMED("uam_trajopt", "%s: %zu live workers: %s", worker_id_.c_str(), live.size(), names.c_str());
        }
        for (const std::string& id : membershipKnown() ? pool_.toPlan(now) : std::vector<std::string>())
        {
          auto it = latest_.find(id);
          if (it == latest_.end())
            continue;
          pool_.attempted(id, keyOf(*it->second));
          take.push_back(it->second);
        }
        owned_ = pool_.ownedCount(now);
        live_workers_ = pool_.liveWorkers(now).size();
        hb.owned = static_cast<uint32_t>(owned_);
      }
      {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        hb.planned = planned_count_;
      }
      heartbeat_pub_.publish(hb);
      for (const auto& a : take)
      {
        ROS_INFO_NAMED("uam_trajopt", "%s: queues %s (revision %u): owned, no trajectory yet", worker_id_.c_str(),
                       a->aircraft_id.c_str(), a->revision);
        enqueue(a);
      }
      diagnostics_.update();
    });
  }

  /// Planning thread: takes the aircraft that waited longest, solves its latest RTA. One aircraft
  /// is planned by one thread at a time; an RTA that arrives meanwhile is planned next.
  void planLoop()
  {
    std::unique_lock<std::mutex> lock(queue_mutex_);
    while (true)
    {
      queue_cv_.wait(lock, [this] { return stop_ || !order_.empty(); });
      if (stop_)
        return;
      const std::string id = order_.front();
      order_.pop_front();
      auto it = pending_.find(id);
      if (it == pending_.end())
        continue;  // withdrawn while waiting
      const uam_msgs::RtaAssignment::ConstPtr a = it->second;
      pending_.erase(it);
      in_progress_.insert(id);
      lock.unlock();
      guarded("planning", [&] { planRta(*a); });
      lock.lock();
      in_progress_.erase(id);
      if (pending_.count(id))
      {
        order_.push_back(id);
        queue_cv_.notify_one();
      }
    }
  }

  void planRta(const uam_msgs::RtaAssignment& a)
  {
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      if (!pool_.owns(a.aircraft_id, wallNow()))
      {
        pool_.forgetAttempt(a.aircraft_id);  // another worker joined and owns it now
        return;
      }
    }
    // The scheduler answers every ETA update, mostly with an unchanged RTA: re-solving those would
    // queue solves behind each other (num_threads run at once; with linear_solver mumps, one) and
    // deliver trajectories long after their RTA changed. Solve only when the arrival time changes.
    const ros::Time arrival = a.landing_time.isZero() ? a.rta : a.landing_time;
    if (!memory_.claim(a.aircraft_id, arrival.toSec()))
    {
      ROS_DEBUG_NAMED("uam_trajopt", "%s: arrival %.1f unchanged, trajectory already planned", a.aircraft_id.c_str(),
                      arrival.toSec());
      std::lock_guard<std::mutex> lock(pool_mutex_);
      pool_.planned(a.aircraft_id, keyOf(a));
      return;
    }
    TrajectoryRequest r = requestFromRta(a, default_conop_, fixed_pitch_);
    const TrajectoryResult result = planRoutedArrival(*planner_, r, rta_route_, warmStart(a.aircraft_id)).result;
    countSolve(result);
    if (result.status != PlanStatus::Optimal)
    {
      memory_.release(a.aircraft_id, arrival.toSec());  // a later update (new state) may succeed
      ROS_WARN_THROTTLE_NAMED(2.0, "uam_trajopt", "no trajectory for %s (rta in %.1f s): %s: %s", a.aircraft_id.c_str(),
                              r.time_to_arrival_s, toString(result.status), result.message.c_str());
      return;
    }
    memory_.remember(a.aircraft_id, result);
    uam_msgs::Trajectory4D t = toTrajectory4D(result, r, a.state.header.stamp, a.aircraft_id, frame_id_);
    t.rta_revision = a.revision;
    t.scheduler_epoch = a.scheduler_epoch;
    t.planner = worker_id_;
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      pool_.planned(a.aircraft_id, keyOf(a));
    }
    trajectory_pub_.publish(t);
    path_pub_.publish(toPath(t));
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++planned_count_;
    }
    ROS_INFO_NAMED("uam_trajopt", "trajectory for %s (revision %u): %.3f MJ, TOD %.0f m, solved in %.3f s",
                   a.aircraft_id.c_str(), a.revision, result.energy_J * 1e-6, result.tod_x_m, result.solve_time_s);
  }

  /// False during the first worker_timeout_s after the start: until every live worker has been
  /// heard, this worker would believe it owns aircraft that others plan. Assignments received
  /// meanwhile are recorded and queued by the first heartbeat tick after it.
  bool membershipKnown() const { return wallNow() - start_wall_s_ >= pool_.params().worker_timeout_s; }

  void countSolve(const TrajectoryResult& result)
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    if (result.status == PlanStatus::Optimal)
      ++solves_ok_;
    else
      ++solves_failed_;
    last_solve_s_ = result.solve_time_s;
    max_solve_s_ = std::max(max_solve_s_, result.solve_time_s);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
  {
    std::size_t queued = 0, in_progress = 0, owned = 0, live_workers = 0;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      queued = order_.size();
      in_progress = in_progress_.size();
    }
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      owned = owned_;
      live_workers = live_workers_;
    }
    std::lock_guard<std::mutex> lock(stats_mutex_);
    if (callback_errors_ > 0)
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%llu callback errors, last: %s",
                    static_cast<unsigned long long>(callback_errors_), last_error_.c_str());
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "planning");
    stat.add("queue length", queued);
    stat.add("in progress", in_progress);
    stat.add("owned aircraft", owned);
    stat.add("live workers", live_workers);
    stat.add("solves ok", solves_ok_);
    stat.add("solves failed", solves_failed_);
    stat.add("trajectories published", planned_count_);
    stat.add("last solve time [s]", last_solve_s_);
    stat.add("largest solve time [s]", max_solve_s_);
    stat.add("battery assessments", assessments_);
    stat.add("last assessment time [s]", last_assess_s_);
    stat.add("callback errors", callback_errors_);
    stat.add("last error", last_error_);
  }

  const TrajectoryResult* warmStart(const std::string& id)
  {
    held_ = memory_.warmStart(id);  // thread_local copy below keeps it alive during the solve
    return held_.get();
  }

  ros::NodeHandle nh_, nh_private_;
  const std::string worker_id_;  ///< node name: the hashing key and Trajectory4D.planner
  const double start_wall_s_ = wallNow();  ///< [s, wall clock]
  std::unique_ptr<TrajectoryPlanner> planner_;
  std::unique_ptr<ArrivalAssessor> assessor_;  ///< references *planner_
  ArrivalRouteInputs rta_route_;                ///< route planner, wind and zones of /uam/rta-driven trajectories
  ros::Publisher trajectory_pub_, path_pub_, heartbeat_pub_;
  ros::ServiceServer service_;
  ros::CallbackQueue intake_queue_;
  std::unique_ptr<ros::AsyncSpinner> intake_spinner_;
  ros::CallbackQueue assess_queue_;  ///< before its server: destroyed after it
  ros::ServiceServer assess_service_;
  std::unique_ptr<ros::AsyncSpinner> assess_spinner_;
  ros::Subscriber rta_sub_, schedule_sub_, trajectory_sub_, worker_sub_;
  ros::WallTimer heartbeat_timer_;
  /// CONOP 1 (nominal level cruise, delay absorbed by the descent): the conventional arrival
  /// profile (docs/conops.md).
  static constexpr int kDefaultConop = 1;
  int default_conop_ = kDefaultConop;
  bool fixed_pitch_ = false;
  std::string frame_id_;

  std::mutex pool_mutex_;  ///< guards pool_, latest_, owned_, live_workers_
  WorkerPool pool_;
  std::map<std::string, uam_msgs::RtaAssignment::ConstPtr> latest_;  ///< latest assignment per aircraft
  std::size_t owned_ = 0, live_workers_ = 1;

  std::mutex queue_mutex_;  ///< guards pending_, order_, in_progress_, stop_
  std::condition_variable queue_cv_;
  std::map<std::string, uam_msgs::RtaAssignment::ConstPtr> pending_;  ///< latest unplanned RTA per aircraft
  std::deque<std::string> order_;                                     ///< aircraft waiting, oldest first
  std::set<std::string> in_progress_;                                  ///< aircraft being planned
  bool stop_ = false;
  std::vector<std::thread> planning_threads_;
  RtaPlanningMemory memory_;  ///< planned arrival and last solution per aircraft
  static thread_local std::shared_ptr<const TrajectoryResult> held_;

  std::mutex stats_mutex_;  ///< guards the counters below
  std::uint64_t solves_ok_ = 0, solves_failed_ = 0, planned_count_ = 0, callback_errors_ = 0, assessments_ = 0;
  double last_solve_s_ = 0.0, max_solve_s_ = 0.0, last_assess_s_ = 0.0;
  std::string last_error_;

  diagnostic_updater::Updater diagnostics_;
};
thread_local std::shared_ptr<const TrajectoryResult> TrajoptNode::held_;

}  // namespace uam_trajopt

int main(int argc, char** argv)
{
  ros::init(argc, argv, "uam_trajopt");
  ros::NodeHandle nh, nh_private("~");
  int threads = 2;
  nh_private.param("num_threads", threads, 2);
  if (threads < 1)
  {
    ROS_FATAL_NAMED("uam_trajopt", "~num_threads must be >= 1, got %d", threads);
    return 1;
  }
  try
  {
    uam_trajopt::TrajoptNode node(nh, nh_private, threads);
    ros::AsyncSpinner spinner(threads);  // service calls run concurrently too
    spinner.start();
    ros::waitForShutdown();
  }
  catch (const std::invalid_argument& e)
  {
    ROS_FATAL_NAMED("uam_trajopt", "bad parameter: %s", e.what());
    return 1;
  }
  return 0;
}
