/**
 * @file rta_stability.h
 * @brief RTA hysteresis for dynamic operation (docs/scheduling.md "Dynamic operation"): between two
 *        reschedules an aircraft keeps the RTA and pad it already holds when the new schedule
 *        would move it by less than a threshold, unless keeping it breaks a separation, its time
 *        window, a priority arrival's slot or makes the schedule later (more lateness).
 *
 * Why: every RTA change makes the trajectory optimizer re-plan that aircraft (seconds of wall
 * time per solve), so small drifts of the schedule on each ETA update left most aircraft
 * without a valid optimized trajectory.
 *
 * How: solve as usual (the candidate); every arrival whose candidate RTA is within the
 * threshold of its current one is fixed at its current RTA and pad, and the problem is solved
 * again with the others scheduled around those. The current slots come from one earlier
 * schedule, so they are separated from each other; the result is nevertheless checked against
 * every separation and earliest time of the original problem, and it is used only if its total
 * lateness and number of LATE arrivals are no worse than the candidate's, no priority arrival
 * lands later, and its objective exceeds the candidate's by no more than what moving each kept
 * arrival by up to the threshold could cost (makespan: the threshold; total delay: the threshold
 * per kept arrival; weighted deviation: that times the arrival's larger penalty rate).
 * Otherwise the candidate is returned. ROS-free.
 */
#pragma once

#include <vector>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/problem.h"

namespace uam_scheduler
{
/// Settings of the RTA hysteresis.
struct RtaHysteresisSettings
{
  /// Keep the current RTA and pad when the new schedule would move the RTA by less than this [s];
  /// 0 = off (every reschedule re-times every unfixed arrival).
  double threshold_s = 0.0;
};

/// The slot an arrival holds from the previous schedule (indexed like Problem::arrivals).
struct CurrentSlot
{
  bool assigned = false;              ///< false: new arrival, nothing to keep
  double rta_s = 0.0;                 ///< current RTA at MF1 [s] (same clock as the problem)
  int pad = 0;                        ///< current 0-based pad
  Status status = Status::Scheduled;  ///< current status (only SCHEDULED slots are kept)
};

/// What the hysteresis did in one reschedule.
struct RtaHysteresisReport
{
  int candidates_kept = 0;  ///< arrivals fixed at their current slot for the second solve
  bool kept = false;        ///< the schedule with kept slots was used (false: the plain candidate)
  int moved = 0;            ///< arrivals with a current slot whose RTA or pad differs in the result
};

/**
 * Solve `problem` with `options`, keeping current slots per the hysteresis (see the file comment).
 * `current` is empty or has one entry per arrival. Throws what solve() throws.
 */
Schedule solveWithRtaHysteresis(const Problem& problem, const SolverOptions& options,
                                const std::vector<CurrentSlot>& current, const RtaHysteresisSettings& settings,
                                RtaHysteresisReport* report = nullptr);

}  // namespace uam_scheduler
