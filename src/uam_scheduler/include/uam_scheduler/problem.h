/**
 * @file problem.h
 * @brief Arrival scheduling problem: arrivals, separation rules, objectives, results (the
 *        dissertation's chapter 5).
 *
 * ROS-free. All times are seconds on one common clock (e.g. seconds after the scheduling
 * instant, or ROS time in seconds); separations are seconds.
 */
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace uam_scheduler
{
/// Vehicle class; numeric values match uam_msgs/EtaRequest CLASS_*.
enum class VehicleClass : uint8_t
{
  Wingless = 0,  ///< multirotor (ehang184, phantom4)
  Winged = 1     ///< tilt-wing / lift+cruise (vahana)
};

/// Number of vehicle classes (size of class-indexed tables).
constexpr int kNumVehicleClasses = 2;

/// Parse "winged" / "wingless" (case-insensitive); throws std::invalid_argument otherwise.
VehicleClass parseVehicleClass(const std::string& name);
/// "winged" or "wingless".
std::string toString(VehicleClass vehicle_class);

/// Operations concept (dissertation 5.2.1 / 5.2.2).
enum class OperationsMode
{
  Emergent,       ///< single pad, MF1 above the pad: sep(i,j) = t_v(i)
  EarlyExpanded,  ///< metering gates, N pads: MF1 sep = max(min_sep, t_v(i)/N), pads as resources
  Matrix          ///< general leader x trailer matrix at MF1, pads as resources
};
OperationsMode parseOperationsMode(const std::string& name);  ///< emergent|expanded|matrix
std::string toString(OperationsMode mode);

/// Objective. Every objective is minimised after the total lateness past the latest times.
enum class Objective
{
  Makespan,           ///< RTA of the last arrival [s]
  TotalDelay,         ///< sum of max(0, RTA - ETA) [s]
  WeightedDeviation   ///< sum of penalty_early*max(0,T-RTA) + penalty_late*max(0,RTA-T) (OR-Library)
};
Objective parseObjective(const std::string& name);  ///< makespan|total-delay|weighted-deviation
std::string toString(Objective objective);

/// Error in the input data; the message names the offending row / field.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// One arrival to be scheduled at MF1.
struct Arrival
{
  std::string id;                                       ///< unique identifier
  VehicleClass vehicle_class = VehicleClass::Wingless;  ///< class used by the separation rules
  double eta_s = 0.0;          ///< ETA at MF1 at nominal cruise speed [s]
  double earliest_s = 0.0;     ///< earliest reachable MF1 time (E) [s]
  double latest_s = 0.0;       ///< latest acceptable MF1 time (L) [s]
  double target_s = std::numeric_limits<double>::quiet_NaN();  ///< target time T for weighted deviation; NaN = ETA
  double penalty_early_per_s = 1.0;  ///< weighted deviation: cost per second before T
  double penalty_late_per_s = 1.0;   ///< weighted deviation: cost per second after T
  int priority = 0;            ///< > 0: priority arrival, gets the earliest slot it can reach
  bool fixed = false;          ///< RTA and pad fixed (frozen horizon); the others are scheduled around it
  double fixed_rta_s = 0.0;    ///< fixed RTA [s] (only if fixed)
  int fixed_pad = 0;           ///< fixed pad (only if fixed)

  /// Target time used by the weighted-deviation objective [s].
  double target() const { return target_s == target_s ? target_s : eta_s; }
};

/// Separation rules, turned into pairwise matrices by buildProblem().
struct SeparationRules
{
  OperationsMode mode = OperationsMode::Emergent;
  int num_pads = 1;  ///< landing pads (parallel resources)
  /// Vertical descent time MF1 -> pad per class, also the emergent separation [s]
  /// (dissertation Table 5.2: wingless leader 173 s, winged leader 151 s).
  double descent_time_s[kNumVehicleClasses] = { 173.0, 151.0 };
  double min_separation_s = 45.0;  ///< expanded ops: minimum MF1 separation [s]
  double pad_clear_time_s = 0.0;   ///< pad stays busy this long after landing [s]
  /// Matrix mode: MF1 separation leader (row) x trailer (column) [s], indexed by VehicleClass.
  double matrix_s[kNumVehicleClasses][kNumVehicleClasses] = { { 173.0, 173.0 }, { 151.0, 151.0 } };
};

/**
 * A scheduling instance with pairwise separations between every pair (not only neighbours):
 * for every ordered pair (i before j): x_j >= x_i + sep_any(i,j), and if i and j use the same
 * pad also x_j >= x_i + sep_same_pad(i,j).
 *
 * Separations are stored per separation group: every arrival belongs to one group
 * (separation_group), and two groups' separations are one entry of a num_groups x num_groups
 * table. buildProblem() makes one group per vehicle class, so its storage is linear in the
 * number of arrivals; pairwise data (OR-Library files) use one group per arrival
 * (setPairwiseSeparations()), limited to kMaxPairwiseArrivals.
 */
struct Problem
{
  std::vector<Arrival> arrivals;
  int num_pads = 1;
  std::vector<int> separation_group;    ///< per arrival: row / column of the group tables
  int num_groups = 0;                   ///< number of separation groups
  std::vector<double> group_sep_any_s;  ///< num_groups x num_groups row-major, leader row, MF1 separation [s]
  std::vector<double> group_sep_same_pad_s;  ///< same layout, same-pad separation (>= sep_any) [s]
  std::vector<double> descent_time_s;  ///< per arrival MF1 -> landed time [s] (landing_time = rta + this)
  double max_separation_s = 0.0;       ///< largest off-diagonal separation [s]
  /// Arrivals with equal class impose and receive identical separations (computeSeparationClasses());
  /// empty = every arrival its own class.
  std::vector<int> separation_class;

  int size() const { return static_cast<int>(arrivals.size()); }
  /// MF1 separation leader -> trailer [s]; 0 for leader == trailer.
  double sepAny(int leader, int trailer) const
  {
    return leader == trailer ? 0.0 : group_sep_any_s[groupIndex(leader, trailer)];
  }
  /// Same-pad separation leader -> trailer [s]; 0 for leader == trailer.
  double sepSamePad(int leader, int trailer) const
  {
    return leader == trailer ? 0.0 : group_sep_same_pad_s[groupIndex(leader, trailer)];
  }
  /// One group per arrival with zero separations (to be filled with setPairwise()).
  /// Throws InputError if the number of arrivals exceeds kMaxPairwiseArrivals.
  void setPairwiseSeparations();
  /// Pairwise data: set the separations of arrival leader before arrival trailer [s].
  void setPairwise(int leader, int trailer, double sep_any_s, double sep_same_pad_s);
  /// Number of stored separation and per-arrival values (memory is about 8 bytes each plus arrivals).
  size_t separationStorageSize() const
  {
    return group_sep_any_s.size() + group_sep_same_pad_s.size() + separation_group.size() + descent_time_s.size();
  }

private:
  size_t groupIndex(int leader, int trailer) const
  {
    return static_cast<size_t>(separation_group[leader]) * static_cast<size_t>(num_groups) +
           static_cast<size_t>(separation_group[trailer]);
  }
};

/// Largest problem with pairwise (per arrival pair) separations: the tables take 16 n^2 bytes.
constexpr int kMaxPairwiseArrivals = 2000;
/// Largest number of arrivals buildProblem() and the readers accept (a documented input limit).
constexpr int kMaxArrivals = 2000000;

/// Check every arrival (finite, non-negative times, E <= L, unique ids); throws InputError naming the row.
void validateArrivals(const std::vector<Arrival>& arrivals);

/// Build the per-class separation tables from class-based rules (validates the arrivals first).
/// Storage is linear in the number of arrivals; throws InputError beyond kMaxArrivals.
Problem buildProblem(const std::vector<Arrival>& arrivals, const SeparationRules& rules);

/// Group arrivals that are interchangeable for every separation (same rows and columns).
void computeSeparationClasses(Problem& problem);

/// Check a problem built elsewhere (e.g. OR-Library): table sizes, group indices, finite non-negative separations.
void validateProblem(const Problem& problem);

/// Settings for computing missing earliest / latest times.
struct TimeWindowSettings
{
  double scheduling_time_s = 0.0;  ///< instant the ETAs are measured from [s]
  /// V_cruise / VMO per class (E = t0 + ratio * (ETA - t0)); defaults reproduce emergent_12.csv.
  double cruise_to_vmo_ratio[kNumVehicleClasses] = { 100.0 / 120.0, 0.625 };
  double latest_margin_min_s = 900.0;   ///< L = ETA + U, U uniform in [min, max] (until a battery model)
  double latest_margin_max_s = 1200.0;
  uint32_t seed = 1;                    ///< U is a deterministic function of (seed, id)
  double metering_gate_transition_s = 30.0;  ///< expanded ops: ETA(MF1) = ETA(MG) + this
};

/// Fill earliest_s / latest_s where they are NaN (not given): E = t0 + ratio (ETA - t0), L = ETA + U.
void computeMissingTimeWindows(std::vector<Arrival>& arrivals, const TimeWindowSettings& settings);

/// Status of one scheduled aircraft.
enum class Status
{
  Scheduled,  ///< RTA within [E, L]
  Late        ///< L cannot be met; lateness says by how much
};

/// One aircraft in a schedule.
struct Assignment
{
  int arrival_index = 0;  ///< index into Problem::arrivals
  int position = 0;       ///< 1-based landing order (by RTA)
  double rta_s = 0.0;     ///< required time of arrival at MF1 [s]
  double landing_time_s = 0.0;  ///< rta + descent time [s]
  int pad = 0;            ///< 0-based pad
  double delay_s = 0.0;   ///< rta - eta [s]
  double lateness_s = 0.0;  ///< max(0, rta - latest) [s]
  Status status = Status::Scheduled;
};

/// A complete schedule (every arrival, never dropped).
struct Schedule
{
  std::string method;
  Objective objective = Objective::Makespan;
  std::vector<Assignment> assignments;  ///< in landing order
  double makespan_s = 0.0;       ///< largest RTA [s]
  double cost = 0.0;             ///< objective value
  double total_lateness_s = 0.0; ///< sum of lateness [s]
  int num_late = 0;
  double lower_bound = std::numeric_limits<double>::quiet_NaN();  ///< proven bound on cost (exact only)
  double gap = std::numeric_limits<double>::quiet_NaN();  ///< (cost - bound) / max(|cost|, 1e-9) (exact only)
  bool proven_optimal = false;
  double solve_time_s = 0.0;
};

/// Objective value of given RTAs [s or weighted s].
double objectiveValue(const Problem& problem, Objective objective, const std::vector<double>& rta_s);

/**
 * Build a Schedule from RTAs and pads (positions by RTA, statuses, costs).
 * Throws std::logic_error if a separation or earliest time is violated by more than 1e-6 s.
 */
Schedule makeSchedule(const Problem& problem, Objective objective, const std::vector<double>& rta_s,
                      const std::vector<int>& pad, const std::string& method);

/// Largest separation / earliest-time violation of a schedule [s] (0 = valid).
double maxViolation(const Problem& problem, const Schedule& schedule);

}  // namespace uam_scheduler
