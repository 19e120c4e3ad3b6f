// The built-in scheduling methods (docs/scheduling.md), one line each, and the registry lookups.
#include "uam_scheduler/scheduling_methods.h"

namespace uam_scheduler
{
namespace
{
SchedulingMethod fcfsMethod()
{
  return { "fcfs", {}, "FCFS (ETA order) + time advance", false,
           [](const Problem& p, const SolverOptions& o) { return solveFcfs(p, o.objective); } };
}
SchedulingMethod ilsTaMethod()
{
  return { "ils-ta", { "ils_ta", "ils" }, "insertion and local search in windows of k, time advance", true,
           [](const Problem& p, const SolverOptions& o) { return solveIlsTa(p, o.objective, o.window_k); } };
}
SchedulingMethod ilsMilpMethod()
{
  return { "ils-milp", { "ils_milp" }, "ILS windows, each candidate sequence timed by an LP", true,
           [](const Problem& p, const SolverOptions& o) { return solveIlsMilp(p, o.objective, o.window_k); } };
}
SchedulingMethod exactMethod()
{
  return { "exact", {}, "state-space DP (small single-pad instances) or warm-started CBC MILP", false,
           [](const Problem& p, const SolverOptions& o) { return solveExact(p, o); } };
}
}  // namespace

// The built-in methods: X(factory), each returning its SchedulingMethod.
#define UAM_SCHEDULER_BUILTIN_METHODS(X) \
  X(fcfsMethod)                          \
  X(ilsTaMethod)                         \
  X(ilsMilpMethod)                       \
  X(exactMethod)

const std::vector<SchedulingMethod>& schedulingMethods()
{
#define UAM_SCHEDULER_LIST_METHOD(factory) factory(),
  static const std::vector<SchedulingMethod> methods{ UAM_SCHEDULER_BUILTIN_METHODS(UAM_SCHEDULER_LIST_METHOD) };
#undef UAM_SCHEDULER_LIST_METHOD
  return methods;
}

const SchedulingMethod* findSchedulingMethod(const std::string& name)
{
  for (const SchedulingMethod& m : schedulingMethods())
  {
    if (m.name == name)
      return &m;
    for (const std::string& alias : m.aliases)
      if (alias == name)
        return &m;
  }
  return nullptr;
}

std::string schedulingMethodNames()
{
  std::string s;
  for (const SchedulingMethod& m : schedulingMethods())
    s += (s.empty() ? "" : ", ") + m.name;
  return s;
}

}  // namespace uam_scheduler
