/**
 * @file battery_policy.h
 * @brief The latest time L(i) from the battery, ROS-free (docs/scheduling.md "Latest time from the battery").
 *
 * The battery's latest time is the latest RTA at MF1 for which the aircraft's minimum-energy trajectory still
 * lands with SoC >= the reserve with probability >= the required one (docs/battery.md). The policy:
 * battery-aware and an assessment present -> L = the battery's latest (LatestSource::Battery; with a given
 * latest too, the earlier of the two); else a given latest (Given); else ETA + U (Nominal). A margin (the
 * extra hover the aircraft can still afford) below `priority_margin_s` makes it a priority arrival.
 * The assessment comes through a BatteryLatestProvider (the node asks the trajectory optimizer's
 * AssessArrival service; tests use a fake).
 */
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>

namespace uam_scheduler
{
struct ArrivalRequest;

/// Where an assignment's latest time comes from; values match uam_msgs/RtaAssignment LATEST_*.
enum class LatestSource : uint8_t
{
  Given = 0,    ///< the request's own latest time
  Nominal = 1,  ///< ETA + U[latest_margin_min_s, latest_margin_max_s]
  Battery = 2   ///< the battery's latest arrival
};
/// "given", "nominal" or "battery".
std::string toString(LatestSource source);

/// The battery's answer for one request (uam_msgs/AssessArrival without ROS types).
struct BatteryAssessment
{
  /// Latest RTA at MF1 the battery allows (ROS time [s]); when no arrival is feasible, the time of the
  /// assessment (the aircraft is LATE at once).
  double latest_arrival_s = std::numeric_limits<double>::quiet_NaN();
  double margin_s = 0.0;  ///< longest extra hover at MF1 keeping P_success >= required [s]
  bool feasible = true;   ///< false: not even the earliest arrival keeps P_success >= required
  std::string message;    ///< detail from the assessment (named in the assignment's message)
};

/// How the scheduler uses the battery (rosparam ~battery_aware, ~priority_margin_s).
struct BatteryPolicy
{
  /// false: the state of charge is ignored entirely (the battery-blind run of a comparison).
  bool battery_aware = true;
  /// An assessed margin below this makes the aircraft a priority arrival [s].
  double priority_margin_s = 120.0;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Battery assessment of a request; std::nullopt when none is available (the latest then falls back).
using BatteryLatestProvider = std::function<std::optional<BatteryAssessment>(const ArrivalRequest&)>;

/// True if `state_of_charge` [-] is a usable battery state: finite and in (0, 1] (NaN and 0: not given).
bool hasKnownStateOfCharge(double state_of_charge);

/// True if the policy wants an assessment of `request`: battery-aware, an update or commit, a known state
/// of charge, no boundary error.
bool needsBatteryAssessment(const ArrivalRequest& request, const BatteryPolicy& policy);

/// If needsBatteryAssessment(), sets request.battery from `provider` (which may return none); returns true
/// if an assessment was attached. Without the need, request.battery is cleared.
bool attachBatteryAssessment(ArrivalRequest& request, const BatteryPolicy& policy,
                             const BatteryLatestProvider& provider);

/// The latest time chosen for one request.
struct LatestDecision
{
  double latest_s = std::numeric_limits<double>::quiet_NaN();  ///< L(i) [s]
  LatestSource source = LatestSource::Nominal;
  double battery_margin_s = std::numeric_limits<double>::quiet_NaN();  ///< Battery: the margin [s]; NaN otherwise
  bool battery_feasible = true;  ///< false: the battery allows no arrival (LATE at once)
  bool priority = false;         ///< the battery margin is below priority_margin_s
  std::string note;              ///< what the assignment's message says about the choice (empty: nothing)
};

/**
 * L(i) of one request: `given_latest_s` (NaN: none), `nominal_latest_s` (ETA + U), `assessment`
 * (ignored unless battery-aware; unusable when its latest is not a finite ROS time). A non-finite or
 * negative margin counts as 0.
 */
LatestDecision decideLatest(const BatteryPolicy& policy, double given_latest_s, double nominal_latest_s,
                            const std::optional<BatteryAssessment>& assessment);

/// When a cached assessment answers a new request of the same aircraft.
struct AssessmentCacheRule
{
  double soc_tolerance = 0.002;        ///< |SoC - cached SoC| <= this [-]
  double distance_tolerance_m = 200.0;  ///< |distance to go - cached| <= this [m]

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The battery-relevant state an assessment was made for.
struct AssessedState
{
  std::string vehicle_type;
  double state_of_charge = std::numeric_limits<double>::quiet_NaN();  ///< [-]
  double distance_to_go_m = 0.0;                                       ///< [m]
  double state_of_charge_std = 0.0;  ///< std of state_of_charge (the onboard estimate's; 0 = not given) [-]
};

/**
 * The newest assessment per aircraft. find() reuses it for a request with the same vehicle type, the
 * state of charge and its standard deviation each within `soc_tolerance` and the distance to go within
 * `distance_tolerance_m` of the
 * state it was made for, so a burst of updates asks the battery once. Not thread-safe.
 */
class BatteryAssessmentCache
{
public:
  /// Throws std::invalid_argument on a bad rule.
  explicit BatteryAssessmentCache(const AssessmentCacheRule& rule = AssessmentCacheRule());

  std::optional<BatteryAssessment> find(const std::string& aircraft_id, const AssessedState& state) const;
  /// The aircraft's newest assessment whatever state it was made for (none if there is none).
  std::optional<BatteryAssessment> newest(const std::string& aircraft_id) const;
  void store(const std::string& aircraft_id, const AssessedState& state, const BatteryAssessment& assessment);
  void erase(const std::string& aircraft_id);
  /// Forget every aircraft for which `keep(aircraft_id)` is false.
  void retain(const std::function<bool(const std::string&)>& keep);
  size_t size() const { return entries_.size(); }

private:
  AssessmentCacheRule rule_;
  std::map<std::string, std::pair<AssessedState, BatteryAssessment>> entries_;
};

}  // namespace uam_scheduler
