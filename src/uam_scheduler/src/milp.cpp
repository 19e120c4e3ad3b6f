// LP timing of a sequence (ILS-MILP) and the exact MILP of Beasley et al. (2000), solved with CBC.
#include <coin/CbcEventHandler.hpp>
#include <coin/CbcModel.hpp>
#include <coin/CbcSolver.hpp>
#include <coin/CglGomory.hpp>
#include <coin/CglMixedIntegerRounding2.hpp>
#include <coin/CglProbing.hpp>
#include <coin/CoinPackedMatrix.hpp>
#include <coin/CoinPackedVector.hpp>
#include <coin/OsiClpSolverInterface.hpp>

#include <algorithm>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <cmath>
#include <limits>
#include <numeric>

#include "detail.h"

namespace uam_scheduler
{
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Weight of one second of lateness against the objective (lateness is minimised first).
constexpr double kLatenessWeight = 1000.0;
/// Pigeonhole same-pad rows are added for at most this many arrivals.
constexpr int kMaxPigeonholeArrivals = 100;

/// Small helper collecting a (MI)LP column by column and row by row.
struct LinearProgram
{
  std::vector<double> col_lb, col_ub, obj;
  std::vector<bool> integer;
  std::vector<int> row_index, col_index;
  std::vector<double> element;
  std::vector<double> row_lb, row_ub;

  int addColumn(double lb, double ub, double cost, bool is_integer = false)
  {
    col_lb.push_back(lb);
    col_ub.push_back(ub);
    obj.push_back(cost);
    integer.push_back(is_integer);
    return static_cast<int>(obj.size()) - 1;
  }
  void addRow(const std::vector<std::pair<int, double>>& terms, double lb, double ub)
  {
    const int r = static_cast<int>(row_lb.size());
    for (const auto& t : terms)
    {
      row_index.push_back(r);
      col_index.push_back(t.first);
      element.push_back(t.second);
    }
    row_lb.push_back(lb);
    row_ub.push_back(ub);
  }
  void load(OsiClpSolverInterface& solver) const
  {
    CoinPackedMatrix m(false, row_index.data(), col_index.data(), element.data(),
                       static_cast<CoinBigIndex>(element.size()));
    m.setDimensions(static_cast<int>(row_lb.size()), static_cast<int>(obj.size()));
    solver.loadProblem(m, col_lb.data(), col_ub.data(), obj.data(), row_lb.data(), row_ub.data());
    for (size_t c = 0; c < integer.size(); ++c)
      if (integer[c])
        solver.setInteger(static_cast<int>(c));
    solver.messageHandler()->setLogLevel(0);
  }
};

/// Effective separation leader a -> trailer b, given whether they share a pad.
double separation(const Problem& p, int a, int b, bool same_pad)
{
  return same_pad ? std::max(p.sepAny(a, b), p.sepSamePad(a, b)) : p.sepAny(a, b);
}

/// Push times up (never fixed ones) so every pair in landing order meets its separation exactly.
void repairTimes(const Problem& p, std::vector<Placement>& order)
{
  std::stable_sort(order.begin(), order.end(), [](const Placement& a, const Placement& b) { return a.rta_s < b.rta_s; });
  for (size_t k = 0; k < order.size(); ++k)
  {
    Placement& b = order[k];
    if (p.arrivals[b.arrival].fixed)
      continue;
    double t = std::max(b.rta_s, p.arrivals[b.arrival].earliest_s);
    for (size_t h = 0; h < k; ++h)
      t = std::max(t, order[h].rta_s + separation(p, order[h].arrival, b.arrival, order[h].pad == b.pad));
    b.rta_s = t;
  }
}

/// Adds objective columns/rows for the arrivals in `vars` (x column per arrival); returns makespan column or -1.
int addObjective(LinearProgram& lp, const Problem& p, Objective objective, const std::vector<int>& arrivals,
                 const std::vector<int>& x_col, double makespan_floor)
{
  int makespan = -1;
  if (objective == Objective::Makespan)
  {
    makespan = lp.addColumn(makespan_floor, kInf, 1.0);
    for (int i : arrivals)
      lp.addRow({ { makespan, 1.0 }, { x_col[i], -1.0 } }, 0.0, kInf);
  }
  for (int i : arrivals)
  {
    const Arrival& a = p.arrivals[i];
    if (objective == Objective::TotalDelay)
    {
      const int d = lp.addColumn(0.0, kInf, 1.0);  // d >= x - eta
      lp.addRow({ { d, 1.0 }, { x_col[i], -1.0 } }, -a.eta_s, kInf);
    }
    else if (objective == Objective::WeightedDeviation)
    {
      const int early = lp.addColumn(0.0, kInf, a.penalty_early_per_s);  // early >= T - x
      const int late = lp.addColumn(0.0, kInf, a.penalty_late_per_s);    // late >= x - T
      lp.addRow({ { early, 1.0 }, { x_col[i], 1.0 } }, a.target(), kInf);
      lp.addRow({ { late, 1.0 }, { x_col[i], -1.0 } }, -a.target(), kInf);
    }
  }
  return makespan;
}
}  // namespace

namespace detail
{
/**
 * Optimal timing (LP) of positions [from, to) of `seq`, pads kept; positions < from are constants,
 * positions >= to follow by time advance. Returns false if the LP failed.
 */
bool lpTimeSequence(const TimeAdvance& ta, const std::vector<int>& seq, std::vector<Placement>& placed, int from,
                    int to, Cost* total)
{
  const Problem& p = ta.problem();
  const int n = p.size();
  LinearProgram lp;
  std::vector<int> x_col(n, -1), vars;
  for (int q = from; q < to; ++q)
  {
    const int i = placed[q].arrival;
    const Arrival& a = p.arrivals[i];
    x_col[i] = lp.addColumn(a.earliest_s, kInf, 1e-4);  // tiny weight: earliest among equals
    vars.push_back(i);
    const int late = lp.addColumn(0.0, kInf, kLatenessWeight);  // late >= x - L
    lp.addRow({ { late, 1.0 }, { x_col[i], -1.0 } }, -a.latest_s, kInf);
  }
  const double smax = p.max_separation_s;
  for (int q = from; q < to; ++q)
  {
    const Placement& b = placed[q];
    // Every earlier aircraft within reach (every pair, not only neighbours); the prefix is constant.
    double& lb = lp.col_lb[x_col[b.arrival]];
    for (int h = q - 1; h >= 0; --h)
    {
      const Placement& a = placed[h];
      const double s = separation(p, a.arrival, b.arrival, a.pad == b.pad);
      if (h >= from)
      {
        if (s > 0.0 || h == q - 1)  // landing order = sequence order
          lp.addRow({ { x_col[b.arrival], 1.0 }, { x_col[a.arrival], -1.0 } }, std::max(s, 0.0), kInf);
        continue;
      }
      if (h < from - 1 && a.rta_s + smax <= placed[from - 1].rta_s)
        break;
      lb = std::max({ lb, a.rta_s + s, h == from - 1 ? a.rta_s : lb });
    }
    // Fixed arrivals keep their side (as time advance placed them).
    for (const Placement& f : ta.fixedPlacements())
    {
      if (f.rta_s <= b.rta_s)
        lp.col_lb[x_col[b.arrival]] =
            std::max(lp.col_lb[x_col[b.arrival]], f.rta_s + separation(p, f.arrival, b.arrival, f.pad == b.pad));
      else
        lp.col_ub[x_col[b.arrival]] =
            std::min(lp.col_ub[x_col[b.arrival]], f.rta_s - separation(p, b.arrival, f.arrival, f.pad == b.pad));
    }
  }
  addObjective(lp, p, ta.objective(), vars, x_col, -kInf);
  OsiClpSolverInterface solver;
  lp.load(solver);
  solver.setHintParam(OsiDoReducePrint, true, OsiHintTry);
  solver.initialSolve();
  if (!solver.isProvenOptimal())
    return false;
  const double* sol = solver.getColSolution();
  for (int q = from; q < to; ++q)
    placed[q].rta_s = std::max(sol[x_col[placed[q].arrival]], p.arrivals[placed[q].arrival].earliest_s);
  // Exact separations after the LP's tolerances, then time advance for the rest.
  for (int q = from; q < static_cast<int>(seq.size()); ++q)
  {
    if (q >= to)
    {
      placed[q] = ta.place(seq[q], placed.data(), q);
      continue;
    }
    double t = placed[q].rta_s;
    for (int h = q - 1; h >= 0; --h)
    {
      if (h < q - 1 && placed[h].rta_s + smax <= t)
        break;
      t = std::max({ t, placed[h].rta_s,
                     placed[h].rta_s + separation(p, placed[h].arrival, placed[q].arrival, placed[h].pad == placed[q].pad) });
    }
    placed[q].rta_s = t;
  }
  if (total)
  {
    Cost c = ta.fixedCost();
    for (const Placement& pl : placed)
      ta.accumulate(c, pl);
    *total = c;
  }
  return true;
}
}  // namespace detail

Schedule solveIlsMilp(const Problem& problem, Objective objective, int window_k)
{
  const auto t0 = std::chrono::steady_clock::now();
  TimeAdvance ta(problem, objective);
  std::vector<int> seq = ta.fcfsOrder();
  const int m = static_cast<int>(seq.size());
  const int k = std::min(std::max(window_k, 1), std::min(m, 7));
  // LP covers the window and this many aircraft after it (all of them for short sequences).
  const int horizon = m <= 60 ? m : 20;
  std::vector<Placement> base = ta.run(seq, nullptr);
  Cost best_cost;
  detail::lpTimeSequence(ta, seq, base, 0, std::min(m, k + horizon), &best_cost);
  if (k >= 2)
  {
    std::vector<int> perm(k);
    for (int i = 0; i + k <= m; ++i)
    {
      std::iota(perm.begin(), perm.end(), 0);
      const std::vector<int> window(seq.begin() + i, seq.begin() + i + k);
      std::vector<int> best_seq = seq;
      std::vector<Placement> best_placed = base;
      // Current order first, re-timed with the LP over the same horizon as the candidates.
      {
        std::vector<Placement> cand = base;
        for (int q = i; q < m; ++q)
          cand[q] = ta.place(seq[q], cand.data(), q);
        Cost c;
        if (detail::lpTimeSequence(ta, seq, cand, i, std::min(m, i + k + horizon), &c))
        {
          if (lexLess(c, best_cost))
            best_placed = cand;
          best_cost = c;
        }
      }
      while (std::next_permutation(perm.begin(), perm.end()))
      {
        std::vector<int> cand_seq = seq;
        for (int w = 0; w < k; ++w)
          cand_seq[i + w] = window[perm[w]];
        std::vector<Placement> cand = base;
        for (int q = i; q < m; ++q)
          cand[q] = ta.place(cand_seq[q], cand.data(), q);  // pads from time advance
        Cost c;
        if (!detail::lpTimeSequence(ta, cand_seq, cand, i, std::min(m, i + k + horizon), &c))
          continue;
        if (lexLess(c, best_cost))
        {
          best_cost = c;
          best_seq = cand_seq;
          best_placed = cand;
        }
      }
      seq = best_seq;
      base = best_placed;
    }
  }
  // Final timing of the whole sequence by one LP (bounded to keep it small for long sequences).
  std::vector<Placement> final_placed = base;
  Cost final_cost;
  if (m <= 400 && detail::lpTimeSequence(ta, seq, final_placed, 0, m, &final_cost) && !lexLess(best_cost, final_cost))
    base = final_placed;
  Schedule s = ta.toSchedule(base, "ils-milp");
  s.solve_time_s = detail::secondsSince(t0);
  return s;
}

namespace detail
{
/**
 * Exact MILP (Beasley et al. 2000): x_i in [E_i, U_i]; for every pair whose order is not
 * certain a binary delta_ij (i before j) with big-M disjunction; pairs with certain order
 * (U_i < E_j) need no binary and pairs that can never conflict (U_i + S_ij <= E_j) no row;
 * for N > 1 pads y_ip (pad choice) and z_ij (same pad). Warm-started from `incumbent`.
 */
namespace
{
/// Stops CBC as soon as it finds a solution at least `fraction` cheaper than the warm start.
class StopOnImprovement : public CbcEventHandler
{
public:
  StopOnImprovement(double warm_objective, double fraction)
    : threshold_(warm_objective - fraction * std::fabs(warm_objective) - 1e-6)
  {
  }
  CbcAction event(CbcEvent which) override
  {
    if ((which == solution || which == heuristicSolution) && model_ &&
        model_->getMinimizationObjValue() < threshold_)
      return stop;
    return noAction;
  }
  CbcEventHandler* clone() const override { return new StopOnImprovement(*this); }

private:
  double threshold_;
};

/// One CBC run of the exact MILP (windows tightened by the incumbent's cost); see exactMilp().
/// With `stop_on_improvement` the run ends early once it finds a clearly cheaper schedule.
Schedule exactMilpRun(const TimeAdvance& ta, const std::vector<Placement>& incumbent, const SolverOptions& options,
                      double makespan_lower_bound, bool stop_on_improvement)
{
  const Problem& p = ta.problem();
  const Objective objective = ta.objective();
  const int n = p.size();
  const int pads = p.num_pads;
  std::vector<double> x0(n), pad0(n);
  double heuristic_makespan = 0.0, heuristic_lateness = 0.0;
  std::vector<Placement> all = incumbent;
  std::vector<bool> held(n, false);  // fixed and priority arrivals keep the slot time advance gave them
  std::vector<double> held_rta(n, 0.0);
  std::vector<int> held_pad(n, 0);
  for (const Placement& f : ta.fixedPlacements())
  {
    all.push_back(f);
    held[f.arrival] = true;
    held_rta[f.arrival] = f.rta_s;
    held_pad[f.arrival] = f.pad;
  }
  // Interchangeable arrivals (same separation class and penalties) whose windows and targets are
  // ordered land in that order in some optimum (exchange argument; the cost is convex in x - T):
  // fix that order, and bring the warm start into it by swapping their slots.
  const auto dominates = [&](int a, int b) {
    const Arrival &A = p.arrivals[a], &B = p.arrivals[b];
    if (held[a] || held[b] || p.separation_class.empty() || p.separation_class[a] != p.separation_class[b] ||
        A.penalty_early_per_s != B.penalty_early_per_s || A.penalty_late_per_s != B.penalty_late_per_s)
      return false;
    const bool le = A.earliest_s <= B.earliest_s && A.target() <= B.target() && A.latest_s <= B.latest_s &&
                    A.eta_s <= B.eta_s;
    const bool eq = A.earliest_s == B.earliest_s && A.target() == B.target() && A.latest_s == B.latest_s &&
                    A.eta_s == B.eta_s;
    return le && (!eq || a < b);
  };
  {
    std::vector<int> slot_of(n, -1);
    for (size_t k = 0; k < all.size(); ++k)
      slot_of[all[k].arrival] = static_cast<int>(k);
    for (bool swapped = true; swapped;)
    {
      swapped = false;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
          if (a != b && dominates(a, b) && all[slot_of[a]].rta_s > all[slot_of[b]].rta_s)
          {
            std::swap(all[slot_of[a]].rta_s, all[slot_of[b]].rta_s);
            std::swap(all[slot_of[a]].pad, all[slot_of[b]].pad);
            swapped = true;
          }
    }
  }
  for (const Placement& pl : all)
  {
    x0[pl.arrival] = pl.rta_s;
    pad0[pl.arrival] = pl.pad;
    heuristic_makespan = std::max(heuristic_makespan, pl.rta_s);
    heuristic_lateness += std::max(0.0, pl.rta_s - p.arrivals[pl.arrival].latest_s);
  }
  const bool soft = heuristic_lateness > 1e-6;
  // Incumbent cost C: every term of the objective is >= 0, so a schedule costing at most C keeps each
  // arrival within C of its own term (x_i in [T_i - C/g_i, T_i + C/h_i] for weighted deviation,
  // x_i <= ETA_i + C for total delay, x_i <= C for makespan). These windows shorten the big-M
  // constants and make many more pairs order-certain.
  double incumbent_cost = kInf;
  if (!soft)
  {
    incumbent_cost = 0.0;
    for (int i = 0; i < n; ++i)
    {
      const Arrival& a = p.arrivals[i];
      if (objective == Objective::WeightedDeviation)
        incumbent_cost += a.penalty_early_per_s * std::max(0.0, a.target() - x0[i]) +
                          a.penalty_late_per_s * std::max(0.0, x0[i] - a.target());
      else if (objective == Objective::TotalDelay)
        incumbent_cost += std::max(0.0, x0[i] - a.eta_s);
    }
    if (objective == Objective::Makespan)
      incumbent_cost = heuristic_makespan;
    incumbent_cost += 1e-6 * (1.0 + std::fabs(incumbent_cost));  // keep the warm start feasible
  }
  LinearProgram lp;
  std::vector<int> x_col(n), late_col(n, -1), all_idx(n);
  std::vector<double> upper(n);
  std::iota(all_idx.begin(), all_idx.end(), 0);
  for (int i = 0; i < n; ++i)
  {
    const Arrival& a = p.arrivals[i];
    // With lateness allowed the search is limited to schedules ending by the heuristic makespan + max sep.
    upper[i] = held[i] ? held_rta[i]
                       : (soft ? std::max(a.latest_s, heuristic_makespan + p.max_separation_s) : a.latest_s);
    double lower = held[i] ? held_rta[i] : a.earliest_s;
    if (!held[i] && std::isfinite(incumbent_cost))
    {
      if (objective == Objective::WeightedDeviation)
      {
        if (a.penalty_early_per_s > 0.0)
          lower = std::max(lower, a.target() - incumbent_cost / a.penalty_early_per_s);
        if (a.penalty_late_per_s > 0.0)
          upper[i] = std::min(upper[i], a.target() + incumbent_cost / a.penalty_late_per_s);
      }
      else if (objective == Objective::TotalDelay)
        upper[i] = std::min(upper[i], a.eta_s + incumbent_cost);
      else
        upper[i] = std::min(upper[i], incumbent_cost);
      lower = std::min(lower, x0[i]);  // never cut the warm start off (rounding)
      upper[i] = std::max(upper[i], x0[i]);
    }
    x_col[i] = lp.addColumn(lower, upper[i], 0.0);
    if (soft && !held[i])
    {
      late_col[i] = lp.addColumn(0.0, kInf, kLatenessWeight);
      lp.addRow({ { late_col[i], 1.0 }, { x_col[i], -1.0 } }, -a.latest_s, kInf);
    }
  }
  std::vector<int> y_col;  // y[i * pads + q]
  if (pads > 1)
  {
    y_col.resize(static_cast<size_t>(n) * pads);
    for (int i = 0; i < n; ++i)
    {
      std::vector<std::pair<int, double>> one;
      for (int q = 0; q < pads; ++q)
      {
        double lb = 0.0, ub = 1.0;
        if (held[i])
          lb = ub = (q == held_pad[i]) ? 1.0 : 0.0;
        y_col[i * pads + q] = lp.addColumn(lb, ub, 0.0, true);
        one.push_back({ y_col[i * pads + q], 1.0 });
      }
      lp.addRow(one, 1.0, 1.0);
    }
    if (ta.fixedPlacements().empty() && n > 0)
    {
      // Pads are interchangeable: label them in order of first use along the FCFS list, so the
      // k-th arrival of that list uses one of the pads 0..k (symmetry breaking); relabel the warm start.
      const std::vector<int>& order = ta.fcfsOrder();
      std::vector<int> relabel(pads, -1);
      int next = 0;
      for (size_t k = 0; k < order.size(); ++k)
      {
        const int i = order[k];
        for (int q = static_cast<int>(k) + 1; q < pads; ++q)
          lp.col_ub[y_col[i * pads + q]] = 0.0;
        // Pad q opens only after pad q-1 has been used by an earlier arrival of the list.
        for (int q = 1; q <= std::min(static_cast<int>(k), pads - 1); ++q)
        {
          std::vector<std::pair<int, double>> terms{ { y_col[i * pads + q], 1.0 } };
          for (size_t h = 0; h < k; ++h)
            terms.push_back({ y_col[order[h] * pads + q - 1], -1.0 });
          lp.addRow(terms, -kInf, 0.0);
        }
        const int old_pad = static_cast<int>(pad0[i]);
        if (relabel[old_pad] < 0)
          relabel[old_pad] = next++;
      }
      for (int q = 0; q < pads; ++q)
        if (relabel[q] < 0)
          relabel[q] = next++;
      for (double& q : pad0)
        q = relabel[static_cast<int>(q)];
    }
  }
  struct PairVars
  {
    int i, j, delta, z;
  };
  std::vector<PairVars> pair_vars;
  for (int i = 0; i < n; ++i)
  {
    for (int j = i + 1; j < n; ++j)
    {
      if (held[i] && held[j])
        continue;
      const double sij_same = separation(p, i, j, true), sji_same = separation(p, j, i, true);
      const double sij_any = p.sepAny(i, j), sji_any = p.sepAny(j, i);
      const double lb_i = lp.col_lb[x_col[i]], lb_j = lp.col_lb[x_col[j]];
      const bool i_first = upper[i] < lb_j || dominates(i, j), j_first = !i_first && (upper[j] < lb_i || dominates(j, i));
      const bool need_ij = upper[i] + sij_same > lb_j;  // constraint i -> j can bind
      const bool need_ji = upper[j] + sji_same > lb_i;
      if ((i_first && !need_ij) || (j_first && !need_ji))
        continue;
      int z = -1;
      const bool pad_matters = pads > 1 && (sij_same > sij_any || sji_same > sji_any);
      if (pad_matters)
      {
        z = lp.addColumn(0.0, 1.0, 0.0, true);
        for (int q = 0; q < pads; ++q)  // z >= y_iq + y_jq - 1
          lp.addRow({ { z, 1.0 }, { y_col[i * pads + q], -1.0 }, { y_col[j * pads + q], -1.0 } }, -1.0, kInf);
      }
      const double dij = pads > 1 ? sij_any : sij_same, dji = pads > 1 ? sji_any : sji_same;
      const double eij = pad_matters ? sij_same - sij_any : 0.0, eji = pad_matters ? sji_same - sji_any : 0.0;
      if (i_first || j_first)
      {
        const int a = i_first ? i : j, b = i_first ? j : i;
        const double d = i_first ? dij : dji, e = i_first ? eij : eji;
        std::vector<std::pair<int, double>> terms{ { x_col[b], 1.0 }, { x_col[a], -1.0 } };
        if (z >= 0 && e > 0)
          terms.push_back({ z, -e });
        lp.addRow(terms, d, kInf);  // x_b - x_a - e z >= d
        pair_vars.push_back({ i, j, -1, z });
        continue;
      }
      const int delta = lp.addColumn(0.0, 1.0, 0.0, true);  // 1: i before j
      const double m_ij = upper[i] + sij_same - lb_j, m_ji = upper[j] + sji_same - lb_i;
      // x_j - x_i - e_ij z - M_ij delta >= d_ij - M_ij
      std::vector<std::pair<int, double>> t1{ { x_col[j], 1.0 }, { x_col[i], -1.0 }, { delta, -m_ij } };
      if (z >= 0 && eij > 0)
        t1.push_back({ z, -eij });
      lp.addRow(t1, dij - m_ij, kInf);
      // x_i - x_j - e_ji z + M_ji delta >= d_ji
      std::vector<std::pair<int, double>> t2{ { x_col[i], 1.0 }, { x_col[j], -1.0 }, { delta, m_ji } };
      if (z >= 0 && eji > 0)
        t2.push_back({ z, -eji });
      lp.addRow(t2, dji, kInf);
      pair_vars.push_back({ i, j, delta, z });
    }
  }
  // Pigeonhole: among pads + 1 arrivals that pairwise need a same-pad variable, two share a pad
  // (z >= the same-pad indicator in every integer solution, so the sum of their z is >= 1).
  // Only up to 100 arrivals: on 150+ the rows slowed CBC's root past its time limit.
  if (pads > 1 && pads <= 3 && n <= kMaxPigeonholeArrivals)
  {
    std::vector<int> zc(static_cast<size_t>(n) * n, -1);
    for (const PairVars& pv : pair_vars)
      if (pv.z >= 0)
        zc[pv.i * n + pv.j] = zc[pv.j * n + pv.i] = pv.z;
    constexpr size_t kMaxPigeonholeRows = 4000;
    size_t rows = 0;
    std::vector<int> pick;
    std::function<void(int)> extend = [&](int from) {
      if (rows >= kMaxPigeonholeRows)
        return;
      if (static_cast<int>(pick.size()) == pads + 1)
      {
        std::vector<std::pair<int, double>> terms;
        for (size_t a = 0; a < pick.size(); ++a)
          for (size_t b = a + 1; b < pick.size(); ++b)
            terms.push_back({ zc[pick[a] * n + pick[b]], 1.0 });
        lp.addRow(terms, 1.0, kInf);
        ++rows;
        return;
      }
      for (int c = from; c < n; ++c)
      {
        bool all = true;
        for (int q : pick)
          all = all && zc[q * n + c] >= 0;
        if (!all)
          continue;
        pick.push_back(c);
        extend(c + 1);
        pick.pop_back();
      }
    };
    extend(0);
  }
  const int first_objective_col = static_cast<int>(lp.obj.size());
  const int makespan_col = addObjective(lp, p, objective, all_idx, x_col, makespan_lower_bound);

  // Warm start: the heuristic schedule in the MILP's variables.
  std::vector<double> start(lp.obj.size(), 0.0);
  for (int i = 0; i < n; ++i)
  {
    start[x_col[i]] = x0[i];
    if (late_col[i] >= 0)
      start[late_col[i]] = std::max(0.0, x0[i] - p.arrivals[i].latest_s);
    if (pads > 1)
      start[y_col[i * pads + static_cast<int>(pad0[i])]] = 1.0;
  }
  for (const PairVars& pv : pair_vars)
  {
    if (pv.delta >= 0)
      start[pv.delta] = (x0[pv.i] < x0[pv.j] || (x0[pv.i] == x0[pv.j] && pv.i < pv.j)) ? 1.0 : 0.0;
    if (pv.z >= 0)
      start[pv.z] = pad0[pv.i] == pad0[pv.j] ? 1.0 : 0.0;
  }
  // Objective helper columns follow x/late/y/z/delta: fill them by their rows' minimum.
  if (makespan_col >= 0)
    start[makespan_col] = std::max(heuristic_makespan, makespan_lower_bound);
  {
    int c = first_objective_col;
    for (int i = 0; i < n && objective != Objective::Makespan; ++i)
    {
      const Arrival& a = p.arrivals[i];
      if (objective == Objective::TotalDelay)
        start[c++] = std::max(0.0, x0[i] - a.eta_s);
      else
      {
        start[c++] = std::max(0.0, a.target() - x0[i]);
        start[c++] = std::max(0.0, x0[i] - a.target());
      }
    }
  }
  double start_obj = 0.0;
  for (size_t c = 0; c < start.size(); ++c)
    start_obj += start[c] * lp.obj[c];

  OsiClpSolverInterface solver;
  lp.load(solver);
  CbcModel model(solver);
  // CBC's standalone driver (presolve, cut and heuristic defaults), warm-started with the heuristic.
  CbcMain0(model);
  model.setLogLevel(options.verbose ? 1 : 0);
  model.setBestSolution(start.data(), static_cast<int>(start.size()), start_obj, true);
  StopOnImprovement stopper(start_obj, 0.01);
  if (stop_on_improvement)
    model.passInEventHandler(&stopper);
  const std::string seconds = std::to_string(std::max(0.1, options.exact_time_limit_s));
  const char* env_flags = std::getenv("UAM_CBC_FLAGS");
  std::vector<std::string> extra;
  if (env_flags)
  {
    std::stringstream ss(env_flags);
    std::string f;
    while (ss >> f)
      extra.push_back(f);
  }
  std::vector<const char*> args{ "uam_scheduler", "-log", options.verbose ? "1" : "0", "-timeMode", "elapsed", "-sec", seconds.c_str(),
                                 "-ratio", "1e-9", "-allow", "1e-6" };
  // CglPreProcess::postProcess crashes (CBC 2.10, Debian 12) when a run ends on its time limit or is
  // stopped early: restarted runs on airland10 with 2 pads, the 80-arrival pad-study instance on 3 pads
  // with a 2-10 s limit. Every run goes without preprocessing.
  args.push_back("-preprocess");
  args.push_back("off");
  for (const std::string& f : extra)
    args.push_back(f.c_str());
  args.push_back("-solve");
  args.push_back("-quit");
  CbcMain1(static_cast<int>(args.size()), args.data(), model);

  std::vector<Placement> result = all;
  const double* best = model.bestSolution();
  if (best)
  {
    for (Placement& pl : result)
    {
      pl.rta_s = best[x_col[pl.arrival]];
      if (pads > 1)
        for (int q = 0; q < pads; ++q)
          if (best[y_col[pl.arrival * pads + q]] > 0.5)
            pl.pad = q;
    }
    repairTimes(p, result);
  }
  std::vector<double> rta(n);
  std::vector<int> pad(n);
  for (const Placement& pl : result)
  {
    rta[pl.arrival] = pl.rta_s;
    pad[pl.arrival] = pl.pad;
  }
  Schedule milp = makeSchedule(p, objective, rta, pad, "exact");
  std::vector<double> rta0(x0.begin(), x0.end());
  std::vector<int> padh(n);
  for (const Placement& pl : all)
    padh[pl.arrival] = pl.pad;
  Schedule heur = makeSchedule(p, objective, rta0, padh, "exact");
  // Keep the MILP answer unless repair made it worse than the warm start.
  const auto key = [](const Schedule& s) { return Cost{ s.total_lateness_s, s.cost, 0.0 }; };
  Schedule out = lexLess(key(heur), key(milp)) ? heur : milp;
  // A proven-optimal CBC run certifies its own objective value as the bound.
  double bound = model.getBestPossibleObjValue();
  if (model.isProvenOptimal() && model.bestSolution())
    bound = std::max(bound, model.getObjValue());  // within CBC's allowable gap (1e-6 absolute)
  if (out.total_lateness_s <= 1e-6)
  {
    out.lower_bound = objective == Objective::Makespan ? std::max(bound, makespan_lower_bound) : bound;
    out.lower_bound = std::min(out.lower_bound, out.cost);
    out.gap = (out.cost - out.lower_bound) / std::max(std::fabs(out.cost), 1e-9);
  }
  else  // bound on the lateness-weighted cost only
  {
    const double total = kLatenessWeight * out.total_lateness_s + out.cost;
    out.lower_bound = std::min(bound, total);
    out.gap = (total - out.lower_bound) / std::max(std::fabs(total), 1e-9);
  }
  out.proven_optimal = model.isProvenOptimal() || out.gap <= 1e-6;
  if (out.gap < 1e-9)
    out.gap = 0.0;
  return out;
}
}  // namespace

Schedule exactMilp(const TimeAdvance& ta, const std::vector<Placement>& incumbent, const SolverOptions& options,
                   double makespan_lower_bound)
{
  // Incumbent-tightened restarts: each run shrinks every window by the incumbent's cost and stops
  // once CBC finds a schedule >= 1 % cheaper, so the next model is tighter (at most kMaxRestarts).
  // Every run's bound is valid for the original problem (no schedule at most as costly as the
  // incumbent is cut off).
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int kMaxRestarts = 8;
  const double budget = std::max(0.1, options.exact_time_limit_s);
  const Problem& p = ta.problem();
  std::vector<bool> is_fixed(p.size(), false);
  for (const Placement& f : ta.fixedPlacements())
    is_fixed[f.arrival] = true;
  const auto key = [](const Schedule& s) { return Cost{ s.total_lateness_s, s.cost, 0.0 }; };
  std::vector<Placement> warm = incumbent;
  Cost warm_key = ta.fixedCost();
  for (const Placement& pl : warm)
    ta.accumulate(warm_key, pl);
  warm_key.sum_rta_s = 0.0;
  Schedule best;
  double best_bound = -kInf;
  for (int run = 0;; ++run)
  {
    const double remaining = budget - secondsSince(t0);
    SolverOptions o = options;
    o.exact_time_limit_s = std::max(0.1, remaining);
    const bool last = run >= kMaxRestarts;
    Schedule s = exactMilpRun(ta, warm, o, makespan_lower_bound, !last);
    const bool improved = lexLess(key(s), warm_key);
    if (std::getenv("UAM_EXACT_DEBUG"))
      std::fprintf(stderr, "exact run %d: warm %.3f -> %.3f bound %.3f proven %d at %.2f s\n", run, warm_key.objective,
                   s.cost, s.lower_bound, s.proven_optimal ? 1 : 0, secondsSince(t0));
    // Bounds of the lateness-free and lateness-weighted costs are not comparable: keep one kind.
    if (run == 0 || (s.total_lateness_s <= 1e-6) == (best.total_lateness_s <= 1e-6))
      best_bound = std::max(best_bound, std::isnan(s.lower_bound) ? -kInf : s.lower_bound);
    if (run == 0 || improved || (s.proven_optimal && !lexLess(key(best), key(s))))
      best = s;
    // A run that neither proved nor improved used all the time it was given.
    if (best.proven_optimal || last || !improved || budget - secondsSince(t0) < 1.0)
      break;
    {
      warm_key = key(s);
      warm.clear();
      for (const Assignment& as : s.assignments)
        if (!is_fixed[as.arrival_index])
          warm.push_back({ as.arrival_index, as.rta_s, as.pad });
    }
  }
  if (!best.proven_optimal && std::isfinite(best_bound))
  {
    const double total = best.total_lateness_s <= 1e-6 ? best.cost : kLatenessWeight * best.total_lateness_s + best.cost;
    best.lower_bound = std::min(best_bound, total);
    best.gap = (total - best.lower_bound) / std::max(std::fabs(total), 1e-9);
    best.proven_optimal = best.gap <= 1e-6;
    if (best.gap < 1e-9)
      best.gap = 0.0;
  }
  return best;
}
}  // namespace detail
}  // namespace uam_scheduler
