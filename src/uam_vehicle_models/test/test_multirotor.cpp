// Multirotor model (docs/vehicle_models.md): known-consequence numbers, derivative checks, solver robustness.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <uam_vehicle_models/atmosphere.h>
#include <uam_vehicle_models/multirotor.h>

#include "test_helpers.h"

namespace uvm = uam_vehicle_models;
using uvm_test::expectPartial;

namespace {
constexpr double kDeg = M_PI / 180.0;

/// The EHang of config/vehicles/ehang184.yaml with its density pinned to sea level: the published numbers
/// (docs/vehicle_models.md) are the sea-level (h = 0) values of the ISA the file uses.
uvm::MultirotorModel ehang() {
  uvm::MultirotorParams p = uvm_test::loadTestVehicle("ehang184").multirotor();
  p.sea_level_density = true;
  return uvm::MultirotorModel(p);
}

uvm::MultirotorModel withIsa(const std::string& name) {
  uvm::MultirotorParams p = uvm_test::loadTestVehicle(name).multirotor();
  p.sea_level_density = false;
  return uvm::MultirotorModel(p);
}
}  // namespace

// ---- docs/vehicle_models.md known consequences (EHang 184). All of them are sea-level numbers: ehang() pins the
// density to sea level, and the ISA comparisons below show that ISA at 500 m does not reproduce them.

TEST(EhangKnownNumbers, TheVehicleFileUsesIsaDensity) {
  const uvm::MultirotorModel file(uvm_test::loadTestVehicle("ehang184").multirotor());
  EXPECT_FALSE(file.params().sea_level_density);
  EXPECT_NEAR(file.density(500.0), uvm::isaDensity(500.0), 1e-12);
  // at h = 0 the ISA is the sea-level atmosphere: the published hover power holds there
  EXPECT_NEAR(file.hoverPower(0.0), ehang().hoverPower(0.0), 1e-9 * ehang().hoverPower(0.0));
  EXPECT_GT(file.hoverPower(500.0), ehang().hoverPower(500.0));
}

TEST(EhangKnownNumbers, HoverAtSeaLevel) {
  const uvm::MultirotorModel model = ehang();
  const double w = model.weight_N();
  EXPECT_NEAR(w, 240.0 * 9.80665, 1e-9);
  const double vh = model.hoverInducedVelocity(w, 0.0).value;
  EXPECT_NEAR(vh, 7.73, 0.005);                       // reference: v_h = 7.73 m/s
  EXPECT_NEAR(model.hoverPower(0.0), 36.4e3, 0.05e3);  // reference: P = 2 m g v_h = 36.4 kW
  EXPECT_NEAR(model.hoverPower(0.0), 2.0 * w * vh, 1e-9 * w * vh);
  // Hover as a trim at zero speed: T = m g, theta = 0, same power.
  const uvm::MultirotorLevelTrim hover = model.levelTrim(0.0, 0.0);
  EXPECT_NEAR(hover.thrust_N, w, 1e-9);
  EXPECT_NEAR(hover.theta_rad, 0.0, 1e-12);
  EXPECT_NEAR(hover.power_W, model.hoverPower(0.0), 1e-6);
}

TEST(EhangKnownNumbers, LevelTrimAtCruiseSpeed) {
  const uvm::MultirotorLevelTrim trim = ehang().levelTrim(27.78, 0.0);
  EXPECT_NEAR(trim.theta_rad / kDeg, 23.0, 0.05);   // reference: 23.0 deg
  EXPECT_NEAR(trim.thrust_N, 2557.0, 1.5);          // reference: 2557 N (measured 2556.2)
  EXPECT_NEAR(trim.induced_W, 11.5e3, 0.05e3);      // reference: induced 11.5 kW (measured 11.54)
  EXPECT_NEAR(trim.parasite_W, 27.7e3, 0.05e3);     // reference: parasite 27.7 kW (measured 27.71)
  // reference total 39.3 kW; its own split sums to 39.2, measured 39.25: +-0.1 kW covers the rounding.
  EXPECT_NEAR(trim.power_W, 39.3e3, 0.1e3);
  EXPECT_NEAR(trim.power_W, trim.induced_W + trim.parasite_W, 1e-9 * trim.power_W);
  // The induced velocity satisfies the momentum-theory fixed point.
  const uvm::MultirotorModel model = ehang();
  const double vh = model.hoverInducedVelocity(trim.thrust_N, 0.0).value;
  const double vcos = 27.78 * std::cos(trim.theta_rad), vsin = 27.78 * std::sin(trim.theta_rad);
  EXPECT_NEAR(trim.induced_velocity_mps, vh * vh / std::hypot(vcos, vsin + trim.induced_velocity_mps), 1e-10);
}

TEST(EhangKnownNumbers, FixedPitchCannotReachCruise) {
  const uvm::MultirotorModel model = ehang();
  const double v6 = model.maxLevelSpeed(6.0 * kDeg, 0.0);
  EXPECT_NEAR(v6, 13.8, 0.05);  // reference: 13.8 m/s (measured 13.835)
  EXPECT_LT(v6, model.params().cruise_speed_mps);
  EXPECT_NEAR(model.levelTrim(v6, 0.0).theta_rad, 6.0 * kDeg, 1e-9);
  // The collective-pitch bound (25 deg) reaches the cruise speed.
  EXPECT_GT(model.maxLevelSpeed(25.0 * kDeg, 0.0), model.params().cruise_speed_mps);
}

TEST(EhangKnownNumbers, VrsSafeDescent) {
  const uvm::MultirotorModel model = ehang();
  const double rate = model.maxVrsSafeDescentRate(0.0);
  EXPECT_NEAR(rate, 3.06, 0.005);  // reference: 0.28 sqrt(2) v_h = 3.06 m/s
  EXPECT_NEAR(rate, 0.28 * std::sqrt(2.0) * model.hoverInducedVelocity(model.weight_N(), 0.0).value, 1e-12);
  // The bound is exactly vrsRatio = -0.28 in axial descent at hover thrust.
  EXPECT_NEAR(model.vrsRatio(model.weight_N(), 0.0, -rate, 0.0, 0.0).value, -0.28, 1e-12);
  const double t = model.fastestVerticalDescentTime(500.0, 5.0);
  // docs/vehicle_models.md: "a little over 160 s" (dissertation 165 s, which includes transients we leave out).
  EXPECT_GT(t, 160.0);
  EXPECT_LT(t, 165.0);
  EXPECT_NEAR(t, 495.0 / rate, 1e-6 * t);  // sea level: constant rate (measured 161.76 s)
  EXPECT_DOUBLE_EQ(model.fastestVerticalDescentTime(5.0, 5.0), 0.0);
  EXPECT_THROW(model.fastestVerticalDescentTime(5.0, 500.0), std::invalid_argument);
}

TEST(EhangKnownNumbers, IsaDensityDoesNotReproduceTheSeaLevelNumbers) {
  // With ISA the same vehicle hovers at 500 m with v_h = 7.92 m/s and descends 500 -> 5 m in 159.8 s
  // (< 160 s): the reference numbers (docs/vehicle_models.md) are the sea-level ones.
  const uvm::MultirotorModel isa = withIsa("ehang184");
  // Momentum theory: v_h = sqrt(T_r / (2 rho A)) scales with sqrt(rho_0 / rho(h)) (rho from the ISA table test).
  const double vh_sea = ehang().hoverInducedVelocity(isa.weight_N(), 0.0).value;
  const double vh_500 = vh_sea * std::sqrt(uvm::isaDensity(0.0) / uvm::isaDensity(500.0));
  EXPECT_NEAR(isa.hoverInducedVelocity(isa.weight_N(), 500.0).value, vh_500, 1e-9 * vh_500);
  EXPECT_NEAR(vh_500, 7.92, 0.005);
  // The VRS-safe rate 0.28 sqrt(2) v_h(h) grows with altitude; the descent time is its integral
  // t = int_5^500 dh / rate(h), here by Simpson's rule on 990 panels (error far below the 0.01 s tolerance).
  const auto rate = [&](double h) {
    return 0.28 * std::sqrt(2.0) * vh_sea * std::sqrt(uvm::isaDensity(0.0) / uvm::isaDensity(h));
  };
  EXPECT_NEAR(isa.maxVrsSafeDescentRate(500.0), rate(500.0), 1e-9 * rate(500.0));
  const int panels = 990;
  const double step = 495.0 / panels;
  double integral = 1.0 / rate(5.0) + 1.0 / rate(500.0);
  for (int k = 1; k < panels; ++k)
    integral += (k % 2 ? 4.0 : 2.0) / rate(5.0 + k * step);
  integral *= step / 3.0;
  const double t_isa = isa.fastestVerticalDescentTime(500.0, 5.0);
  EXPECT_NEAR(t_isa, integral, 0.01);
  EXPECT_NEAR(integral, 159.8, 0.05);
  EXPECT_LT(t_isa, ehang().fastestVerticalDescentTime(500.0, 5.0));
  EXPECT_GT(isa.levelTrim(27.78, 500.0).theta_rad, 0.0);
  EXPECT_LT(isa.levelTrim(27.78, 500.0).theta_rad / kDeg, 22.5);  // less drag at 500 m ISA
}

TEST(EhangSteadyHelpers, DescentRateCapBinds) {
  uvm::MultirotorParams p = uvm_test::loadTestVehicle("ehang184").multirotor();
  p.descent_rate_max_mps = 2.0;  // below the VRS-safe 3.06 m/s
  const uvm::MultirotorModel model(p);
  EXPECT_NEAR(model.fastestVerticalDescentTime(500.0, 5.0), 495.0 / 2.0, 1e-9);
  // ISA with a cap crossing the VRS rate inside the interval: piecewise integral vs a fine midpoint sum.
  p.sea_level_density = false;
  const uvm::MultirotorModel isa(p);
  p.descent_rate_max_mps = 0.5 * (isa.maxVrsSafeDescentRate(5.0) + isa.maxVrsSafeDescentRate(500.0));
  const uvm::MultirotorModel crossing(p);
  double reference = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double h = 5.0 + (i + 0.5) * 495.0 / n;
    reference += (495.0 / n) / std::min(crossing.maxVrsSafeDescentRate(h), p.descent_rate_max_mps);
  }
  EXPECT_NEAR(crossing.fastestVerticalDescentTime(500.0, 5.0), reference, 1e-6 * reference);
}

TEST(EhangSteadyHelpers, MinPowerSpeedEnduranceRange) {
  const uvm::MultirotorModel model = ehang();
  const double v = model.minPowerSpeed(0.0);
  const double p = model.levelTrim(v, 0.0).power_W;
  EXPECT_GT(v, 5.0);
  EXPECT_LT(v, model.params().cruise_speed_mps);
  // A minimum: 0.1 m/s either side costs more (relative margin 1e-9 against round-off).
  EXPECT_LE(p, model.levelTrim(v - 0.1, 0.0).power_W * (1 + 1e-9));
  EXPECT_LE(p, model.levelTrim(v + 0.1, 0.0).power_W * (1 + 1e-9));
  EXPECT_LT(p, model.hoverPower(0.0));
  // Endurance and range: E / P and V E / P.
  const double energy_J = 50e3 * 3600.0;  // 50 kWh
  EXPECT_NEAR(model.endurance_s(v, energy_J, 0.0), energy_J / p, 1e-9 * energy_J / p);
  EXPECT_NEAR(model.range_m(27.78, energy_J, 0.0), 27.78 * energy_J / model.levelTrim(27.78, 0.0).power_W, 1e-6);
  // The max-endurance speed is the min-power speed: no speed on a grid endures longer.
  for (double s = 0.0; s <= model.params().vmo_mps; s += 0.5) {
    EXPECT_LE(model.endurance_s(s, energy_J, 0.0), model.endurance_s(v, energy_J, 0.0) * (1 + 1e-9)) << s;
  }
}

TEST(EhangSteadyHelpers, PowerLimitCapsMaxLevelSpeed) {
  uvm::MultirotorParams p = uvm_test::loadTestVehicle("ehang184").multirotor();
  p.max_power_W = 40e3;  // below the trim power at the 25 deg pitch-limited speed (29.14 m/s: 43.3 kW)
  const uvm::MultirotorModel model(p);
  const double v = model.maxLevelSpeed(25.0 * kDeg, 0.0);
  EXPECT_NEAR(model.levelTrim(v, 0.0).power_W, 40e3, 1e-3);
  EXPECT_LT(model.levelTrim(v, 0.0).theta_rad, 25.0 * kDeg);
  p.max_power_W = 20e3;  // below the minimum trim power (22.26 kW): cannot fly level at all
  EXPECT_DOUBLE_EQ(uvm::MultirotorModel(p).maxLevelSpeed(25.0 * kDeg, 0.0), 0.0);
}

// ---- Phantom 4 (docs/vehicle_models.md) ----

TEST(PhantomKnownNumbers, MinimumPowerSpeedRegion) {
  // The dissertation's mission (fixed 1200 s, range free, 5 m -> 5 m) minimizes the integral of P
  // over a fixed duration, so its cruise optimum is the minimum-power speed up to the end effects
  // of the 0.1 m/s boundary speeds (the mission optimum was 12.089 m/s, near the 10 m/s
  // return-to-home speed). The steady helper gives 11.38 m/s at 5 m ISA; the region tested is
  // [10, 12.1] m/s.
  const uvm::MultirotorModel model(uvm_test::loadTestVehicle("phantom4").multirotor());
  const double v = model.minPowerSpeed(5.0);
  EXPECT_GE(v, 10.0);
  EXPECT_LE(v, 12.1);
  EXPECT_LT(model.levelTrim(v, 5.0).power_W, model.levelTrim(12.089, 5.0).power_W * (1 + 1e-12));
  // Plain rotors: hover P = m g v_h (no coaxial factor).
  const double vh = model.hoverInducedVelocity(model.weight_N(), 5.0).value;
  EXPECT_NEAR(model.hoverPower(5.0), model.weight_N() * vh, 1e-12);
  EXPECT_DOUBLE_EQ(model.inducedPowerFactor(), 1.0);
}

// ---- derivative checks, value-parameterized over the multirotor configs ----

struct PointCase {
  double thrust_factor;  // T / (m g)
  double vx, vh, theta, altitude;
  const char* label;
};

class MultirotorDerivatives : public ::testing::TestWithParam<const char*> {
 protected:
  // ISA so that the altitude partials are exercised.
  uvm::MultirotorModel model_ = withIsa(GetParam());
  const std::vector<PointCase> cases_ = {
      {1.0, 0.0, 0.0, 0.0, 5.0, "hover"},
      {1.08, 20.0, 0.0, 0.35, 500.0, "forward flight"},
      {1.1, 5.0, 3.0, 0.1, 200.0, "climb"},
      {0.95, 10.0, -2.0, 0.2, 300.0, "forward descent"},
      {0.98, 0.0, -1.5, 0.0, 100.0, "slight axial descent"},
      {0.9, 12.0, -4.0, -0.15, 50.0, "descent, negative pitch"},
  };
};

TEST_P(MultirotorDerivatives, DynamicsJacobians) {
  for (const PointCase& c : cases_) {
    uvm::MultirotorState y(100.0, c.altitude, c.vx, c.vh);
    uvm::MultirotorControl u(c.theta, c.thrust_factor * model_.weight_N());
    uvm::MultirotorDynamicsJacobian jac;
    model_.dynamics(y, u, &jac);
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col < 4; ++col) {
        expectPartial(std::string(c.label) + " df/dy(" + std::to_string(row) + "," + std::to_string(col) + ")",
                      jac.df_dy(row, col),
                      [&](double x) { uvm::MultirotorState yy = y; yy(col) = x; return model_.dynamics(yy, u)(row); },
                      y(col));
      }
      for (int col = 0; col < 2; ++col) {
        expectPartial(std::string(c.label) + " df/du(" + std::to_string(row) + "," + std::to_string(col) + ")",
                      jac.df_du(row, col),
                      [&](double x) { uvm::MultirotorControl uu = u; uu(col) = x; return model_.dynamics(y, uu)(row); },
                      u(col));
      }
    }
  }
}

// Checks all six partials of a MultirotorScalar function of (v_i, T, V_x, V_h, theta, h).
void checkPointPartials(const std::string& what, const uvm::MultirotorScalar& s,
                        const std::function<uvm::MultirotorScalar(double, double, double, double, double, double)>& f,
                        double vi, double thrust, double vx, double vh, double theta, double h) {
  EXPECT_DOUBLE_EQ(s.value, f(vi, thrust, vx, vh, theta, h).value) << what;
  expectPartial(what + " d/dv_i", s.d_induced_velocity, [&](double x) { return f(x, thrust, vx, vh, theta, h).value; }, vi);
  expectPartial(what + " d/dT", s.d_thrust, [&](double x) { return f(vi, x, vx, vh, theta, h).value; }, thrust);
  expectPartial(what + " d/dVx", s.d_vx, [&](double x) { return f(vi, thrust, x, vh, theta, h).value; }, vx);
  expectPartial(what + " d/dVh", s.d_vh, [&](double x) { return f(vi, thrust, vx, x, theta, h).value; }, vh);
  expectPartial(what + " d/dtheta", s.d_theta, [&](double x) { return f(vi, thrust, vx, vh, x, h).value; }, theta);
  expectPartial(what + " d/dh", s.d_altitude, [&](double x) { return f(vi, thrust, vx, vh, theta, x).value; }, h);
}

TEST_P(MultirotorDerivatives, InducedVelocityResidualPowerVrs) {
  for (const PointCase& c : cases_) {
    const double thrust = c.thrust_factor * model_.weight_N();
    const double vi = model_.inducedVelocity(thrust, c.vx, c.vh, c.theta, c.altitude).value;
    const std::string label(c.label);
    const auto residual = [&](double v, double t, double vx, double vh, double th, double h) {
      return model_.inducedVelocityResidual(v, t, vx, vh, th, h);
    };
    // Off the root too (v_i * 1.3), where the residual is not 0.
    for (double vi_eval : {vi, 1.3 * vi}) {
      checkPointPartials(label + " residual", residual(vi_eval, thrust, c.vx, c.vh, c.theta, c.altitude), residual,
                         vi_eval, thrust, c.vx, c.vh, c.theta, c.altitude);
    }
    const auto power = [&](double v, double t, double vx, double vh, double th, double) {
      return model_.power(t, v, vx, vh, th);
    };
    checkPointPartials(label + " power", power(vi, thrust, c.vx, c.vh, c.theta, c.altitude), power, vi, thrust, c.vx,
                       c.vh, c.theta, c.altitude);
    const auto vrs = [&](double, double t, double vx, double vh, double th, double h) {
      return model_.vrsRatio(t, vx, vh, th, h);
    };
    checkPointPartials(label + " vrs", vrs(vi, thrust, c.vx, c.vh, c.theta, c.altitude), vrs, vi, thrust, c.vx, c.vh,
                       c.theta, c.altitude);
    const auto solved = [&](double, double t, double vx, double vh, double th, double h) {
      return model_.inducedVelocity(t, vx, vh, th, h);
    };
    checkPointPartials(label + " v_i solver (IFT)", solved(vi, thrust, c.vx, c.vh, c.theta, c.altitude), solved, vi,
                       thrust, c.vx, c.vh, c.theta, c.altitude);
    const auto hover_vi = [&](double, double t, double, double, double, double h) {
      return model_.hoverInducedVelocity(t, h);
    };
    checkPointPartials(label + " v_h", hover_vi(vi, thrust, c.vx, c.vh, c.theta, c.altitude), hover_vi, vi, thrust,
                       c.vx, c.vh, c.theta, c.altitude);
    // The split adds up to the total.
    const uvm::MultirotorPowerSplit split = model_.powerSplit(thrust, vi, c.vx, c.vh, c.theta);
    EXPECT_NEAR(split.total_W, split.induced_W + split.parasite_W, 1e-12 * std::fabs(split.total_W) + 1e-12);
    EXPECT_DOUBLE_EQ(split.total_W, model_.power(thrust, vi, c.vx, c.vh, c.theta).value);
  }
}

INSTANTIATE_TEST_SUITE_P(Vehicles, MultirotorDerivatives, ::testing::Values("ehang184", "phantom4"),
                         uvm_test::vehicleNameParam);

// ---- induced-velocity solver robustness ----

class InducedVelocitySolver : public ::testing::TestWithParam<const char*> {};

TEST_P(InducedVelocitySolver, ConvergesOnAGridOfFlightConditions) {
  // Grid: T/(m g) in {0.3, 1, 1.8}, V_x in [0, 35], V_h in [-10, 10], theta in [-0.5, 0.5] rad, ISA 0 / 1000 m.
  // Each solution: finite, positive, residual |r| <= 1e-9 v_h^4, and the largest root (r > 0 on a
  // grid of 200 points from 1.001 v_i to v_i + |V sin alpha| + 2 v_h).
  const uvm::MultirotorModel model = withIsa(GetParam());
  int checked = 0;
  for (double tf : {0.3, 1.0, 1.8}) {
    for (double vx = 0.0; vx <= 35.0; vx += 5.0) {
      for (double vh = -10.0; vh <= 10.0; vh += 2.5) {
        for (double theta = -0.5; theta <= 0.5001; theta += 0.25) {
          for (double h : {0.0, 1000.0}) {
            const double thrust = tf * model.weight_N();
            const double vi = model.inducedVelocity(thrust, vx, vh, theta, h).value;
            const double axial = vx * std::sin(theta) + vh * std::cos(theta);
            const double vh4 = std::pow(model.hoverInducedVelocity(thrust, h).value, 4);
            ASSERT_TRUE(std::isfinite(vi));
            EXPECT_GT(vi, 0.0);
            const double span = std::fabs(axial) + 2.0 * std::sqrt(std::sqrt(vh4));
            for (int k = 0; k < 200; ++k) {
              const double above = 1.001 * vi + span * k / 199.0;
              ASSERT_GT(model.inducedVelocityResidual(above, thrust, vx, vh, theta, h).value, 0.0)
                  << "root above v_i at " << above << " (T " << thrust << " vx " << vx << " vh " << vh << ")";
            }
            EXPECT_LE(std::fabs(model.inducedVelocityResidual(vi, thrust, vx, vh, theta, h).value), 1e-9 * vh4)
                << "T " << thrust << " vx " << vx << " vh " << vh << " theta " << theta << " h " << h;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 3 * 8 * 9 * 5 * 2);
}

TEST_P(InducedVelocitySolver, ClosedFormLimits) {
  const uvm::MultirotorModel model = withIsa(GetParam());
  const double w = model.weight_N();
  const double vh = model.hoverInducedVelocity(w, 0.0).value;
  // Hover: v_i = v_h.
  EXPECT_NEAR(model.inducedVelocity(w, 0.0, 0.0, 0.0, 0.0).value, vh, 1e-12 * vh);
  // Axial climb / descent (theta = 0, V_x = 0): v_i = -V_c/2 + sqrt(V_c^2/4 + v_h^2), including deep
  // descent beyond the windmill-brake boundary (V_c = -2.5 v_h) where the normal-working-state branch is returned.
  for (double vc : {4.0, 0.5, -0.5, -0.28 * std::sqrt(2.0) * vh, -1.5 * vh, -2.5 * vh}) {
    const double expected = -vc / 2.0 + std::sqrt(vc * vc / 4.0 + vh * vh);
    EXPECT_NEAR(model.inducedVelocity(w, 0.0, vc, 0.0, 0.0).value, expected, 1e-10 * expected) << vc;
  }
  // Fast edgewise flight: v_i -> v_h^2 / V (Glauert), within 0.5 % at V = 10 v_h.
  const double v = 10.0 * vh;
  EXPECT_NEAR(model.inducedVelocity(w, v, 0.0, 0.0, 0.0).value, vh * vh / v, 0.005 * vh * vh / v);
  // Zero thrust: zero induced velocity.
  EXPECT_DOUBLE_EQ(model.inducedVelocity(0.0, 10.0, 0.0, 0.1, 0.0).value, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Vehicles, InducedVelocitySolver, ::testing::Values("ehang184", "phantom4"),
                         uvm_test::vehicleNameParam);

TEST(MultirotorParamsValidation, RejectsNonPhysicalValuesNamingTheField) {
  const auto expectRejected = &uvm_test::expectRejectedNamingField<uvm::MultirotorModel, uvm::MultirotorParams>;
  uvm::MultirotorParams p;
  p.mass_kg = -1.0;
  expectRejected(p, "mass_kg");
  p = {};
  p.rotor_radius_m = 0.0;
  expectRejected(p, "rotor_radius_m");
  p = {};
  p.flat_plate_front_m2 = -0.5;
  expectRejected(p, "flat_plate_front_m2");
  p = {};
  p.thrust_max_N = 1000.0;  // below the weight
  expectRejected(p, "thrust_max_N");
  p = {};
  p.altitude_min_m = 4000.0;
  expectRejected(p, "altitude_min_m");
  p = {};
  p.num_rotors = 7;
  expectRejected(p, "num_rotors");
  p = {};
  p.vrs_ratio_min = 0.28;
  expectRejected(p, "vrs_ratio_min");
  EXPECT_NO_THROW(uvm::MultirotorModel(uvm::MultirotorParams{}));
}
