// Algorithm tests: emergent_12 worked example (docs/scheduling.md), guarantees between methods, pads, priority.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/io.h"
#include "test_util.h"
#include "uam_scheduler/time_advance.h"

using namespace uam_scheduler;

namespace
{
Problem emergent12()
{
  SeparationRules rules;  // emergent, 1 pad, wingless leader 173 s, winged leader 151 s
  return buildProblem(readArrivalsCsvFile(std::string(UAM_TEST_DATA_DIR) + "/emergent_12.csv"), rules);
}

SolverOptions options(Method method, int k = 3, Objective objective = Objective::Makespan)
{
  SolverOptions o;
  o.method = method;
  o.window_k = k;
  o.objective = objective;
  return o;
}

std::vector<std::string> order(const Problem& p, const Schedule& s)
{
  std::vector<std::string> ids;
  for (const Assignment& a : s.assignments)
    ids.push_back(p.arrivals[a.arrival_index].id);
  return ids;
}
}  // namespace

// docs/scheduling.md worked example: exact optimum 1807.94 s meeting every latest time (tolerance 0.01 s).
TEST(Emergent12, ExactFindsPublishedOptimum)
{
  const Problem p = emergent12();
  const Schedule s = solve(p, options(Method::Exact));
  EXPECT_NEAR(s.makespan_s, 1807.94, 0.01);
  EXPECT_EQ(s.num_late, 0);
  EXPECT_TRUE(s.proven_optimal);
  EXPECT_NEAR(s.gap, 0.0, 1e-9);
  EXPECT_LE(maxViolation(p, s), 1e-6);
  for (const Assignment& a : s.assignments)
    EXPECT_EQ(a.status, Status::Scheduled) << p.arrivals[a.arrival_index].id;
}

// The order quoted in docs/scheduling.md is one optimum: timing it by TA gives 1807.94 s too.
TEST(Emergent12, QuotedOrderHasOptimalMakespan)
{
  const Problem p = emergent12();
  TimeAdvance ta(p, Objective::Makespan);
  const std::vector<std::string> ids{ "a01", "a03", "a10", "a08", "a12", "a07", "a04", "a02", "a05", "a06", "a09", "a11" };
  std::vector<int> seq;
  for (const std::string& id : ids)
    for (int i = 0; i < p.size(); ++i)
      if (p.arrivals[i].id == id)
        seq.push_back(i);
  Cost c;
  ta.run(seq, &c);
  EXPECT_NEAR(c.objective, 1807.94, 0.01);
  EXPECT_NEAR(c.lateness_s, 0.0, 1e-9);
}

// docs/scheduling.md: FCFS + TA and ILS-TA with small windows cannot meet every latest time and say who is LATE.
// Measured here: FCFS leaves a10 LATE (87.21 s), ILS-TA k = 2 leaves a08 LATE (2.29 s); this ILS-TA
// (lateness first, ties by sum of RTAs) already meets every window from k = 3 on (checked below).
TEST(Emergent12, HeuristicsReportLateAircraft)
{
  const Problem p = emergent12();
  struct Case
  {
    Method method;
    int k;
    const char* late_id;
    double lateness_s;
  };
  for (const Case& c : { Case{ Method::Fcfs, 1, "a10", 87.21 }, Case{ Method::IlsTa, 2, "a08", 2.29 } })
  {
    const Schedule s = solve(p, options(c.method, c.k));
    EXPECT_EQ(s.num_late, 1) << toString(c.method) << " k=" << c.k;
    EXPECT_EQ(static_cast<int>(s.assignments.size()), p.size());  // never dropped
    EXPECT_LE(maxViolation(p, s), 1e-6);
    for (const Assignment& a : s.assignments)
    {
      const Arrival& arr = p.arrivals[a.arrival_index];
      if (arr.id == c.late_id)
      {
        EXPECT_EQ(a.status, Status::Late) << arr.id;
        EXPECT_NEAR(a.lateness_s, c.lateness_s, 0.01);
        EXPECT_NEAR(a.lateness_s, a.rta_s - arr.latest_s, 1e-9);
      }
      else
        EXPECT_EQ(a.status, Status::Scheduled) << arr.id;
    }
  }
}

// Lexicographic guarantees on the worked example: ILS-TA never worse than FCFS, exact never worse than any.
TEST(Emergent12, MethodOrdering)
{
  const Problem p = emergent12();
  const Schedule fcfs = solve(p, options(Method::Fcfs));
  const Schedule exact = solve(p, options(Method::Exact));
  for (int k = 2; k <= 8; ++k)
  {
    const Schedule ils = solve(p, options(Method::IlsTa, k));
    EXPECT_LE(ils.total_lateness_s, fcfs.total_lateness_s + 1e-9) << "k=" << k;
    EXPECT_LE(exact.total_lateness_s, ils.total_lateness_s + 1e-9) << "k=" << k;
    if (k >= 3)
      EXPECT_EQ(ils.num_late, 0) << "k=" << k;
  }
  const Schedule milp = solve(p, options(Method::IlsMilp, 3));
  EXPECT_LE(exact.total_lateness_s, milp.total_lateness_s + 1e-9);
  EXPECT_LE(maxViolation(p, milp), 1e-6);
}

namespace
{
Problem randomProblem(uint32_t seed, int count, double window_s, OperationsMode mode, int pads)
{
  SeparationRules r;
  r.mode = mode;
  r.num_pads = pads;
  if (mode == OperationsMode::Matrix)
  {  // non-triangular leader x trailer matrix: pairwise (not only neighbour) separation matters
    r.matrix_s[0][0] = 90;
    r.matrix_s[0][1] = 200;
    r.matrix_s[1][0] = 60;
    r.matrix_s[1][1] = 120;
  }
  return buildProblem(test::poissonInstance(count, window_s, seed), r);
}

Cost lexCost(const Schedule& s)
{
  return Cost{ s.total_lateness_s, s.cost, 0.0 };
}
}  // namespace

// ILS-TA is never worse than FCFS + TA, and the exact DP never worse than any heuristic
// (lexicographic: lateness, then makespan; tolerance 1e-7 relative), on 30 seeded instances.
TEST(Properties, MethodOrderingOnRandomInstances)
{
  int checked = 0;
  for (uint32_t seed = 1; seed <= 10; ++seed)
  {
    for (OperationsMode mode : { OperationsMode::Emergent, OperationsMode::Matrix })
    {
      const Problem p = randomProblem(seed, 9, 1200.0, mode, 1);
      const Schedule fcfs = solve(p, options(Method::Fcfs));
      const Schedule exact = solve(p, options(Method::Exact));
      ASSERT_TRUE(exact.proven_optimal);
      EXPECT_FALSE(lexLess(lexCost(fcfs), lexCost(exact))) << "seed " << seed;
      for (int k : { 2, 3, 5, 7 })
      {
        const Schedule ils = solve(p, options(Method::IlsTa, k));
        EXPECT_FALSE(lexLess(lexCost(fcfs), lexCost(ils))) << "seed " << seed << " k " << k;
        EXPECT_FALSE(lexLess(lexCost(ils), lexCost(exact))) << "seed " << seed << " k " << k;
        EXPECT_LE(maxViolation(p, ils), 1e-6);
        ++checked;
      }
      const Schedule milp = solve(p, options(Method::IlsMilp, 3));
      EXPECT_FALSE(lexLess(lexCost(milp), lexCost(exact))) << "seed " << seed;
      EXPECT_LE(maxViolation(p, milp), 1e-6);
    }
  }
  EXPECT_EQ(checked, 80);
}

// The DP and the CBC MILP are two exact methods: same optimum (tolerance 1e-4 s) on instances without lateness.
TEST(Properties, DpAndMilpAgree)
{
  int compared = 0;
  for (uint32_t seed = 1; seed <= 6; ++seed)
  {
    const Problem p = randomProblem(seed, 8, 1800.0, OperationsMode::Matrix, 1);
    SolverOptions dp = options(Method::Exact);
    SolverOptions milp = dp;
    milp.exact_dp_max_arrivals = 0;  // force the MILP
    milp.exact_time_limit_s = 20.0;
    const Schedule a = solve(p, dp), b = solve(p, milp);
    if (a.num_late > 0)
      continue;
    ASSERT_TRUE(b.proven_optimal) << "seed " << seed;
    EXPECT_NEAR(a.cost, b.cost, 1e-4) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

// The exact MILP on its time limit (80 arrivals in an hour on 3 pads, expanded ops, 2 s: CBC stops
// before it proves optimality) returns a feasible schedule no worse than FCFS (tolerance 1e-6 s)
// instead of crashing in CBC's preprocessing.
TEST(Properties, ExactMilpOnItsTimeLimitReturnsASchedule)
{
  std::vector<Arrival> arrivals = readArrivalsCsvFile(std::string(UAM_TEST_DATA_DIR) + "/pads_80.csv");
  computeMissingTimeWindows(arrivals, TimeWindowSettings());
  SeparationRules rules;
  rules.mode = OperationsMode::EarlyExpanded;
  rules.num_pads = 3;
  const Problem p = buildProblem(arrivals, rules);
  SolverOptions exact = options(Method::Exact);
  exact.exact_time_limit_s = 2.0;
  const Schedule s = solve(p, exact);
  const Schedule fcfs = solve(p, options(Method::Fcfs));
  ASSERT_EQ(s.assignments.size(), arrivals.size());
  EXPECT_LE(maxViolation(p, s), 1e-6);
  EXPECT_FALSE(lexLess(lexCost(fcfs), lexCost(s)));
}

// N pads as parallel resources: every pair meets its MF1 and same-pad separation; more pads never hurt.
TEST(Properties, PadsAreParallelResources)
{
  double previous = std::numeric_limits<double>::infinity();
  for (int pads = 1; pads <= 4; ++pads)
  {
    const Problem p = randomProblem(3, 40, 1800.0, OperationsMode::EarlyExpanded, pads);
    const Schedule s = solve(p, options(Method::IlsTa, 4));
    EXPECT_LE(maxViolation(p, s), 1e-6) << pads;
    std::vector<int> used(pads, 0);
    for (const Assignment& a : s.assignments)
      ++used.at(a.pad);
    for (int q = 0; q < pads; ++q)
      EXPECT_GT(used[q], 0) << "pad " << q << " unused with " << pads << " pads";
    EXPECT_LE(s.makespan_s, previous + 1e-6) << pads;
    previous = s.makespan_s;
  }
}

// docs/scheduling.md "Priority": a priority arrival lands at the earliest slot it can reach, the others around it;
// fixed (frozen) arrivals keep RTA and pad.
TEST(Properties, PriorityAndFixedArrivals)
{
  Problem p = emergent12();
  const int a05 = 4;  // a05: wingless, E = 201.52
  ASSERT_EQ(p.arrivals[a05].id, "a05");
  p.arrivals[a05].priority = 1;
  p.arrivals[0].fixed = true;  // a01 frozen at 20 s on pad 0
  p.arrivals[0].fixed_rta_s = 20.0;
  for (Method m : { Method::Fcfs, Method::IlsTa, Method::IlsMilp, Method::Exact })
  {
    const Schedule s = solve(p, options(m, 3));
    EXPECT_LE(maxViolation(p, s), 1e-6) << toString(m);
    for (const Assignment& a : s.assignments)
    {
      if (a.arrival_index == a05)
        EXPECT_NEAR(a.rta_s, 201.52, 1e-6) << toString(m);  // 20 + 173 = 193 < E: reachable at E
      if (a.arrival_index == 0)
        EXPECT_NEAR(a.rta_s, 20.0, 1e-9) << toString(m);
    }
  }
}

// OR-Library airland1 (10 planes): published optima 700 / 90 / 0 for 1 / 2 / 3 runways
// (Beasley et al. 2000); the exact solver must prove them (tolerance 1e-6).
TEST(OrLibrary, Airland1PublishedOptima)
{
  const double published[] = { 700.0, 90.0, 0.0 };
  for (int pads = 1; pads <= 3; ++pads)
  {
    const Problem p = readOrlibFile(std::string(UAM_TEST_DATA_DIR) + "/airland1.txt", pads);
    SolverOptions o = options(Method::Exact, 3, Objective::WeightedDeviation);
    o.exact_time_limit_s = 30.0;
    const Schedule s = solve(p, o);
    EXPECT_NEAR(s.cost, published[pads - 1], 1e-6) << pads;
    EXPECT_TRUE(s.proven_optimal) << pads;
    EXPECT_EQ(s.num_late, 0);
    EXPECT_LE(maxViolation(p, s), 1e-6);
  }
}

// Multi-pad instances whose MILP bound was weak (same-pad variables relax to 0): the exact solver must
// reach the published optimum (Beasley et al. 2000) and prove it (bound = cost, 1e-6 absolute).
struct MultiPadCase
{
  const char* file;
  int pads;
  double published;
};

TEST(OrLibrary, MultiPadPublishedOptimaProven)
{
  const MultiPadCase cases[] = { { "airland4.txt", 2, 640.0 }, { "airland4.txt", 3, 130.0 },
                                 { "airland5.txt", 3, 170.0 }, { "airland8.txt", 2, 135.0 } };
  for (const MultiPadCase& c : cases)
  {
    const Problem p = readOrlibFile(std::string(UAM_TEST_DATA_DIR) + "/" + c.file, c.pads);
    SolverOptions o = options(Method::Exact, 3, Objective::WeightedDeviation);
    o.exact_time_limit_s = 30.0;  // each proves in < 3 s here; the limit only guards against a hang
    const Schedule s = solve(p, o);
    EXPECT_NEAR(s.cost, c.published, 1e-6) << c.file << " pads " << c.pads;
    EXPECT_TRUE(s.proven_optimal) << c.file << " pads " << c.pads;
    EXPECT_NEAR(s.lower_bound, s.cost, 1e-6) << c.file << " pads " << c.pads;
    EXPECT_EQ(s.num_late, 0);
    EXPECT_LE(maxViolation(p, s), 1e-6);
  }
}

// airland8 violates the triangle inequality: separation is checked between every pair on a runway.
TEST(OrLibrary, Airland8EveryPairSeparated)
{
  const Problem p = readOrlibFile(std::string(UAM_TEST_DATA_DIR) + "/airland8.txt", 1);
  ASSERT_EQ(p.size(), 50);
  bool violates_triangle = false;
  for (int i = 0; i < p.size() && !violates_triangle; ++i)
    for (int j = 0; j < p.size() && !violates_triangle; ++j)
      for (int k = 0; k < p.size() && !violates_triangle; ++k)
        if (i != j && j != k && i != k && p.sepSamePad(i, j) + p.sepSamePad(j, k) < p.sepSamePad(i, k))
          violates_triangle = true;
  EXPECT_TRUE(violates_triangle);
  const Schedule s = solve(p, options(Method::IlsTa, 4, Objective::WeightedDeviation));
  EXPECT_LE(maxViolation(p, s), 1e-6);
  EXPECT_EQ(s.num_late, 0);
}

// Objectives are selectable and evaluated as documented.
TEST(Properties, TotalDelayObjective)
{
  const Problem p = emergent12();
  const Schedule s = solve(p, options(Method::Exact, 3, Objective::TotalDelay));
  double delay = 0.0;
  for (const Assignment& a : s.assignments)
    delay += std::max(0.0, a.rta_s - p.arrivals[a.arrival_index].eta_s);
  EXPECT_NEAR(s.cost, delay, 1e-6);
  const Schedule ils = solve(p, options(Method::IlsTa, 3, Objective::TotalDelay));
  EXPECT_FALSE(lexLess(lexCost(ils), lexCost(s)));
}
