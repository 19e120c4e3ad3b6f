// uam_vehicle_models_bench: cost of the model functions an optimizer or scheduler calls.
//   rosrun uam_vehicle_models uam_vehicle_models_bench [--repeat N]
// Prints a table: function, calls, mean time per call [us]. Inputs are fixed (deterministic).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/vehicle.h>

namespace uvm = uam_vehicle_models;

namespace {
volatile double g_sink = 0.0;  // keeps the optimizer from removing the benchmarked calls

void row(const std::string& name, int calls, const std::function<double(int)>& body) {
  const auto start = std::chrono::steady_clock::now();
  double sum = 0.0;
  for (int i = 0; i < calls; ++i) sum += body(i);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  g_sink = g_sink + sum;
  std::printf("| %-52s | %9d | %12.3f |\n", name.c_str(), calls, 1e6 * seconds / calls);
}
}  // namespace

int main(int argc, char** argv) {
  int repeat = 1;
  CLI::App app("Timing table of the vehicle model calls (microseconds per call).", "uam_vehicle_models_bench");
  app.add_option("--repeat", repeat, "repetitions of every timed loop [count]")
      ->check(uvm::cli::integerRange(1, 1000))
      ->capture_default_str();
  const int parsed = uvm::cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  try {
    const uvm::VehicleConfig ehang_config = uvm::loadVehicleConfig("ehang184");
    uvm::MultirotorParams isa = ehang_config.multirotor();
    isa.sea_level_density = false;
    const uvm::MultirotorModel ehang(isa);
    const uvm::TiltWingModel vahana(uvm::loadVehicleConfig("vahana").tiltWing());
    const uvm::VehicleConfig phantom_config = uvm::loadVehicleConfig("phantom4");
    const uvm::BatteryModel battery(*ehang_config.battery);
    const double w = ehang.weight_N();
    const int n = 200000 * repeat;

    std::printf("| %-52s | %9s | %12s |\n", "function (EHang ISA unless noted)", "calls", "us / call");
    std::printf("|%s|%s|%s|\n", std::string(54, '-').c_str(), std::string(11, '-').c_str(), std::string(14, '-').c_str());
    row("dynamics + Jacobians", n, [&](int i) {
      uvm::MultirotorDynamicsJacobian jac;
      const uvm::MultirotorState y(0.0, 500.0 + 1e-3 * (i % 100), 20.0, -1.0);
      return ehang.dynamics(y, uvm::MultirotorControl(0.3, 1.05 * w), &jac)(2) + jac.df_dy(2, 2);
    });
    row("inducedVelocityResidual + partials", n, [&](int i) {
      return ehang.inducedVelocityResidual(3.0 + 1e-4 * (i % 100), 1.05 * w, 20.0, -1.0, 0.3, 500.0).d_thrust;
    });
    row("inducedVelocity, forward flight (Newton)", n, [&](int i) {
      return ehang.inducedVelocity(1.05 * w, 20.0 + 1e-4 * (i % 100), -1.0, 0.3, 500.0).value;
    });
    row("inducedVelocity, hover", n, [&](int i) {
      return ehang.inducedVelocity(w * (1.0 + 1e-6 * (i % 100)), 0.0, 0.0, 0.0, 500.0).value;
    });
    row("inducedVelocity, fast axial descent (eigen fallback)", n / 10, [&](int i) {
      return ehang.inducedVelocity(0.3 * w, 5.0, -10.0 - 1e-4 * (i % 100), 0.0, 0.0).value;
    });
    row("power + partials", n, [&](int i) { return ehang.power(w, 3.0, 20.0 + 1e-4 * (i % 100), -1.0, 0.3).d_theta; });
    row("vrsRatio + partials", n, [&](int i) { return ehang.vrsRatio(w, 0.0, -3.0 + 1e-4 * (i % 100), 0.0, 500.0).value; });
    row("levelTrim", n / 10, [&](int i) { return ehang.levelTrim(27.78 - 1e-4 * (i % 100), 500.0).power_W; });
    row("minPowerSpeed (NLopt)", n / 1000, [&](int i) { return ehang.minPowerSpeed(500.0 + i % 3); });
    row("fastestVerticalDescentTime 500 -> 5 m", n / 100, [&](int i) {
      return ehang.fastestVerticalDescentTime(500.0 - 1e-3 * (i % 100), 5.0);
    });
    row("vahana cruiseTrim", n / 10, [&](int i) { return vahana.cruiseTrim(45.5 + 1e-3 * (i % 100), 500.0).power_W; });
    row("vahana cruiseAcceleration + partials", n, [&](int i) {
      return vahana.cruiseAcceleration(50.0 + 1e-4 * (i % 100), 0.1, 900.0, 500.0).d_alpha;
    });
    row("vahana verticalPower + partials", n, [&](int i) {
      return vahana.verticalPower(-3.0 + 1e-4 * (i % 100), 7300.0, 200.0).d_thrust;
    });
    row("verticalDescentTime_s(config) (phantom4, via config)", n / 100, [&](int i) {
      return uvm::verticalDescentTime_s(phantom_config, 100.0 - 1e-3 * (i % 100), 5.0);
    });
    row("loadVehicleConfig(\"ehang184\") (YAML parse + checks)", 200 * repeat,
        [&](int) { return uvm::mass_kg(uvm::loadVehicleConfig("ehang184")); });
    const std::vector<uvm::PowerSample> mission = {{0.0, 39.2e3}, {720.0, 36.4e3}, {882.0, 36.4e3}};
    row("battery assess, 882 s mission, 1000 samples", 5 * repeat,
        [&](int i) { return battery.assess(mission, 1 + i).success_probability; });
    row("battery maxAdditionalHover_s, 1000 samples", repeat,
        [&](int) { return battery.maxAdditionalHover_s(mission, 36.4e3); });
  } catch (const std::exception& e) {
    return uvm::cli::reportError("uam_vehicle_models_bench", e.what());
  }
  return 0;
}
