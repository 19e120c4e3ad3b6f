// Exact state-space dynamic program (docs/scheduling.md "Exact"): states are (set of arrivals placed,
// boundary state = every placed arrival that can still constrain a later one). Two partial
// sequences with the same state have the same set of completions, so only the cheaper one is
// kept. With leader-based separations the boundary is the last arrival and this is the classic
// (set, last) DP; with arbitrary matrices (no triangle inequality) it stays exact because the
// boundary keeps every arrival still within the largest separation. Time advance gives the
// optimal timing of a sequence on one pad for regular objectives (makespan, total delay, lateness).
#include <algorithm>
#include <limits>
#include <string>
#include <unordered_map>

#include "detail.h"

namespace uam_scheduler
{
namespace detail
{
/// Returns false if the state limit was exceeded (then nothing is written).
bool exactDp(const TimeAdvance& ta, const Cost& incumbent, size_t max_states, std::vector<Placement>* best_out,
             Cost* best_cost, size_t* states_out)
{
  const std::vector<int>& free = ta.fcfsOrder();
  const int m = static_cast<int>(free.size());
  if (m > 30)
    return false;
  const double smax = ta.problem().max_separation_s;
  const Objective objective = ta.objective();

  struct State
  {
    Cost cost;            // cost of the placed free arrivals
    uint32_t mask = 0;
    int parent = -1;
    Placement last;
    std::vector<Placement> boundary;  // landing order
  };
  // Completion bounds (single pad: every pair on the same pad): each remaining r lands no earlier
  // than max(E_r, x_last + sep(last, r)); the remaining ones chain at least their smallest separations.
  const Problem& prob = ta.problem();
  const auto sep = [&](int a, int b) { return std::max(prob.sepAny(a, b), prob.sepSamePad(a, b)); };
  std::vector<double> out_min(m, 0.0);
  for (int a = 0; a < m; ++a)
  {
    double v = std::numeric_limits<double>::infinity();
    for (int b = 0; b < m; ++b)
      if (b != a)
        v = std::min(v, sep(free[a], free[b]));
    out_min[a] = m > 1 ? v : 0.0;
  }
  const bool have_fixed = !ta.fixedPlacements().empty();
  const auto completionBound = [&](uint32_t mask, const Placement& last, int last_local, Cost c) {
    double chain = 0.0, largest = 0.0, latest_release = 0.0;
    for (int r = 0; r < m; ++r)
    {
      if (mask & (1u << r))
        continue;
      const Arrival& a = prob.arrivals[free[r]];
      const double t = std::max(a.earliest_s, last.rta_s + sep(last.arrival, free[r]));
      c.lateness_s += std::max(0.0, t - a.latest_s);
      if (objective == Objective::TotalDelay)
        c.objective += std::max(0.0, t - a.eta_s);
      chain += out_min[r];
      largest = std::max(largest, out_min[r]);
      latest_release = std::max(latest_release, t);
    }
    if (objective == Objective::Makespan && !have_fixed)
    {
      const double own = last_local >= 0 ? out_min[last_local] : 0.0;
      if (mask != (1u << m) - 1u)
        c.objective = std::max({ c.objective, latest_release, last.rta_s + own + chain - largest });
    }
    return c;
  };
  std::vector<State> states(1);
  std::vector<int> layer{ 0 };
  std::string key;
  for (int depth = 0; depth < m; ++depth)
  {
    std::unordered_map<std::string, int> next;
    next.reserve(layer.size() * 4);
    std::vector<int> next_layer;
    for (int sid : layer)
    {
      for (int j = 0; j < m; ++j)
      {
        if (states[sid].mask & (1u << j))
          continue;
        const State& s = states[sid];
        const Placement pl = ta.place(free[j], s.boundary.data(), static_cast<int>(s.boundary.size()));
        Cost c = s.cost;
        ta.accumulate(c, pl);
        if (cannotImprove(combine(ta.fixedCost(), completionBound(states[sid].mask | (1u << j), pl, j, c), objective),
                          incumbent))
          continue;
        std::vector<Placement> boundary;
        boundary.reserve(s.boundary.size() + 1);
        for (const Placement& b : s.boundary)
          if (b.rta_s + smax > pl.rta_s)
            boundary.push_back(b);
        boundary.push_back(pl);
        const uint32_t mask = s.mask | (1u << j);
        key.assign(reinterpret_cast<const char*>(&mask), sizeof mask);
        appendBoundaryKey(key, prob, boundary.data(), static_cast<int>(boundary.size()), !have_fixed);
        auto it = next.find(key);
        if (it != next.end())
        {
          State& old = states[it->second];
          if (lexLess(c, old.cost))
          {
            old.cost = c;
            old.parent = sid;
            old.last = pl;
            old.boundary = std::move(boundary);
          }
          continue;
        }
        if (states.size() >= max_states)
          return false;
        State ns;
        ns.cost = c;
        ns.mask = mask;
        ns.parent = sid;
        ns.last = pl;
        ns.boundary = std::move(boundary);
        next.emplace(key, static_cast<int>(states.size()));
        next_layer.push_back(static_cast<int>(states.size()));
        states.push_back(std::move(ns));
      }
    }
    layer.swap(next_layer);
  }
  if (states_out)
    *states_out = states.size();
  int best = -1;
  for (int sid : layer)
    if (best < 0 || lexLess(states[sid].cost, states[best].cost))
      best = sid;
  best_out->clear();
  if (best < 0 && m > 0)
  {
    *best_cost = incumbent;  // every completion was cut by the incumbent: the incumbent is optimal
    return true;
  }
  for (int sid = best; sid > 0; sid = states[sid].parent)
    best_out->push_back(states[sid].last);
  std::reverse(best_out->begin(), best_out->end());
  *best_cost = m > 0 ? combine(ta.fixedCost(), states[best].cost, objective) : ta.fixedCost();
  return true;
}
}  // namespace detail
}  // namespace uam_scheduler
