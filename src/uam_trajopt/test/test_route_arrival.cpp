// Routed arrivals (docs/lateral_route.md "Routed arrivals"): a lateral route in the request sets the distance flown,
// the along-track wind (the length-weighted mean over its segments) and the placement of the profile; the route
// planners fill requests. EHang 184, default geometry (20 km out at 500 m, CONOP 1, RTA 1500 s).
#include <gtest/gtest.h>

#include <uam_trajopt/multirotor_ocp.h>
#include <uam_trajopt/route_arrival.h>
#include <uam_trajopt/route_geometry.h>
#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/vehicle.h>
#include <uam_vehicle_models/wind_config.h>

#include "ehang_request.h"
#include "run_command.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;
using uam_trajopt_test::ehang;

const TrajectoryPlanner& planner() { return uam_trajopt_test::defaultPlanner(); }

const um::VehicleConfig& ehangConfig()
{
  static const um::VehicleConfig config = um::loadVehicleConfig("ehang184");
  return config;
}

NoFlyZones downtownZones() { return loadNoFlyZones(um::defaultConfigDir() + "/airspace/no_fly_downtown.yaml"); }

void expectContains(const std::string& text, const std::string& needle)
{
  EXPECT_NE(text.find(needle), std::string::npos) << "'" << needle << "' not in: " << text;
}

// Arc length along a three-point polyline: positions on each segment, the segment's direction, clamping at the ends;
// coincident points are merged.
TEST(RouteGeometry, PointAtArcLengthFollowsTheSegments)
{
  const RoutePolyline route({ { 3000.0, 4000.0 }, { 3000.0, 0.0 }, { 3000.0, 0.0 }, { 0.0, 0.0 } });
  EXPECT_EQ(route.points().size(), 3u);
  EXPECT_DOUBLE_EQ(route.length_m(), 7000.0);
  Eigen::Vector2d dir;
  const Eigen::Vector2d p1 = route.pointAt(1000.0, &dir);
  EXPECT_NEAR((p1 - Eigen::Vector2d(3000.0, 3000.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((dir - Eigen::Vector2d(0.0, -1.0)).norm(), 0.0, 1e-12);
  const Eigen::Vector2d p2 = route.pointAt(5500.0, &dir);
  EXPECT_NEAR((p2 - Eigen::Vector2d(1500.0, 0.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((dir - Eigen::Vector2d(-1.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(route.pointAt(-10.0).x(), 3000.0, 1e-12);
  EXPECT_NEAR(route.pointAt(1e9).norm(), 0.0, 1e-12);
  EXPECT_NEAR(route.distanceTo_m({ 2000.0, 2000.0 }), 1000.0, 1e-9);
  EXPECT_THROW(RoutePolyline({ { 1.0, 1.0 } }), std::invalid_argument);
  EXPECT_THROW(RoutePolyline({ { NAN, 1.0 }, { 0.0, 0.0 } }), std::invalid_argument);
  EXPECT_NE(routeKey({ { 3000.0, 4000.0 }, { 0.0, 0.0 } }), routeKey({ { 3000.0, 4001.0 }, { 0.0, 0.0 } }));
  EXPECT_EQ(routeKey({}), "");
}

// A uniform 8 m/s wind from 30 deg, w = (-8 sin 30, -8 cos 30) = (-4, -6.928) m/s, over the route (3000, 4000) ->
// (3000, 0) -> (0, 0): 4000 m south (tailwind 6.928 m/s) and 3000 m west (tailwind 4 m/s), so
// W = (4000 * 6.928 + 3000 * 4) / 7000 = 5.673 m/s at every height; dW/dh = 0. The straight track is the one-segment
// route.
TEST(RoutedArrival, AlongTrackWindIsTheLengthWeightedMeanOfTheSegments)
{
  const um::WindFieldPtr wind = um::windFromOptions("", "8,30");
  const AlongTrackWind w = alongTrackWindOfRoute(wind, { { 3000.0, 4000.0 }, { 3000.0, 0.0 }, { 0.0, 0.0 } });
  const double expected = (4000.0 * 8.0 * std::cos(M_PI / 6.0) + 3000.0 * 8.0 * std::sin(M_PI / 6.0)) / 7000.0;
  for (double h : { 5.0, 500.0, 2000.0 })
  {
    double d_dh = 1.0;
    EXPECT_NEAR(w.at(h, &d_dh), expected, 1e-9 * expected) << "h = " << h;
    EXPECT_NEAR(d_dh, 0.0, 1e-9);
  }
  const double bearing = 0.9;
  const AlongTrackWind straight = alongTrackWindOf(wind, bearing, 20000.0);
  const AlongTrackWind one_segment = alongTrackWindOfRoute(
      wind, { 20000.0 * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)), Eigen::Vector2d::Zero() });
  const double headwind = -um::alongTrack_mps(*wind, 0.0, 0.0, 500.0, 0.0, bearing);  // flying toward the vertiport
  EXPECT_NEAR(straight.at(500.0), headwind, 1e-9);
  EXPECT_NEAR(one_segment.at(500.0), straight.at(500.0), 1e-12);
  EXPECT_EQ(one_segment.key, straight.key);
  EXPECT_TRUE(alongTrackWindOfRoute(nullptr, { { 1.0, 0.0 }, { 0.0, 0.0 } }).calm());
}

// With power-law shear w(h) = w_ref (h / 10 m)^(1/7) the route's mean scales the same way, W(h) = W_ref (h / 10)^(1/7)
// and dW/dh = W(h) / (7 h): the many-segment mean between its 1 m knots within 1e-6 relative, its slope within 1 %.
TEST(RoutedArrival, ShearedAlongTrackWindOfARouteScalesWithHeight)
{
  um::PowerLawWindParams shear;
  shear.speed_mps = 8.0;
  shear.from_deg = 30.0;
  shear.shear_exponent = 1.0 / 7.0;
  const auto wind = std::make_shared<um::PowerLawWind>(shear);
  const AlongTrackWind w = alongTrackWindOfRoute(wind, { { 3000.0, 4000.0 }, { 3000.0, 0.0 }, { 0.0, 0.0 } });
  const double w_ref = (4000.0 * 8.0 * std::cos(M_PI / 6.0) + 3000.0 * 8.0 * std::sin(M_PI / 6.0)) / 7000.0;
  for (double h : { 20.25, 333.5, 1234.75, 2999.5, 3500.0 })
  {
    const double expected = w_ref * std::pow(h / 10.0, 1.0 / 7.0);
    double d_dh = 0.0;
    EXPECT_NEAR(w.at(h, &d_dh), expected, 1e-6 * expected) << "h = " << h;
    EXPECT_NEAR(d_dh, expected / (7.0 * h), 0.01 * expected / (7.0 * h)) << "h = " << h;
  }
}

// In calm air the two-point route from the start to the vertiport is today's straight arrival: the same energy
// (1e-9 relative), the same profile, positions within 1e-6 m of (D - x)(cos b, sin b); without a route the
// placement is that formula exactly. The straight planner on the request's own track leaves the request unrouted
// and reports the line.
TEST(RoutedArrival, StraightRouteInCalmAirIsTheUnroutedPlan)
{
  const double bearing = 0.6;
  TrajectoryRequest unrouted = ehang(1, 1500);
  unrouted.approach_bearing_rad = bearing;
  TrajectoryRequest routed = unrouted;
  const Eigen::Vector2d start = 20000.0 * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  routed.route_m = { start, Eigen::Vector2d::Zero() };
  const TrajectoryResult a = planner().plan(unrouted), b = planner().plan(routed);
  ASSERT_EQ(a.status, PlanStatus::Optimal) << a.message;
  ASSERT_EQ(b.status, PlanStatus::Optimal) << b.message;
  EXPECT_NEAR(b.energy_J, a.energy_J, 1e-9 * a.energy_J);
  EXPECT_NEAR(b.distance_m, 20000.0, 1e-6);
  EXPECT_NE(b.warm_start_key, a.warm_start_key);  // the route is part of the cache key
  ASSERT_EQ(a.profile.size(), b.profile.size());
  const TrackPlacement today(unrouted, a.distance_m), along(routed, b.distance_m);
  for (std::size_t k = 0; k < a.profile.size(); ++k)
  {
    const ProfilePoint& p = a.profile[k];
    ASSERT_NEAR(b.profile[k].x, p.x, 1e-6);
    ASSERT_NEAR(b.profile[k].h, p.h, 1e-6);
    Eigen::Vector2d dir_today, dir_route;
    const Eigen::Vector2d at_today = today.at(p.x, &dir_today);
    EXPECT_EQ(at_today.x(), (a.distance_m - p.x) * std::cos(bearing));
    EXPECT_EQ(at_today.y(), (a.distance_m - p.x) * std::sin(bearing));
    EXPECT_EQ(dir_today.x(), -std::cos(bearing));
    ASSERT_NEAR((along.at(b.profile[k].x, &dir_route) - at_today).norm(), 0.0, 1e-6) << "t = " << p.t;
    ASSERT_NEAR((dir_route - dir_today).norm(), 0.0, 1e-12);
  }
  TrajectoryRequest planned = unrouted;
  const RouteArrivalResult line = planArrivalRoute("straight", start, nullptr, {}, ehangConfig(), planned);
  ASSERT_TRUE(line.ok()) << line.message;
  EXPECT_TRUE(planned.route_m.empty());
  EXPECT_EQ(planned.distance_m, unrouted.distance_m);
  ASSERT_EQ(line.route_m.size(), 2u);
  EXPECT_NEAR(line.length_m, 20000.0, 1e-6);
  EXPECT_DOUBLE_EQ(line.altitude_m, 500.0);
}

void expectRoutedAroundTheZones(const std::string& planner_name);

/// Every sample of @p res placed on @p request's route lies on @p route (< 1e-6 m) and outside every zone.
void expectOnTheRouteAndClear(const TrajectoryRequest& request, const TrajectoryResult& res,
                              const RouteArrivalResult& route, const NoFlyZones& zones)
{
  const RoutePolyline polyline(route.route_m);
  const TrackPlacement placement(request, res.distance_m);
  for (const ProfilePoint& p : res.profile)
  {
    const Eigen::Vector2d at = placement.at(p.x);
    ASSERT_LT(polyline.distanceTo_m(at), 1e-6) << "t = " << p.t;
    ASSERT_GT(noFlyClearance_m(at, zones.circles, zones.polygons), 0.0) << "t = " << p.t;
  }
}

// Around the stadium and the hospital of config/airspace/no_fly_downtown.yaml (both on the straight line from 20 km
// east), with the MDP and the OCP planner: the route starts at the start and ends at the vertiport; the arrival
// flies its length; every output sample lies on the route and outside every zone; the detour costs more energy
// than the straight line (through the zones). The straight planner refuses the line through them.
TEST(RoutedArrival, AroundTheDowntownZonesEverySampleIsOnTheRouteAndClear)
{
  for (const char* planner_name : { "mdp", "ocp" })
  {
    SCOPED_TRACE(planner_name);
    expectRoutedAroundTheZones(planner_name);
    if (HasFatalFailure())
      return;
  }
  const NoFlyZones zones = downtownZones();
  const Eigen::Vector2d start(20000.0, 0.0);
  TrajectoryRequest through = ehang(1, 1500);
  const RouteArrivalResult refused = planArrivalRoute("straight", start, nullptr, zones, ehangConfig(), through);
  EXPECT_EQ(refused.status, PlanStatus::BadRequest);
  expectContains(refused.message, "no-fly");
  EXPECT_TRUE(through.route_m.empty());
}

void expectRoutedAroundTheZones(const std::string& planner_name)
{
  const NoFlyZones zones = downtownZones();
  TrajectoryRequest request = ehang(1, 1500);
  const Eigen::Vector2d start(20000.0, 0.0);
  const RouteArrivalResult route = planArrivalRoute(planner_name, start, nullptr, zones, ehangConfig(), request);
  ASSERT_TRUE(route.ok()) << route.message;
  ASSERT_GE(route.route_m.size(), 3u);
  EXPECT_EQ(route.route_m.front(), start);
  EXPECT_EQ(route.route_m.back(), Eigen::Vector2d::Zero());
  EXPECT_GT(route.min_no_fly_clearance_m, 0.0);
  EXPECT_GT(route.length_m, 20000.0 + 100.0);
  EXPECT_EQ(request.route_m, route.route_m);
  EXPECT_DOUBLE_EQ(request.distance_m, route.length_m);
  const TrajectoryResult res = planner().plan(request);
  ASSERT_EQ(res.status, PlanStatus::Optimal) << res.message;
  EXPECT_NEAR(res.distance_m, route.length_m, 1e-9 * route.length_m);
  EXPECT_NEAR(res.profile.back().x, route.length_m, 0.01 * route.length_m);
  expectOnTheRouteAndClear(request, res, route, zones);
  const TrajectoryResult straight = planner().plan(ehang(1, 1500));
  ASSERT_EQ(straight.status, PlanStatus::Optimal) << straight.message;
  EXPECT_GT(res.energy_J, straight.energy_J);
  std::printf("[ %s ] route %.1f m, %zu points, clearance %.1f m, planned in %.3f s; %.3f MJ (straight %.3f MJ)\n",
              planner_name.c_str(), route.length_m, route.route_m.size(), route.min_no_fly_clearance_m,
              route.planning_time_s, res.energy_J * 1e-6, straight.energy_J * 1e-6);
}

// The request's route is checked at the boundary: distance_to_go more than 1 m from its length, a non-finite point,
// an end away from the vertiport, a route on a fixed-duration mission; the route planner refuses an unknown name
// (listing the valid ones), a start inside a zone and a non-multirotor for mdp (unless the inputs say a vehicle
// without a route model flies straight), never throwing.
TEST(RoutedArrival, BadRoutesAndPlannerInputsAreClearAnswers)
{
  TrajectoryRequest r = ehang(1, 1500);
  r.route_m = { { 3000.0, 4000.0 }, { 3000.0, 0.0 }, { 0.0, 0.0 } };
  EXPECT_EQ(validateRequest(r), "");
  r.distance_m = 7000.5;
  EXPECT_EQ(validateRequest(r), "");
  r.distance_m = 7001.5;
  expectContains(validateRequest(r), "route length");
  EXPECT_EQ(planner().plan(r).status, PlanStatus::BadRequest);
  r.distance_m = 0.0;
  r.route_m[1].y() = NAN;
  expectContains(validateRequest(r), "route point 1");
  r.route_m = { { 3000.0, 4000.0 }, { 3000.0, 10.0 } };
  expectContains(validateRequest(r), "vertiport");
  TrajectoryRequest mission = r;
  mission.route_m = { { 3000.0, 4000.0 }, { 0.0, 0.0 } };
  mission.fixed_duration_mission = true;
  expectContains(validateRequest(mission), "mission");

  TrajectoryRequest request = ehang(1, 1500);
  const RouteArrivalResult unknown = planArrivalRoute("dijkstra", { 20000.0, 0.0 }, nullptr, {}, ehangConfig(), request);
  EXPECT_EQ(unknown.status, PlanStatus::BadRequest);
  expectContains(unknown.message, "straight|mdp|ocp");
  EXPECT_THROW(routePlannerFromName("dijkstra"), std::invalid_argument);
  EXPECT_EQ(routePlannerFromName("ocp"), RoutePlanner::Ocp);
  const RouteArrivalResult inside =
      planArrivalRoute("mdp", { 10000.0, 300.0 }, nullptr, downtownZones(), ehangConfig(), request);
  EXPECT_EQ(inside.status, PlanStatus::BadRequest);
  expectContains(inside.message, "no-fly zone");
  EXPECT_TRUE(request.route_m.empty());
  TrajectoryRequest vahana = request;
  vahana.vehicle_type = "vahana";
  ArrivalRouteInputs mdp;
  mdp.planner = "mdp";
  const RouteArrivalResult tiltwing = routeRequest(vahana, mdp);
  EXPECT_EQ(tiltwing.status, PlanStatus::BadRequest);
  expectContains(tiltwing.message, "multirotor");
  ArrivalRouteInputs fleet = mdp;  // a fleet-wide setting: the tilt-wing flies the straight route
  fleet.straight_without_route_model = true;
  TrajectoryRequest vahana_fleet = vahana;
  const RouteArrivalResult straight = routeRequest(vahana_fleet, fleet);
  EXPECT_TRUE(straight.ok()) << straight.message;
  EXPECT_EQ(straight.planner, RoutePlanner::Straight);
  EXPECT_NEAR(straight.length_m, requestStart_m(vahana_fleet, um::loadVehicleConfig("vahana")).norm(), 1e-6);
  TrajectoryRequest ehang_fleet = request;  // the multirotor still plans with mdp
  EXPECT_EQ(routeRequest(ehang_fleet, fleet).planner, RoutePlanner::Mdp);
  TrajectoryRequest nobody = request;
  nobody.vehicle_type = "no_such_aircraft";
  EXPECT_EQ(routeRequest(nobody, mdp).status, PlanStatus::UnknownVehicle);
}

// planRoutedArrival answers from its first failing stage: a NaN request (validation), a straight line through the
// zones (the route), else the planner with the route filled in.
TEST(RoutedArrival, RoutedPlanAnswersFromTheFirstFailingStage)
{
  ArrivalRouteInputs inputs;
  inputs.zones = downtownZones();
  TrajectoryRequest nan = ehang(1, 1500);
  nan.initial_speed_mps = NAN;
  const RoutedPlan refused = planRoutedArrival(planner(), nan, inputs);
  EXPECT_FALSE(refused.planned);
  EXPECT_EQ(refused.result.status, PlanStatus::BadRequest);
  expectContains(refused.result.message, "initial_speed");
  TrajectoryRequest through = ehang(1, 1500);
  const RoutedPlan blocked = planRoutedArrival(planner(), through, inputs);
  EXPECT_FALSE(blocked.planned);
  EXPECT_EQ(blocked.result.status, PlanStatus::BadRequest);
  expectContains(blocked.result.message, "no-fly");
  inputs.planner = "mdp";
  TrajectoryRequest around = ehang(1, 1500);
  const RoutedPlan flown = planRoutedArrival(planner(), around, inputs);
  ASSERT_TRUE(flown.planned);
  ASSERT_EQ(flown.result.status, PlanStatus::Optimal) << flown.result.message;
  EXPECT_EQ(around.route_m, flown.route.route_m);
  EXPECT_NEAR(flown.result.distance_m, flown.route.length_m, 1e-9 * flown.route.length_m);
}

// The wind of the request's fields: a name under config/wind/, a uniform wind, neither (calm); both, NaN and an
// unreadable file are errors naming the field.
TEST(RoutedArrival, RequestWindFieldsAreCheckedNamingTheField)
{
  const um::WindFieldPtr named = requestWind("uniform_west_10", 0.0, 0.0);
  ASSERT_TRUE(named);
  EXPECT_NEAR(named->windAt(0.0, 0.0, 500.0, 0.0).x(), 10.0, 1e-9);  // a 10 m/s westerly blows east
  const um::WindFieldPtr uniform = requestWind("", 5.0, 90.0);
  ASSERT_TRUE(uniform);
  EXPECT_NEAR(uniform->windAt(0.0, 0.0, 500.0, 0.0).x(), -5.0, 1e-9);
  EXPECT_FALSE(requestWind("", 0.0, 123.0));
  const auto expectInvalid = [](const std::string& file, double speed, double from, const std::string& needle) {
    try
    {
      requestWind(file, speed, from);
      ADD_FAILURE() << "no error for '" << file << "' " << speed << " " << from;
    }
    catch (const std::invalid_argument& e)
    {
      expectContains(e.what(), needle);
    }
  };
  expectInvalid("uniform_west_10", 5.0, 90.0, "both");
  expectInvalid("", NAN, 90.0, "wind_speed");
  expectInvalid("", 5.0, INFINITY, "wind_from_deg");
  expectInvalid("", 80.0, 90.0, "wind_speed");
  expectInvalid("/nonexistent/wind.yaml", 0.0, 0.0, "/nonexistent/wind.yaml");
  EXPECT_THROW(requestNoFlyZones("/nonexistent/no_fly.yaml"), std::invalid_argument);
  EXPECT_TRUE(requestNoFlyZones("").circles.empty());
}
uam_test::RunResult runCli(const std::string& args)
{
  return uam_test::runCommand(UAM_TRAJOPT_CLI_EXE, args, ::testing::TempDir() + "/uam_trajopt_cli_err.txt");
}

// uam_trajopt_cli --planner / --no-fly: the MDP route around the downtown zones is flown (its length the distance,
// route_length_m in the JSON); without a planner the straight 20 km; the straight line through the zones is
// refused (exit 1, BAD_REQUEST naming the zones); an unknown planner and an unreadable airspace file are bad input
// (exit 2).
TEST(RoutedArrivalCli, PlannerAndNoFlyOptions)
{
  const std::string base = "--vehicle ehang184 --conop 1 --time-to-arrival 1500";
  const std::string zones = um::defaultConfigDir() + "/airspace/no_fly_downtown.yaml";
  const uam_test::RunResult routed = runCli(base + " --planner mdp --no-fly " + zones);
  ASSERT_EQ(routed.exit_code, 0) << routed.out;
  const nlohmann::json j = nlohmann::json::parse(uam_test::lastLine(routed.out));
  EXPECT_EQ(j.at("status"), "OPTIMAL");
  EXPECT_EQ(j.at("route_planner"), "mdp");
  EXPECT_GT(j.at("route_length_m").get<double>(), 20100.0);
  EXPECT_NEAR(j.at("distance_m").get<double>(), j.at("route_length_m").get<double>(), 1e-6);
  const uam_test::RunResult straight = runCli(base);
  ASSERT_EQ(straight.exit_code, 0) << straight.out;
  EXPECT_NEAR(nlohmann::json::parse(uam_test::lastLine(straight.out)).at("route_length_m").get<double>(), 20000.0,
              1e-6);
  const uam_test::RunResult through = runCli(base + " --planner straight --no-fly " + zones);
  EXPECT_EQ(through.exit_code, 1);
  const nlohmann::json jt = nlohmann::json::parse(uam_test::lastLine(through.out));
  EXPECT_EQ(jt.at("status"), "BAD_REQUEST");
  expectContains(jt.at("message").get<std::string>(), "no-fly");
  EXPECT_EQ(runCli(base + " --planner dijkstra").exit_code, 2);
  EXPECT_EQ(runCli(base + " --no-fly /nonexistent/no_fly.yaml").exit_code, 2);
}
}  // namespace
