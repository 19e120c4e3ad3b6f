// Tilt-wing model (docs/vehicle_models.md): descent time, cruise trim, transition, derivative checks.
#include <gtest/gtest.h>

#include <cmath>

#include <uam_vehicle_models/atmosphere.h>
#include <uam_vehicle_models/tiltwing.h>

#include "test_helpers.h"

namespace uvm = uam_vehicle_models;
using uvm_test::expectPartial;

namespace {
uvm::TiltWingModel vahana() { return uvm::TiltWingModel(uvm_test::loadTestVehicle("vahana").tiltWing()); }
}  // namespace

TEST(VahanaKnownNumbers, VerticalDescentTime) {
  // docs/vehicle_models.md: fastest VRS-safe descent 500 -> 5 m about 150 s (dissertation 151 s). This is an ISA
  // number (vahana.yaml: sea_level_density false): measured 151.59 s; at sea level the same model
  // gives 153.44 s. Tolerance: within 1 s of 151 s.
  const uvm::TiltWingModel model = vahana();
  ASSERT_FALSE(model.params().sea_level_density);
  const double t = model.fastestVerticalDescentTime(500.0, 5.0);
  EXPECT_NEAR(t, 151.0, 1.0);
  uvm::TiltWingParams sea = model.params();
  sea.sea_level_density = true;
  const uvm::TiltWingModel sea_model(sea);
  const double t_sea = sea_model.fastestVerticalDescentTime(500.0, 5.0);
  EXPECT_NEAR(t_sea, 495.0 / sea_model.maxVrsSafeDescentRate(0.0), 1e-6 * t_sea);
  EXPECT_NEAR(t_sea, 153.44, 0.05);
  // The rate bound is V_c / v_h = vrs_ratio_min at hover thrust.
  const double rate = model.maxVrsSafeDescentRate(500.0);
  EXPECT_NEAR(model.vrsRatio(-rate, model.weight_N(), 500.0).value, -0.28, 1e-12);
}

TEST(VahanaKnownNumbers, HoverAndTransitionPower) {
  const uvm::TiltWingModel model = vahana();
  const double w = model.weight_N();
  const double vh = std::sqrt(w / 8.0 / (2.0 * uvm::isaDensity(500.0) * M_PI * 0.95 * 0.95));
  EXPECT_NEAR(model.hoverPower(500.0), w * vh / 0.8, 1e-9 * w * vh);
  EXPECT_NEAR(model.transitionPower(500.0).value, model.hoverPower(500.0), 1e-9);
  // Hover is the V_c = 0 point of the vertical model: v_i = v_h, P = T v_h / eta.
  EXPECT_NEAR(model.verticalInducedVelocity(0.0, w, 500.0).value, vh, 1e-12 * vh);
  EXPECT_NEAR(model.verticalPower(0.0, w, 500.0).value, model.hoverPower(500.0), 1e-6);
  EXPECT_NEAR(model.verticalAcceleration(0.0, w, 500.0).value, 0.0, 1e-12);
}

TEST(VahanaCruise, TrimSatisfiesLevelFlightOverTheSpeedRange) {
  const uvm::TiltWingModel model = vahana();
  double previous_alpha = 1.0;
  for (double v : {45.5, 50.0, 60.0, 70.0, 80.0}) {  // docs/vehicle_models.md reference speeds
    const uvm::TiltWingCruiseTrim trim = model.cruiseTrim(v, 500.0);
    EXPECT_NEAR(model.cruiseAcceleration(v, trim.alpha_rad, trim.thrust_N, 500.0).value, 0.0, 1e-9) << v;
    EXPECT_NEAR(model.cruiseVerticalForceResidual(v, trim.alpha_rad, trim.thrust_N, 500.0).value, 0.0, 1e-6) << v;
    EXPECT_NEAR(trim.power_W, trim.induced_W + trim.parasite_W, 1e-9 * trim.power_W) << v;
    EXPECT_NEAR(trim.power_W, trim.drag_N * v / 0.8, 1e-9 * trim.power_W) << v;
    EXPECT_GT(trim.alpha_rad, 0.0);
    EXPECT_LT(trim.alpha_rad, previous_alpha);  // less angle of attack at higher speed
    EXPECT_LT(trim.lift_coefficient, model.params().cl_max);
    previous_alpha = trim.alpha_rad;
  }
  // Measured at 45.5 m/s, 500 m ISA: alpha 8.88 deg, C_L 0.672, T 785.5 N, P 44.14 kW.
  const uvm::TiltWingCruiseTrim slow = model.cruiseTrim(45.5, 500.0);
  EXPECT_NEAR(slow.alpha_rad * 180.0 / M_PI, 8.88, 0.01);
  EXPECT_NEAR(slow.power_W, 44.14e3, 0.01e3);
  // Induced-drag power falls and zero-lift power rises with speed.
  const uvm::TiltWingCruiseTrim fast = model.cruiseTrim(80.0, 500.0);
  EXPECT_LT(fast.induced_W, slow.induced_W);
  EXPECT_GT(fast.parasite_W, slow.parasite_W);
  // Below the stall speed the trim needs C_L > cl_max: a clear error.
  EXPECT_THROW(model.cruiseTrim(20.0, 500.0), std::runtime_error);
  EXPECT_THROW(model.cruiseTrim(-1.0, 500.0), std::invalid_argument);
  // Consistency of the vehicle data: C_L = cl_max at V_stall (35 m/s) at sea level, within 0.5 %.
  uvm::TiltWingParams sea = model.params();
  sea.sea_level_density = true;
  const double cl_at_stall = 2.0 * model.weight_N() / (1.225 * 35.0 * 35.0 * sea.wing_area_m2);
  EXPECT_NEAR(cl_at_stall, sea.cl_max, 0.005 * sea.cl_max);
}

TEST(VahanaTransition, ClosedFormMatchesIntegratedDeceleration) {
  // RK4 integration of dV/dt = transitionAcceleration(V), dx/dt = V from 45.5 m/s until V reaches
  // transition_end_speed_mps; closed-form time and distance agree within 1e-6 relative.
  const uvm::TiltWingModel model = vahana();
  const double h = 500.0, v_end = model.params().transition_end_speed_mps;
  double v = 45.5, x = 0.0, t = 0.0;
  const double dt = 1e-3;
  const auto acc = [&](double s) { return model.transitionAcceleration(s, h).value; };
  while (true) {
    const double k1 = acc(v), k2 = acc(v + 0.5 * dt * k1), k3 = acc(v + 0.5 * dt * k2), k4 = acc(v + dt * k3);
    const double v_next = v + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (v_next <= v_end) {
      const double frac = (v - v_end) / (v - v_next);  // linear interpolation of the last step
      t += frac * dt;
      x += frac * dt * 0.5 * (v + v_end);
      break;
    }
    x += dt * 0.5 * (v + v_next);
    t += dt;
    v = v_next;
  }
  const double t_closed = model.transitionTime_s(45.5, h), x_closed = model.transitionDistance_m(45.5, h);
  EXPECT_NEAR(t, t_closed, 1e-6 * t_closed);
  EXPECT_NEAR(x, x_closed, 1e-5 * x_closed);  // trapezoidal distance: slightly looser
  EXPECT_NEAR(model.transitionEnergy_J(45.5, h), model.transitionPower(h).value * t_closed, 1e-6);
  EXPECT_DOUBLE_EQ(model.transitionTime_s(0.5, h), 0.0);
  // Initial deceleration: D / m with D = q S (0.039 + 1 * sin 90 deg).
  const double q = 0.5 * uvm::isaDensity(h) * 45.5 * 45.5;
  EXPECT_NEAR(-acc(45.5), q * 8.93 * 1.039 / 752.2, 1e-9);
}

// ---- derivative checks (central differences, relative tolerance uvm_test::kRelTol = 1e-5) ----

namespace {
void checkPartials(const std::string& what, const uvm::TiltWingScalar& s,
                   const std::function<double(double, double, double, double)>& f, double v, double alpha,
                   double thrust, double h) {
  EXPECT_DOUBLE_EQ(s.value, f(v, alpha, thrust, h)) << what;
  expectPartial(what + " d/dV", s.d_speed, [&](double x) { return f(x, alpha, thrust, h); }, v);
  expectPartial(what + " d/dalpha", s.d_alpha, [&](double x) { return f(v, x, thrust, h); }, alpha);
  expectPartial(what + " d/dT", s.d_thrust, [&](double x) { return f(v, alpha, x, h); }, thrust);
  expectPartial(what + " d/dh", s.d_altitude, [&](double x) { return f(v, alpha, thrust, x); }, h);
}
}  // namespace

TEST(TiltWingDerivatives, CruiseFunctions) {
  const uvm::TiltWingModel m = vahana();
  for (const auto& [v, alpha, thrust, h] : {std::tuple{45.5, 0.15, 800.0, 500.0}, std::tuple{70.0, 0.05, 1500.0, 1200.0},
                                            std::tuple{60.0, -0.02, 3000.0, 10.0}}) {
    checkPartials("C_L", m.liftCoefficient(alpha), [&](double, double a, double, double) { return m.liftCoefficient(a).value; },
                  v, alpha, thrust, h);
    checkPartials("lift", m.lift(v, alpha, h),
                  [&](double s, double a, double, double hh) { return m.lift(s, a, hh).value; }, v, alpha, thrust, h);
    checkPartials("drag", m.cruiseDrag(v, alpha, h),
                  [&](double s, double a, double, double hh) { return m.cruiseDrag(s, a, hh).value; }, v, alpha, thrust, h);
    checkPartials("acceleration", m.cruiseAcceleration(v, alpha, thrust, h),
                  [&](double s, double a, double t, double hh) { return m.cruiseAcceleration(s, a, t, hh).value; }, v,
                  alpha, thrust, h);
    checkPartials("vertical residual", m.cruiseVerticalForceResidual(v, alpha, thrust, h),
                  [&](double s, double a, double t, double hh) { return m.cruiseVerticalForceResidual(s, a, t, hh).value; },
                  v, alpha, thrust, h);
    checkPartials("power", m.cruisePower(v, alpha, thrust),
                  [&](double s, double a, double t, double) { return m.cruisePower(s, a, t).value; }, v, alpha, thrust, h);
  }
}

TEST(TiltWingDerivatives, TransitionFunctions) {
  const uvm::TiltWingModel m = vahana();
  for (const auto& [v, h] : {std::pair{45.5, 500.0}, std::pair{10.0, 50.0}, std::pair{2.0, 1500.0}}) {
    checkPartials("transition drag", m.transitionDrag(v, h),
                  [&](double s, double, double, double hh) { return m.transitionDrag(s, hh).value; }, v, 0.0, 0.0, h);
    checkPartials("transition acceleration", m.transitionAcceleration(v, h),
                  [&](double s, double, double, double hh) { return m.transitionAcceleration(s, hh).value; }, v, 0.0,
                  0.0, h);
    checkPartials("transition power", m.transitionPower(h),
                  [&](double, double, double, double hh) { return m.transitionPower(hh).value; }, v, 0.0, 0.0, h);
  }
}

TEST(TiltWingDerivatives, VerticalFunctions) {
  const uvm::TiltWingModel m = vahana();
  const double w = m.weight_N();
  for (const auto& [vc, thrust, h] : {std::tuple{-3.0, w, 500.0}, std::tuple{0.0, 1.05 * w, 5.0},
                                      std::tuple{2.0, 1.2 * w, 100.0}, std::tuple{-1.0, 0.9 * w, 300.0}}) {
    checkPartials("v_h", m.hoverInducedVelocity(thrust, h),
                  [&](double, double, double t, double hh) { return m.hoverInducedVelocity(t, hh).value; }, vc, 0.0,
                  thrust, h);
    checkPartials("vertical acceleration", m.verticalAcceleration(vc, thrust, h),
                  [&](double s, double, double t, double hh) { return m.verticalAcceleration(s, t, hh).value; }, vc, 0.0,
                  thrust, h);
    checkPartials("vertical v_i", m.verticalInducedVelocity(vc, thrust, h),
                  [&](double s, double, double t, double hh) { return m.verticalInducedVelocity(s, t, hh).value; }, vc,
                  0.0, thrust, h);
    checkPartials("vertical power", m.verticalPower(vc, thrust, h),
                  [&](double s, double, double t, double hh) { return m.verticalPower(s, t, hh).value; }, vc, 0.0,
                  thrust, h);
    checkPartials("vrs ratio", m.vrsRatio(vc, thrust, h),
                  [&](double s, double, double t, double hh) { return m.vrsRatio(s, t, hh).value; }, vc, 0.0, thrust, h);
    // v_i solves momentum theory v_i (V_c + v_i) = v_h^2.
    const double vi = m.verticalInducedVelocity(vc, thrust, h).value;
    const double vh = m.hoverInducedVelocity(thrust, h).value;
    EXPECT_NEAR(vi * (vc + vi), vh * vh, 1e-10 * vh * vh);
  }
}

TEST(TiltWingParamsValidation, RejectsNonPhysicalValuesNamingTheField) {
  const auto expectRejected = &uvm_test::expectRejectedNamingField<uvm::TiltWingModel, uvm::TiltWingParams>;
  uvm::TiltWingParams p;
  p.mass_kg = 0.0;
  expectRejected(p, "mass_kg");
  p = {};
  p.rotor_radius_m = -0.95;
  expectRejected(p, "rotor_radius_m");
  p = {};
  p.aspect_ratio = 8.0;  // inconsistent with span^2 / area = 5.29
  expectRejected(p, "aspect_ratio");
  p = {};
  p.propeller_efficiency = 1.2;
  expectRejected(p, "propeller_efficiency");
  p = {};
  p.cruise_speed_min_mps = 90.0;  // above the max
  expectRejected(p, "cruise_speed");
  p = {};
  p.wing_area_m2 = -8.93;
  expectRejected(p, "wing_area_m2");
  EXPECT_NO_THROW(uvm::TiltWingModel(uvm::TiltWingParams{}));
}
