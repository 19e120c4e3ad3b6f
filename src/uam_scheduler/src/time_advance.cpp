#include "uam_scheduler/time_advance.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace uam_scheduler
{
namespace
{
bool lessTol(double a, double b)
{
  return a < b - 1e-7 * std::max(1.0, std::max(std::fabs(a), std::fabs(b)));
}
}  // namespace

bool lexLess(const Cost& a, const Cost& b)
{
  if (lessTol(a.lateness_s, b.lateness_s))
    return true;
  if (lessTol(b.lateness_s, a.lateness_s))
    return false;
  if (lessTol(a.objective, b.objective))
    return true;
  if (lessTol(b.objective, a.objective))
    return false;
  return lessTol(a.sum_rta_s, b.sum_rta_s);
}

TimeAdvance::TimeAdvance(const Problem& problem, Objective objective) : problem_(problem), objective_(objective)
{
  const int n = problem.size();
  std::vector<int> priority;
  for (int i = 0; i < n; ++i)
  {
    const Arrival& a = problem.arrivals[i];
    if (a.fixed)
      fixed_.push_back({ i, a.fixed_rta_s, a.fixed_pad });
    else if (a.priority > 0)
      priority.push_back(i);
    else
      fcfs_.push_back(i);
  }
  std::sort(fixed_.begin(), fixed_.end(), [](const Placement& a, const Placement& b) { return a.rta_s < b.rta_s; });
  // docs/scheduling.md: a priority arrival gets the earliest slot it can reach; the others are scheduled around it.
  std::stable_sort(priority.begin(), priority.end(), [&](int a, int b) {
    if (problem.arrivals[a].priority != problem.arrivals[b].priority)
      return problem.arrivals[a].priority > problem.arrivals[b].priority;
    return problem.arrivals[a].earliest_s < problem.arrivals[b].earliest_s;
  });
  for (int j : priority)
  {
    Placement best;
    for (int pad = 0; pad < problem.num_pads; ++pad)
    {
      const double t = resolveFixed(j, pad, problem.arrivals[j].earliest_s);
      if (best.arrival < 0 || t < best.rta_s)
        best = { j, t, pad };
    }
    fixed_.push_back(best);
    std::sort(fixed_.begin(), fixed_.end(),
              [](const Placement& a, const Placement& b) { return a.rta_s < b.rta_s; });
  }
  std::stable_sort(fcfs_.begin(), fcfs_.end(),
                   [&](int a, int b) { return problem.arrivals[a].eta_s < problem.arrivals[b].eta_s; });
  for (const Placement& f : fixed_)
    accumulate(fixed_cost_, f);
}

double TimeAdvance::resolveFixed(int j, int pad, double t) const
{
  // Push t past every fixed arrival whose separation window it falls into (both directions).
  bool changed = true;
  for (int iteration = 0; changed && iteration <= static_cast<int>(fixed_.size()) + 1; ++iteration)
  {
    changed = false;
    for (const Placement& f : fixed_)
    {
      if (f.arrival == j)
        continue;
      double after = problem_.sepAny(f.arrival, j), before = problem_.sepAny(j, f.arrival);
      if (f.pad == pad)
      {
        after = std::max(after, problem_.sepSamePad(f.arrival, j));
        before = std::max(before, problem_.sepSamePad(j, f.arrival));
      }
      if (t > f.rta_s - before + 1e-9 && t < f.rta_s + after - 1e-9)
      {
        t = f.rta_s + after;
        changed = true;
      }
    }
  }
  return t;
}

Placement TimeAdvance::place(int j, const Placement* history, int history_size) const
{
  const Arrival& a = problem_.arrivals[j];
  double lb = a.earliest_s;
  if (objective_ == Objective::WeightedDeviation)  // landing before the target only costs
    lb = std::max(lb, std::min(a.target(), a.latest_s));
  if (history_size > 0)
    lb = std::max(lb, history[history_size - 1].rta_s);
  const int pads = problem_.num_pads;
  double any = lb;
  double pad_time[64];
  std::fill(pad_time, pad_time + pads, lb);
  const double smax = problem_.max_separation_s;
  for (int h = history_size - 1; h >= 0; --h)
  {
    const Placement& p = history[h];
    if (p.rta_s + smax <= lb)
      break;  // history is in landing order: nothing earlier can bind
    any = std::max(any, p.rta_s + problem_.sepAny(p.arrival, j));
    pad_time[p.pad] = std::max(pad_time[p.pad], p.rta_s + problem_.sepSamePad(p.arrival, j));
  }
  Placement best;
  for (int pad = 0; pad < pads; ++pad)
  {
    double t = std::max(any, pad_time[pad]);
    if (!fixed_.empty())
      t = resolveFixed(j, pad, t);
    if (best.arrival < 0 || t < best.rta_s)
      best = { j, t, pad };
  }
  return best;
}

void TimeAdvance::accumulate(Cost& cost, const Placement& p) const
{
  const Arrival& a = problem_.arrivals[p.arrival];
  cost.lateness_s += std::max(0.0, p.rta_s - a.latest_s);
  cost.sum_rta_s += p.rta_s;
  switch (objective_)
  {
    case Objective::Makespan:
      cost.objective = std::max(cost.objective, p.rta_s);
      break;
    case Objective::TotalDelay:
      cost.objective += std::max(0.0, p.rta_s - a.eta_s);
      break;
    case Objective::WeightedDeviation:
      cost.objective += a.penalty_early_per_s * std::max(0.0, a.target() - p.rta_s) +
                        a.penalty_late_per_s * std::max(0.0, p.rta_s - a.target());
      break;
  }
}

std::vector<Placement> TimeAdvance::run(const std::vector<int>& sequence, Cost* total) const
{
  std::vector<Placement> out(sequence.size());
  Cost cost = fixed_cost_;
  for (size_t k = 0; k < sequence.size(); ++k)
  {
    out[k] = place(sequence[k], out.data(), static_cast<int>(k));
    accumulate(cost, out[k]);
  }
  if (total)
    *total = cost;
  return out;
}

Schedule TimeAdvance::toSchedule(const std::vector<Placement>& placements, const std::string& method) const
{
  const int n = problem_.size();
  std::vector<double> rta(n, 0.0);
  std::vector<int> pad(n, 0);
  for (const Placement& f : fixed_)
  {
    rta[f.arrival] = f.rta_s;
    pad[f.arrival] = f.pad;
  }
  for (const Placement& p : placements)
  {
    rta[p.arrival] = p.rta_s;
    pad[p.arrival] = p.pad;
  }
  return makeSchedule(problem_, objective_, rta, pad, method);
}

}  // namespace uam_scheduler
