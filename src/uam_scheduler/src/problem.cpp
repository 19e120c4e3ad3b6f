#include "uam_scheduler/problem.h"

#include "detail.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace uam_scheduler
{
namespace
{
std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string rowName(const std::vector<Arrival>& arrivals, size_t i)
{
  std::ostringstream os;
  os << "row " << (i + 1) << " (id '" << arrivals[i].id << "')";
  return os.str();
}

// splitmix64: deterministic per-id pseudo-random numbers, independent of the order of the rows.
uint64_t mix(uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
}  // namespace

VehicleClass parseVehicleClass(const std::string& name)
{
  const std::string n = lower(name);
  if (n == "wingless" || n == "multirotor")
    return VehicleClass::Wingless;
  if (n == "winged" || n == "tiltwing" || n == "tilt-wing")
    return VehicleClass::Winged;
  throw std::invalid_argument("unknown vehicle class '" + name + "' (expected winged or wingless)");
}

std::string toString(VehicleClass vehicle_class)
{
  return vehicle_class == VehicleClass::Winged ? "winged" : "wingless";
}

OperationsMode parseOperationsMode(const std::string& name)
{
  const std::string n = lower(name);
  if (n == "emergent")
    return OperationsMode::Emergent;
  if (n == "expanded" || n == "early-expanded" || n == "early_expanded")
    return OperationsMode::EarlyExpanded;
  if (n == "matrix")
    return OperationsMode::Matrix;
  throw std::invalid_argument("unknown operations mode '" + name + "' (expected emergent, expanded or matrix)");
}

std::string toString(OperationsMode mode)
{
  switch (mode)
  {
    case OperationsMode::Emergent:
      return "emergent";
    case OperationsMode::EarlyExpanded:
      return "expanded";
    default:
      return "matrix";
  }
}

Objective parseObjective(const std::string& name)
{
  const std::string n = lower(name);
  if (n == "makespan")
    return Objective::Makespan;
  if (n == "total-delay" || n == "total_delay")
    return Objective::TotalDelay;
  if (n == "weighted-deviation" || n == "weighted_deviation")
    return Objective::WeightedDeviation;
  throw std::invalid_argument("unknown objective '" + name +
                              "' (expected makespan, total-delay or weighted-deviation)");
}

std::string toString(Objective objective)
{
  switch (objective)
  {
    case Objective::Makespan:
      return "makespan";
    case Objective::TotalDelay:
      return "total-delay";
    default:
      return "weighted-deviation";
  }
}

void validateArrivals(const std::vector<Arrival>& arrivals)
{
  std::unordered_set<std::string> ids;
  for (size_t i = 0; i < arrivals.size(); ++i)
  {
    const Arrival& a = arrivals[i];
    const std::string row = rowName(arrivals, i);
    if (a.id.empty())
      throw InputError("row " + std::to_string(i + 1) + ": empty id");
    if (!ids.insert(a.id).second)
      throw InputError(row + ": duplicate id");
    const std::pair<const char*, double> fields[] = { { "eta", a.eta_s },
                                                      { "earliest", a.earliest_s },
                                                      { "latest", a.latest_s } };
    for (const auto& f : fields)
    {
      if (!std::isfinite(f.second))
        throw InputError(row + ": " + f.first + " is not a finite number");
      if (f.second < 0.0)
        throw InputError(row + ": " + f.first + " is negative (" + std::to_string(f.second) + ")");
    }
    if (a.earliest_s > a.latest_s)
      throw InputError(row + ": earliest (" + std::to_string(a.earliest_s) + ") > latest (" +
                       std::to_string(a.latest_s) + ")");
    if (static_cast<int>(a.vehicle_class) >= kNumVehicleClasses)
      throw InputError(row + ": unknown vehicle class");
    if (!std::isfinite(a.target()) || !std::isfinite(a.penalty_early_per_s) ||
        !std::isfinite(a.penalty_late_per_s) || a.penalty_early_per_s < 0 || a.penalty_late_per_s < 0)
      throw InputError(row + ": target/penalties must be finite and penalties non-negative");
    if (a.fixed && (!std::isfinite(a.fixed_rta_s) || a.fixed_pad < 0))
      throw InputError(row + ": fixed RTA must be finite and fixed pad >= 0");
  }
}

void Problem::setPairwiseSeparations()
{
  const size_t n = arrivals.size();
  if (n > static_cast<size_t>(kMaxPairwiseArrivals))
    throw InputError("pairwise separations are limited to " + std::to_string(kMaxPairwiseArrivals) +
                     " arrivals (got " + std::to_string(n) + ")");
  num_groups = static_cast<int>(n);
  separation_group.resize(n);
  std::iota(separation_group.begin(), separation_group.end(), 0);
  group_sep_any_s.assign(n * n, 0.0);
  group_sep_same_pad_s.assign(n * n, 0.0);
}

void Problem::setPairwise(int leader, int trailer, double sep_any, double sep_same_pad)
{
  const size_t k = groupIndex(leader, trailer);
  group_sep_any_s[k] = sep_any;
  group_sep_same_pad_s[k] = sep_same_pad;
}

namespace
{
/// Arrivals per separation group.
std::vector<int> groupCounts(const Problem& p)
{
  std::vector<int> count(p.num_groups, 0);
  for (int g : p.separation_group)
    ++count[g];
  return count;
}

/// True if some pair of distinct arrivals has groups (leader, trailer).
bool pairExists(const std::vector<int>& count, int leader, int trailer)
{
  return leader == trailer ? count[leader] >= 2 : count[leader] >= 1 && count[trailer] >= 1;
}

/// Largest separation between two distinct arrivals [s].
double largestSeparation(const Problem& p)
{
  const std::vector<int> count = groupCounts(p);
  double largest = 0.0;
  for (int g = 0; g < p.num_groups; ++g)
    for (int h = 0; h < p.num_groups; ++h)
      if (pairExists(count, g, h))
      {
        const size_t k = static_cast<size_t>(g) * p.num_groups + h;
        largest = std::max({ largest, p.group_sep_any_s[k], p.group_sep_same_pad_s[k] });
      }
  return largest;
}
}  // namespace

void validateProblem(const Problem& problem)
{
  validateArrivals(problem.arrivals);
  const size_t n = problem.arrivals.size();
  if (n > static_cast<size_t>(kMaxArrivals))
    throw InputError("at most " + std::to_string(kMaxArrivals) + " arrivals (got " + std::to_string(n) + ")");
  if (problem.num_pads < 1 || problem.num_pads > 64)
    throw InputError("number of pads must be in 1..64 (got " + std::to_string(problem.num_pads) + ")");
  const size_t groups = problem.num_groups < 0 ? 0 : static_cast<size_t>(problem.num_groups);
  if (problem.separation_group.size() != n || problem.group_sep_any_s.size() != groups * groups ||
      problem.group_sep_same_pad_s.size() != groups * groups || problem.descent_time_s.size() != n)
    throw InputError("separation tables do not match the number of arrivals");
  for (size_t i = 0; i < n; ++i)
  {
    if (problem.separation_group[i] < 0 || static_cast<size_t>(problem.separation_group[i]) >= groups)
      throw InputError(rowName(problem.arrivals, i) + ": separation group out of range");
    if (problem.arrivals[i].fixed && problem.arrivals[i].fixed_pad >= problem.num_pads)
      throw InputError(rowName(problem.arrivals, i) + ": fixed pad " +
                       std::to_string(problem.arrivals[i].fixed_pad) + " >= number of pads");
  }
  const std::vector<int> count = groupCounts(problem);
  std::vector<int> first_row(groups, -1);
  for (size_t i = n; i-- > 0;)
    first_row[problem.separation_group[i]] = static_cast<int>(i);
  for (size_t g = 0; g < groups; ++g)
    for (size_t h = 0; h < groups; ++h)
    {
      if (!pairExists(count, static_cast<int>(g), static_cast<int>(h)))
        continue;
      const double a = problem.group_sep_any_s[g * groups + h], s = problem.group_sep_same_pad_s[g * groups + h];
      if (!std::isfinite(a) || !std::isfinite(s) || a < 0 || s < 0)
        throw InputError(rowName(problem.arrivals, first_row[g]) + ": separation to row " +
                         std::to_string(first_row[h] + 1) + " must be finite and non-negative");
    }
}

Problem buildProblem(const std::vector<Arrival>& arrivals, const SeparationRules& rules)
{
  if (arrivals.size() > static_cast<size_t>(kMaxArrivals))
    throw InputError("at most " + std::to_string(kMaxArrivals) + " arrivals (got " +
                     std::to_string(arrivals.size()) + ")");
  validateArrivals(arrivals);
  if (rules.num_pads < 1 || rules.num_pads > 64)
    throw InputError("number of pads must be in 1..64 (got " + std::to_string(rules.num_pads) + ")");
  for (int c = 0; c < kNumVehicleClasses; ++c)
  {
    if (!std::isfinite(rules.descent_time_s[c]) || rules.descent_time_s[c] < 0)
      throw InputError("descent time of class " + toString(static_cast<VehicleClass>(c)) +
                       " must be finite and >= 0");
    for (int d = 0; d < kNumVehicleClasses; ++d)
      if (!std::isfinite(rules.matrix_s[c][d]) || rules.matrix_s[c][d] < 0)
        throw InputError("separation matrix entries must be finite and >= 0");
  }
  Problem p;
  p.arrivals = arrivals;
  p.num_pads = rules.num_pads;
  const size_t n = arrivals.size();
  p.num_groups = kNumVehicleClasses;
  p.separation_group.resize(n);
  p.descent_time_s.resize(n);
  for (size_t i = 0; i < n; ++i)
  {
    const int ci = static_cast<int>(arrivals[i].vehicle_class);
    p.separation_group[i] = ci;
    p.descent_time_s[i] = rules.descent_time_s[ci];
  }
  p.group_sep_any_s.assign(kNumVehicleClasses * kNumVehicleClasses, 0.0);
  p.group_sep_same_pad_s.assign(kNumVehicleClasses * kNumVehicleClasses, 0.0);
  const double pads = rules.num_pads;
  for (int ci = 0; ci < kNumVehicleClasses; ++ci)
  {
    const double tv = rules.descent_time_s[ci];
    // A pad is busy from the leader's MF1 time until it has landed and cleared.
    const double pad_busy = tv + rules.pad_clear_time_s;
    for (int cj = 0; cj < kNumVehicleClasses; ++cj)
    {
      double any = 0.0;
      switch (rules.mode)
      {
        case OperationsMode::Emergent:  // sep(i,j) = t_v(i)
          any = rules.num_pads == 1 ? pad_busy : 0.0;
          break;
        case OperationsMode::EarlyExpanded:  // sep(i,j) = max(min_sep, t_v(i)/N)
          any = std::max(rules.min_separation_s, tv / pads);
          break;
        case OperationsMode::Matrix:
          any = rules.matrix_s[ci][cj];
          break;
      }
      p.group_sep_any_s[ci * kNumVehicleClasses + cj] = any;
      p.group_sep_same_pad_s[ci * kNumVehicleClasses + cj] = std::max(any, pad_busy);
    }
  }
  p.max_separation_s = largestSeparation(p);
  validateProblem(p);
  computeSeparationClasses(p);
  return p;
}

void computeSeparationClasses(Problem& p)
{
  const int n = p.size();
  const int groups = p.num_groups;
  const std::vector<int> count = groupCounts(p);
  p.separation_class.assign(n, -1);
  std::vector<int> representative;
  const auto any = [&](int g, int h) { return p.group_sep_any_s[static_cast<size_t>(g) * groups + h]; };
  const auto pad = [&](int g, int h) { return p.group_sep_same_pad_s[static_cast<size_t>(g) * groups + h]; };
  // Arrivals i and r are interchangeable if their separations to and from every other arrival j
  // agree; j ranges over the groups that still have a member once i and r are set aside.
  const auto same = [&](int i, int r) {
    const int g = p.separation_group[i], h = p.separation_group[r];
    if (g == h)
      return true;
    if (any(g, h) != any(h, g) || pad(g, h) != pad(h, g))
      return false;
    for (int e = 0; e < groups; ++e)
    {
      if (count[e] - (e == g) - (e == h) <= 0)
        continue;
      if (any(g, e) != any(h, e) || any(e, g) != any(e, h) || pad(g, e) != pad(h, e) || pad(e, g) != pad(e, h))
        return false;
    }
    return true;
  };
  for (int i = 0; i < n; ++i)
  {
    if (representative.size() <= 64)  // beyond that, classes are not worth the checks
      for (size_t c = 0; c < representative.size() && p.separation_class[i] < 0; ++c)
        if (same(i, representative[c]))
          p.separation_class[i] = static_cast<int>(c);
    if (p.separation_class[i] < 0)
    {
      p.separation_class[i] = n + i;  // unique if not grouped
      if (representative.size() <= 64)
      {
        p.separation_class[i] = static_cast<int>(representative.size());
        representative.push_back(i);
      }
    }
  }
}

void computeMissingTimeWindows(std::vector<Arrival>& arrivals, const TimeWindowSettings& s)
{
  for (Arrival& a : arrivals)
  {
    const int c = static_cast<int>(a.vehicle_class);
    if (std::isnan(a.earliest_s) && std::isfinite(a.eta_s))  // dissertation: E = (V_cruise/VMO) ETA
      a.earliest_s = s.scheduling_time_s + s.cruise_to_vmo_ratio[c] * (a.eta_s - s.scheduling_time_s);
    if (std::isnan(a.latest_s) && std::isfinite(a.eta_s))
    {
      uint64_t h = mix(s.seed);
      for (unsigned char ch : a.id)
        h = mix(h ^ ch);
      const double u01 = static_cast<double>(h >> 11) / 9007199254740992.0;
      a.latest_s = a.eta_s + s.latest_margin_min_s + u01 * (s.latest_margin_max_s - s.latest_margin_min_s);
    }
  }
}

double objectiveValue(const Problem& problem, Objective objective, const std::vector<double>& rta)
{
  double v = 0.0;
  for (size_t i = 0; i < rta.size(); ++i)
  {
    const Arrival& a = problem.arrivals[i];
    switch (objective)
    {
      case Objective::Makespan:
        v = i == 0 ? rta[i] : std::max(v, rta[i]);
        break;
      case Objective::TotalDelay:
        v += std::max(0.0, rta[i] - a.eta_s);
        break;
      case Objective::WeightedDeviation:
        v += a.penalty_early_per_s * std::max(0.0, a.target() - rta[i]) +
             a.penalty_late_per_s * std::max(0.0, rta[i] - a.target());
        break;
    }
  }
  return v;
}

double maxViolation(const Problem& problem, const Schedule& schedule)
{
  const int n = problem.size();
  std::vector<double> x(n, 0.0);
  std::vector<int> pad(n, 0);
  for (const Assignment& as : schedule.assignments)
  {
    x[as.arrival_index] = as.rta_s;
    pad[as.arrival_index] = as.pad;
  }
  // Leader before trailer: smaller RTA, ties by index. A pair further apart than the largest
  // separation cannot violate it, so each leader only looks at the trailers within that window.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
  const double window = largestSeparation(problem);
  double worst = 0.0;
  for (int k = 0; k < n; ++k)
  {
    const int i = order[k];
    if (!problem.arrivals[i].fixed)  // fixed (frozen) arrivals keep their RTA whatever their window says
      worst = std::max(worst, problem.arrivals[i].earliest_s - x[i]);
    for (int m = k + 1; m < n && x[order[m]] - x[i] < window; ++m)
    {
      const int j = order[m];
      if (problem.arrivals[i].fixed && problem.arrivals[j].fixed)
        continue;  // given together
      double need = problem.sepAny(i, j);
      if (pad[i] == pad[j])
        need = std::max(need, problem.sepSamePad(i, j));
      worst = std::max(worst, x[i] + need - x[j]);
    }
  }
  return worst;
}

Schedule makeSchedule(const Problem& problem, Objective objective, const std::vector<double>& rta,
                      const std::vector<int>& pad, const std::string& method)
{
  const int n = problem.size();
  Schedule s;
  s.method = method;
  s.objective = objective;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rta[a] < rta[b]; });
  s.assignments.reserve(n);
  for (int k = 0; k < n; ++k)
  {
    const int i = order[k];
    const Arrival& a = problem.arrivals[i];
    Assignment as;
    as.arrival_index = i;
    as.position = k + 1;
    as.rta_s = rta[i];
    as.landing_time_s = rta[i] + problem.descent_time_s[i];
    as.pad = pad[i];
    as.delay_s = rta[i] - a.eta_s;
    as.lateness_s = std::max(0.0, rta[i] - a.latest_s);
    if (as.lateness_s > 1e-6)
    {
      as.status = Status::Late;
      ++s.num_late;
      s.total_lateness_s += as.lateness_s;
    }
    else
      as.lateness_s = 0.0;
    s.makespan_s = k == 0 ? rta[i] : std::max(s.makespan_s, rta[i]);
    s.assignments.push_back(as);
  }
  s.cost = objectiveValue(problem, objective, rta);
  const double violation = maxViolation(problem, s);
  if (violation > 1e-6)
    throw std::logic_error(method + ": schedule violates a separation or earliest time by " +
                           std::to_string(violation) + " s");
  return s;
}

namespace detail
{
std::string formatNumber(double v)
{
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

void requireFiniteNonNegative(double v, const char* name)
{
  if (!std::isfinite(v) || v < 0.0)
    throw std::invalid_argument(std::string(name) + " must be a finite number >= 0 (got " + formatNumber(v) + ")");
}
}  // namespace detail

}  // namespace uam_scheduler
