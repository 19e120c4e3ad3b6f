// Lateral route OCP in wind (lateral_ocp.h, docs/lateral_route.md): calm air, uniform and sheared wind, no-fly zones,
// input validation. EHang 184 from config/vehicles at 500 m (ISA).
#include <gtest/gtest.h>

#include <uam_trajopt/lateral_ocp.h>
#include <uam_vehicle_models/vehicle.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ehang_request.h"
#include "run_command.h"  // uam_vehicle_models/test


namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;

using uam_trajopt_test::ehangModelFromConfig;
const um::MultirotorModel& ehang() { return ehangModelFromConfig(); }

const Eigen::Vector2d kFrom(0.0, 0.0), kTo(10000.0, 0.0);  // 10 km eastbound

double maxAbsY(const LateralRouteResult& r)
{
  double y = 0.0;
  for (const auto& s : r.samples)
    y = std::max(y, std::fabs(s.y));
  return y;
}

double speedBoundMax() { return std::min(ehang().params().ground_speed_max_mps, ehang().params().vmo_mps); }

/// Steady straight cruise over distance d in an along-track wind w (positive: tailwind) at the best constant
/// airspeed: min over V of d P_trim(V) / (V + w) [J] (the hand calculation of the wind tests); that V [m/s].
double steadyCruiseInWind_J(double d, double w, double* best_airspeed = nullptr)
{
  double best = 1e300;
  for (double v = 3.0; v <= speedBoundMax(); v += 0.001)
    if (v + w > 0.5 && d * ehang().levelTrim(v, 500.0).power_W / (v + w) < best)
    {
      best = d * ehang().levelTrim(v, 500.0).power_W / (v + w);
      if (best_airspeed)
        *best_airspeed = v;
    }
  return best;
}

/// Start and end at airspeed v (no kinetic energy gained or spent, as in the steady hand calculation).
LateralRouteOptions steadyEnds(double v)
{
  LateralRouteOptions o;
  o.initial_speed_mps = o.final_speed_mps = v;
  return o;
}

// Calm air, starting and ending at the best constant speed V*: the optimum is the straight line at V*; its
// energy is the straight cruise's (P_trim(V*) d / V*) within 0.1 %, the track within 1 m of the line.
TEST(LateralRoute, CalmAirFliesTheStraightLineAtTheBestSpeed)
{
  double v_best = 0.0;
  const double reference = straightCruiseEnergy_J(ehang(), 10000.0, 500.0, 3.0, speedBoundMax(), &v_best);
  const LateralRouteResult r = planLateralRoute(ehang(), kFrom, kTo, {}, {}, {}, steadyEnds(v_best));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.energy_J, reference, 1e-3 * reference);
  EXPECT_LT(maxAbsY(r), 1.0);
  EXPECT_NEAR(r.length_m, 10000.0, 1.0);
  EXPECT_NEAR(10000.0 / r.duration_s, v_best, 0.01 * v_best);
  EXPECT_TRUE(std::isinf(r.min_no_fly_clearance_m));
  ASSERT_FALSE(r.samples.empty());
  EXPECT_NEAR(r.samples.back().energy, r.energy_J, 2e-3 * r.energy_J);  // trapezoid of the output samples
}

// Uniform wind along the track: a tailwind lowers the energy and the flight time, a headwind raises both, by
// what the steady-cruise hand calculation min_V d P(V) / (V + w) gives (within 0.5 %).
TEST(LateralRoute, AlongTrackWindMatchesTheSteadyCruiseHandCalculation)
{
  double v_calm = 0.0, v_tail = 0.0, v_head = 0.0;
  steadyCruiseInWind_J(10000.0, 0.0, &v_calm);
  const double e_tail = steadyCruiseInWind_J(10000.0, 5.0, &v_tail), e_head = steadyCruiseInWind_J(10000.0, -5.0, &v_head);
  const LateralRouteResult calm = planLateralRoute(ehang(), kFrom, kTo, {}, {}, {}, steadyEnds(v_calm));
  const LateralRouteResult tail =
      planLateralRoute(ehang(), kFrom, kTo, uniformHorizontalWind(5.0, 0.0), {}, {}, steadyEnds(v_tail));
  const LateralRouteResult head =
      planLateralRoute(ehang(), kFrom, kTo, uniformHorizontalWind(-5.0, 0.0), {}, {}, steadyEnds(v_head));
  ASSERT_TRUE(calm.ok() && tail.ok() && head.ok()) << tail.message << " / " << head.message;
  EXPECT_LT(v_tail, v_calm);  // fly slower with the wind, faster against it
  EXPECT_GT(v_head, v_calm);
  EXPECT_LT(tail.energy_J, calm.energy_J);
  EXPECT_GT(head.energy_J, calm.energy_J);
  EXPECT_LT(tail.duration_s, calm.duration_s);
  EXPECT_GT(head.duration_s, calm.duration_s);
  EXPECT_NEAR(tail.energy_J, e_tail, 5e-3 * e_tail);
  EXPECT_NEAR(head.energy_J, e_head, 5e-3 * e_head);
  EXPECT_LT(maxAbsY(tail), 1.0);
  EXPECT_LT(maxAbsY(head), 1.0);
}

// A uniform crosswind (5 m/s from the north) keeps the ground track straight; the aircraft crabs into the
// wind (heading north of east by about asin(5 / V_T)) and pays for it.
TEST(LateralRoute, UniformCrosswindCrabsOnAStraightTrack)
{
  double v_best = 0.0;
  straightCruiseEnergy_J(ehang(), 10000.0, 500.0, 3.0, speedBoundMax(), &v_best);
  const LateralRouteResult calm = planLateralRoute(ehang(), kFrom, kTo, {}, {}, {}, steadyEnds(v_best));
  ASSERT_TRUE(calm.ok()) << calm.message;
  const LateralRouteResult cross =
      planLateralRoute(ehang(), kFrom, kTo, uniformHorizontalWind(0.0, -5.0), {}, {}, steadyEnds(v_best));
  ASSERT_TRUE(cross.ok()) << cross.message;
  EXPECT_LT(maxAbsY(cross), 1.0);
  EXPECT_GT(cross.energy_J, calm.energy_J);
  const LateralRoutePoint& mid = cross.samples[cross.samples.size() / 2];
  EXPECT_NEAR(mid.heading, std::asin(5.0 / mid.airspeed), 0.01);
}

// A sheared wind, w_east = 3 m/s per km north of the line (a tailwind growing northward, none on the line):
// the route bends north into the tailwind and costs less than the straight line, which flies in calm air.
TEST(LateralRoute, ShearedWindBendsTheRouteIntoTheTailwind)
{
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  J(0, 1) = 3.0 / 1000.0;  // d w_east / d y
  const HorizontalWindField shear = linearHorizontalWind(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), J);
  const LateralRouteResult calm = planLateralRoute(ehang(), kFrom, kTo, {}, {}, {});
  const LateralRouteResult r = planLateralRoute(ehang(), kFrom, kTo, shear, {}, {});
  ASSERT_TRUE(r.ok()) << r.message;
  const auto mid = std::max_element(r.samples.begin(), r.samples.end(),
                                    [](const auto& a, const auto& b) { return a.y < b.y; });
  EXPECT_GT(mid->y, 200.0);  // north of the line
  EXPECT_LT(r.energy_J, calm.energy_J);
  EXPECT_GT(r.length_m, 10000.0);
}

// No-fly zones on the direct line: a circle and a convex polygon. Every output sample (1 s and collocation
// points) stays outside (clearance >= 0), the route is longer than the line and costs more.
TEST(LateralRoute, NoFlyZonesAreNeverEntered)
{
  const LateralRouteResult calm = planLateralRoute(ehang(), kFrom, kTo, {}, {}, {});
  const NoFlyCircle circle{"stadium", 5000.0, 100.0, 1200.0};
  const LateralRouteResult c = planLateralRoute(ehang(), kFrom, kTo, {}, {circle}, {});
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_GE(c.min_no_fly_clearance_m, 0.0);
  for (const auto& s : c.samples)
    ASSERT_GE(s.no_fly_clearance, 0.0) << "t = " << s.t;
  EXPECT_GT(c.length_m, 10000.0 + 100.0);
  EXPECT_GT(c.energy_J, calm.energy_J);

  const NoFlyPolygon square{"hospital", {{4000.0, -1000.0}, {6000.0, -1000.0}, {6000.0, 1300.0}, {4000.0, 1300.0}}};
  const LateralRouteResult q = planLateralRoute(ehang(), kFrom, kTo, {}, {}, {square});
  ASSERT_TRUE(q.ok()) << q.message;
  EXPECT_GE(q.min_no_fly_clearance_m, 0.0);
  EXPECT_GT(q.length_m, 10000.0 + 100.0);
  const auto south = std::min_element(q.samples.begin(), q.samples.end(),
                                      [](const auto& a, const auto& b) { return a.y < b.y; });
  EXPECT_LT(south->y, -1000.0);  // around the nearer (southern) side
}

// A fixed flight time is flown exactly; a fixed initial speed and heading are kept.
TEST(LateralRoute, FixedTimeSpeedAndHeadingAreHonoured)
{
  LateralRouteOptions o;
  o.duration_s = 1000.0;
  o.initial_speed_mps = 20.0;
  o.initial_heading_rad = 0.3;
  const LateralRouteResult r = planLateralRoute(ehang(), kFrom, kTo, {}, {}, {}, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.duration_s, 1000.0, 1e-6);
  EXPECT_NEAR(r.samples.front().airspeed, 20.0, 1e-6);
  EXPECT_NEAR(r.samples.front().heading, 0.3, 1e-6);
  EXPECT_NEAR(r.samples.back().x, 10000.0, 1e-3);
  EXPECT_NEAR(r.samples.back().y, 0.0, 1e-3);
}

void expectInvalid(const std::function<void()>& call, const std::string& needle)
{
  try
  {
    call();
    FAIL() << "expected std::invalid_argument mentioning '" << needle << "'";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(LateralRoute, BadInputsAreRejectedNamingTheField)
{
  const NoFlyCircle around_start{"start zone", 0.0, 0.0, 500.0};
  expectInvalid([&] { planLateralRoute(ehang(), kFrom, kTo, {}, {around_start}, {}); }, "from");
  const NoFlyPolygon concave{"arrow", {{0.0, 5000.0}, {2000.0, 5000.0}, {1000.0, 5500.0}, {2000.0, 6000.0}, {0.0, 6000.0}}};
  expectInvalid([&] { planLateralRoute(ehang(), kFrom, kTo, {}, {}, {concave}); }, "arrow");
  expectInvalid([&] { planLateralRoute(ehang(), kFrom, Eigen::Vector2d(std::nan(""), 0.0), {}, {}, {}); }, "from/to");
  LateralRouteOptions o;
  o.duration_s = -5.0;
  expectInvalid([&] { planLateralRoute(ehang(), kFrom, kTo, {}, {}, {}, o); }, "duration_s");
  o = LateralRouteOptions();
  o.altitude_m = 1e6;
  expectInvalid([&] { planLateralRoute(ehang(), kFrom, kTo, {}, {}, {}, o); }, "altitude_m");
}

// The airspace file of the examples loads (a circle and a convex polygon); malformed files are refused naming the
// file, the zone and the key.
TEST(NoFlyFile, ExampleLoadsAndBadFilesAreRejected)
{
  const std::string example = um::defaultConfigDir() + "/airspace/no_fly_downtown.yaml";
  const NoFlyZones zones = loadNoFlyZones(example);
  ASSERT_EQ(zones.circles.size(), 1u);
  ASSERT_EQ(zones.polygons.size(), 1u);
  EXPECT_EQ(zones.circles[0].name, "stadium");
  EXPECT_DOUBLE_EQ(zones.circles[0].radius_m, 1500.0);
  EXPECT_EQ(zones.polygons[0].vertices_m.size(), 4u);
  const auto bad = [](const std::string& text, const std::string& needle) {
    const std::string path = ::testing::TempDir() + "/no_fly_bad.yaml";
    std::ofstream(path) << text;
    expectInvalid([&] { loadNoFlyZones(path); }, needle);
  };
  bad("no_fly:\n  - name: a\n    circle: {center_m: [0, 0]}\n", "radius_m");
  bad("no_fly:\n  - name: a\n    circle: {center_m: [0, 0], radius_m: .nan}\n", "not finite");
  bad("no_fly:\n  - name: a\n    circel: {center_m: [0, 0], radius_m: 5}\n", "circel");
  bad("no_fly:\n  - name: arrow\n    polygon_m: [[0, 0], [2, 0], [1, 0.5], [2, 1], [0, 1]]\n", "convex");
  bad("zones: []\n", "no_fly");
  expectInvalid([] { loadNoFlyZones("/nonexistent/no_fly.yaml"); }, "/nonexistent/no_fly.yaml");
}

// A wind field of uam_vehicle_models as the route's horizontal field; the straight route in it is the closed form
// of a steady cruise: duration D / (V + w_along) with the crab, energy P_trim(V) times that.
TEST(StraightRoute, IsTheSteadyCruiseOfTheWindTriangle)
{
  um::PowerLawWindParams westerly;
  westerly.speed_mps = 10.0;
  westerly.from_deg = 270.0;  // blowing east: a tailwind eastbound
  const HorizontalWindField tail = horizontalWindAt(std::make_shared<um::PowerLawWind>(westerly), 500.0);
  const HorizontalWindSample s = tail(1234.0, -567.0);
  EXPECT_NEAR(s.velocity_mps.x(), 10.0, 1e-9);
  EXPECT_NEAR(s.velocity_mps.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.jacobian.norm(), 0.0, 1e-9);
  LateralRouteOptions o;
  o.initial_speed_mps = 20.0;
  const LateralRouteResult r = straightLateralRoute(ehang(), kFrom, kTo, tail, {}, {}, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const double p_trim = ehang().levelTrim(20.0, 500.0).power_W;
  EXPECT_NEAR(r.duration_s, 10000.0 / 30.0, 1e-9);
  EXPECT_NEAR(r.energy_J, p_trim * 10000.0 / 30.0, 1e-6 * r.energy_J);
  // 5 m/s from the north: ground speed sqrt(20^2 - 5^2), heading asin(5 / 20) north of the track
  const LateralRouteResult cross = straightLateralRoute(ehang(), kFrom, kTo, uniformHorizontalWind(0.0, -5.0), {}, {}, o);
  ASSERT_TRUE(cross.ok()) << cross.message;
  EXPECT_NEAR(cross.duration_s, 10000.0 / std::sqrt(375.0), 1e-9);
  EXPECT_NEAR(cross.samples.front().heading, std::asin(0.25), 1e-12);
  // a crosswind above the airspeed cannot be flown on the line
  EXPECT_FALSE(straightLateralRoute(ehang(), kFrom, kTo, uniformHorizontalWind(0.0, -25.0), {}, {}, o).ok());
}

uam_test::RunResult runRoute(const std::string& args)
{
  return uam_test::runCommand(UAM_ROUTE_EXE, args, ::testing::TempDir() + "/uam_route_err.txt");
}

using uam_test::lastLine;

// uam_route: the 20 km eastern approach around the example's stadium and hospital (clearance >= 0 at every
// sample), its CSV, the same line flown straight through them (reported, exit 1), and bad input (exit 2).
TEST(RouteCli, PlansAroundTheZonesWritesTheCsvAndRejectsBadInput)
{
  const std::string zones = um::defaultConfigDir() + "/airspace/no_fly_downtown.yaml";
  const std::string csv = ::testing::TempDir() + "/route.csv";
  const uam_test::RunResult ocp = runRoute("--vehicle ehang184 --from 20000,0 --no-fly " + zones + " --output " + csv);
  ASSERT_EQ(ocp.exit_code, 0) << ocp.out;
  const nlohmann::json j = nlohmann::json::parse(lastLine(ocp.out));
  EXPECT_EQ(j.at("status"), "OPTIMAL");
  EXPECT_GE(j.at("min_no_fly_clearance_m").get<double>(), 0.0);
  EXPECT_GT(j.at("length_m").get<double>(), 20000.0);
  for (const char* key : {"energy_J", "time_s", "solve_time_s"})
    EXPECT_GT(j.at(key).get<double>(), 0.0) << key;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,h,v_air,heading,power");

  const uam_test::RunResult straight = runRoute("--vehicle ehang184 --from 20000,0 --planner straight --no-fly " + zones);
  EXPECT_EQ(straight.exit_code, 1);
  const nlohmann::json js = nlohmann::json::parse(lastLine(straight.out));
  EXPECT_EQ(js.at("status"), "NO_FLY_VIOLATION");
  EXPECT_LT(js.at("min_no_fly_clearance_m").get<double>(), 0.0);

  // a 10 m/s westerly: westbound into it costs more than calm air, eastbound with it less
  const double calm = nlohmann::json::parse(lastLine(runRoute("--vehicle ehang184 --from 20000,0").out)).at("energy_J");
  const double head = nlohmann::json::parse(lastLine(runRoute("--vehicle ehang184 --from 20000,0 --wind-uniform 10,270").out))
                          .at("energy_J");
  const double tail = nlohmann::json::parse(lastLine(runRoute("--vehicle ehang184 --from -20000,0 --wind-uniform 10,270").out))
                          .at("energy_J");
  EXPECT_GT(head, calm);
  EXPECT_LT(tail, calm);

  EXPECT_EQ(runRoute("--vehicle ehang184 --from 20000").exit_code, 2);
  EXPECT_EQ(runRoute("--vehicle vahana --from 20000,0").exit_code, 2);
  EXPECT_EQ(runRoute("--vehicle ehang184 --from 20000,0 --wind /nonexistent.yaml").exit_code, 2);
  EXPECT_EQ(runRoute("--vehicle ehang184 --from 0,0").exit_code, 2);  // the start is the vertiport itself
}
}  // namespace
