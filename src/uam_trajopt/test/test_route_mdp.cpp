// Decision-step route planner (route_mdp.h, docs/lateral_route.md "MDP planner"): reaches the fix, never enters a
// no-fly zone, energy against the lateral OCP's optimum on the same wind, separation between aircraft planned
// together. EHang 184 at 500 m (ISA).
#include <gtest/gtest.h>

#include <uam_trajopt/route_mdp.h>
#include <uam_vehicle_models/vehicle.h>
#include <uam_vehicle_models/wind_config.h>

#include <cmath>

#include "ehang_request.h"
#include <string>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;

const um::MultirotorModel& ehang() { return uam_trajopt_test::ehangModelFromConfig(); }

HorizontalWindField windFile(const std::string& name)
{
  return horizontalWindAt(um::loadWindField(um::defaultConfigDir() + "/wind/" + name).field, 500.0);
}

struct Case
{
  std::string name;
  HorizontalWindField wind;
  NoFlyZones zones;
  double energy_tolerance;  ///< relative to the lateral OCP's optimum
};

// On every example field (calm, 10 m/s westerly, sheared, urban grid, and calm with the downtown zones) the planner
// reaches the fix from 20 km east, never enters a zone, and its energy is within 5 % of the lateral OCP's optimum on
// the same wind and zones (both free in time and speed). The urban grid's channel of strong headwind needs more
// look-ahead than the 30 s rollouts: there it is within 10 % (measured 8 %; benchmarks/results/route_planners.md).
TEST(RouteMdp, ReachesTheFixOutsideTheZonesNearTheOptimalEnergy)
{
  const Eigen::Vector2d from(20000.0, 0.0), to(0.0, 0.0);
  const NoFlyZones downtown = loadNoFlyZones(um::defaultConfigDir() + "/airspace/no_fly_downtown.yaml");
  const std::vector<Case> cases = { { "calm", {}, {}, 0.05 },
                                    { "uniform_west_10", windFile("uniform_west_10.yaml"), {}, 0.05 },
                                    { "sheared", windFile("sheared.yaml"), {}, 0.05 },
                                    { "urban_grid", windFile("urban_grid.yaml"), {}, 0.10 },
                                    { "calm + no_fly_downtown", {}, downtown, 0.05 } };
  for (const Case& c : cases)
  {
    const LateralRouteResult ocp = planLateralRoute(ehang(), from, to, c.wind, c.zones.circles, c.zones.polygons);
    ASSERT_TRUE(ocp.ok()) << c.name << ": " << ocp.message;
    const MdpRoute mdp = planMdpRoute(ehang(), from, to, c.wind, c.zones, {}, LateralRouteOptions());
    EXPECT_TRUE(mdp.reached) << c.name << ": " << mdp.message;
    EXPECT_GE(mdp.min_no_fly_clearance_m, 0.0) << c.name;
    EXPECT_LT(mdp.energy_J, (1.0 + c.energy_tolerance) * ocp.energy_J) << c.name;
  }
}

// Two aircraft whose direct courses cross at the same time: the second, planned against the first, keeps the
// separation (300 m) at every sample, and both reach their fixes.
TEST(RouteMdp, AircraftPlannedTogetherKeepTheirSeparation)
{
  const MdpRoute first = planMdpRoute(ehang(), { -10000.0, 0.0 }, { 10000.0, 0.0 }, {}, {}, {}, LateralRouteOptions());
  ASSERT_TRUE(first.reached) << first.message;
  const MdpRoute second = planMdpRoute(ehang(), { 0.0, -10000.0 }, { 0.0, 10000.0 }, {}, {}, { first }, LateralRouteOptions());
  ASSERT_TRUE(second.reached) << second.message;
  EXPECT_GE(second.min_separation_m, RouteMdpParams().separation_m);
  // without the first aircraft the second would have flown through the crossing at the same time
  const MdpRoute alone = planMdpRoute(ehang(), { 0.0, -10000.0 }, { 0.0, 10000.0 }, {}, {}, {}, LateralRouteOptions());
  double closest = 1e300;
  for (const auto& s : alone.samples)
  {
    for (const auto& f : first.samples)
      if (std::fabs(f.t - s.t) < 0.5)
        closest = std::min(closest, std::hypot(f.x - s.x, f.y - s.y));
  }
  EXPECT_LT(closest, RouteMdpParams().separation_m);
}
}  // namespace
