// FCFS + time advance and ILS-TA (Malik & Jung 2016 insertion and local search).
//
// Speed: a window permutation only changes the window and the aircraft after it. The prefix
// is kept, the permutations are enumerated depth-first so shared prefixes are timed once,
// a partial order whose boundary state (set placed + every placed aircraft that can still
// constrain a later one) was already reached at no higher cost is cut (this collapses the k!
// orders to roughly the 2^k x k states of a DP when separations are leader-based), and the
// tail after the window is re-timed only until it rejoins the current schedule.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>

#include "uam_scheduler/algorithms.h"
#include "detail.h"
#include "uam_scheduler/time_advance.h"

namespace uam_scheduler
{
namespace detail
{
Cost combine(Cost a, const Cost& b, Objective objective)
{
  a.lateness_s += b.lateness_s;
  a.sum_rta_s += b.sum_rta_s;
  a.objective = objective == Objective::Makespan ? std::max(a.objective, b.objective) : a.objective + b.objective;
  return a;
}

bool cannotImprove(const Cost& partial, const Cost& best)
{
  const auto less = [](double a, double b) { return a < b - 1e-7 * std::max(1.0, std::max(std::fabs(a), std::fabs(b))); };
  if (less(best.lateness_s, partial.lateness_s))
    return true;
  return !less(partial.lateness_s, best.lateness_s) && less(best.objective, partial.objective);
}

void appendBoundaryKey(std::string& key, const Problem& problem, const Placement* placed, int count,
                       bool pads_symmetric)
{
  // Placed aircraft that can still constrain a later one: rta + smax > time of the last one.
  // Recorded by separation class (aircraft of one class impose the same separations) and, when
  // the pads are interchangeable, with pads relabelled in order of appearance.
  if (count <= 0)
    return;
  const double smax = problem.max_separation_s;
  const double last = placed[count - 1].rta_s;
  int relabel[64];
  std::fill(relabel, relabel + problem.num_pads, -1);
  int next_label = 0;
  for (int h = count - 1; h >= 0; --h)
  {
    if (h < count - 1 && placed[h].rta_s + smax <= last)
      break;
    const int32_t cls = problem.separation_class.empty() ? placed[h].arrival
                                                         : problem.separation_class[placed[h].arrival];
    const int64_t t = std::llround(placed[h].rta_s * 1e6);
    int32_t pad = placed[h].pad;
    if (pads_symmetric)
    {
      if (relabel[pad] < 0)
        relabel[pad] = next_label++;
      pad = relabel[pad];
    }
    key.append(reinterpret_cast<const char*>(&cls), sizeof cls);
    key.append(reinterpret_cast<const char*>(&t), sizeof t);
    key.append(reinterpret_cast<const char*>(&pad), sizeof pad);
  }
}
}  // namespace detail

namespace
{
using detail::cannotImprove;
using detail::secondsSince;
using detail::combine;

class WindowSearch
{
public:
  WindowSearch(const TimeAdvance& ta, std::vector<int>& sequence, std::vector<Placement>& baseline, int k)
    : ta_(ta), seq_(sequence), base_(baseline), k_(k), m_(static_cast<int>(sequence.size()))
  {
    cur_ = base_;
    suffix_.resize(m_ + 1);
    suffix_[m_] = Cost{};
    updateSuffix(m_ - 1, 0);
    prefix_ = ta.fixedCost();
    memo_.reserve(4096);
    pads_symmetric_ = ta.fixedPlacements().empty();
  }

  void optimizeWindow(int i)
  {
    if (i > 0)
    {
      Cost one;
      ta_.accumulate(one, base_[i - 1]);
      prefix_ = combine(prefix_, one, ta_.objective());
    }
    start_ = i;
    window_.assign(seq_.begin() + i, seq_.begin() + i + k_);
    best_ = combine(prefix_, suffix_[i], ta_.objective());
    best_perm_.resize(k_);
    for (int w = 0; w < k_; ++w)
      best_perm_[w] = w;
    perm_.assign(k_, 0);
    memo_.clear();
    // cur_ equals base_ except where the previous window tried orders (from i-1 on, up to dirty_end_).
    const int first = std::max(i - 1, 0);
    if (dirty_end_ >= first)
      std::copy(base_.begin() + first, base_.begin() + dirty_end_ + 1, cur_.begin() + first);
    dirty_end_ = -1;
    dfs(0, 0u, Cost{});

    bool identity = true;
    for (int w = 0; w < k_; ++w)
      identity = identity && best_perm_[w] == w;
    if (identity)
      return;
    for (int w = 0; w < k_; ++w)
      seq_[i + w] = window_[best_perm_[w]];
    // Re-time the rest; past the window (the sequence is unchanged there), once the placements that
    // can still bind equal the previous ones, every later placement is unchanged too.
    replaced_.clear();
    int last_changed = m_ - 1;
    for (int p = i; p < m_; ++p)
    {
      replaced_.push_back(base_[p]);
      base_[p] = ta_.place(seq_[p], base_.data(), p);
      if (p >= i + k_ - 1 && unchangedFrom(i, p))
      {
        last_changed = p;
        break;
      }
    }
    updateSuffix(last_changed, i);
    dirty_end_ = std::max(dirty_end_, last_changed);
  }

private:
  /// suffix_[p] = cost of base_[p..m) for p = from down to to (suffix_[from + 1] is up to date).
  void updateSuffix(int from, int to)
  {
    for (int p = from; p >= to; --p)
    {
      Cost one;
      ta_.accumulate(one, base_[p]);
      suffix_[p] = combine(one, suffix_[p + 1], ta_.objective());
    }
  }

  /// True if every placement up to p that can still bind a later one (rta + smax > rta of p) is
  /// the one it replaced (replaced_ holds the previous base_ from position i on).
  bool unchangedFrom(int i, int p) const
  {
    const double smax = ta_.problem().max_separation_s, x = base_[p].rta_s;
    for (int h = p; h >= i; --h)
    {
      const Placement& now = base_[h];
      if (h < p && now.rta_s + smax <= x)
        return true;
      const Placement& before = replaced_[h - i];
      if (now.arrival != before.arrival || now.rta_s != before.rta_s || now.pad != before.pad)
        return false;
    }
    return true;
  }

  void dfs(int d, uint32_t used, const Cost& partial)
  {
    const int pos = start_ + d;
    if (d > 0)
    {
      key_.clear();
      key_.append(reinterpret_cast<const char*>(&used), sizeof used);
      detail::appendBoundaryKey(key_, ta_.problem(), cur_.data(), pos, pads_symmetric_);
      auto it = memo_.find(key_);
      if (it != memo_.end() && !lexLess(partial, it->second))
        return;  // same future, no cheaper past
      memo_[key_] = partial;
    }
    if (d == k_)
    {
      leaf(partial);
      return;
    }
    for (int w = 0; w < k_; ++w)
    {
      if (used & (1u << w))
        continue;
      const Placement pl = ta_.place(window_[w], cur_.data(), pos);
      cur_[pos] = pl;
      dirty_end_ = std::max(dirty_end_, pos);
      Cost next = partial;
      ta_.accumulate(next, pl);
      if (cannotImprove(combine(prefix_, next, ta_.objective()), best_))
        continue;
      perm_[d] = w;
      dfs(d + 1, used | (1u << w), next);
    }
  }

  /// True if the boundary state after position p equals the current schedule's (up to pad labels):
  /// then the rest of the sequence is timed exactly as in the current schedule.
  bool rejoined(int p) const
  {
    const Problem& prob = ta_.problem();
    const double smax = prob.max_separation_s, x = cur_[p].rta_s;
    int cur_to_base[64], base_to_cur[64];
    std::fill(cur_to_base, cur_to_base + prob.num_pads, -1);
    std::fill(base_to_cur, base_to_cur + prob.num_pads, -1);
    for (int h = p; h >= 0; --h)
    {
      const Placement& c = cur_[h];
      const Placement& b = base_[h];
      if (h < p && c.rta_s + smax <= x)
        return b.rta_s + smax <= x;
      if (c.rta_s != b.rta_s)
        return false;
      if (c.arrival != b.arrival &&
          (prob.separation_class.empty() || prob.separation_class[c.arrival] != prob.separation_class[b.arrival]))
        return false;
      if (!pads_symmetric_)
      {
        if (c.pad != b.pad)
          return false;
        continue;
      }
      if (cur_to_base[c.pad] < 0 && base_to_cur[b.pad] < 0)
      {
        cur_to_base[c.pad] = b.pad;
        base_to_cur[b.pad] = c.pad;
      }
      else if (cur_to_base[c.pad] != b.pad || base_to_cur[b.pad] != c.pad)
        return false;
    }
    return true;
  }

  void leaf(const Cost& partial)
  {
    Cost total = combine(prefix_, partial, ta_.objective());
    for (int p = start_ + k_; p < m_; ++p)
    {
      const Placement pl = ta_.place(seq_[p], cur_.data(), p);
      cur_[p] = pl;
      dirty_end_ = std::max(dirty_end_, p);
      ta_.accumulate(total, pl);
      if (rejoined(p))
      {
        total = combine(total, suffix_[p + 1], ta_.objective());
        break;
      }
      if (cannotImprove(total, best_))
        return;
    }
    if (lexLess(total, best_))
    {
      best_ = total;
      for (int w = 0; w < k_; ++w)
        best_perm_[w] = perm_[w];
    }
  }

  const TimeAdvance& ta_;
  std::vector<int>& seq_;
  std::vector<Placement>& base_;
  const int k_;
  const int m_;
  std::vector<Placement> cur_;
  std::vector<Cost> suffix_;
  std::vector<Placement> replaced_;  ///< base_ from the window start on, before an improvement
  int dirty_end_ = -1;               ///< last position where cur_ may differ from base_
  Cost prefix_;
  int start_ = 0;
  std::vector<int> window_;
  std::vector<int> perm_, best_perm_;
  Cost best_;
  std::unordered_map<std::string, Cost> memo_;
  std::string key_;
  bool pads_symmetric_ = true;
};

}  // namespace

namespace detail
{
double secondsSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}


std::vector<Placement> ilsSequence(const TimeAdvance& ta, int window_k, std::vector<int>* sequence_out)
{
  std::vector<int> seq = ta.fcfsOrder();
  const int m = static_cast<int>(seq.size());
  std::vector<Placement> base = ta.run(seq, nullptr);
  const int k = std::min(std::max(window_k, 1), std::min(m, 10));
  if (k >= 2)
  {
    WindowSearch search(ta, seq, base, k);
    for (int i = 0; i + k <= m; ++i)
      search.optimizeWindow(i);
  }
  if (sequence_out)
    *sequence_out = seq;
  return base;
}
}  // namespace detail

Schedule solveFcfs(const Problem& problem, Objective objective)
{
  const auto t0 = std::chrono::steady_clock::now();
  TimeAdvance ta(problem, objective);
  Schedule s = ta.toSchedule(ta.run(ta.fcfsOrder(), nullptr), "fcfs");
  s.solve_time_s = secondsSince(t0);
  return s;
}

Schedule solveIlsTa(const Problem& problem, Objective objective, int window_k)
{
  const auto t0 = std::chrono::steady_clock::now();
  TimeAdvance ta(problem, objective);
  Schedule s = ta.toSchedule(detail::ilsSequence(ta, window_k, nullptr), "ils-ta");
  s.solve_time_s = secondsSince(t0);
  return s;
}

}  // namespace uam_scheduler
