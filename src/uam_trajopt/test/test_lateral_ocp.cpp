// Lateral route OCP in wind (lateral_ocp.h, docs/lateral_route.md): calm air, uniform and sheared wind, no-fly zones,
// input validation. EHang 184 from config/vehicles at 500 m (ISA).
#include <gtest/gtest.h>

#include <uam_trajopt/lateral_ocp.h>
#include <uam_vehicle_models/vehicle.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;

const um::MultirotorModel& ehang()
{
  static const um::MultirotorModel m(um::loadVehicleConfig("ehang184").multirotor());
  return m;
}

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
}  // namespace
