/// @file rta_planning.h
/// @brief What a trajectory worker remembers per aircraft between RTA assignments (the trajopt node and the
/// headless run, uam_headless): the arrival time it last planned, so an assignment with the same arrival is not
/// planned again, and the aircraft's last solution, the warm start of its next solve. ROS-free, thread-safe.
#pragma once

#include <uam_trajopt/trajectory_planner.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace uam_trajopt
{
class RtaPlanningMemory
{
public:
  /// Arrivals closer than this to the one last planned count as unchanged [s] (below the sim's 1 s RTA-match
  /// tolerance).
  static constexpr double kSameArrival_s = 0.5;

  /// True if @p arrival_s [s] differs by kSameArrival_s or more from the arrival last planned for @p id (or there
  /// is none); then it becomes the one planned.
  bool claim(const std::string& id, double arrival_s);
  /// Forgets the planned arrival of @p id if it is still @p arrival_s (the solve failed: a later update may succeed).
  void release(const std::string& id, double arrival_s);
  /// The last solution kept for @p id (null: none, or an empty id).
  std::shared_ptr<const TrajectoryResult> warmStart(const std::string& id) const;
  /// Keeps @p result (without its sampled profile) as the warm start of @p id's next solve (not for an empty id).
  void remember(const std::string& id, const TrajectoryResult& result);

private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const TrajectoryResult>> last_;
  std::map<std::string, double> planned_arrival_s_;
};

}  // namespace uam_trajopt
