/// @file simulator.h
/// ROS-free arrival simulator: aircraft enter the planning horizon from the traffic list, fly
/// nominal cruise until an RTA arrives, then the kinematic fallback to that RTA until an optimized
/// trajectory replaces it, land or divert. Each aircraft carries its own battery pack
/// (aircraft_battery.h), drained by the power it flies. Committed slots, assignment versions and the
/// re-announcement to a restarted scheduler follow docs/reliability.md. The node only converts
/// messages and time.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "uam_sim/aircraft_battery.h"
#include "uam_sim/battery_telemetry.h"
#include "uam_sim/profile.h"
#include "uam_sim/traffic.h"
#include "uam_sim/wind_flight.h"

namespace uam_sim {

/// Behaviour settings of the simulator.
struct SimSettings {
  double rta_wait_timeout_s = 900.0;     ///< holding at MF1 without an RTA for this long -> divert [s]
  bool divert_late = false;              ///< LATE assignment: divert (true) or land late (false)
  /// LATE past the battery's latest time (Assignment::battery_latest): divert, as the advisory says; it cannot
  /// land with its reserve (docs/battery.md "In the loop")
  bool divert_battery_late = true;
  double eta_update_threshold_s = 30.0;  ///< no RTA yet: re-announce the ETA when it drifts by more [s]
  /// With a (not yet frozen) RTA: re-announce the current nominal ETA this often while before MF1 [s]; 0 = never.
  double eta_update_period_s = 60.0;
  double rta_match_tolerance_s = 1.0;    ///< a trajectory belongs to an assignment if its RTA is this close [s]
};

/// Where the current profile of an aircraft comes from.
enum class ProfileSource { Nominal, Fallback, Optimized };

/// Lifecycle of one aircraft.
enum class AircraftStatus { Pending, Flying, Landed, Diverted };

/// Advisory attached to an assignment (values match uam_msgs/RtaAssignment ADVISORY_*).
enum class Advisory : std::uint8_t { None = 0, HoldOrDivert = 1, Displaced = 2, CommitRefused = 3 };

/// Scheduler assignment as the simulator needs it.
struct Assignment {
  double rta_s = 0.0;           ///< required time at MF1 [s]
  double landing_time_s = 0.0;  ///< expected landing [s]; 0 = RTA + the vehicle's descent time
  int pad = 0;                  ///< 0-based pad index (out of range -> pad 0 with a note)
  bool late = false;            ///< scheduler status LATE
  bool withdrawn = false;       ///< scheduler status WITHDRAWN or REJECTED -> divert
  bool frozen = false;          ///< inside the scheduler's frozen horizon (no more ETA updates)
  double latest_s = 0.0;        ///< latest time the scheduler used [s] (0 = not given)
  bool battery_latest = false;  ///< that latest time is the battery's (uam_msgs/RtaAssignment LATEST_BATTERY)
  std::string message;
  std::uint64_t scheduler_epoch = 0;  ///< scheduler instance that issued it (newer instance: larger)
  std::uint32_t revision = 0;         ///< per-aircraft revision within that instance
  Advisory advisory = Advisory::None;
  bool priority = false;              ///< scheduled as a priority arrival (uam_msgs/RtaAssignment priority)
};

/// True if assignment version (@p epoch, @p revision) is newer than (@p held_epoch, @p held_revision)
/// (lexicographic order).
bool isNewerVersion(std::uint64_t epoch, std::uint32_t revision, std::uint64_t held_epoch,
                    std::uint32_t held_revision);

/// Per-aircraft record (kept for the whole run; the summary is built from it).
struct AircraftRecord {
  Arrival arrival;
  AircraftStatus status = AircraftStatus::Pending;
  ProfileSource source = ProfileSource::Nominal;
  bool has_assignment = false;
  Assignment assignment;
  double first_eta_s = 0.0, last_eta_s = 0.0;  ///< ETA at MF1 announced first / last [s]
  double last_eta_time_s = 0.0;                ///< when the last ETA was announced [s]
  /// Latest acceptable MF1 time from the first assignment [s] (0 = none yet). It is a property of the
  /// aircraft (battery), so ETA updates carry it instead of letting the scheduler re-derive it.
  double latest_s = 0.0;
  double landing_time_s = 0.0;                 ///< actual landing (meter fix reached) [s]
  double divert_time_s = 0.0;
  std::string divert_reason;
  double energy_J = 0.0;                       ///< energy used since entry [J]
  bool flew_fallback = false;                  ///< flew the kinematic fallback after an RTA at some point
  int trajectories_received = 0;
  double trajectory_rta_s = 0.0;               ///< RTA of the optimized trajectory being flown [s]
  double committed_rta_s = 0.0;                ///< slot (MF1 RTA) announced as committed when the descent began [s]
  double reasserted_against_rta_s = 0.0;       ///< last RTA refused while descending (answered once) [s]
  int assignments_received = 0;                ///< assignments accepted as newer than the one held
  int stale_assignments = 0;                   ///< assignments ignored as not newer than the one held
  int go_arounds = 0;                          ///< descents left because the commit was refused
  /// Version of the newest assignment received (applied, or refused while descending); 0/0 = none.
  std::uint64_t held_epoch = 0;
  std::uint32_t held_revision = 0;
  /// Its own pack when its vehicle has a pack block and its initial SoC is known; empty: energy counting.
  std::optional<AircraftBattery> battery;
  /// Its battery management system (telemetry, onboard SoC estimate) when it has a pack and the scenario's
  /// battery_telemetry rate is > 0.
  std::optional<BatteryMonitor> monitor;
  bool end_of_discharge_reported = false;      ///< the EndOfDischarge event went out
  double soc_landing = std::numeric_limits<double>::quiet_NaN();        ///< SoC at landing [-] (NaN: unknown / not landed)
  double voltage_landing_V = std::numeric_limits<double>::quiet_NaN();  ///< pack voltage at landing [V] (NaN: no pack)
  bool below_reserve = false;                  ///< landed with soc_landing below its vehicle's reserve_soc
  /// Onboard SoC estimate and its std at landing [-] (NaN: no filter, or not landed).
  double soc_landing_estimate = std::numeric_limits<double>::quiet_NaN();
  double soc_landing_estimate_std = std::numeric_limits<double>::quiet_NaN();
  /// Priority of the newest assignment received (also one refused while descending).
  bool priority = false;
  /// When the current profile reaches MF1 [s]: the fallback's MF1 time, or the flown time at which an
  /// optimized trajectory reaches its point of the RTA; NaN while unknown (nominal cruise).
  double mf1_time_s = std::numeric_limits<double>::quiet_NaN();
  /// At landing: mf1_time_s - the assignment's RTA at MF1 [s] (NaN: not landed or unknown).
  double mf1_arrival_error_s = std::numeric_limits<double>::quiet_NaN();
  /// Energy the aircraft plans to use [J]: what it used up to its last profile change plus that profile's
  /// energy as planned (an optimized trajectory's as received, before it is flown in the true wind).
  double energy_planned_J = 0.0;
  /// Its turbulence (the scenario's wind.turbulence, its own stream); empty in steady wind.
  std::optional<GustSeries> gust;
  // current flight
  FlightProfile profile;
  ProfileSample last_sample;
  double last_time_s = 0.0;
};

/// Event produced while advancing time (the node turns them into messages).
struct SimEvent {
  /// EtaRequest: new or updated ETA. Commit: the aircraft keeps its slot (slot_rta_s, slot_pad).
  /// Withdraw: it leaves the schedule. Landed / Diverted: it is done. EndOfDischarge: its pack's voltage
  /// went below V_EOD at time_s (it keeps flying, drawing no more charge; once per aircraft).
  enum class Type { EtaRequest, Withdraw, Landed, Diverted, Commit, EndOfDischarge };
  Type type;
  std::string aircraft_id;
  double time_s = 0.0;
  double eta_s = 0.0;  ///< EtaRequest / Commit: ETA at MF1 [s] (Commit: the slot's RTA)
  std::string reason;
  double earliest_s = 0.0;  ///< EtaRequest update with a window: earliest MF1 time (flying at VMO) [s]; 0 = unset
  double latest_s = 0.0;    ///< EtaRequest update with a window: the aircraft's latest time [s]; 0 = unset
  double slot_rta_s = 0.0;  ///< Commit: the slot's RTA at MF1 [s]
  int slot_pad = 0;         ///< Commit: the slot's 0-based pad
  std::uint32_t last_revision = 0;  ///< requests: revision of the last assignment the aircraft holds (0 = none)
};

/// Kinematic and energy state of one flying aircraft at the current time.
struct AircraftSnapshot {
  const AircraftRecord* record = nullptr;
  ProfileSample sample;
  double distance_to_go_m = 0.0;   ///< horizontal distance to the vertiport centroid [m]
  double along_track_m = 0.0;      ///< entry distance minus distance to go [m]
  double ground_speed_mps = 0.0, vertical_speed_mps = 0.0;
  double bearing_rad = 0.0;        ///< direction vertiport -> aircraft [rad]
  /// What the aircraft reports: with an onboard filter its SoC estimate as of the last telemetry sample
  /// (NaN once the filter has stopped on an input it rejects); otherwise true_state_of_charge. NaN when unknown.
  double state_of_charge = 0.0;
  double state_of_charge_std = 0.0;  ///< std of state_of_charge: the filter's; 0 when it is the truth [-]
  /// Pack: the cells' end-of-discharge event state as of the pack's last step (at most 1 s before
  /// sample.time_s while flying). No pack: initial SoC - energy used / battery capacity. NaN when unknown.
  double true_state_of_charge = 0.0;
  /// The onboard filter's cell-state mean and covariance (empty without a filter).
  uam_vehicle_models::InitialCellDistribution cell_estimate;
  double battery_voltage_V = std::numeric_limits<double>::quiet_NaN();  ///< pack voltage [V]; NaN without a pack
};

/// Arrival and energy of one landed aircraft against its plan.
struct AircraftResult {
  std::string id;
  double mf1_arrival_error_s = std::numeric_limits<double>::quiet_NaN();  ///< actual MF1 time - RTA [s]
  double energy_planned_J = 0.0;  ///< AircraftRecord::energy_planned_J [J]
  double energy_flown_J = 0.0;    ///< energy used [J]
};

/// Run summary numbers (times relative to the scenario start).
struct SimSummary {
  int aircraft = 0, landed = 0, diverted = 0, late = 0, pending = 0;
  int flew_fallback = 0, optimized = 0;  ///< landed on an optimized trajectory / flew fallback at some point
  int landed_on_fallback = 0;            ///< landed on the kinematic fallback
  double makespan_s = 0.0;               ///< last landing after the scenario start [s]
  double total_energy_J = 0.0;
  double mean_delay_s = 0.0, max_delay_s = 0.0;  ///< RTA - first ETA over assigned aircraft [s]
  int go_arounds = 0;                    ///< descents left because the scheduler refused the commit
  std::vector<std::string> late_ids, diverted_ids;
  std::vector<std::string> optimized_ids;  ///< landed on an optimized trajectory
  int landings_below_reserve = 0;        ///< landed with a SoC below the vehicle's reserve
  int end_of_discharge = 0;              ///< aircraft whose pack reached the end of discharge
  int priority_landings = 0;             ///< landed with its newest assignment a priority one
  double min_soc_landing = std::numeric_limits<double>::quiet_NaN();  ///< lowest SoC at landing (NaN: none known)
  std::vector<std::string> below_reserve_ids, end_of_discharge_ids, priority_ids;
  /// Per vehicle type: reserve SoC (NaN: none) and battery model ("pack", "energy" counting, or "none").
  std::map<std::string, double> reserve_soc;
  std::map<std::string, std::string> battery_model;
  /// Landed aircraft: arrival error at MF1 and planned / flown energy, in landing order of the records.
  std::vector<AircraftResult> results;
  /// Mean and largest |mf1_arrival_error_s| over the landed aircraft with a known one [s] (NaN: none).
  double mean_abs_mf1_arrival_error_s = std::numeric_limits<double>::quiet_NaN();
  double max_abs_mf1_arrival_error_s = std::numeric_limits<double>::quiet_NaN();
  /// Mean and largest |energy_flown_J - energy_planned_J| over the landed aircraft [J] (NaN: none landed).
  double mean_abs_energy_error_J = std::numeric_limits<double>::quiet_NaN();
  double max_abs_energy_error_J = std::numeric_limits<double>::quiet_NaN();
};

/// The run's results as the sim summary's JSON keys (aircraft, landed, diverted, late, not_finished,
/// landed_on_optimized_trajectory, landed_on_fallback, flew_fallback, makespan_s, mean_delay_s,
/// max_delay_s, total_energy_J, late_ids, diverted_ids, optimized_ids, go_arounds, landings_below_reserve,
/// end_of_discharge, priority_landings, min_soc_landing, below_reserve_ids, end_of_discharge_ids,
/// priority_ids, battery_reserve_soc and battery_model per vehicle type, aircraft_results per aircraft id
/// {mf1_arrival_error_s, energy_planned_J, energy_flown_J}, mean_abs_mf1_arrival_error_s,
/// max_abs_mf1_arrival_error_s, mean_abs_energy_error_J, max_abs_energy_error_J). The library escapes
/// every string; NaN and Inf are written as null by dump().
nlohmann::json summaryToJson(const SimSummary& summary);

class TrafficSimulator {
 public:
  /// @param vehicles performance per vehicle_type; every arrival's type must be present (throws ScenarioError).
  /// Throws ScenarioError naming the aircraft when its ground speed at cruise speed in the scenario's forecast
  /// wind, straight from its entry point to MF1, is <= kMinGroundSpeed_mps.
  TrafficSimulator(const ScenarioConfig& scenario, std::vector<Arrival> arrivals,
                   std::map<std::string, VehiclePerformance> vehicles, SimSettings settings);

  /// Advances to absolute time @p time_s (>= the previous one), returning the events in order.
  std::vector<SimEvent> advance(double time_s);
  /// The telemetry samples taken since the last call, in time order per aircraft (battery_telemetry.h).
  std::vector<BatteryTelemetry> takeTelemetry();
  /// Applies a scheduler assignment at the current time; false (and @p why) if the aircraft is
  /// unknown, not flying, or the assignment is not newer (epoch, revision) than the one it holds
  /// (@p why then begins with "stale"). Events (a divert, a re-asserted commit) are appended to
  /// @p events. A descending aircraft keeps its slot against a moved RTA and re-asserts its commit
  /// once per moved RTA, except with Advisory::CommitRefused: then it leaves the descent (a
  /// go-around) and flies the kinematic fallback from its current state to the new slot.
  bool assign(const std::string& id, const Assignment& assignment, std::vector<SimEvent>* events,
              std::string* why);
  /// True if @p assignment is newer than the one aircraft @p id holds (false for an unknown aircraft
  /// or one that is not flying).
  bool isNewer(const std::string& id, const Assignment& assignment) const;
  /// Re-announcement to a (re)started scheduler at time @p time_s (the current time): for every
  /// flying aircraft a Commit with its slot if its assignment is frozen or it is descending
  /// (committed), else an EtaRequest with its current ETA and its window (earliest at VMO and the
  /// latest time it holds, when it holds one and can still make it).
  std::vector<SimEvent> reannounce(double time_s) const;
  /// Replaces the aircraft's profile by an optimized trajectory from the current time on, flown in the
  /// scenario's true wind (flyPlanInWind(); as received in calm air);
  /// false if unknown, finished, the trajectory ends before now, or it was planned for another
  /// RTA than the current assignment (@p trajectory_rta_s must be within rta_match_tolerance_s of the
  /// assignment's RTA at MF1 or of its scheduled landing: either reading of "RTA" is accepted).
  bool setTrajectory(const std::string& id, const FlightProfile& trajectory, double trajectory_rta_s,
                     std::string* why);

  double now() const { return now_s_; }
  bool finished() const;
  std::vector<AircraftSnapshot> flyingSnapshots() const;
  /// State of one aircraft at @p time_s on its current profile (energy as of the last advance).
  AircraftSnapshot snapshotAt(const AircraftRecord& record, double time_s) const;
  /// SoC, its std and pack voltage [V] the aircraft entered with, as it reports them (its filter's first
  /// estimate; without a filter its pack at rest, std 0; no pack: initial_soc and NaN), for the entry request,
  /// which the record may already have flown past by a tick.
  /// @p cell (optional): the filter's entry cell-state distribution (empty without a filter).
  void entryBatteryState(const AircraftRecord& record, double* soc, double* soc_std, double* voltage_V,
                         uam_vehicle_models::InitialCellDistribution* cell = nullptr) const;
  const std::vector<AircraftRecord>& records() const { return records_; }
  const AircraftRecord* find(const std::string& id) const;
  const VehiclePerformance& vehicle(const std::string& type) const { return vehicles_.at(type); }
  SimSummary summary() const;
  const ScenarioConfig& scenario() const { return scenario_; }

 private:
  AircraftRecord* findMutable(const std::string& id);
  void padPosition(int pad, double* x, double* y) const;
  void divert(AircraftRecord* rec, const std::string& reason, std::vector<SimEvent>* events);
  /// Energy and pack up to @p time_s on the current profile; @p exact: the pack exactly to @p time_s (the
  /// flight ends or its profile is about to change), else on its whole-step grid.
  void integrateTo(AircraftRecord* rec, double time_s, bool exact = false);
  /// True SoC and pack voltage now (the snapshot's definition).
  void batteryState(const AircraftRecord& rec, double* soc, double* voltage_V) const;
  /// What the aircraft reports now: its filter's estimate and std, else the truth @p true_soc with std 0.
  void reportedStateOfCharge(const AircraftRecord& rec, double true_soc, double* soc, double* soc_std) const;
  /// Takes the monitor's samples due on the pack's step grid.
  void sampleTelemetry(AircraftRecord* rec);
  /// ETA at MF1 from the current state at cruise speed (@p at_vmo: at VMO) through the air, over the ground
  /// at that airspeed plus the forecast tailwind along the straight track to MF1 at the cruise altitude.
  /// @throws ScenarioError naming the aircraft for a ground speed <= kMinGroundSpeed_mps.
  double predictedEta(const AircraftRecord& rec, bool at_vmo = false) const;
  /// Mean ground speed [m/s] at @p airspeed_mps from (@p x_m, @p y_m) to MF1's cruise part (forecastGroundSpeed_mps).
  double etaGroundSpeed_mps(const AircraftRecord& rec, double x_m, double y_m, double time_s, double airspeed_mps) const;
  /// The profile just set from now on is what the aircraft plans: energy_planned_J = energy used + @p planned's
  /// energy from now to its end.
  void planEnergy(AircraftRecord* rec, const FlightProfile& planned);
  bool matchesAssignment(double trajectory_rta_s, const Assignment& a) const;
  /// The aircraft keeps its current slot (RTA at MF1 and pad).
  SimEvent commitEvent(const AircraftRecord& rec, double time_s, const std::string& reason) const;
  /// ETA update at @p time_s with the aircraft's window (earliest at VMO, the latest it holds) when it
  /// holds a latest time it can still make; no window otherwise.
  SimEvent etaUpdateEvent(const AircraftRecord& rec, double time_s, const std::string& reason) const;
  /// Replaces the profile by the kinematic fallback from the current state to assignment @p a.
  void flyFallback(AircraftRecord* rec, const Assignment& a);

  ScenarioConfig scenario_;
  std::vector<AircraftRecord> records_;
  std::map<std::string, VehiclePerformance> vehicles_;
  SimSettings settings_;
  double now_s_ = 0.0;
  std::vector<BatteryTelemetry> telemetry_;
};

}  // namespace uam_sim
