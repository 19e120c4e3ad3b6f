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
 *
 * Battery (docs/scheduling.md "Latest time from the battery"): with ~battery_aware, the first request of an
 * aircraft with a known state of charge is assessed by the AssessArrival service (~assess_service) on the
 * node's assessment thread before it is submitted, so neither the intake nor the scheduler's timers wait
 * for the service; requests of one aircraft keep their order. Later updates are submitted at once with the
 * aircraft's newest assessment, which is refreshed in the background when the state has changed (cache
 * rule) and the assessment is older than ~assess_refresh_s. A commit or a withdrawal never waits: requests
 * of that aircraft still waiting for their first assessment are submitted before it, without one.
 */
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <uam_msgs/AssessArrival.h>
#include <uam_msgs/EtaRequest.h>
#include <uam_msgs/RtaAssignment.h>
#include <uam_msgs/Schedule.h>

#include "uam_scheduler/arrival_manager.h"
#include "uam_scheduler/yaml_parameters.h"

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
  // Battery (the policy itself: manager.battery, [battery_aware] and [priority_margin_s]).
  std::string assess_service = "/uam_trajopt/assess_arrival";  ///< [assess_service] AssessArrival service
  int assess_conop = 1;             ///< [assess_conop] OptimizeTrajectory CONOP_* asked for wingless aircraft
  double assess_timeout_s = 10.0;   ///< [assess_timeout_s] longer calls: latest nominal, no further call until it ends [s]
  double assess_retry_s = 5.0;      ///< [assess_retry_s] service absent: look again after this wall time [s]
  AssessmentCacheRule assess_cache; ///< [assess_cache_soc_tolerance], [assess_cache_distance_m]
  /// [assess_refresh_s] a changed state re-asks the service in the background once the aircraft's newest
  /// assessment is this old (ROS time) [s]
  double assess_refresh_s = 300.0;
  /// [assess_max_wait_s] a request that waited this long (wall time) for its first assessment is submitted
  /// without one (latest nominal) and the assessment is asked in the background instead [s]
  double assess_max_wait_s = 2.0;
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
/**
 * The same parameters from a YAML mapping (a scheduler profile with its overrides; the headless run,
 * uam_headless) with the pad count of the vertiport `pads_source` (`vertiport_pads`; 0: none, [num_pads]
 * or 1). Same rules and errors as above.
 */
SchedulerNodeParams loadSchedulerNodeParams(const YamlParameters& params, int vertiport_pads,
                                            const std::string& pads_source);

/// `t_s` as a ros::Time; false (and `out` untouched) if not finite or outside [0, 4294967295] s. Never throws.
bool toRosTime(double t_s, ros::Time* out);
/// Empty if every float of the state is finite (state_of_charge may be NaN: unknown), else the reason
/// naming the field.
std::string validateVehicleState(const uam_msgs::VehicleState& state);
/// The request as plain values; problems found in the message (unknown action, NaN in the state, a zero
/// ETA) go to ArrivalRequest::boundary_error. Never throws.
ArrivalRequest toArrivalRequest(const uam_msgs::EtaRequest& msg);
/// The AssessArrival request for an ETA request: its state (distance to go, altitude, ground speed, state of
/// charge and its std, NaN std as 0 = the pack's), start_time = the state's stamp (the request's if zero).
uam_msgs::AssessArrival::Request toAssessRequest(const uam_msgs::EtaRequest& msg, uint8_t conop);
/// The battery-relevant state of an ETA request (the assessment cache's key): vehicle type, state of charge and
/// its std (NaN std as 0), distance to go.
AssessedState assessedState(const uam_msgs::EtaRequest& msg);
/// The assessment in an AssessArrival answer: OK -> the latest RTA at MF1 and the margin; NO_FEASIBLE_ARRIVAL
/// -> latest = `now_s`, not feasible; anything else (or an OK without a latest arrival) -> none, with the
/// reason in `problem`. The answer's latest_arrival is the end of the trajectory, at the final fix above the
/// pad (the scheduler's landing time); the latest RTA at MF1 is `descent_time_s` (the class's MF1 -> pad
/// time) earlier. Never throws.
std::optional<BatteryAssessment> fromAssessResponse(const uam_msgs::AssessArrival::Response& response, double now_s,
                                                    double descent_time_s, std::string* problem);
/// An output as a message (times outside the ROS range, which the manager never produces, become 0).
uam_msgs::RtaAssignment toRtaAssignment(const AssignmentOutput& out, const ros::Time& stamp,
                                        const uam_msgs::VehicleState& state);
/// The /uam/rta messages of a step: toRtaAssignment() of each output with the aircraft's newest accepted state
/// (`states`; an empty state for an aircraft without one) and, for an answer, request_stamp = the newest stamp of
/// its queued requests exactly (`queued_stamps`, not through double seconds).
std::vector<uam_msgs::RtaAssignment>
toRtaAssignments(const StepResult& result, const ros::Time& stamp,
                 const std::unordered_map<std::string, uam_msgs::VehicleState>& states,
                 const std::unordered_map<std::string, ros::Time>& queued_stamps);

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
  /// Validate and submit one request (after its assessment, if any); publishes a rejection at once.
  void submitRequest(const uam_msgs::EtaRequest& msg, const ArrivalRequest& request);
  /// True if the request went to the assessment thread (it needs a service call, or an earlier request of
  /// the aircraft waits there); false: submit it now (with a cached assessment attached, if one applies).
  bool routeToAssessment(const uam_msgs::EtaRequest::ConstPtr& msg, ArrivalRequest& request);
  void assessmentLoop();
  /// The service's assessment of one request (none: unavailable, failed, timed out; counted and logged).
  std::optional<BatteryAssessment> callAssessService(const uam_msgs::EtaRequest& msg);
  /// MF1 -> pad time of a vehicle class [s] (0 for an unknown class, which the manager rejects).
  double descentTimeOf(uint8_t vehicle_class) const;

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

  struct QueuedAssessment
  {
    uam_msgs::EtaRequest::ConstPtr msg;
    ArrivalRequest request;
    bool refresh_only = false;  ///< store the assessment for later requests; the request was already submitted
    ros::WallTime queued_at;    ///< when it entered the queue
  };
  /// Submits, in order, the requests of `aircraft_id` that wait for a first assessment (without one): a
  /// commit or withdrawal of the aircraft is submitted next. Caller holds submit_order_mutex_, not assess_mutex_.
  void flushAssessments(const std::string& aircraft_id);
  /// Held while a request leaves the assessment path for the manager, so requests of one aircraft keep
  /// their order; taken before assess_mutex_ and mutex_.
  std::mutex submit_order_mutex_;
  /// Battery assessment thread state; assess_mutex_ is taken after mutex_, never before it.
  std::mutex assess_mutex_;  ///< guards the members below up to the client
  std::condition_variable assess_cv_;
  std::deque<QueuedAssessment> assess_queue_;    ///< requests waiting for a first assessment, in arrival order
  std::deque<QueuedAssessment> assess_refresh_;  ///< background refreshes (after the queue), one per aircraft
  std::unordered_map<std::string, int> assess_pending_;  ///< per aircraft: requests queued or in the service
  std::unordered_map<std::string, double> assess_asked_at_s_;  ///< per aircraft: ROS time of the newest call asked
  std::optional<QueuedAssessment> assess_in_flight_;  ///< the queued request in the service now
  bool assess_in_flight_flushed_ = false;  ///< it was submitted by flushAssessments(): do not submit it again
  uint64_t assess_refreshes_ = 0;          ///< background refreshes asked
  uint64_t assess_overdue_ = 0;            ///< requests submitted without their first assessment (assess_max_wait_s)
  BatteryAssessmentCache assess_cache_;
  bool assess_stop_ = false;
  uint64_t assess_calls_ = 0;        ///< service calls made
  uint64_t assess_cache_hits_ = 0;   ///< requests answered from the cache
  uint64_t assess_unavailable_ = 0;  ///< no call: service absent or a call still hanging (latest nominal)
  uint64_t assess_failures_ = 0;     ///< failed calls, timeouts, non-OK answers other than no feasible arrival
  uint64_t assess_no_feasible_ = 0;  ///< NO_FEASIBLE_ARRIVAL answers
  double assess_last_call_s_ = 0.0;     ///< wall time of the last call [s]
  double assess_largest_call_s_ = 0.0;  ///< largest wall time of a call [s]
  std::string assess_last_problem_;
  // Used by the assessment thread only.
  ros::ServiceClient assess_client_;  ///< persistent
  ros::WallTime assess_absent_since_; ///< zero: not known absent
  std::future<bool> assess_hung_call_;  ///< a call that outlived assess_timeout_s (valid until it ends)
  std::thread assess_thread_;
};

}  // namespace uam_scheduler
