// Battery pack model and Monte Carlo feasibility (docs/vehicle_models.md "Battery").
#include <gtest/gtest.h>

#include <cmath>

#include <yaml-cpp/yaml.h>

#include <uam_vehicle_models/battery.h>
#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/vehicle.h>

#include "test_helpers.h"

namespace uvm = uam_vehicle_models;

namespace {
std::vector<uvm::PowerSample> constantPower(double power_W, double duration_s) {
  return {{0.0, power_W}, {duration_s, power_W}};
}

/// Exact integral of cellOpenCircuitVoltage over [a, b] (piecewise linear: trapezoid per 0.1 piece).
double ocvIntegral(double a, double b) {
  double sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double s0 = a + (b - a) * i / n, s1 = a + (b - a) * (i + 1) / n;
    sum += 0.5 * (uvm::cellOpenCircuitVoltage(s0) + uvm::cellOpenCircuitVoltage(s1)) * (s1 - s0);
  }
  return sum;
}
}  // namespace

TEST(Battery, CellOpenCircuitVoltage) {
  EXPECT_DOUBLE_EQ(uvm::cellOpenCircuitVoltage(0.0), 3.0);
  EXPECT_DOUBLE_EQ(uvm::cellOpenCircuitVoltage(1.0), 4.2);
  EXPECT_DOUBLE_EQ(uvm::cellOpenCircuitVoltage(1.5), 4.2);
  EXPECT_DOUBLE_EQ(uvm::cellOpenCircuitVoltage(-0.5), 3.0);
  for (double s = 0.0; s < 1.0; s += 0.01) {
    EXPECT_LT(uvm::cellOpenCircuitVoltage(s), uvm::cellOpenCircuitVoltage(s + 0.01) + 1e-15) << s;
  }
}

TEST(Battery, CurrentSolvesThePowerBalance) {
  const uvm::BatteryModel model{uvm::BatteryParams{}};
  const uvm::BatteryState state = model.nominalState();
  for (double power : {0.0, 10e3, 40e3, 150e3, -5e3}) {
    const double i = model.current_A(power, 0.7, state);
    const double ocv = 100 * uvm::cellOpenCircuitVoltage(0.7);
    EXPECT_NEAR(i * (ocv - i * state.resistance_ohm), power, 1e-9 * (1.0 + std::fabs(power))) << power;
  }
  // Beyond OCV^2 / (4 R) the pack cannot deliver: NaN.
  const double ocv = 100 * uvm::cellOpenCircuitVoltage(0.7);
  EXPECT_TRUE(std::isnan(model.current_A(1.01 * ocv * ocv / (4.0 * state.resistance_ohm), 0.7, state)));
}

TEST(Battery, LosslessDischargeConservesEnergy) {
  // R = 0: E = Q n_s integral OCV dSoC, so the final SoC must satisfy it (relative 1e-4:
  // RK4 with 1 s steps across the kinks of the OCV table).
  uvm::BatteryParams p;
  p.resistance_ohm = 0.0;
  const uvm::BatteryModel model(p);
  uvm::BatteryState state = model.nominalState();
  state.initial_soc = 0.95;
  const double power = 36e3, duration = 600.0;
  const uvm::DischargeResult r = model.discharge(constantPower(power, duration), state, 1.0);
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.energy_J, power * duration, 1e-6 * power * duration);
  const double stored = p.capacity_Ah * 3600.0 * p.series_cells * ocvIntegral(r.final_soc, 0.95);
  EXPECT_NEAR(stored, power * duration, 1e-4 * power * duration);
  ASSERT_EQ(r.soc.size(), 2u);
  EXPECT_DOUBLE_EQ(r.soc.back(), r.final_soc);
  // Losses: with resistance the same profile ends at a lower SoC.
  uvm::BatteryState lossy = state;
  lossy.resistance_ohm = 0.1;
  EXPECT_LT(model.discharge(constantPower(power, duration), lossy).final_soc, r.final_soc);
}

TEST(Battery, EmptyPackAndBadProfiles) {
  const uvm::BatteryModel model{uvm::BatteryParams{}};
  // 14.4 kWh cannot deliver 40 kW for an hour.
  const uvm::DischargeResult r = model.discharge(constantPower(40e3, 3600.0), model.nominalState());
  EXPECT_FALSE(r.feasible);
  EXPECT_THROW(model.discharge({{0.0, 1.0}}, model.nominalState()), std::invalid_argument);
  EXPECT_THROW(model.discharge({{10.0, 1.0}, {5.0, 1.0}}, model.nominalState()), std::invalid_argument);
}

namespace {
uvm::BatteryParams fewSamples() {  // 200 samples keep these tests fast
  uvm::BatteryParams p;
  p.monte_carlo_samples = 200;
  return p;
}
}  // namespace

TEST(Battery, MonteCarloIsDeterministicAndMonotone) {
  const uvm::BatteryModel model{fewSamples()};  // reserve 0.5
  const auto a = model.assess(constantPower(36e3, 600.0), 7);
  const auto b = model.assess(constantPower(36e3, 600.0), 7);
  EXPECT_DOUBLE_EQ(a.success_probability, b.success_probability);
  EXPECT_EQ(a.samples, 200);
  // Short flight: go with certainty; far too long: hold; in between the probability falls with duration.
  EXPECT_DOUBLE_EQ(model.assess(constantPower(36e3, 60.0)).success_probability, 1.0);
  EXPECT_TRUE(model.assess(constantPower(36e3, 60.0)).go);
  EXPECT_DOUBLE_EQ(model.assess(constantPower(36e3, 1200.0)).success_probability, 0.0);
  double previous = 1.0;
  bool fractional = false;  // some duration in the sweep gives 0 < P < 1
  for (double duration = 500.0; duration <= 800.0; duration += 25.0) {
    const double p = model.assess(constantPower(36e3, duration)).success_probability;
    EXPECT_LE(p, previous) << duration;
    fractional = fractional || (p > 0.0 && p < 1.0);
    previous = p;
  }
  EXPECT_TRUE(fractional);
}

TEST(Battery, MaxAdditionalHoverIsTheGoHoldBoundary) {
  const uvm::BatteryModel model{fewSamples()};
  const std::vector<uvm::PowerSample> mission = constantPower(39e3, 300.0);
  const double hover = model.maxAdditionalHover_s(mission, 36.4e3);
  EXPECT_GT(hover, 0.0);
  const auto with = [&](double d) {
    return model.assess({{0.0, 39e3}, {300.0, 36.4e3}, {300.0 + d, 36.4e3}}).go;
  };
  // The time-domain Monte Carlo (RK4, 5 s steps) agrees with the SoC-domain quantile within 1 s.
  EXPECT_TRUE(with(hover - 1.0));
  EXPECT_FALSE(with(hover + 1.0));
  // Hover endurance: with R = 0 and a full-to-reserve swing it is the stored energy over the power.
  uvm::BatteryParams lossless = fewSamples();
  lossless.resistance_ohm = 0.0;
  lossless.cutoff_voltage_V = 0.0;
  const uvm::BatteryModel ideal(lossless);
  const double stored_J = lossless.capacity_Ah * 3600.0 * lossless.series_cells * ocvIntegral(lossless.reserve_soc, 0.9);
  EXPECT_NEAR(ideal.hoverTimeToLimit_s(ideal.nominalState(), 0.9, 30e3), stored_J / 30e3, 1e-6 * stored_J / 30e3);
  EXPECT_DOUBLE_EQ(ideal.hoverTimeToLimit_s(ideal.nominalState(), 0.4, 30e3), 0.0);  // below the reserve
  // A mission that is already a "hold" leaves no hover.
  EXPECT_DOUBLE_EQ(model.maxAdditionalHover_s(constantPower(39e3, 1200.0), 36.4e3), 0.0);
}

TEST(Battery, EhangDefaultMissionIsAGo) {
  // 20 km level cruise at 27.78 m/s (trim power) then the 500 -> 5 m VRS-safe descent at hover power:
  // with the ehang184.yaml pack (14.4 kWh, reserve 0.2) this is a go.
  const uvm::VehicleConfig config = uvm_test::loadTestVehicle("ehang184");
  ASSERT_TRUE(config.battery.has_value());
  const uvm::MultirotorModel vehicle(config.multirotor());
  const uvm::BatteryModel battery(*config.battery);
  const double cruise_s = 20000.0 / 27.78, descent_s = vehicle.fastestVerticalDescentTime(500.0, 5.0);
  const std::vector<uvm::PowerSample> profile = {{0.0, vehicle.levelTrim(27.78, 500.0).power_W},
                                                 {cruise_s, vehicle.hoverPower(0.0)},
                                                 {cruise_s + descent_s, vehicle.hoverPower(0.0)}};
  const uvm::FeasibilityAssessment a = battery.assess(profile);
  EXPECT_TRUE(a.go);
  EXPECT_GT(a.mean_final_soc, config.battery->reserve_soc);
  EXPECT_LT(a.mean_final_soc, config.battery->initial_soc_mean);
}

TEST(Battery, ValidationNamesTheField) {
  const auto expectRejected = &uvm_test::expectRejectedNamingField<uvm::BatteryModel, uvm::BatteryParams>;
  uvm::BatteryParams p;
  p.capacity_Ah = 0.0;
  expectRejected(p, "battery_capacity_Ah");
  p = {};
  p.reserve_soc = 1.5;
  expectRejected(p, "battery_reserve_soc");
  p = {};
  p.cutoff_voltage_V = 500.0;  // above 100 x 4.2 V
  expectRejected(p, "battery_cutoff_voltage_V");
  p = {};
  p.resistance_ohm = -0.1;
  expectRejected(p, "battery_resistance_ohm");
  p = {};
  p.monte_carlo_samples = 0;
  expectRejected(p, "battery_monte_carlo_samples");
}

TEST(Battery, YamlBlockIsAllOrNothing) {
  for (const char* name : {"ehang184", "vahana", "phantom4"}) {
    EXPECT_TRUE(uvm_test::loadTestVehicle(name).battery.has_value()) << name;
  }
  EXPECT_NEAR(uvm::BatteryModel(*uvm_test::loadTestVehicle("ehang184").battery).nominalEnergy_J(), 14.4e3 * 3600.0,
              0.01 * 14.4e3 * 3600.0);
  // Without any battery_ key: no battery, no error.
  YAML::Node node = YAML::LoadFile(uvm_test::configDir() + "/vehicles/vahana.yaml");
  std::vector<std::string> battery_keys;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (key.rfind("battery_", 0) == 0) battery_keys.push_back(key);
  }
  EXPECT_EQ(battery_keys.size(), 11u);
  for (const auto& key : battery_keys) node.remove(key);
  EXPECT_FALSE(uvm::vehicleConfigFromYaml(node, "no_battery.yaml").battery.has_value());
}
