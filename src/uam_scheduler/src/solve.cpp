#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "detail.h"
#include "uam_scheduler/scheduling_methods.h"

namespace uam_scheduler
{
namespace detail
{
bool exactDp(const TimeAdvance& ta, const Cost& incumbent, size_t max_states, std::vector<Placement>* best_out,
             Cost* best_cost, size_t* states_out);
bool lpTimeSequence(const TimeAdvance& ta, const std::vector<int>& seq, std::vector<Placement>& placed, int from,
                    int to, Cost* total);
Schedule exactMilp(const TimeAdvance& ta, const std::vector<Placement>& incumbent, const SolverOptions& options,
                   double makespan_lower_bound);
}  // namespace detail

Method parseMethod(const std::string& name)
{
  const SchedulingMethod* method = findSchedulingMethod(name);
  if (!method)
    throw std::invalid_argument("unknown method '" + name + "' (expected one of " + schedulingMethodNames() + ")");
  return Method{ method->name };
}

std::string toString(const Method& method) { return method.name; }

double makespanLowerBound(const Problem& problem)
{
  const int n = problem.size();
  if (n == 0)
    return -std::numeric_limits<double>::infinity();
  // Separation every arrival imposes on whoever follows it at the shared resource.
  std::vector<double> out(n, std::numeric_limits<double>::infinity()), release(n);
  for (int i = 0; i < n; ++i)
  {
    const Arrival& a = problem.arrivals[i];
    release[i] = a.fixed ? a.fixed_rta_s : a.earliest_s;
    for (int j = 0; j < n; ++j)
      if (j != i)
        out[i] = std::min(out[i], problem.num_pads == 1 ? std::max(problem.sepAny(i, j), problem.sepSamePad(i, j))
                                                        : problem.sepAny(i, j));
    if (n == 1)
      out[i] = 0.0;
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return release[a] > release[b]; });
  // Arrivals released at or after t all use the resource after t: t + sum(out) - max(out).
  double best = release[order[0]], sum = 0.0, largest = 0.0;
  for (int k = 0; k < n; ++k)
  {
    const int i = order[k];
    sum += out[i];
    largest = std::max(largest, out[i]);
    if (k + 1 < n && release[order[k + 1]] == release[i])
      continue;
    best = std::max(best, release[i] + sum - largest);
  }
  return best;
}

Schedule solveExact(const Problem& problem, const SolverOptions& options)
{
  const auto t0 = std::chrono::steady_clock::now();
  TimeAdvance ta(problem, options.objective);
  std::vector<int> seq;
  std::vector<Placement> warm = detail::ilsSequence(ta, options.exact_warm_start_k, &seq);
  Cost warm_cost = ta.fixedCost();
  for (const Placement& pl : warm)
    ta.accumulate(warm_cost, pl);
  const int m = static_cast<int>(seq.size());

  if (problem.num_pads == 1 && options.objective != Objective::WeightedDeviation &&
      m <= options.exact_dp_max_arrivals)
  {
    std::vector<Placement> best;
    Cost best_cost;
    size_t states = 0;
    if (detail::exactDp(ta, warm_cost, 4000000, &best, &best_cost, &states))
    {
      if (best.empty() && m > 0)
        best = warm;
      Schedule s = ta.toSchedule(best, "exact");
      s.lower_bound = s.cost;
      s.gap = 0.0;
      s.proven_optimal = true;
      s.solve_time_s = detail::secondsSince(t0);
      return s;
    }
  }
  // Warm start: the ILS-TA sequence, re-timed by an LP when that is cheaper (e.g. weighted deviation).
  if (m <= 400)
  {
    std::vector<Placement> timed = warm;
    Cost timed_cost;
    if (detail::lpTimeSequence(ta, seq, timed, 0, m, &timed_cost) && lexLess(timed_cost, warm_cost))
    {
      warm = timed;
      warm_cost = timed_cost;
    }
  }
  // Weighted deviation: time advance never lands early, so ILS with LP timing usually warm-starts better.
  if (options.objective == Objective::WeightedDeviation && problem.size() <= options.exact_milp_max_arrivals)
  {
    const Schedule lp_ils = solveIlsMilp(problem, options.objective, 3);
    std::vector<bool> is_fixed(problem.size(), false);
    for (const Placement& f : ta.fixedPlacements())
      is_fixed[f.arrival] = true;
    std::vector<Placement> placed;
    Cost c = ta.fixedCost();
    for (const Assignment& a : lp_ils.assignments)
      if (!is_fixed[a.arrival_index])
      {
        placed.push_back({ a.arrival_index, a.rta_s, a.pad });
        ta.accumulate(c, placed.back());
      }
    if (lexLess(c, warm_cost))
    {
      warm = placed;
      warm_cost = c;
    }
  }
  const double lb = options.objective == Objective::Makespan ? makespanLowerBound(problem)
                                                             : -std::numeric_limits<double>::infinity();
  const bool meets_bound = std::isfinite(lb) && warm_cost.lateness_s <= 1e-9 && warm_cost.objective <= lb + 1e-9;
  if (problem.size() > options.exact_milp_max_arrivals || meets_bound)
  {
    Schedule s = ta.toSchedule(warm, "exact");
    if (std::isfinite(lb) && s.total_lateness_s <= 1e-6)
    {
      s.lower_bound = std::min(lb, s.cost);
      s.gap = (s.cost - s.lower_bound) / std::max(std::fabs(s.cost), 1e-9);
      s.proven_optimal = s.gap <= 1e-9;
    }
    s.solve_time_s = detail::secondsSince(t0);
    return s;
  }
  Schedule s = detail::exactMilp(ta, warm, options, std::isfinite(lb) ? lb : 0.0);
  s.solve_time_s = detail::secondsSince(t0);
  return s;
}

Schedule solve(const Problem& problem, const SolverOptions& options)
{
  validateProblem(problem);
  if (options.window_k < 1 || options.window_k > 10)
    throw InputError("window k must be in 1..10 (got " + std::to_string(options.window_k) + ")");
  const SchedulingMethod* method = findSchedulingMethod(options.method.name);
  if (!method)
    throw InputError("unknown method '" + options.method.name + "' (expected one of " + schedulingMethodNames() + ")");
  return method->solve(problem, options);
}

}  // namespace uam_scheduler
