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
