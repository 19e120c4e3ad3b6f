/**
 * @file scheduling_methods.h
 * @brief Scheduling methods by registration: a name (plus aliases) and the function that schedules a
 *        Problem. solve(), parseMethod(), the node's `~method`, the CLI's `--method` and the benchmarks
 *        all read the table from here.
 *
 * Adding a method is one new file that defines its solve function, plus one line in
 * UAM_SCHEDULER_BUILTIN_METHODS (src/methods/builtin_methods.cpp). A method must return every arrival
 * with a status and keep fixed arrivals where they are (docs/scheduling.md).
 */
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "uam_scheduler/algorithms.h"

namespace uam_scheduler
{
/// One scheduling method.
struct SchedulingMethod
{
  std::string name;                  ///< registry name, lower case with dashes ("ils-ta")
  std::vector<std::string> aliases;  ///< further accepted spellings ("ils_ta", "ils")
  std::string summary;               ///< one line for help texts
  bool uses_window_k = false;        ///< reads SolverOptions::window_k
  /// Schedules a validated problem (solve() validates it and the options first).
  std::function<Schedule(const Problem&, const SolverOptions&)> solve;
};

/// The registered methods, in registration order (the built-in ones).
const std::vector<SchedulingMethod>& schedulingMethods();
/// The method named `name` (or an alias); nullptr if none.
const SchedulingMethod* findSchedulingMethod(const std::string& name);
/// "fcfs, ils-ta, ils-milp, exact" (for messages and help texts).
std::string schedulingMethodNames();

}  // namespace uam_scheduler
