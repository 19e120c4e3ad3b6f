// Reduced multirotor phase models (the model of docs/vehicle_models.md restricted to steady, level and vertical flight):
// derivatives, the level-flight thrust, and what the restrictions buy in the CONOP solves.
#include <gtest/gtest.h>
#include <uam_trajopt/multirotor_ocp.h>
#include <uam_trajopt/trajectory_planner.h>

#include <uam_vehicle_models/vehicle.h>

#include "ehang_request.h"
#include "phase_jacobian_check.h"

#include <cmath>
#include <memory>
#include <vector>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;

std::shared_ptr<const um::MultirotorModel> ehangModel()
{
  return std::make_shared<um::MultirotorModel>(um::MultirotorParams());
}

/// The shape under test at a deterministic point: the full point [x, h, Vx, Vh, theta, T, dtheta,
/// dT, v_i] of a slow descending deceleration, restricted to the shape's own variables.
class ReducedShapes : public ::testing::TestWithParam<MultirotorPhaseShape>
{
protected:
  ReducedShapes()
    : full_(std::make_shared<MultirotorPhaseDynamics>(ehangModel(), 90.0, 0.5))
    , d_(full_, GetParam(), 500.0, 20.0, 20000.0)
  {
    const double full_point[9] = {1234.0, 321.0, 12.0, -1.5, 0.08, 2400.0, 0.01, 3.0, 6.0};
    for (const std::vector<int>* map : {&d_.stateMap(), &d_.controlMap(), &d_.algebraicMap()})
      for (int j : *map)
        w_.push_back(full_point[j]);
  }
  std::shared_ptr<const MultirotorPhaseDynamics> full_;
  const ReducedMultirotorDynamics d_;
  std::vector<double> w_;
};

// Analytic Jacobian (chain rule through the shape's map) against central differences of
// evaluate(). Tolerance: 1e-6 relative to the entry size + 1e-6.
TEST_P(ReducedShapes, JacobianMatchesCentralDifferences)
{
  uam_trajopt_test::expectJacobianMatchesCentralDifferences(d_, w_);
}

// The Hessian that differences only the non-affine variables equals the one that differences all
// of them, for weights on every output. Tolerance: 1e-6 relative to the largest entry.
TEST_P(ReducedShapes, HessianEqualsDifferencingEveryVariable)
{
  const int n = d_.numPointVariables(), m = d_.numOutputs();
  std::vector<double> weights(m);
  for (int o = 0; o < m; ++o)
    weights[o] = 0.3 + 0.7 * std::sin(1.0 + o);  // every output weighted, signs mixed
  std::vector<double> reduced(n * n), all(n * n);
  d_.hessian(w_.data(), weights.data(), reduced.data());
  d_.PhaseDynamics::hessian(w_.data(), weights.data(), all.data());
  double scale = 0.0;
  for (double v : all)
    scale = std::max(scale, std::fabs(v));
  for (int k = 0; k < n * n; ++k)
    EXPECT_NEAR(reduced[k], all[k], 1e-6 * std::max(1.0, scale)) << "entry " << k / n << "," << k % n;
}

INSTANTIATE_TEST_SUITE_P(AllShapes, ReducedShapes,
                         ::testing::Values(MultirotorPhaseShape::Free, MultirotorPhaseShape::Steady,
                                           MultirotorPhaseShape::Level, MultirotorPhaseShape::Vertical));

// Level flight carries no altitude: thrust is m g / cos(theta), so the vertical acceleration of
// the full model is zero at any pitch (1e-9 m/s^2), and the steady shape is the level trim.
TEST(ReducedMultirotor, LevelThrustHoldsAltitudeAndSteadyIsTheTrim)
{
  auto model = ehangModel();
  auto full = std::make_shared<MultirotorPhaseDynamics>(model, 90.0, 0.5);
  const ReducedMultirotorDynamics level(full, MultirotorPhaseShape::Level, 500.0, 0.0, 0.0);
  for (double theta : {-0.3, -0.05, 0.0, 0.2, 0.4})
  {
    const double w[5] = {100.0, 15.0, theta, 0.0, 5.0};  // x, Vx, theta | dtheta | v_i
    double wf[9];
    level.expand(w, wf);
    EXPECT_NEAR(wf[5] * std::cos(theta), model->weight_N(), 1e-9 * model->weight_N());
    const Eigen::Vector4d f = model->dynamics(Eigen::Vector4d(wf[0], wf[1], wf[2], wf[3]),
                                              Eigen::Vector2d(wf[4], wf[5]));
    EXPECT_NEAR(f(3), 0.0, 1e-9);
  }
  const ReducedMultirotorDynamics steady(full, MultirotorPhaseShape::Steady, 500.0, 27.78, 0.0);
  const um::MultirotorLevelTrim trim = model->levelTrim(27.78, 500.0);
  const double x = 42.0;
  std::vector<double> out(steady.numOutputs());
  steady.evaluate(&x, out.data(), nullptr);
  EXPECT_NEAR(out[0], 27.78, 1e-12);                     // dx/dt
  EXPECT_NEAR(out.back(), trim.power_W, 1e-6 * trim.power_W);  // L = P_trim (no rates)
}

using uam_trajopt_test::ehang;

// CONOPs 3 and 4 fly level and hover, then descend vertically: with the reduced phases the
// RK4 re-integration lands within the docs/transcription.md limits (1 % of 20 km, 2 m of altitude), and the
// hover costs exactly hover power times its duration (1e-6 relative).
TEST(ReducedMultirotor, LevelAndHoverConopsReintegrateWithinTheSpecLimits)
{
  const TrajectoryPlanner planner{PlannerOptions()};
  for (int conop : {3, 4})
  {
    const TrajectoryResult r = planner.plan(ehang(conop, 1500));
    ASSERT_EQ(r.status, PlanStatus::Optimal) << "CONOP " << conop << ": " << r.message;
    EXPECT_LT(r.reintegration_error_distance_m, 0.01 * r.distance_m) << "CONOP " << conop;
    EXPECT_LT(r.reintegration_error_altitude_m, 2.0) << "CONOP " << conop;
    if (conop == 4)
    {
      const double hover_s = r.phaseDuration(FlightPhase::Hover);
      EXPECT_GT(hover_s, 300.0);
      const double hover_W = ehangModel()->hoverPower(r.initial_altitude_m);
      EXPECT_NEAR(r.phaseEnergy(FlightPhase::Hover), hover_W * hover_s, 1e-6 * hover_W * hover_s);
    }
  }
}

// An aircraft flying faster than the model's max ground speed (27.78 m/s) but within VMO
// (33.33 m/s) gets a trajectory that starts at its speed; above VMO the request is refused.
TEST(ReducedMultirotor, StartAboveMaxGroundSpeedUpToVmoIsPlanned)
{
  const TrajectoryPlanner planner{PlannerOptions()};
  TrajectoryRequest r = ehang(1, 1200);
  r.initial_speed_mps = 31.0;
  const TrajectoryResult ok = planner.plan(r);
  ASSERT_EQ(ok.status, PlanStatus::Optimal) << ok.message;
  ASSERT_FALSE(ok.profile.empty());
  EXPECT_NEAR(ok.profile.front().vx, 31.0, 1e-6);
  r.initial_speed_mps = 34.0;
  const TrajectoryResult bad = planner.plan(r);
  EXPECT_EQ(bad.status, PlanStatus::BadRequest);
  EXPECT_NE(bad.message.find("VMO"), std::string::npos) << bad.message;
}

}  // namespace

// The free-duration minimum-energy vertical descent (CONOPs 3 and 4) against fixed-duration solves
// over its range [1.02 T_min, 3 T_min]: none is cheaper (within 1e-6 relative, the solver tolerance),
// its duration lies in the range, and the solve reaches the fix.
TEST(ReducedMultirotor, FreeDurationVerticalDescentIsTheMinimumOverFixedDurations)
{
  const auto model = ehangModel();
  MultirotorMission mission;
  mission.pitch_max_rad = model->params().pitch_max_deg * M_PI / 180.0;
  const MeshSizes mesh;
  const OcpSolution fastest = solveOcp(buildVerticalDescent(model, mission, OcpObjective::MinimumTime, 0.0, mesh).problem);
  ASSERT_TRUE(fastest.ok()) << fastest.message;
  const double t_min = fastest.phases[0].duration;
  ASSERT_GT(t_min, 0.0);
  const OcpSolution best =
      solveOcp(buildMinimumEnergyVerticalDescent(model, mission, 1.02 * t_min, 3.0 * t_min, mesh).problem);
  ASSERT_TRUE(best.ok()) << best.message;
  const double t_best = best.phases[0].duration;
  EXPECT_GE(t_best, 1.02 * t_min * (1.0 - 1e-9));
  EXPECT_LE(t_best, 3.0 * t_min * (1.0 + 1e-9));
  for (double factor : {1.02, 1.25, 1.5, 2.0, 3.0})
  {
    const OcpSolution fixed =
        solveOcp(buildVerticalDescent(model, mission, OcpObjective::Energy, factor * t_min, mesh).problem);
    ASSERT_TRUE(fixed.ok()) << "T = " << factor << " T_min: " << fixed.message;
    EXPECT_GE(fixed.objective, best.objective * (1.0 - 1e-6)) << "T = " << factor << " T_min";
  }
  EXPECT_THROW(buildMinimumEnergyVerticalDescent(model, mission, 10.0, 5.0, mesh), std::invalid_argument);
}
