// RTA hysteresis (rta_stability.h): slots kept below the threshold, never at the price of a
// separation, a window, lateness, a priority arrival or more than keeping itself costs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "test_util.h"
#include "uam_scheduler/rta_stability.h"

using namespace uam_scheduler;

namespace
{
constexpr double kTol_s = 1e-9;  // kept RTAs are copied, not recomputed

/// A wingless arrival that may land until 10000 s.
Arrival wingless(const std::string& id, double eta_s, double earliest_s)
{
  return test::arrival(id, VehicleClass::Wingless, eta_s, earliest_s, 10000.0);
}

/// Expanded ops, 4 pads: MF1 separation max(45 s, t_v / 4) = 45 s, a pad busy until landed.
SeparationRules fourPads()
{
  SeparationRules rules;
  rules.mode = OperationsMode::EarlyExpanded;
  rules.num_pads = 4;
  return rules;
}

/// Seeded Poisson traffic (ETAs uniform in [0, window]), windows per docs/scheduling.md.
std::vector<Arrival> poisson(int count, double window_s, uint32_t seed)
{
  return test::poissonInstance(count, window_s, seed);
}

SolverOptions ilsTa()
{
  SolverOptions o;
  o.method = Method::IlsTa;
  o.window_k = 3;
  return o;
}

/// Current slots taken from a schedule of the same arrivals.
std::vector<CurrentSlot> slotsOf(const Schedule& s, int n)
{
  std::vector<CurrentSlot> out(n);
  for (const Assignment& as : s.assignments)
  {
    CurrentSlot& c = out[as.arrival_index];
    c.assigned = true;
    c.rta_s = as.rta_s;
    c.pad = as.pad;
    c.status = as.status;
  }
  return out;
}

std::vector<double> rtas(const Schedule& s, int n)
{
  std::vector<double> out(n, 0.0);
  for (const Assignment& as : s.assignments)
    out[as.arrival_index] = as.rta_s;
  return out;
}

RtaHysteresisSettings threshold(double seconds)
{
  RtaHysteresisSettings h;
  h.threshold_s = seconds;
  return h;
}

// Emergent ops, one pad, three wingless arrivals: a chain 173 s apart starting at a's earliest time.
std::vector<Arrival> chain(double first_earliest_s)
{
  return { wingless("a", first_earliest_s, first_earliest_s), wingless("b", 150.0, 120.0),
           wingless("c", 160.0, 130.0) };
}
}  // namespace

// Threshold 0: exactly the plain schedule (every RTA and pad, tolerance 1e-9 s).
TEST(RtaHysteresis, OffIsThePlainSchedule)
{
  const Problem p0 = buildProblem(poisson(30, 3600.0, 4), fourPads());
  const Schedule previous = solve(p0, ilsTa());
  Problem p1 = p0;
  for (Arrival& a : p1.arrivals)
    a.earliest_s += 7.0;  // every earliest time 7 s later
  const Schedule plain = solve(p1, ilsTa());
  RtaHysteresisReport report;
  const Schedule s = solveWithRtaHysteresis(p1, ilsTa(), slotsOf(previous, p1.size()), threshold(0.0), &report);
  ASSERT_EQ(s.assignments.size(), plain.assignments.size());
  for (size_t k = 0; k < s.assignments.size(); ++k)
  {
    EXPECT_EQ(s.assignments[k].arrival_index, plain.assignments[k].arrival_index);
    EXPECT_NEAR(s.assignments[k].rta_s, plain.assignments[k].rta_s, kTol_s);
    EXPECT_EQ(s.assignments[k].pad, plain.assignments[k].pad);
  }
  EXPECT_FALSE(report.kept);
  EXPECT_EQ(report.candidates_kept, 0);
}

// The chain could move 8 s earlier (a's earliest time moved from 100 s to 92 s): with a 10 s
// threshold all three keep their slots (100, 273, 446 s); with 5 s all three move.
TEST(RtaHysteresis, SmallDriftKeepsTheSlotsLargerMoves)
{
  SeparationRules rules;  // emergent, one pad: wingless leader 173 s
  const Problem p0 = buildProblem(chain(100.0), rules);
  const Schedule previous = solve(p0, ilsTa());
  ASSERT_EQ(rtas(previous, 3), (std::vector<double>{ 100.0, 273.0, 446.0 }));
  const Problem p1 = buildProblem(chain(92.0), rules);
  const std::vector<CurrentSlot> current = slotsOf(previous, 3);

  RtaHysteresisReport report;
  const Schedule kept = solveWithRtaHysteresis(p1, ilsTa(), current, threshold(10.0), &report);
  EXPECT_TRUE(report.kept);
  EXPECT_EQ(report.candidates_kept, 3);
  EXPECT_EQ(report.moved, 0);
  const std::vector<double> r = rtas(kept, 3);
  EXPECT_NEAR(r[0], 100.0, kTol_s);
  EXPECT_NEAR(r[1], 273.0, kTol_s);
  EXPECT_NEAR(r[2], 446.0, kTol_s);
  EXPECT_LE(maxViolation(p1, kept), 1e-6);
  EXPECT_NEAR(kept.makespan_s, 446.0, kTol_s);  // 8 s later than the candidate: what keeping costs

  const Schedule moved = solveWithRtaHysteresis(p1, ilsTa(), current, threshold(5.0), &report);
  EXPECT_FALSE(report.kept);
  EXPECT_EQ(report.moved, 3);
  const std::vector<double> m = rtas(moved, 3);
  EXPECT_NEAR(m[0], 92.0, 1e-6);
  EXPECT_NEAR(m[1], 265.0, 1e-6);
  EXPECT_NEAR(m[2], 438.0, 1e-6);
}

// A slot the aircraft can no longer reach (earliest time now after it) is never kept, and keeping
// the others must not push it far back: a's earliest time moves 8 s later, b and c would keep
// theirs only by sending a behind them (makespan 446 -> 619 s), so the candidate is used.
TEST(RtaHysteresis, UnreachableSlotMovesAndTheChainFollows)
{
  SeparationRules rules;
  const Problem p0 = buildProblem(chain(100.0), rules);
  const Schedule previous = solve(p0, ilsTa());
  const Problem p1 = buildProblem(chain(108.0), rules);
  RtaHysteresisReport report;
  const Schedule s = solveWithRtaHysteresis(p1, ilsTa(), slotsOf(previous, 3), threshold(60.0), &report);
  EXPECT_EQ(report.candidates_kept, 2);  // b and c (a's slot 100 s < its earliest 108 s)
  EXPECT_FALSE(report.kept);
  const std::vector<double> r = rtas(s, 3);
  EXPECT_NEAR(r[0], 108.0, 1e-6);
  EXPECT_NEAR(r[1], 281.0, 1e-6);
  EXPECT_NEAR(r[2], 454.0, 1e-6);
  EXPECT_LE(maxViolation(p1, s), 1e-6);
}

// Expanded ops, 4 pads: one aircraft (x) would be re-sequenced three slots back and the three it
// passes would move one slot (45 s) earlier, on other pads. With a 60 s threshold those three keep
// their slots and x its own (it fits nowhere else earlier): nothing moves, makespan unchanged.
TEST(RtaHysteresis, LeapfrogOfOneAircraftIsSuppressed)
{
  const SeparationRules rules = fourPads();
  std::vector<Arrival> v = { wingless("x", 100.0, 100.0), wingless("p", 110.0, 110.0), wingless("q", 120.0, 120.0),
                             wingless("r", 130.0, 130.0) };
  const Problem p0 = buildProblem(v, rules);
  const Schedule previous = solve(p0, ilsTa());
  ASSERT_EQ(rtas(previous, 4), (std::vector<double>{ 100.0, 145.0, 190.0, 235.0 }));
  // x now reports a later earliest time (it has been absorbing delay): the plain schedule puts it last.
  v[0].earliest_s = 200.0;
  v[0].eta_s = 200.0;
  const Problem p1 = buildProblem(v, rules);
  const Schedule plain = solve(p1, ilsTa());
  EXPECT_NEAR(plain.makespan_s, 245.0, 1e-6);  // p, q, r 35 s earlier (110, 155, 200 s), x at 200 or 245 s
  // x's slot (100 s) is before its new earliest time, so x must move; p, q, r keep theirs and x
  // goes behind r: 35 s later than in the plain schedule, within the 60 s threshold.
  RtaHysteresisReport report;
  const Schedule s = solveWithRtaHysteresis(p1, ilsTa(), slotsOf(previous, 4), threshold(60.0), &report);
  EXPECT_TRUE(report.kept);
  const std::vector<double> r = rtas(s, 4);
  EXPECT_NEAR(r[1], 145.0, kTol_s);
  EXPECT_NEAR(r[2], 190.0, kTol_s);
  EXPECT_NEAR(r[3], 235.0, kTol_s);
  EXPECT_NEAR(r[0], 280.0, 1e-6);  // x after r (235 + 45 s)
  EXPECT_EQ(report.moved, 1);
  EXPECT_LE(maxViolation(p1, s), 1e-6);
  EXPECT_LE(s.makespan_s, plain.makespan_s + 60.0);
}

// Keeping slots must not make anybody LATE who is not LATE in the plain schedule, however large the
// threshold: a's earliest time moves 8 s later and it must land by 200 s; keeping b and c (273,
// 446 s) would send a behind them (619 s, LATE), so the plain schedule (108, 281, 454 s) is used.
TEST(RtaHysteresis, NeverMoreLateness)
{
  SeparationRules rules;
  const Problem p0 = buildProblem(chain(100.0), rules);
  const Schedule previous = solve(p0, ilsTa());
  std::vector<Arrival> v = chain(108.0);
  v[0].latest_s = 200.0;
  const Problem p1 = buildProblem(v, rules);
  RtaHysteresisReport report;
  const Schedule s = solveWithRtaHysteresis(p1, ilsTa(), slotsOf(previous, 3), threshold(1000.0), &report);
  EXPECT_EQ(report.candidates_kept, 2);
  EXPECT_FALSE(report.kept);
  EXPECT_EQ(s.num_late, 0);
  EXPECT_NEAR(s.total_lateness_s, 0.0, 1e-9);
  EXPECT_NEAR(rtas(s, 3)[0], 108.0, 1e-6);
  EXPECT_LE(maxViolation(p1, s), 1e-6);
}

// A new priority arrival gets the same slot as without the hysteresis (the earliest it can reach):
// a could keep its slot (100 s; the plain schedule has it at 95 s), but then the priority arrival
// m (earliest 270 s) could land only at 273 s, so a moves.
TEST(RtaHysteresis, PriorityArrivalIsNotBlockedByKeptSlots)
{
  SeparationRules rules;
  const Problem p0 = buildProblem(chain(100.0), rules);
  const Schedule previous = solve(p0, ilsTa());
  std::vector<Arrival> v = chain(95.0);
  Arrival prio = test::arrival("m", VehicleClass::Winged, 270.0, 270.0, 10000.0);
  prio.priority = 1;
  v.push_back(prio);
  const Problem p1 = buildProblem(v, rules);
  std::vector<CurrentSlot> current = slotsOf(previous, 3);
  current.push_back(CurrentSlot());  // new
  const Schedule plain = solve(p1, ilsTa());
  const Schedule s = solveWithRtaHysteresis(p1, ilsTa(), current, threshold(60.0));
  EXPECT_NEAR(rtas(plain, 4)[3], 270.0, 1e-6);
  EXPECT_NEAR(rtas(s, 4)[3], 270.0, 1e-6);
  EXPECT_NEAR(rtas(s, 4)[0], 95.0, 1e-6);
  EXPECT_LE(maxViolation(p1, s), 1e-6);
}

// Dynamic run on Poisson traffic (expanded, 4 pads, 40 arrivals in 30 min, seed 11), as the node
// sees it: 60 reschedules, each after one aircraft (chosen at random, fixed seed) reports an earliest
// time moved by -30..+30 s. Every schedule meets every separation and earliest time (tolerance
// 1e-6 s), has no more lateness than the plain one and a makespan at most 60 s later; with a 60 s
// threshold the other aircraft change RTA or pad less often than without (measured: 26 against 39;
// what remains are chains at capacity that must follow a reporting aircraft whose slot now lies
// before its earliest time, where keeping them would make it LATE or cost more than 60 s).
TEST(RtaHysteresis, DynamicRunKeepsSeparationAndReducesChanges)
{
  const SeparationRules rules = fourPads();
  const std::vector<Arrival> base = poisson(40, 1800.0, 11);
  int changes[2] = { 0, 0 };
  for (int variant = 0; variant < 2; ++variant)
  {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> drift(-30.0, 30.0);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(base.size()) - 1);
    std::vector<Arrival> v = base;
    const Problem p0 = buildProblem(v, rules);
    std::vector<CurrentSlot> current = slotsOf(solve(p0, ilsTa()), p0.size());
    for (int round = 0; round < 60; ++round)
    {
      const int reporter = pick(rng);
      Arrival& a = v[reporter];
      a.earliest_s = std::max(0.0, a.earliest_s + drift(rng));
      a.latest_s = std::max(a.latest_s, a.earliest_s);
      const Problem p = buildProblem(v, rules);
      const Schedule plain = solve(p, ilsTa());
      const Schedule s = solveWithRtaHysteresis(p, ilsTa(), current, threshold(variant == 0 ? 0.0 : 60.0));
      ASSERT_LE(maxViolation(p, s), 1e-6) << "round " << round;
      EXPECT_LE(s.total_lateness_s, plain.total_lateness_s + 1e-6) << "round " << round;
      EXPECT_LE(s.num_late, plain.num_late) << "round " << round;
      EXPECT_LE(s.makespan_s, plain.makespan_s + 60.0 + 1e-6) << "round " << round;
      const std::vector<CurrentSlot> next = slotsOf(s, p.size());
      for (int i = 0; i < p.size(); ++i)  // collateral changes: aircraft other than the reporting one
        if (i != reporter && (std::fabs(next[i].rta_s - current[i].rta_s) > 1e-6 || next[i].pad != current[i].pad))
          ++changes[variant];
      current = next;
    }
  }
  EXPECT_GT(changes[0], 0);
  EXPECT_LT(changes[1], changes[0]) << "without " << changes[0] << ", with " << changes[1];
}

// Wrong number of current slots is an input error naming both sizes.
TEST(RtaHysteresis, SlotCountMismatchIsAnError)
{
  SeparationRules rules;
  const Problem p = buildProblem(chain(100.0), rules);
  try
  {
    solveWithRtaHysteresis(p, ilsTa(), std::vector<CurrentSlot>(2), threshold(10.0));
    FAIL() << "no error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("2 current slots for 3 arrivals"), std::string::npos) << e.what();
  }
}
