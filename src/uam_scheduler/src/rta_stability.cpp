#include "uam_scheduler/rta_stability.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uam_scheduler
{
namespace
{
constexpr double kTolerance_s = 1e-6;  // same tolerance as makeSchedule's separation check

int countMoved(const Schedule& s, const std::vector<CurrentSlot>& current)
{
  int moved = 0;
  for (const Assignment& as : s.assignments)
  {
    const CurrentSlot& c = current[as.arrival_index];
    if (c.assigned && (std::fabs(as.rta_s - c.rta_s) > kTolerance_s || as.pad != c.pad))
      ++moved;
  }
  return moved;
}
/// What the objective may lose by keeping slots: each kept arrival's RTA is off by less than the
/// threshold, so at most the threshold for the makespan, the threshold per kept arrival for the total
/// delay, and that times its larger penalty rate for the weighted deviation.
double costAllowance(const Problem& sticky, const Problem& problem, Objective objective, double threshold_s)
{
  if (objective == Objective::Makespan)
    return threshold_s;
  double allowance = 0.0;
  for (int i = 0; i < problem.size(); ++i)
    if (sticky.arrivals[i].fixed && !problem.arrivals[i].fixed)
    {
      const Arrival& a = problem.arrivals[i];
      allowance += threshold_s * (objective == Objective::TotalDelay
                                      ? 1.0
                                      : std::max(a.penalty_early_per_s, a.penalty_late_per_s));
    }
  return allowance;
}
}  // namespace

Schedule solveWithRtaHysteresis(const Problem& problem, const SolverOptions& options,
                                const std::vector<CurrentSlot>& current, const RtaHysteresisSettings& settings,
                                RtaHysteresisReport* report)
{
  RtaHysteresisReport local;
  RtaHysteresisReport& r = report ? *report : local;
  r = RtaHysteresisReport();
  const Schedule candidate = solve(problem, options);
  if (current.empty())
    return candidate;
  if (current.size() != problem.arrivals.size())
    throw InputError("RTA hysteresis: " + std::to_string(current.size()) + " current slots for " +
                     std::to_string(problem.arrivals.size()) + " arrivals");
  r.moved = countMoved(candidate, current);
  if (!(settings.threshold_s > 0.0))
    return candidate;

  // Arrivals the candidate moves by less than the threshold keep their current slot, if that slot is
  // still inside their window [E, L]. Fixed (frozen) and priority arrivals are left to the solver.
  Problem sticky = problem;
  for (const Assignment& as : candidate.assignments)
  {
    const int i = as.arrival_index;
    const CurrentSlot& c = current[i];
    Arrival& a = sticky.arrivals[i];
    if (!c.assigned || a.fixed || a.priority > 0 || c.status != Status::Scheduled || as.status != Status::Scheduled)
      continue;
    if (std::fabs(as.rta_s - c.rta_s) >= settings.threshold_s || c.pad < 0 || c.pad >= problem.num_pads)
      continue;
    if (c.rta_s < a.earliest_s - kTolerance_s || c.rta_s > a.latest_s + kTolerance_s)
      continue;
    a.fixed = true;
    a.fixed_rta_s = c.rta_s;
    a.fixed_pad = c.pad;
    ++r.candidates_kept;
  }
  if (r.candidates_kept == 0)
    return candidate;

  Schedule kept;
  try
  {
    const Schedule s = solve(sticky, options);
    // Re-check against the original problem, where the kept arrivals are not fixed: every separation
    // (also between two kept slots) and every earliest time must hold (makeSchedule throws otherwise).
    std::vector<double> rta(problem.arrivals.size());
    std::vector<int> pad(problem.arrivals.size());
    for (const Assignment& as : s.assignments)
    {
      rta[as.arrival_index] = as.rta_s;
      pad[as.arrival_index] = as.pad;
    }
    kept = makeSchedule(problem, options.objective, rta, pad, candidate.method);
    kept.solve_time_s = candidate.solve_time_s + s.solve_time_s;
  }
  catch (const std::logic_error&)
  {
    return candidate;
  }
  if (kept.total_lateness_s > candidate.total_lateness_s + kTolerance_s || kept.num_late > candidate.num_late)
    return candidate;
  std::vector<double> candidate_rta(problem.arrivals.size());
  for (const Assignment& as : candidate.assignments)
    candidate_rta[as.arrival_index] = as.rta_s;
  for (const Assignment& as : kept.assignments)
    if (problem.arrivals[as.arrival_index].priority > 0 && as.rta_s > candidate_rta[as.arrival_index] + kTolerance_s)
      return candidate;  // docs/scheduling.md: a priority arrival gets the earliest slot it can reach
  if (kept.cost > candidate.cost + costAllowance(sticky, problem, options.objective, settings.threshold_s) +
                      kTolerance_s * std::max(1.0, std::fabs(candidate.cost)))
    return candidate;
  r.kept = true;
  r.moved = countMoved(kept, current);
  return kept;
}

}  // namespace uam_scheduler
