// Vahana tilt-wing arrival (docs/vehicle_models.md, docs/conops.md): phase-model derivatives, the reported power, and the
// reference case (50 km, h 500 -> 5 m, RTA 1500 s) at the five constant cruise speeds and free speed.
#include <gtest/gtest.h>
#include <uam_trajopt/tiltwing_ocp.h>
#include <uam_trajopt/trajectory_planner.h>

#include "phase_jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace
{
using namespace uam_trajopt;
namespace um = uam_vehicle_models;

std::shared_ptr<const um::TiltWingModel> vahanaModel()
{
  return std::make_shared<um::TiltWingModel>(um::TiltWingParams());
}

/// A deterministic point of each phase kind: cruise [x, V, alpha, T], transition [x, V],
/// hover [x], descent [h, V_c, T, dT/dt].
std::vector<double> pointOf(FlightPhase kind)
{
  switch (kind)
  {
    case FlightPhase::Cruise:
      return {1234.0, 52.0, 0.12, 1400.0};
    case FlightPhase::Transition:
      return {45000.0, 20.0};
    case FlightPhase::Hover:
      return {50000.0};
    case FlightPhase::Descent:
      return {321.0, -1.7, 7200.0, 35.0};
  }
  return {};
}

class TiltWingPhases : public ::testing::TestWithParam<FlightPhase>
{
};

// Analytic point Jacobian against central differences of evaluate(), with a non-zero thrust-rate
// weight (the descent's regularization). Tolerance: 1e-6 relative to the entry size + 1e-6.
TEST_P(TiltWingPhases, JacobianMatchesCentralDifferences)
{
  const TiltWingPhaseDynamics d(vahanaModel(), GetParam(), 500.0, 50000.0, 0.05);
  uam_trajopt_test::expectJacobianMatchesCentralDifferences(d, pointOf(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(AllKinds, TiltWingPhases,
                         ::testing::Values(FlightPhase::Cruise, FlightPhase::Transition, FlightPhase::Hover,
                                           FlightPhase::Descent));

// The descent carries thrust as a state driven by dT/dt: its derivative is the rate, only [h, V_c]
// are re-integrated, the integrand adds w_T (dT/dt)^2, and the power reported (the energy the
// planner integrates) is T (V_c + v_i) / eta alone (1e-9 relative).
TEST(TiltWingDescent, ThrustIsARateDrivenStateAndPowerExcludesTheRegularization)
{
  auto model = vahanaModel();
  const double weight = 0.05;
  const TiltWingPhaseDynamics d(model, FlightPhase::Descent, 500.0, 50000.0, weight);
  ASSERT_EQ(d.numStates(), 3);
  ASSERT_EQ(d.numControls(), 1);
  EXPECT_EQ(d.numIntegratedStates(), 2);
  const std::vector<double> w = pointOf(FlightPhase::Descent);
  std::vector<double> out(d.numOutputs());
  d.evaluate(w.data(), out.data(), nullptr);
  EXPECT_DOUBLE_EQ(out[2], w[3]);  // dT/dt
  const double power = model->verticalPower(w[1], w[2], w[0]).value;
  ProfilePoint pt;
  d.toProfile(w.data(), out.data(), pt);
  EXPECT_NEAR(pt.power, power, 1e-9 * power);
  EXPECT_NEAR(pt.thrust, w[2], 1e-12);
  EXPECT_NEAR(out.back(), power + weight * w[3] * w[3], 1e-9 * power);
}

TrajectoryRequest vahana(double speed)
{
  TrajectoryRequest r;
  r.vehicle_type = "vahana";
  r.time_to_arrival_s = 1500.0;
  r.cruise_mode = static_cast<int>(CruiseMode::ConstantSpeed);
  r.cruise_speed_mps = speed;
  return r;
}

const TrajectoryPlanner& planner()
{
  static const TrajectoryPlanner p{PlannerOptions()};
  return p;
}

/// Reference-case result per constant cruise speed, solved once per test binary.
const TrajectoryResult& referenceCase(double speed)
{
  static std::map<double, TrajectoryResult> results;
  auto it = results.find(speed);
  if (it == results.end())
    it = results.emplace(speed, planner().plan(vahana(speed))).first;
  return it->second;
}

// docs/vehicle_models.md reference case: phases, durations and the constant cruise speed are consistent.
TEST(TiltWing, ReferenceCasePhasesAndBookkeeping)
{
  const TrajectoryResult& slow = referenceCase(45.5);
  ASSERT_EQ(slow.status, PlanStatus::Optimal) << slow.message;
  ASSERT_EQ(slow.phases.size(), 4u);
  EXPECT_EQ(slow.phases[0].phase, FlightPhase::Cruise);
  EXPECT_EQ(slow.phases[3].phase, FlightPhase::Descent);
  // constant speed: the cruise covers (50 km - transition distance) at 45.5 m/s
  EXPECT_NEAR(slow.profile.front().vx, 45.5, 1e-6);
  double total = 0.0;
  for (const auto& p : slow.phases)
    total += p.duration_s;
  EXPECT_NEAR(total, 1500.0, 1e-6);
  EXPECT_NEAR(slow.profile.back().h, 5.0, 1e-3);
  // the vertical descent from 500 m cannot be faster than the VRS-limited ~151 s of docs/vehicle_models.md
  EXPECT_GT(slow.phases[3].duration_s, 150.0);
}

// Delay the cruise does not absorb waits in the hover at cruise altitude after the conversion, not low over the
// pad: at every constant cruise speed the aircraft is below cruise altitude only for its vertical descent, at
// most 5 % longer than the fastest VRS-limited one (about 151 s from 500 m, docs/vehicle_models.md).
TEST(TiltWing, DelayWaitsAtCruiseAltitudeNotOverThePad)
{
  for (double speed : {45.5, 60.0, 80.0})
  {
    const TrajectoryResult& r = referenceCase(speed);
    ASSERT_EQ(r.status, PlanStatus::Optimal) << speed << " m/s: " << r.message;
    double first_low = r.profile.back().t;
    for (const ProfilePoint& p : r.profile)
      if (p.h < 500.0 - 1.0)
      {
        first_low = p.t;
        break;
      }
    const double low_s = r.profile.back().t - first_low;
    EXPECT_GT(low_s, 150.0) << speed << " m/s";
    EXPECT_LT(low_s, 1.05 * 152.0 + 1.0) << speed << " m/s";
    EXPECT_GT(r.phaseDuration(FlightPhase::Hover), 0.0) << speed << " m/s: the delay is hovered at cruise altitude";
  }
}

// docs/transcription.md mesh accuracy at every constant cruise speed of the reference case: open-loop RK4 from
// the optimal controls lands within 2 m of the fix altitude and 1 % (500 m) of the distance.
TEST(TiltWing, ReintegrationLandsWithinSpecAtEveryCruiseSpeed)
{
  for (double speed : {45.5, 50.0, 60.0, 70.0, 80.0})
  {
    const TrajectoryResult& r = referenceCase(speed);
    ASSERT_EQ(r.status, PlanStatus::Optimal) << speed << " m/s: " << r.message;
    EXPECT_LT(r.reintegration_error_altitude_m, 2.0) << speed << " m/s";
    EXPECT_LT(r.reintegration_error_distance_m, 0.01 * 50000.0) << speed << " m/s";
  }
}

// The dissertation's finding: delay is best put into cruise at the slowest speed, so the energy
// grows strictly with the constant cruise speed (45.5 < 50 < 60 < 70 < 80 m/s; the measured gaps
// are 15-32 MJ on about 90-200 MJ, so "strictly" carries a 1 % margin), and the free-speed mode,
// a relaxation of every constant speed, flies the slowest one: its energy is within 0.1 % of
// the 45.5 m/s energy (and not above it by more than the solver tolerance, 1e-5 relative).
TEST(TiltWing, SlowestCruiseIsCheapestAndFreeSpeedFindsIt)
{
  const std::vector<double> speeds = {45.5, 50.0, 60.0, 70.0, 80.0};
  for (size_t i = 0; i + 1 < speeds.size(); ++i)
  {
    const TrajectoryResult &a = referenceCase(speeds[i]), &b = referenceCase(speeds[i + 1]);
    ASSERT_EQ(a.status, PlanStatus::Optimal) << a.message;
    ASSERT_EQ(b.status, PlanStatus::Optimal) << b.message;
    EXPECT_LT(a.energy_J * 1.01, b.energy_J) << speeds[i] << " vs " << speeds[i + 1] << " m/s";
  }
  TrajectoryRequest free_speed = vahana(0.0);
  free_speed.cruise_mode = static_cast<int>(CruiseMode::FreeSpeed);
  const TrajectoryResult f = planner().plan(free_speed);
  ASSERT_EQ(f.status, PlanStatus::Optimal) << f.message;
  const double slowest = referenceCase(45.5).energy_J;
  EXPECT_LT(f.energy_J, slowest * (1.0 + 1e-5));
  EXPECT_NEAR(f.energy_J, slowest, 1e-3 * slowest);
  EXPECT_LT(f.reintegration_error_altitude_m, 2.0);
  EXPECT_LT(f.reintegration_error_distance_m, 0.01 * 50000.0);
}

// docs/transcription.md: the energy at the default mesh is within 0.5 % of a twice-finer mesh, on the case with
// the longest descent (80 m/s cruise).
TEST(TiltWing, EnergyConvergedOnTwiceFinerMesh)
{
  const TrajectoryResult& coarse = referenceCase(80.0);
  ASSERT_EQ(coarse.status, PlanStatus::Optimal) << coarse.message;
  PlannerOptions fine_options;
  fine_options.mesh_factor = 2.0;
  const TrajectoryResult fine = TrajectoryPlanner(fine_options).plan(vahana(80.0));
  ASSERT_EQ(fine.status, PlanStatus::Optimal) << fine.message;
  EXPECT_NEAR(coarse.energy_J, fine.energy_J, 5e-3 * fine.energy_J);
  EXPECT_LT(fine.reintegration_error_altitude_m, 2.0);
}

TEST(TiltWing, RejectsCruiseSpeedOutsideBounds)
{
  const TrajectoryResult r = planner().plan(vahana(30.0));  // below 1.3 V_stall = 45.5
  EXPECT_EQ(r.status, PlanStatus::BadRequest);
  EXPECT_NE(r.message.find("cruise_speed"), std::string::npos) << r.message;
}

}  // namespace
