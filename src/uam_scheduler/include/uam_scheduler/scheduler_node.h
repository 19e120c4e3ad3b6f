/**
 * @file scheduler_node.h
 * @brief ROS node `uam_scheduler`: ETA requests in, RTAs out, over the ROS-free ArrivalManager.
 *
 * Intake: /uam/eta_requests (uam_msgs/EtaRequest) on its own callback queue and spinner thread; the
 * callback converts, validates and submits (an invalid request is answered REJECTED at once).
 * Batching: a wall timer (batch_period_s) steps the manager when requests are queued, the periodic
 * timer (timer_period_s, ROS time) steps it anyway (retirement, frozen horizon). Every output goes
 * to /uam/rta; /uam/schedule (latched) after every step that changed anything. The epoch is
 * published latched on /uam/scheduler_epoch at start; nothing is scheduled during the first
 * startup_collect_s so a re-announcement lands in one batch. Health on /diagnostics
 * (diagnostic_updater, hardware id "uam_scheduler"). Parameters: config/scheduler/*.yaml and
 * src/uam_scheduler/README.md; the contract: docs/reliability.md.
 */
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <uam_msgs/EtaRequest.h>
#include <uam_msgs/RtaAssignment.h>
#include <uam_msgs/Schedule.h>

#include "uam_scheduler/arrival_manager.h"

namespace uam_scheduler
{
/// Node settings (rosparam names in brackets; the policy's in ArrivalManagerParams).
struct SchedulerNodeParams
{
  ArrivalManagerParams manager;     ///< the policy (keys: config/scheduler/emergent.yaml)
  double timer_period_s = 5.0;      ///< [timer_period_s] periodic step, ROS time (0 = off) [s]
  double batch_period_s = 0.05;     ///< [batch_period_s] wall period of the batch step [s]
  double startup_collect_s = 1.0;   ///< [startup_collect_s] no step during this wall time after start [s]
  int request_queue_size = 20000;   ///< [request_queue_size] subscriber queue of /uam/eta_requests
  int rta_queue_size = 20000;       ///< [rta_queue_size] publisher queue of /uam/rta
};

/**
 * Fill params from the private node handle; throws std::runtime_error naming a bad parameter.
 * Configuration sources (docs/scheduling.md "Configuration"): with [scenario_file] (and [config_dir],
 * default: the scenario file's directory's parent) every key of the scenario's scheduler profile not set
 * yet is set on the node handle, and the pad count is the scenario's vertiport's; with [vertiport_file]
 * the pad count is that vertiport's; otherwise [num_pads] (default 1). A [num_pads] other than the
 * vertiport's, or a pad count unsuited to [operations] (checkPadCount()), is an error.
 */
SchedulerNodeParams loadSchedulerNodeParams(const ros::NodeHandle& nh_private);

/// `t_s` as a ros::Time; false (and `out` untouched) if not finite or outside [0, 4294967295] s. Never throws.
bool toRosTime(double t_s, ros::Time* out);
/// Empty if every float of the state is finite (state_of_charge may be NaN: unknown), else the reason
/// naming the field.
std::string validateVehicleState(const uam_msgs::VehicleState& state);
/// The request as plain values; problems found in the message (unknown action, NaN in the state, a zero
/// ETA) go to ArrivalRequest::boundary_error. Never throws.
ArrivalRequest toArrivalRequest(const uam_msgs::EtaRequest& msg);
/// An output as a message (times outside the ROS range, which the manager never produces, become 0).
uam_msgs::RtaAssignment toRtaAssignment(const AssignmentOutput& out, const ros::Time& stamp,
                                        const uam_msgs::VehicleState& state);

class SchedulerNode
{
public:
  SchedulerNode(ros::NodeHandle nh, ros::NodeHandle nh_private);
  ~SchedulerNode();

private:
  void onRequest(const ros::MessageEvent<uam_msgs::EtaRequest const>& event);
  void onBatchTimer(const ros::WallTimerEvent&);
  void onTimer(const ros::TimerEvent&);
  void onDiagnosticsTimer(const ros::WallTimerEvent&);
  /// Step the manager and publish its outputs (`only_if_queued`: skip when the queue is empty).
  void runStep(bool only_if_queued);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  void countCallbackError(const char* where, const std::string& what);

  ros::NodeHandle nh_, nh_private_;
  SchedulerNodeParams params_;
  uint64_t epoch_ns_ = 0;
  ros::WallTime start_wall_;
  ros::CallbackQueue intake_queue_;
  std::unique_ptr<ros::AsyncSpinner> intake_spinner_;
  ros::Subscriber request_sub_;
  ros::Publisher rta_pub_, schedule_pub_, epoch_pub_;
  ros::Timer timer_;
  ros::WallTimer batch_timer_, diagnostics_timer_;
  diagnostic_updater::Updater updater_;

  std::mutex mutex_;  ///< guards everything below
  std::unique_ptr<ArrivalManager> manager_;
  std::unordered_map<std::string, uam_msgs::VehicleState> states_;  ///< newest accepted state per aircraft
  /// Newest header.stamp per aircraft among the queued requests (echoed exactly as request_stamp).
  std::unordered_map<std::string, ros::Time> queued_stamps_;
  std::map<std::string, uint32_t> last_seq_;  ///< newest header.seq per publisher
  uint64_t requests_received_ = 0;
  uint64_t transport_gaps_ = 0;     ///< requests missing in header.seq, all publishers
  uint64_t callback_errors_ = 0;
  uint32_t schedule_sequence_ = 0;
  std::string last_callback_error_;
};

}  // namespace uam_scheduler
