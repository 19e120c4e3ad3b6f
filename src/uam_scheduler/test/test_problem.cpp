// Problem building, validation (errors name the row) and time windows.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_util.h"
#include "uam_scheduler/problem.h"

using namespace uam_scheduler;

using test::arrival;

TEST(Problem, EmergentSeparationIsLeaderDescentTime)
{
  SeparationRules rules;
  const Problem p = buildProblem({ arrival("w", VehicleClass::Winged, 0, 0, 100),
                                   arrival("m", VehicleClass::Wingless, 10, 5, 100) },
                                 rules);
  EXPECT_DOUBLE_EQ(p.sepSamePad(0, 1), 151.0);
  EXPECT_DOUBLE_EQ(p.sepSamePad(1, 0), 173.0);
  EXPECT_DOUBLE_EQ(p.max_separation_s, 173.0);
}

TEST(Problem, ExpandedSeparationIsMaxOfMinSepAndDescentOverPads)
{
  SeparationRules rules;
  rules.mode = OperationsMode::EarlyExpanded;
  rules.num_pads = 3;
  const Problem p = buildProblem({ arrival("w", VehicleClass::Winged, 0, 0, 100),
                                   arrival("m", VehicleClass::Wingless, 10, 5, 100) },
                                 rules);
  EXPECT_DOUBLE_EQ(p.sepAny(0, 1), std::max(45.0, 151.0 / 3));
  EXPECT_DOUBLE_EQ(p.sepAny(1, 0), std::max(45.0, 173.0 / 3));
  EXPECT_DOUBLE_EQ(p.sepSamePad(0, 1), 151.0);  // pad busy until landed (+ clear time 0)
  rules.num_pads = 2;
  const Problem p2 = buildProblem(p.arrivals, rules);
  EXPECT_DOUBLE_EQ(p2.sepAny(1, 0), 86.5);
}

TEST(Problem, MalformedInputNamesTheRow)
{
  SeparationRules rules;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expectError = [&](std::vector<Arrival> arrivals, const std::string& fragment) {
    try
    {
      buildProblem(arrivals, rules);
      ADD_FAILURE() << "no error for " << fragment;
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const Arrival ok = arrival("a", VehicleClass::Winged, 10, 5, 100);
  expectError({ ok, arrival("b", VehicleClass::Winged, nan, 5, 100) }, "row 2 (id 'b'): eta is not a finite");
  expectError({ ok, arrival("b", VehicleClass::Winged, 10, -1, 100) }, "row 2 (id 'b'): earliest is negative");
  expectError({ ok, arrival("b", VehicleClass::Winged, 10, 50, 40) }, "row 2 (id 'b'): earliest (50");
  expectError({ ok, arrival("a", VehicleClass::Winged, 10, 5, 100) }, "row 2 (id 'a'): duplicate id");
  Arrival bad_class = ok;
  bad_class.id = "c";
  bad_class.vehicle_class = static_cast<VehicleClass>(7);
  expectError({ ok, bad_class }, "row 2 (id 'c'): unknown vehicle class");
  EXPECT_THROW(parseVehicleClass("glider"), std::invalid_argument);
}

TEST(Problem, MissingTimeWindowsFollowSpec)
{
  std::vector<Arrival> a{ arrival("a01", VehicleClass::Wingless, 17.92, NAN, NAN),
                          arrival("a02", VehicleClass::Winged, 117.39, NAN, 2000) };
  TimeWindowSettings tw;
  computeMissingTimeWindows(a, tw);
  EXPECT_NEAR(a[0].earliest_s, 14.94, 0.01);  // emergent_12.csv row a01 (V_cruise/VMO = 100/120)
  EXPECT_NEAR(a[1].earliest_s, 73.37, 0.01);  // row a02 (0.625)
  EXPECT_GE(a[0].latest_s - a[0].eta_s, 900.0);
  EXPECT_LE(a[0].latest_s - a[0].eta_s, 1200.0);
  EXPECT_DOUBLE_EQ(a[1].latest_s, 2000.0);  // given: kept
  std::vector<Arrival> b{ arrival("a01", VehicleClass::Wingless, 17.92, NAN, NAN) };
  computeMissingTimeWindows(b, tw);
  EXPECT_DOUBLE_EQ(b[0].latest_s, a[0].latest_s);  // deterministic per (seed, id)
}

TEST(Problem, ClassRuleStorageIsLinearInArrivals)
{
  // 10,000 arrivals alternating class: a dense pair matrix would hold 2e8 values (1.6 GB).
  std::vector<Arrival> arrivals;
  const int n = 10000;
  for (int i = 0; i < n; ++i)
    arrivals.push_back(arrival("a" + std::to_string(i), i % 2 ? VehicleClass::Winged : VehicleClass::Wingless,
                               90.0 * i, 80.0 * i, 90.0 * i + 3600.0));
  SeparationRules rules;
  rules.mode = OperationsMode::EarlyExpanded;
  rules.num_pads = 2;
  const Problem p = buildProblem(arrivals, rules);
  // Per arrival: its group and descent time; per class pair: two separations.
  EXPECT_LE(p.separationStorageSize(), static_cast<size_t>(2 * n + 2 * kNumVehicleClasses * kNumVehicleClasses));
  EXPECT_EQ(p.num_groups, kNumVehicleClasses);
  // The accessors still answer for every pair: leader wingless 173 s / 2 pads, winged 151 s / 2.
  EXPECT_DOUBLE_EQ(p.sepAny(0, n - 1), 86.5);
  EXPECT_DOUBLE_EQ(p.sepAny(n - 1, 0), 75.5);
  EXPECT_DOUBLE_EQ(p.sepSamePad(2, 4), 173.0);
  EXPECT_DOUBLE_EQ(p.sepSamePad(4, 4), 0.0);  // no separation from itself
  EXPECT_DOUBLE_EQ(p.max_separation_s, 173.0);
  // Two classes: every arrival of a class is interchangeable with the others of that class.
  EXPECT_EQ(p.separation_class[0], p.separation_class[n - 2]);
  EXPECT_EQ(p.separation_class[1], p.separation_class[n - 1]);
  EXPECT_NE(p.separation_class[0], p.separation_class[1]);
}

TEST(Problem, SingleArrivalOfAClassHasNoSelfSeparation)
{
  // Matrix rules with a large winged-after-winged entry: with one winged arrival that entry
  // binds no pair, so it is not the largest separation.
  SeparationRules rules;
  rules.mode = OperationsMode::Matrix;
  rules.matrix_s[1][1] = 500.0;
  const Problem p = buildProblem({ arrival("w", VehicleClass::Winged, 0, 0, 1000),
                                   arrival("m", VehicleClass::Wingless, 10, 5, 1000) },
                                 rules);
  EXPECT_DOUBLE_EQ(p.max_separation_s, 173.0);
}

TEST(Problem, PairwiseSeparationsHaveADocumentedLimit)
{
  Problem p;
  p.arrivals.resize(kMaxPairwiseArrivals + 1);
  try
  {
    p.setPairwiseSeparations();
    FAIL() << "expected InputError";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("limited to " + std::to_string(kMaxPairwiseArrivals)), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(p.group_sep_any_s.empty());
}

TEST(Problem, MaxViolationFindsNonAdjacentSamePadPairs)
{
  // Three pads, expanded ops: MF1 separation max(45, 173/3) = 57.67 s, same pad 173 s (wingless).
  SeparationRules rules;
  rules.mode = OperationsMode::EarlyExpanded;
  rules.num_pads = 3;
  const Problem p = buildProblem({ arrival("a", VehicleClass::Wingless, 0, 0, 5000),
                                   arrival("b", VehicleClass::Wingless, 0, 0, 5000),
                                   arrival("c", VehicleClass::Wingless, 0, 0, 5000) },
                                 rules);
  Schedule s;
  const double rta[] = { 0.0, 60.0, 180.0 };
  const int pad[] = { 0, 1, 0 };
  for (int i = 0; i < 3; ++i)
  {
    Assignment as;
    as.arrival_index = i;
    as.rta_s = rta[i];
    as.pad = pad[i];
    s.assignments.push_back(as);
  }
  EXPECT_DOUBLE_EQ(maxViolation(p, s), 0.0);  // a -> c on pad 0: 180 s >= 173 s
  s.assignments[2].rta_s = 120.0;  // neighbours 60 s apart (>= 57.67 s), a -> c 53 s short on pad 0
  EXPECT_DOUBLE_EQ(maxViolation(p, s), 53.0);
  s.assignments[2].rta_s = 110.0;  // b -> c 7.67 s short, a -> c 63 s short
  EXPECT_DOUBLE_EQ(maxViolation(p, s), 63.0);
}
