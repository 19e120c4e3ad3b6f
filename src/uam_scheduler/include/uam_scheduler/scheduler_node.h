/**
 * @file scheduler_node.h
 * @brief ROS node `uam_scheduler`: ETA requests in, RTAs out (SPEC 4 "dynamic operation", SPEC 7 topics).
 *
 * Subscribes /uam/eta_requests (uam_msgs/EtaRequest); on every new, updated or withdrawn ETA
 * and on a timer it reschedules all known aircraft, keeping a frozen horizon (aircraft whose RTA
 * is closer than freeze_horizon_s keep RTA and pad; the others keep theirs when the new schedule
 * would move them by less than rta_hysteresis_s, see rta_stability.h), publishes changed assignments (and the
 * answer to every request, exactly once) on /uam/rta and the whole schedule, latched, on
 * /uam/schedule. Parameters (private, see config/scheduler/*.yaml) are read once at start.
 */
#pragma once

#include <deque>
#include <map>
#include <string>
#include <utility>

#include <ros/ros.h>
#include <uam_msgs/EtaRequest.h>
#include <uam_msgs/RtaAssignment.h>
#include <uam_msgs/Schedule.h>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/problem.h"
#include "uam_scheduler/rta_stability.h"

namespace uam_scheduler
{
/// Node settings (rosparam names in brackets).
struct SchedulerNodeParams
{
  SeparationRules rules;          ///< [operations, num_pads, descent_time_*_s, min_separation_s, pad_clear_time_s, separation_matrix_s]
  SolverOptions solver;           ///< [method, window_k, objective, exact_time_limit_s]
  TimeWindowSettings windows;     ///< [cruise_to_vmo_ratio_*, latest_margin_min_s, latest_margin_max_s, seed]
  double freeze_horizon_s = 120.0;  ///< [freeze_horizon_s] RTA closer than this: frozen
  double timer_period_s = 5.0;      ///< [timer_period_s] periodic rescheduling (0 = off)
  double retire_after_s = 60.0;     ///< [retire_after_s] drop aircraft this long after their landing time
  double rta_change_tolerance_s = 1e-3;  ///< [rta_change_tolerance_s] smaller RTA changes are not republished
  RtaHysteresisSettings hysteresis;      ///< [rta_hysteresis_s] keep the current RTA and pad below this change
  /// [sequence_by_earliest_eta] the FCFS key of a known aircraft is the earliest ETA it announced: an
  /// update with a later ETA (an aircraft absorbing its assigned delay flies slower than nominal, so
  /// its nominal ETA drifts later) does not move it back in the sequence; its feasibility still
  /// follows the update (earliest / latest times). false: the latest ETA is the key.
  bool sequence_by_earliest_eta = true;
};

/// Fill params from the private node handle; throws std::runtime_error naming a bad parameter.
SchedulerNodeParams loadSchedulerNodeParams(const ros::NodeHandle& nh_private);

class SchedulerNode
{
public:
  SchedulerNode(ros::NodeHandle nh, ros::NodeHandle nh_private);

private:
  struct Tracked
  {
    uam_msgs::EtaRequest request;
    Arrival arrival;  ///< absolute times [s] (ROS time in seconds)
    uam_msgs::RtaAssignment assignment;
    bool assigned = false;
    /// The last few distinct slots (RTA [s], pad) this aircraft was given, newest last: a request
    /// pinned to an earlier slot (the aircraft is committed to it) finds its pad here.
    std::deque<std::pair<double, uint32_t>> recent_slots;
  };

  void onRequest(const uam_msgs::EtaRequest::ConstPtr& msg);
  void onTimer(const ros::TimerEvent&);
  /// Reschedule everything; publish changed assignments plus the one for `answer_id` (if not empty).
  void reschedule(const std::string& answer_id);
  /// Empty string if valid, else the reason.
  std::string validate(const uam_msgs::EtaRequest& msg) const;
  void reject(const uam_msgs::EtaRequest& msg, const std::string& reason);

  ros::NodeHandle nh_, nh_private_;
  SchedulerNodeParams params_;
  ros::Subscriber request_sub_;
  ros::Publisher rta_pub_, schedule_pub_;
  ros::Timer timer_;
  std::map<std::string, Tracked> tracked_;
};

}  // namespace uam_scheduler
