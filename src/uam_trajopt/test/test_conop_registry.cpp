// CONOPs and vehicle types by registration (conop.h, arrival_model.h): the built-in tables, unknown
// numbers and types, and a toy CONOP registered here through the public registry and planned by
// TrajectoryPlanner like a built-in one.
#include <gtest/gtest.h>
#include <uam_trajopt/arrival_model.h>
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>
#include <uam_trajopt/trajectory_planner.h>

#include "ehang_request.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using namespace uam_trajopt;
using uam_trajopt_test::ehang;

/// Toy CONOP 6: level cruise at a free speed to a stop above the vertiport, a hover there at cruise
/// altitude of free duration, then the minimum-energy vertical descent. With the hover at zero
/// duration it is CONOP 3 (guessed as such, so on CONOP 3's mesh), so its optimum lies between
/// CONOP 0 (the relaxation of all) and CONOP 3.
class HoverAtAltitudeConop : public ConopBuilder
{
public:
  int number() const override { return 6; }
  std::string name() const override { return "hover-at-altitude"; }
  std::string summary() const override { return "free-speed cruise, hover above the pad, vertical descent"; }
  std::string badRequest(const MultirotorConopCheck& check) const override { return check.levelCruiseRule(); }
  bool needsVerticalDescent() const override { return true; }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    const MultirotorMission& m = kit.mission();
    const double cruise_s = std::max(60.0, kit.totalTime_s() - m.vertical_descent_s);  // guess: no hover
    kit.addCruise(MultirotorSegment::LevelFree, m.distance_m, 0.0, cruise_s);
    kit.addPadHover(m.initial_altitude_m, kit.totalTime_s() - cruise_s - m.vertical_descent_s);
    kit.addVerticalDescent();
    FlightOcp f = kit.assemble();
    MultirotorConopKit::stopAboveVertiport(f, 0, m);
    return f;
  }
};

PlannerOptions withToyConop()
{
  auto conops = std::make_shared<ConopRegistry>();
  registerBuiltinConops(*conops);
  conops->add(std::make_shared<HoverAtAltitudeConop>());
  PlannerOptions options;
  options.conops = conops;
  return options;
}

TEST(ConopRegistry, ListsTheBuiltinConopsZeroToFiveWithNames)
{
  const std::shared_ptr<const ConopRegistry> conops = builtinConops();
  EXPECT_EQ(conops->numbers(), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  const std::vector<std::string> names = {"free",           "descent-absorbs", "fixed-tod",
                                          "cruise-absorbs", "hover-absorbs",   "split"};
  for (int n = 0; n <= 5; ++n)
  {
    ASSERT_NE(conops->find(n), nullptr) << n;
    EXPECT_EQ(conops->find(n)->number(), n);
    EXPECT_EQ(conops->find(n)->name(), names[n]);
    EXPECT_FALSE(conops->find(n)->summary().empty()) << n;
  }
  EXPECT_EQ(conops->find(6), nullptr);
  EXPECT_EQ(conops->find(-1), nullptr);
  EXPECT_EQ(conops->listing(), "0 free, 1 descent-absorbs, 2 fixed-tod, 3 cruise-absorbs, 4 hover-absorbs, 5 split");
  // the CONOPs that need the minimum-energy vertical descent / the earliest arrival first
  for (int n = 0; n <= 5; ++n)
  {
    EXPECT_EQ(conops->find(n)->needsVerticalDescent(), n == 3 || n == 4) << n;
    EXPECT_EQ(conops->find(n)->earliestArrivalFirst(), n == 2 || n == 5) << n;
  }
}

TEST(ConopRegistry, RefusesNullAndTakenNumbers)
{
  ConopRegistry conops;
  registerBuiltinConops(conops);
  EXPECT_THROW(conops.add(nullptr), std::invalid_argument);
  try
  {
    registerBuiltinConops(conops);
    FAIL() << "registering CONOP 0 twice must throw";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("CONOP 0"), std::string::npos) << e.what();
  }
}

TEST(ConopRegistry, UnknownConopIsBadRequestListingTheRegisteredOnes)
{
  const TrajectoryPlanner builtin{PlannerOptions()};
  const TrajectoryResult res = builtin.plan(ehang(6, 1500));
  EXPECT_EQ(res.status, PlanStatus::BadRequest);
  EXPECT_NE(res.message.find("conop 6"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find(builtinConops()->listing()), std::string::npos) << res.message;
  EXPECT_EQ(res.iterations, 0);  // answered before any solve

  const PlannerOptions toy = withToyConop();
  EXPECT_EQ(validateRequest(ehang(6, 1500), toy), "");
  const std::string bad = validateRequest(ehang(7, 1500), toy);
  EXPECT_NE(bad.find("conop 7"), std::string::npos) << bad;
  EXPECT_NE(bad.find("6 hover-at-altitude"), std::string::npos) << bad;
  EXPECT_NE(bad.find("0 free"), std::string::npos) << bad;
}

// The toy CONOP, registered above, plans like a built-in one: optimal, on time at the fix, its
// phases in order, the vertical descent of CONOP 3 (the same cached sub-problem), and its energy
// between CONOP 0 (which relaxes it) and CONOP 3 (which it relaxes), within 0.1 %.
TEST(ConopRegistry, ToyConopPlansThroughThePlanner)
{
  const TrajectoryPlanner planner{withToyConop()};
  const double rta_s = 1500.0;
  const TrajectoryResult toy = planner.plan(ehang(6, rta_s));
  ASSERT_EQ(toy.status, PlanStatus::Optimal) << toy.message;
  ASSERT_EQ(toy.phases.size(), 3u);
  EXPECT_EQ(toy.phases[0].phase, FlightPhase::Cruise);
  EXPECT_EQ(toy.phases[1].phase, FlightPhase::Hover);
  EXPECT_EQ(toy.phases[2].phase, FlightPhase::Descent);
  double total_s = 0.0;
  for (const PhaseSummary& p : toy.phases)
    total_s += p.duration_s;
  EXPECT_NEAR(total_s, rta_s, 1e-6);
  ASSERT_FALSE(toy.profile.empty());
  EXPECT_NEAR(toy.profile.back().t, rta_s, 1e-6);
  EXPECT_NEAR(toy.profile.back().x, 20000.0, 1e-6);  // the vertical descent holds x at the pad
  EXPECT_NEAR(toy.profile.back().h, 5.0, 1e-6);
  EXPECT_LE(toy.reintegration_error_altitude_m, 2.0);
  EXPECT_LE(toy.reintegration_error_distance_m, 0.01 * 20000.0);

  const TrajectoryResult free = planner.plan(ehang(0, rta_s));
  const TrajectoryResult cruise_absorbs = planner.plan(ehang(3, rta_s));
  ASSERT_EQ(free.status, PlanStatus::Optimal) << free.message;
  ASSERT_EQ(cruise_absorbs.status, PlanStatus::Optimal) << cruise_absorbs.message;
  EXPECT_GE(toy.energy_J, free.energy_J * (1.0 - 1e-3));
  EXPECT_LE(toy.energy_J, cruise_absorbs.energy_J * (1.0 + 1e-3));
  EXPECT_NEAR(toy.phases[2].duration_s, cruise_absorbs.phases[1].duration_s, 1e-6);
}

TEST(ArrivalModelRegistry, BuiltinTypesAndAVehicleTypeWithoutModelIsUnknownVehicle)
{
  const std::shared_ptr<const ArrivalModelRegistry> models = builtinArrivalModels();
  EXPECT_EQ(models->listing(), "multirotor, tiltwing");
  ASSERT_NE(models->find("multirotor"), nullptr);
  EXPECT_EQ(models->find("multirotor")->type(), "multirotor");
  EXPECT_EQ(models->find("no_such_type"), nullptr);

  PlannerOptions options;
  options.arrival_models = std::make_shared<ArrivalModelRegistry>();  // no model at all
  const TrajectoryResult res = TrajectoryPlanner(options).plan(ehang(1, 1500));
  EXPECT_EQ(res.status, PlanStatus::UnknownVehicle);
  EXPECT_NE(res.message.find("'multirotor'"), std::string::npos) << res.message;
  EXPECT_EQ(res.iterations, 0);
}
}  // namespace
