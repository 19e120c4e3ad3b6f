/**
 * @file arrival_manager.h
 * @brief The arrival policy of the vertiport scheduler, ROS-free: requests in, assignments out.
 *
 * `ArrivalManager` keeps every tracked aircraft and its current assignment. Requests are validated
 * when submitted (an invalid one is answered at once, `submit()` returns the rejection) and queued;
 * `step()` applies the whole queue, reschedules once and returns one output per aircraft whose
 * assignment changed or that was answered, plus the full schedule. Times are double seconds of ROS
 * time (seconds since 1970); every time the manager outputs lies in ROS time's range
 * [0, 4294967295] s. Policy (docs/reliability.md):
 * - windows: a missing earliest / latest time is computed by computeMissingTimeWindows() (problem.h);
 *   with the battery (battery_policy.h) L(i) is the battery's latest; a battery latest before the
 *   earliest time leaves the aircraft LATE at once (hold or divert); a small battery margin makes it a
 *   priority arrival;
 * - FCFS key: the earliest ETA an aircraft announced (`sequence_by_earliest_eta`);
 * - frozen horizon: an assignment whose RTA is closer than `freeze_horizon_s` keeps RTA and pad
 *   while the aircraft can still make it;
 * - commits (`RequestAction::Commit` with a slot) fix the aircraft at that slot; conflicts follow
 *   docs/reliability.md "Committed slots and conflicts": a committed aircraft displaces a merely
 *   frozen one (`Advisory::Displaced`), the first commit beats a later one (`Advisory::CommitRefused`;
 *   the refused aircraft keeps the fixed slot it held, if any, else it is re-sequenced). Two fixed
 *   aircraft conflict when they are closer than the Problem's separation for that leader / trailer
 *   pair (MF1 separation on any pads, same-pad separation on one pad);
 * - LATE aircraft whose latest time has passed keep the slot they hold; no earliest time before now;
 * - RTA hysteresis (rta_stability.h); retirement `retire_after_s` after the landing time.
 */
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_set>
#include <vector>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/battery_policy.h"
#include "uam_scheduler/problem.h"
#include "uam_scheduler/rta_stability.h"

namespace uam_scheduler
{
/// Earliest and latest representable ROS time [s since 1970] (ros::Time: unsigned 32-bit seconds).
constexpr double kRosTimeMin_s = 0.0;
constexpr double kRosTimeMax_s = 4294967295.0;
/// True if `t_s` is finite and inside [kRosTimeMin_s, kRosTimeMax_s].
inline bool insideRosTimeRange(double t_s) { return t_s >= kRosTimeMin_s && t_s <= kRosTimeMax_s; }

/// What a request asks for; values match uam_msgs/EtaRequest ACTION_*.
enum class RequestAction : uint8_t
{
  Update = 0,    ///< new or updated ETA
  Withdraw = 1,  ///< remove the aircraft
  Commit = 2     ///< the aircraft keeps the slot (slot_rta_s, slot_pad)
};

/// Status of an answer; values match uam_msgs/RtaAssignment STATUS_*.
enum class AnswerStatus : uint8_t
{
  Scheduled = 0,
  Late = 1,
  Withdrawn = 2,
  Rejected = 3
};

/// Advisory; values match uam_msgs/RtaAssignment ADVISORY_*.
enum class Advisory : uint8_t
{
  None = 0,
  HoldOrDivert = 1,   ///< LATE
  Displaced = 2,      ///< a committed aircraft took this aircraft's frozen slot
  CommitRefused = 3   ///< another aircraft committed to this slot first
};

/// Policy settings (defaults match config/scheduler/emergent.yaml except where noted).
struct ArrivalManagerParams
{
  SeparationRules rules;        ///< separation, pads
  SolverOptions solver;         ///< method, objective, ILS window
  TimeWindowSettings windows;   ///< missing earliest / latest times (scheduling_time_s is set per request)
  BatteryPolicy battery;        ///< latest time from the battery, priority by battery margin
  double freeze_horizon_s = 120.0;        ///< RTA closer than this to now: frozen [s]
  double retire_after_s = 60.0;           ///< forget an aircraft this long after its landing time [s]
  double rta_change_tolerance_s = 1e-3;   ///< smaller RTA changes do not count as a change [s]
  RtaHysteresisSettings hysteresis;       ///< keep the current slot below this RTA change
  /// FCFS key of a known aircraft = the earliest ETA it announced (false: its newest ETA).
  bool sequence_by_earliest_eta = true;
  /// Vehicle types accepted (config/vehicles/<name>.yaml); an empty vehicle_type is always rejected.
  std::set<std::string> known_vehicle_types{ "ehang184", "vahana", "phantom4" };
  double max_past_s = 3600.0;      ///< reject eta / earliest / latest / slot older than now - this [s]
  double max_future_s = 86400.0;   ///< reject eta / earliest / latest / slot newer than now + this [s]
  size_t max_tracked_aircraft = 10000;  ///< new aircraft beyond this many are shed (REJECTED "capacity: ...")

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// One request, as plain values (uam_msgs/EtaRequest without ROS types).
struct ArrivalRequest
{
  std::string aircraft_id;
  std::string vehicle_type;
  int vehicle_class = 0;     ///< 0 wingless, 1 winged (VehicleClass); anything else is rejected
  RequestAction action = RequestAction::Update;
  int priority = 0;          ///< > 0: priority arrival
  double stamp_s = 0.0;      ///< time the request was issued [s]
  double eta_s = std::numeric_limits<double>::quiet_NaN();       ///< ETA at MF1 [s]; NaN only for a commit (then the slot)
  double earliest_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN = compute
  double latest_s = std::numeric_limits<double>::quiet_NaN();    ///< NaN = compute
  double slot_rta_s = std::numeric_limits<double>::quiet_NaN();  ///< commit: the slot's RTA at MF1 [s]
  uint32_t slot_pad = 0;     ///< commit: the slot's 0-based pad
  uint32_t last_revision = 0;  ///< revision of the last assignment the aircraft received; a new track continues from it
  /// Problem found by the caller at the boundary (e.g. a NaN in the vehicle state); non-empty: rejected with it.
  std::string boundary_error;
  double state_of_charge = std::numeric_limits<double>::quiet_NaN();      ///< [-] in (0, 1]; NaN or 0: unknown
  double state_of_charge_std = std::numeric_limits<double>::quiet_NaN();  ///< its standard deviation [-]; NaN: not given
  /// The battery's assessment (attachBatteryAssessment()); used only when params.battery.battery_aware.
  std::optional<BatteryAssessment> battery;
};

/// One assignment or answer (uam_msgs/RtaAssignment without ROS types; times [s], 0 = not set).
struct AssignmentOutput
{
  std::string aircraft_id;
  std::string vehicle_type;
  AnswerStatus status = AnswerStatus::Rejected;
  std::string message;
  Advisory advisory = Advisory::None;
  double eta_s = 0.0;            ///< ETA as requested [s]
  double earliest_s = 0.0;       ///< earliest time used [s]
  double latest_s = 0.0;         ///< latest time used [s]
  LatestSource latest_source = LatestSource::Nominal;  ///< where latest_s comes from
  bool priority = false;         ///< scheduled as a priority arrival (request priority or a small battery margin)
  double battery_margin_s = std::numeric_limits<double>::quiet_NaN();  ///< LatestSource::Battery: margin [s]; NaN otherwise
  double rta_s = 0.0;            ///< RTA at MF1 [s]
  double landing_time_s = 0.0;   ///< rta + descent time [s]
  uint32_t sequence_position = 0;  ///< 1-based landing order
  uint32_t pad = 0;
  double delay_s = 0.0;          ///< rta - eta [s]
  double lateness_s = 0.0;       ///< max(0, rta - latest) [s]
  bool frozen = false;           ///< fixed: frozen horizon, committed, or LATE holding its slot
  bool committed = false;        ///< fixed by an accepted commit
  uint32_t revision = 0;
  uint64_t scheduler_epoch = 0;
  double request_stamp_s = 0.0;  ///< newest stamp of the requests answered (0: unsolicited change)
  uint32_t requests_answered = 0;
};

/// Running totals (since construction).
struct ArrivalManagerCounters
{
  uint64_t requests_submitted = 0;
  uint64_t requests_answered = 0;  ///< sum of requests_answered over every output
  uint64_t requests_rejected = 0;  ///< answered REJECTED (including shed)
  uint64_t requests_shed = 0;      ///< rejected for capacity
  uint64_t steps = 0;
  uint64_t scheduling_failures = 0;  ///< solver exceptions (the step fell back to FCFS or kept the old slots)
  uint64_t displaced = 0;            ///< frozen aircraft displaced by a commit
  uint64_t commits_refused = 0;
  double last_step_s = 0.0;     ///< wall time of the last step [s]
  double largest_step_s = 0.0;  ///< largest wall time of a step [s]
  std::string last_error;       ///< last scheduling failure (empty: none)
};

/// What one step produced.
struct StepResult
{
  std::vector<AssignmentOutput> outputs;   ///< changed or answered aircraft (one each)
  std::vector<AssignmentOutput> schedule;  ///< every current assignment, in landing order
  std::vector<std::string> retired;        ///< aircraft forgotten this step (landed + retire_after_s)
  bool changed = false;       ///< anything in the schedule changed (outputs or retirements)
  double makespan_s = 0.0;    ///< RTA of the last arrival [s] (0: empty)
  double cost = 0.0;          ///< objective (makespan: seconds after now)
  double solve_time_s = 0.0;  ///< wall time of the reschedule [s]
  int num_late = 0;
};

/// The arrival policy (file comment). Not thread-safe: callers serialise access.
class ArrivalManager
{
public:
  /// `scheduler_epoch`: this instance's id (the node passes its wall-clock start [ns since 1970]).
  /// Throws std::invalid_argument on bad params (ArrivalManagerParams::validate()).
  ArrivalManager(const ArrivalManagerParams& params, uint64_t scheduler_epoch);

  /// Validate and queue `request` (`now_s`: current ROS time [s]). An invalid request is answered at
  /// once: the REJECTED answer is returned (requests_answered = 1) and nothing is queued.
  std::optional<AssignmentOutput> submit(const ArrivalRequest& request, double now_s);

  /// Apply the queue (commits, then withdrawals, then updates; one answer per aircraft), retire
  /// landed aircraft, reschedule once. Never throws for any input accepted by submit().
  StepResult step(double now_s);

  size_t queueLength() const { return queue_.size(); }
  size_t trackedCount() const { return tracks_.size(); }
  /// True if the aircraft is tracked or has a queued request.
  bool knows(const std::string& aircraft_id) const;
  const ArrivalManagerCounters& counters() const { return counters_; }
  const ArrivalManagerParams& params() const { return params_; }
  uint64_t schedulerEpoch() const { return epoch_; }
  int lateCount() const { return num_late_; }

private:
  struct Track
  {
    std::string vehicle_type;
    VehicleClass vehicle_class = VehicleClass::Wingless;
    int priority = 0;
    double requested_eta_s = 0.0;  ///< newest ETA (echoed)
    double fcfs_key_s = 0.0;       ///< FCFS key (the solver's ETA)
    double earliest_s = 0.0;
    double latest_s = 0.0;           ///< latest time the solver uses (>= earliest) [s]
    LatestDecision latest;           ///< L(i) as decided (a battery latest may lie before earliest_s)
    bool committed = false;
    double commit_rta_s = 0.0;
    int commit_pad = 0;
    uint64_t commit_order = 0;  ///< smaller = committed first
    bool frozen = false;        ///< frozen horizon (sticky while reachable)
    bool assigned = false;
    uint32_t base_revision = 0;  ///< revision before the first assignment
    AssignmentOutput assignment;
  };
  struct Pending  ///< one aircraft's requests in the current batch
  {
    ArrivalRequest last;                   ///< the newest one (an update after a commit refreshes ETA and window)
    std::optional<ArrivalRequest> commit;  ///< the newest commit, if any
    size_t commit_index = 0;               ///< submission order of that commit (the first commit wins)
    uint32_t count = 0;
    double newest_stamp_s = 0.0;
    std::string note;  ///< added to the answer's message
    bool answered = false;  ///< answered already (withdrawn, shed, rejected)
  };
  using Batch = std::map<std::string, Pending>;

  struct Slot  ///< a fixed slot in one reschedule
  {
    std::string id;
    VehicleClass vehicle_class = VehicleClass::Wingless;
    double rta_s = 0.0;
    int pad = 0;
  };

  std::string validateRequest(const ArrivalRequest& request, double now_s) const;
  struct Window
  {
    double eta_s = 0.0;
    double earliest_s = 0.0;
    double latest_s = 0.0;  ///< for the solver: max(earliest, L(i)) when L(i) is the battery's
    LatestDecision latest;
  };
  /// Earliest / latest time of a request (missing ones computed, L(i) by decideLatest()); false + reason if
  /// not usable.
  bool requestWindow(const ArrivalRequest& request, double now_s, Window* window, std::string* reason) const;
  AssignmentOutput rejection(const ArrivalRequest& request, const std::string& reason) const;
  void answer(AssignmentOutput& out, const Pending& pending) const;
  void applyWithdraw(const std::string& id, Pending& pending, StepResult& result);
  void applyRequest(const std::string& id, Pending& pending, double now_s, StepResult& result);
  /// Fixed slots for this reschedule (commits, frozen horizon, LATE holding), conflicts resolved.
  std::map<std::string, Slot> fixedSlots(double now_s, Batch& batch);
  bool conflicts(const Slot& a, const Slot& b) const;
  void reschedule(double now_s, Batch& batch, StepResult& result);

  ArrivalManagerParams params_;
  uint64_t epoch_;
  std::vector<std::pair<std::string, ArrivalRequest>> queue_;  ///< (id, request) in submission order
  std::unordered_set<std::string> queued_ids_;                  ///< aircraft with a queued request
  std::map<std::string, Track> tracks_;
  ArrivalManagerCounters counters_;
  uint64_t next_commit_order_ = 1;
  int num_late_ = 0;
  /// Separation leader class x trailer class [s], from buildProblem() on two arrivals.
  double sep_any_s_[kNumVehicleClasses][kNumVehicleClasses] = {};
  double sep_same_pad_s_[kNumVehicleClasses][kNumVehicleClasses] = {};
  /// Per-step scratch: advisory and message of aircraft displaced / refused this step.
  std::map<std::string, std::pair<Advisory, std::string>> advisories_;
  size_t submission_counter_ = 0;
};

}  // namespace uam_scheduler
