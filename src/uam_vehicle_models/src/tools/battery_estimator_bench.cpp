// uam_battery_estimator_bench: per-step cost of the cell UKF (benchmarks/battery_estimator.sh,
// docs/battery_estimation.md).
//   rosrun uam_vehicle_models uam_battery_estimator_bench [--repeat N] [--steps N]
// Prints one markdown table row per case (median and best of the repeats, wall time and the thread's CPU
// time, per filter step) against the 50 microsecond target, then the estimate of the timed run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <time.h>
#include <vector>

#include <uam_vehicle_models/battery_estimator.h>
#include <uam_vehicle_models/cli_util.h>

namespace uvm = uam_vehicle_models;

namespace {

struct Timing {
  double median_us, best_us, cpu_median_us, cpu_best_us;  // per step
};

double threadCpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

Timing timePerStep(int repeat, int steps, const std::function<void()>& run) {
  std::vector<double> wall, cpu;
  for (int k = 0; k < repeat; ++k) {
    const double c0 = threadCpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    run();
    wall.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / steps);
    cpu.push_back((threadCpu_us() - c0) / steps);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], wall.front(), cpu[cpu.size() / 2], cpu.front()};
}

void printRow(const std::string& name, const Timing& t, const char* target) {
  std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %s |\n", name.c_str(), t.median_us, t.best_us, t.cpu_median_us,
              t.cpu_best_us, target);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 15, steps = 3000;
  CLI::App app("Per-step cost of the cell UKF (median and best of --repeat runs).", "uam_battery_estimator_bench");
  app.add_option("--repeat", repeat, "runs per case")->check(uvm::cli::integerRange(1, 1000))->capture_default_str();
  app.add_option("--steps", steps, "filter steps of 1 s per run (2 A from full: at most 3500)")
      ->check(uvm::cli::integerRange(1, 3500))
      ->capture_default_str();
  const int parsed = uvm::cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;

  // Measurements of the true cell at 2 A with 10 mV, 0.05 A and 0.1 K noise, precomputed so that only the
  // filter is timed.
  const uvm::ElectrochemCellParams cell_params;
  const auto truth = uvm::makeElectrochemCell(cell_params);
  uvm::CellState state = truth->restState(1.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  std::vector<double> current(steps), voltage(steps), temperature(steps), soc_true(steps);
  for (int k = 0; k < steps; ++k) {
    truth->step(state, 2.0, 1.0);
    current[k] = 2.0 + 0.05 * unit_normal(rng);
    voltage[k] = truth->voltage_V(state) + 0.01 * unit_normal(rng);
    temperature[k] = truth->temperature_K(state) + 0.1 * unit_normal(rng);
    soc_true[k] = truth->stateOfCharge(state, truth->voltage_V(state));
  }
  uvm::CellStateEstimator filter(cell_params);
  uvm::SocEstimate soc;
  double soc_sum = 0.0;  // keeps the SoC evaluations from being optimized away

  std::printf("| case (per filter step) | wall median [us] | wall best [us] | CPU median [us] | CPU best [us] | target [us] |\n"
              "|---|---|---|---|---|---|\n");
  const Timing full = timePerStep(repeat, steps, [&] {
    filter.initialize(0.8, 0.2);
    for (int k = 0; k < steps; ++k) {
      filter.predict(current[k], 1.0);
      filter.update(voltage[k], temperature[k]);
      soc = filter.stateOfCharge();
      soc_sum += soc.mean;
    }
  });
  printRow("predict + update (V, T) + SoC, " + std::to_string(steps) + " steps", full, "50");
  const Timing voltage_only = timePerStep(repeat, steps, [&] {
    filter.initialize(0.8, 0.2);
    for (int k = 0; k < steps; ++k) {
      filter.predict(current[k], 1.0);
      filter.update(voltage[k]);
    }
  });
  printRow("predict + update (V only), no SoC", voltage_only, "-");
  const Timing predict_only = timePerStep(repeat, steps, [&] {
    filter.initialize(0.8, 0.2);
    for (int k = 0; k < steps; ++k) filter.predict(current[k], 1.0);
  });
  printRow("predict only", predict_only, "-");
  const Timing soc_only = timePerStep(repeat, steps, [&] {
    for (int k = 0; k < steps; ++k) soc_sum += filter.stateOfCharge().mean;
  });
  printRow("SoC mean and std only (17 sigma points)", soc_only, "-");

  filter.initialize(0.8, 0.2);
  for (int k = 0; k < steps; ++k) {
    filter.predict(current[k], 1.0);
    filter.update(voltage[k], temperature[k]);
  }
  soc = filter.stateOfCharge();
  std::printf("after %d s from a guess 0.2 low: SoC true %.4f, estimate %.4f +- %.4f (checksum %.1f)\n", steps,
              soc_true[steps - 1], soc.mean, soc.std, soc_sum > 0.0 ? 1.0 : 0.0);
  return 0;
}
