// uam_trajopt node (SPEC 7): service ~optimize_trajectory (= /uam_trajopt/optimize_trajectory),
// subscriber /uam/rta -> Trajectory4D on /uam/trajectories plus nav_msgs/Path on ~path.
// RTAs go to a latest-wins mailbox per aircraft served by num_threads planning threads (an RTA
// replaced before its solve started is never solved); parameters: config/solver/trajopt.yaml.
#include <uam_trajopt/ros_conversions.h>
#include <uam_trajopt/trajectory_planner.h>

#include <nav_msgs/Path.h>
#include <ros/ros.h>

#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace uam_trajopt
{
class TrajoptNode
{
public:
  TrajoptNode(ros::NodeHandle nh, ros::NodeHandle nh_private, int planning_threads)
    : nh_(nh), nh_private_(nh_private)
  {
    PlannerOptions o;
    std::string hessian;
    nh_private_.param("config_dir", o.config_dir, std::string());
    nh_private_.param("hessian", hessian, std::string("exact"));
    if (hessian != "exact" && hessian != "limited-memory")
    {
      ROS_ERROR_NAMED("uam_trajopt", "~hessian must be exact or limited-memory, got '%s'; using exact", hessian.c_str());
      hessian = "exact";
    }
    o.solver.hessian = hessian == "exact" ? HessianMode::Exact : HessianMode::LimitedMemory;
    nh_private_.param("linear_solver", o.solver.linear_solver, o.solver.linear_solver);
    if (!knownLinearSolver(o.solver.linear_solver))
    {
      ROS_ERROR_NAMED("uam_trajopt", "~linear_solver must be multifrontal or mumps, got '%s'; using multifrontal",
                      o.solver.linear_solver.c_str());
      o.solver.linear_solver = "multifrontal";
    }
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
    nh_private_.param("default_conop", default_conop_, kDefaultConop);
    nh_private_.param("fixed_pitch", fixed_pitch_, false);
    nh_private_.param("frame_id", frame_id_, std::string("vertiport"));
    if (default_conop_ < 0 || default_conop_ >= kNumConops)
    {
      ROS_ERROR_NAMED("uam_trajopt", "~default_conop %d is not one of 0..5; using %d", default_conop_, kDefaultConop);
      default_conop_ = kDefaultConop;
    }
    planner_ = std::make_unique<TrajectoryPlanner>(o);
    trajectory_pub_ = nh_.advertise<uam_msgs::Trajectory4D>("/uam/trajectories", 20);
    path_pub_ = nh_private_.advertise<nav_msgs::Path>("path", 20);
    service_ = nh_private_.advertiseService("optimize_trajectory", &TrajoptNode::onService, this);
    for (int i = 0; i < std::max(1, planning_threads); ++i)
      workers_.emplace_back([this] { planLoop(); });
    rta_sub_ = nh_.subscribe("/uam/rta", 100, &TrajoptNode::onRta, this);
    ROS_INFO_NAMED("uam_trajopt", "uam_trajopt ready (hessian %s, conop %d, frame %s)", hessian.c_str(),
                   default_conop_, frame_id_.c_str());
  }

  ~TrajoptNode()
  {
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      stop_ = true;
    }
    queue_cv_.notify_all();
    for (auto& w : workers_)
      w.join();
  }

private:
  bool onService(uam_msgs::OptimizeTrajectory::Request& req, uam_msgs::OptimizeTrajectory::Response& res)
  {
    const TrajectoryRequest r = requestFromService(req);
    const TrajectoryResult result = planner_->plan(r, warmStart(req.aircraft_id, r));
    fillResponse(result, res);
    const ros::Time start = req.start_time.isZero() ? ros::Time::now() : req.start_time;
    if (result.status == PlanStatus::Optimal)
    {
      res.trajectory = toTrajectory4D(result, r, req.approach_bearing, start, req.aircraft_id, frame_id_);
      remember(req.aircraft_id, result);
    }
    ROS_INFO_NAMED("uam_trajopt", "service %s conop %d rta %.1f s: %s (%s) %.3f MJ in %.3f s", r.vehicle_type.c_str(),
                   r.conop, r.time_to_arrival_s, toString(result.status), result.message.c_str(),
                   result.energy_J * 1e-6, result.solve_time_s);
    return true;  // the status field carries failures
  }

  /// Files the RTA in the aircraft's mailbox (replacing one whose solve has not started).
  void onRta(const uam_msgs::RtaAssignment::ConstPtr& a)
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (a->status == uam_msgs::RtaAssignment::STATUS_WITHDRAWN || a->status == uam_msgs::RtaAssignment::STATUS_REJECTED)
    {
      pending_.erase(a->aircraft_id);  // nothing to plan for any more
      return;
    }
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
      planRta(*a);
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
    // The scheduler answers every ETA update, mostly with an unchanged RTA: re-solving those would
    // queue solves behind each other (num_threads run at once; with linear_solver mumps, one) and
    // deliver trajectories long after their RTA changed. Solve only when the arrival time changes.
    const ros::Time arrival = a.landing_time.isZero() ? a.rta : a.landing_time;
    if (!claimArrival(a.aircraft_id, arrival))
    {
      ROS_DEBUG_NAMED("uam_trajopt", "%s: arrival %.1f unchanged, trajectory already planned", a.aircraft_id.c_str(),
                      arrival.toSec());
      return;
    }
    const TrajectoryRequest r = requestFromRta(a, default_conop_, fixed_pitch_);
    const TrajectoryResult result = planner_->plan(r, warmStart(a.aircraft_id, r));
    if (result.status != PlanStatus::Optimal)
    {
      releaseArrival(a.aircraft_id, arrival);  // a later update (new state) may succeed
      ROS_WARN_THROTTLE_NAMED(2.0, "uam_trajopt", "no trajectory for %s (rta in %.1f s): %s: %s", a.aircraft_id.c_str(),
                              r.time_to_arrival_s, toString(result.status), result.message.c_str());
      return;
    }
    remember(a.aircraft_id, result);
    const uam_msgs::Trajectory4D t =
        toTrajectory4D(result, r, a.state.approach_bearing, a.state.header.stamp, a.aircraft_id, frame_id_);
    trajectory_pub_.publish(t);
    path_pub_.publish(toPath(t));
    ROS_INFO_NAMED("uam_trajopt", "trajectory for %s: %.3f MJ, TOD %.0f m, solved in %.3f s", a.aircraft_id.c_str(),
                   result.energy_J * 1e-6, result.tod_x_m, result.solve_time_s);
  }

  /// True if `arrival` differs (by more than kSameArrival_s) from the one last planned for `id`; records it.
  bool claimArrival(const std::string& id, const ros::Time& arrival)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = planned_arrival_.find(id);
    if (it != planned_arrival_.end() && std::fabs((it->second - arrival).toSec()) < kSameArrival_s)
      return false;
    planned_arrival_[id] = arrival;
    return true;
  }
  void releaseArrival(const std::string& id, const ros::Time& arrival)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = planned_arrival_.find(id);
    if (it != planned_arrival_.end() && it->second == arrival)
      planned_arrival_.erase(it);
  }

  std::shared_ptr<const TrajectoryResult> last(const std::string& id)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = last_.find(id);
    return it == last_.end() ? nullptr : it->second;
  }
  const TrajectoryResult* warmStart(const std::string& id, const TrajectoryRequest&)
  {
    if (id.empty())
      return nullptr;
    held_ = last(id);  // thread_local copy below keeps it alive during the solve
    return held_.get();
  }
  void remember(const std::string& id, const TrajectoryResult& r)
  {
    if (id.empty())
      return;
    auto keep = std::make_shared<TrajectoryResult>(r);
    keep->profile.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    last_[id] = keep;
  }

  ros::NodeHandle nh_, nh_private_;
  std::unique_ptr<TrajectoryPlanner> planner_;
  ros::Publisher trajectory_pub_, path_pub_;
  ros::ServiceServer service_;
  ros::Subscriber rta_sub_;
  /// CONOP 1 (nominal level cruise, delay absorbed by the descent): the conventional arrival
  /// profile. CONOP 0, the free relaxation, climbs far above the cruise altitude at late RTAs
  /// (README "Vehicle problems").
  static constexpr int kDefaultConop = static_cast<int>(Conop::DescentAbsorbs);
  int default_conop_ = kDefaultConop;
  bool fixed_pitch_ = false;
  std::string frame_id_;
  std::mutex mutex_;
  std::mutex queue_mutex_;  ///< guards pending_, order_, in_progress_, stop_
  std::condition_variable queue_cv_;
  std::map<std::string, uam_msgs::RtaAssignment::ConstPtr> pending_;  ///< latest unplanned RTA per aircraft
  std::deque<std::string> order_;                                     ///< aircraft waiting, oldest first
  std::set<std::string> in_progress_;                                  ///< aircraft being planned
  bool stop_ = false;
  std::vector<std::thread> workers_;
  std::map<std::string, std::shared_ptr<const TrajectoryResult>> last_;
  std::map<std::string, ros::Time> planned_arrival_;  ///< arrival time of the last RTA planned per aircraft
  static constexpr double kSameArrival_s = 0.5;       ///< [s] below the sim's 1 s RTA-match tolerance
  static thread_local std::shared_ptr<const TrajectoryResult> held_;
};
thread_local std::shared_ptr<const TrajectoryResult> TrajoptNode::held_;

}  // namespace uam_trajopt

int main(int argc, char** argv)
{
  ros::init(argc, argv, "uam_trajopt");
  ros::NodeHandle nh, nh_private("~");
  int threads = 2;
  nh_private.param("num_threads", threads, 2);
  uam_trajopt::TrajoptNode node(nh, nh_private, threads);
  ros::AsyncSpinner spinner(std::max(1, threads));  // service calls run concurrently too
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
