// Where the delay waits (docs/conops.md "Where the delay waits"): in the cruise, the descent or a hold at cruise
// altitude, never in a hover low over the pad, for every EHang CONOP at every grid RTA and for the Vahana.
#include <gtest/gtest.h>
#include <uam_trajopt/trajectory_planner.h>

#include "ehang_request.h"

#include <cmath>
#include <map>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

namespace
{
using namespace uam_trajopt;

/// One request: vehicle, CONOP (EHang) and RTA [s].
struct DelayCase
{
  std::string vehicle;
  int conop;
  double rta_s;
};

std::ostream& operator<<(std::ostream& os, const DelayCase& c)
{
  return os << c.vehicle << " CONOP " << c.conop << " RTA " << c.rta_s << " s";
}

TrajectoryRequest requestOf(const DelayCase& c)
{
  if (c.vehicle == "ehang184")
    return uam_trajopt_test::ehang(c.conop, c.rta_s);
  TrajectoryRequest r;  // as test_tiltwing.cpp: constant cruise at the nominal speed (45.5 m/s)
  r.vehicle_type = c.vehicle;
  r.time_to_arrival_s = c.rta_s;
  r.cruise_mode = static_cast<int>(CruiseMode::ConstantSpeed);
  return r;
}

const TrajectoryPlanner& planner()
{
  static const TrajectoryPlanner p{PlannerOptions()};
  return p;
}

/// Each case solved once per test binary by one planner (its sub-problem caches shared).
const TrajectoryResult& resultOf(const DelayCase& c)
{
  static std::map<std::tuple<std::string, int, double>, TrajectoryResult> results;
  const auto key = std::make_tuple(c.vehicle, c.conop, c.rta_s);
  auto it = results.find(key);
  if (it == results.end())
    it = results.emplace(key, planner().plan(requestOf(c))).first;
  return it->second;
}

// The criterion. A sample is "stopped low" when the ground speed is below 0.5 m/s, |V_h| below 0.2 m/s and the
// altitude more than 2 m below the start (cruise) altitude. The time between two consecutive output samples that
// are both stopped low is hover time below cruise altitude. A final descent needs some of it only for its flare:
// it ends at rest at the fix, and its last approach to rest is stopped low by this definition. The fixed-TOD
// descent's flare lasts at most 20 s (MultirotorConopKit::kFlareMax_s) (its glide keeps >= 1 m/s), and the
// optimizer may spend that flare nearly stopped (18 s in ISA air, where a hover low is cheaper); the vertical
// descents of CONOPs 3 and 4 and the Vahana settle within a few seconds. 20 s is far below the hovers over the
// pad that fixed-TOD CONOPs with a hover phase at the fix fly (CONOP 2 at 1380 s: 49 s; CONOP 5 at 1500 s: 74 s).
constexpr double kStoppedSpeed_mps = 0.5, kStoppedVerticalSpeed_mps = 0.2, kBelowCruise_m = 2.0;
constexpr double kFlareAllowance_s = 20.0;

double hoverBelowCruiseAltitude_s(const TrajectoryResult& r)
{
  const double cruise_h = r.profile.front().h;
  auto stoppedLow = [&](const ProfilePoint& p) {
    return std::fabs(p.vx) < kStoppedSpeed_mps && std::fabs(p.vh) < kStoppedVerticalSpeed_mps &&
           p.h < cruise_h - kBelowCruise_m;
  };
  double low_s = 0.0;
  for (size_t i = 1; i < r.profile.size(); ++i)
    if (stoppedLow(r.profile[i - 1]) && stoppedLow(r.profile[i]))
      low_s += r.profile[i].t - r.profile[i - 1].t;
  return low_s;
}

/// Time the output spends stopped (the same speed limits) within 2 m of the cruise altitude [s].
double hoverAtCruiseAltitude_s(const TrajectoryResult& r)
{
  const double cruise_h = r.profile.front().h;
  auto stoppedHigh = [&](const ProfilePoint& p) {
    return std::fabs(p.vx) < kStoppedSpeed_mps && std::fabs(p.vh) < kStoppedVerticalSpeed_mps &&
           p.h >= cruise_h - kBelowCruise_m;
  };
  double high_s = 0.0;
  for (size_t i = 1; i < r.profile.size(); ++i)
    if (stoppedHigh(r.profile[i - 1]) && stoppedHigh(r.profile[i]))
      high_s += r.profile[i].t - r.profile[i - 1].t;
  return high_s;
}

class DelayPlacement : public ::testing::TestWithParam<DelayCase>
{
};

TEST_P(DelayPlacement, NoHoverBelowCruiseAltitudeBeyondTheFlare)
{
  const DelayCase& c = GetParam();
  const TrajectoryResult& r = resultOf(c);
  if (r.status == PlanStatus::InfeasibleRta)
  {
    EXPECT_TRUE(std::isfinite(r.earliest_feasible_arrival_s)) << c;
    EXPECT_GT(r.earliest_feasible_arrival_s, c.rta_s) << c;
    return;
  }
  ASSERT_EQ(r.status, PlanStatus::Optimal) << c << ": " << r.message;
  ASSERT_GT(r.profile.size(), 2u) << c;
  EXPECT_NEAR(r.profile.back().t, c.rta_s, 1e-6) << c;
  EXPECT_LE(hoverBelowCruiseAltitude_s(r), kFlareAllowance_s) << c;
}

// The fixed-TOD CONOPs cannot absorb a late RTA in their descent: at 30 min the delay beyond the fastest descent
// (about 470 s for CONOP 2, 220 s for CONOP 5) is waited stopped at cruise altitude.
TEST(DelayPlacement, FixedTodConopsHoldLateDelayAtCruiseAltitude)
{
  for (int conop : {2, 5})
  {
    const DelayCase c{"ehang184", conop, 1800.0};
    const TrajectoryResult& r = resultOf(c);
    ASSERT_EQ(r.status, PlanStatus::Optimal) << c << ": " << r.message;
    EXPECT_GT(hoverAtCruiseAltitude_s(r), 100.0) << c;
    EXPECT_NEAR(hoverAtCruiseAltitude_s(r), r.phaseDuration(FlightPhase::Hover), 5.0) << c;
  }
}

// CONOP 5 holds at 1800 s but not at 1380 s (its descent's share of the delay, 30 s, the slower glide absorbs):
// a warm start from one answer for the other RTA has other phases, and still reaches the cold optimum (0.1 %).
TEST(DelayPlacement, WarmStartAcrossTheHoldThresholdReachesTheColdOptimum)
{
  const TrajectoryResult& hold = resultOf({"ehang184", 5, 1800.0});
  const TrajectoryResult& glide = resultOf({"ehang184", 5, 1380.0});
  ASSERT_EQ(hold.status, PlanStatus::Optimal) << hold.message;
  ASSERT_EQ(glide.status, PlanStatus::Optimal) << glide.message;
  ASSERT_NE(hold.phases.size(), glide.phases.size());
  for (const auto& [from, to] : {std::make_pair(&hold, &glide), std::make_pair(&glide, &hold)})
  {
    const double rta = to->profile.back().t;
    const TrajectoryResult warm = planner().plan(uam_trajopt_test::ehang(5, rta), from);
    ASSERT_EQ(warm.status, PlanStatus::Optimal) << rta << " s: " << warm.message;
    EXPECT_NEAR(warm.energy_J, to->energy_J, 1e-3 * to->energy_J) << rta << " s";
    EXPECT_EQ(warm.phases.size(), to->phases.size()) << rta << " s";
  }
}

std::vector<DelayCase> allCases()
{
  std::vector<DelayCase> cases;
  for (int conop = 0; conop <= 5; ++conop)
    for (double rta : {1260.0, 1380.0, 1500.0, 1680.0, 1800.0})
      cases.push_back({"ehang184", conop, rta});
  cases.push_back({"vahana", 0, 1500.0});
  cases.push_back({"vahana", 0, 2400.0});  // 1100 s of cruise: most of the delay waits in the hold
  return cases;
}

std::string caseName(const ::testing::TestParamInfo<DelayCase>& info)
{
  return info.param.vehicle + "_conop" + std::to_string(info.param.conop) + "_rta" +
         std::to_string(static_cast<int>(info.param.rta_s));
}

INSTANTIATE_TEST_SUITE_P(GridRtas, DelayPlacement, ::testing::ValuesIn(allCases()), caseName);
}  // namespace
