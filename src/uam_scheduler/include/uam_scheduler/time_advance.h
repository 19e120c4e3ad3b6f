/**
 * @file time_advance.h
 * @brief Time advance (TA, docs/scheduling.md): place arrivals one after another at the earliest time that
 *        respects the separations to every earlier arrival, the fixed arrivals and a pad.
 *
 * Shared by FCFS, ILS-TA and the exact DP. Landing order equals sequence order
 * (RTA non-decreasing along the sequence); fixed arrivals (frozen horizon, priority) are
 * placed first and the sequence is fitted around them.
 */
#pragma once

#include <vector>

#include "uam_scheduler/problem.h"

namespace uam_scheduler
{
/// Lexicographic cost: lateness first, then the objective, then the sum of RTAs (tie-break).
struct Cost
{
  double lateness_s = 0.0;  ///< sum of max(0, RTA - L) [s]
  double objective = 0.0;   ///< makespan [s], total delay [s] or weighted deviation
  double sum_rta_s = 0.0;   ///< sum of RTAs (prefers earlier schedules among equals) [s]
};
/// a < b lexicographically (tolerance 1e-7 relative per component).
bool lexLess(const Cost& a, const Cost& b);

/// One placed arrival.
struct Placement
{
  int arrival = -1;    ///< index into Problem::arrivals
  double rta_s = 0.0;  ///< MF1 time [s]
  int pad = 0;         ///< 0-based pad
};

/// Time-advance engine for one problem and objective.
class TimeAdvance
{
public:
  /// Places fixed arrivals as given and priority arrivals (priority desc, then earliest time)
  /// at the earliest slot they can reach; the rest are "free".
  TimeAdvance(const Problem& problem, Objective objective);

  /// Place arrival j after the sequence history[0..history_size-1] (landing order).
  /// Only entries with rta + max_separation > lower bound are examined.
  Placement place(int j, const Placement* history, int history_size) const;

  /// Add the cost of one placement.
  void accumulate(Cost& cost, const Placement& placement) const;
  /// Cost of the fixed and priority arrivals alone.
  const Cost& fixedCost() const { return fixed_cost_; }
  /// Fixed (incl. priority) placements sorted by RTA.
  const std::vector<Placement>& fixedPlacements() const { return fixed_; }
  /// Free arrivals in FCFS order (ETA, then index).
  const std::vector<int>& fcfsOrder() const { return fcfs_; }

  /// TA over a whole sequence; returns the placements (same order) and the total cost.
  std::vector<Placement> run(const std::vector<int>& sequence, Cost* total) const;
  /// Schedule from fixed placements + sequence placements.
  Schedule toSchedule(const std::vector<Placement>& placements, const std::string& method) const;

  const Problem& problem() const { return problem_; }
  Objective objective() const { return objective_; }

private:
  double resolveFixed(int j, int pad, double t) const;

  const Problem& problem_;
  Objective objective_;
  std::vector<Placement> fixed_;
  std::vector<int> fcfs_;
  Cost fixed_cost_;
};

}  // namespace uam_scheduler
