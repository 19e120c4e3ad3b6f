// uam_battery_bench: wall times of the battery models (benchmarks/battery_bench.sh, docs/battery.md).
//   rosrun uam_vehicle_models uam_battery_bench [--repeat N] [--samples N] [--steps N]
// Prints one table row per case (median and best of the repeats, wall time and the thread's CPU time, which
// leaves out the time the thread waits for a core on a shared machine) against the 20 ms Monte Carlo target:
// the Monte Carlo assessment (blocked discharge kernel), with its margin search, the one-step electrochemistry
// kernel alone on each instruction set this CPU runs, the one-sample-at-a-time reference and one cell.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <time.h>
#include <vector>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/feasibility.h>

#include "../electrochem_kernel.h"

namespace uvm = uam_vehicle_models;

namespace {

struct Timing {
  double median_ms, best_ms;          // wall time
  double cpu_median_ms, cpu_best_ms;  // CPU time of this thread
};

double threadCpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

Timing timeIt(int repeat, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int k = 0; k < repeat; ++k) {
    const double c0 = threadCpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(threadCpu_ms() - c0);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], wall.front(), cpu[cpu.size() / 2], cpu.front()};
}

void printRow(const std::string& name, const Timing& t, const char* target, int digits = 2) {
  std::printf("| %s | %.*f | %.*f | %.*f | %.*f | %s |\n", name.c_str(), digits, t.median_ms, digits, t.best_ms, digits,
              t.cpu_median_ms, digits, t.cpu_best_ms, target);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5, samples = 500, steps = 1800;
  CLI::App app("Battery model wall times (median and best of --repeat runs).", "uam_battery_bench");
  app.add_option("--repeat", repeat, "runs per case")->check(uvm::cli::integerRange(1, 1000))->capture_default_str();
  app.add_option("--samples", samples, "Monte Carlo samples")->check(uvm::cli::integerRange(1, 100000))->capture_default_str();
  app.add_option("--steps", steps, "profile length in 1 s steps")->check(uvm::cli::integerRange(1, 100000))->capture_default_str();
  const int parsed = uvm::cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;

  // One electrochemistry cell at about 2 A (8 W) for the profile: the Monte Carlo target case.
  uvm::PackParams pack_params;
  const uvm::BatteryPack pack(pack_params);
  const uvm::LoadProfile profile = uvm::LoadProfile::constant(uvm::LoadKind::Power, 8.0, steps);
  uvm::FeasibilityParams fp;
  fp.monte_carlo_samples = samples;
  fp.reserve_soc = 0.3;
  uvm::FeasibilityOptions no_margin;
  no_margin.compute_margin = false;
  uvm::FeasibilityResult result;

  std::printf("| case | wall median [ms] | wall best [ms] | CPU median [ms] | CPU best [ms] | target [ms] |\n"
              "|---|---|---|---|---|---|\n");
  const Timing mc = timeIt(repeat, [&] { result = assessFeasibility(pack, profile, fp, 1, no_margin); });
  printRow("Monte Carlo P_success, " + std::to_string(samples) + " samples x " + std::to_string(steps) +
               " steps (vectorized)",
           mc, "20");
  const Timing mc_margin = timeIt(repeat, [&] { result = assessFeasibility(pack, profile, fp, 1); });
  printRow("same + margin (hover until every sample fails; margin " + std::to_string(static_cast<int>(result.margin_s)) +
               " s)",
           mc_margin, "-");
  // The electrochemistry kernel alone: the Monte Carlo's cells and step count at a fixed 2 A, with the
  // voltages after every step (no masking, no currents from power: the feasibility bookkeeping left out).
  const uvm::ElectrochemCellParams cell_params;
  const uvm::detail::ElectrochemConstants constants = uvm::detail::electrochemConstants(cell_params);
  const auto electrochem = uvm::makeElectrochemCell(cell_params);
  const Eigen::ArrayXd ones = Eigen::ArrayXd::Ones(samples);
  const Eigen::ArrayXd amps = Eigen::ArrayXd::Constant(samples, 2.0);
  Eigen::ArrayXd kernel_v(samples);
  for (uvm::detail::SimdPath path : {uvm::detail::SimdPath::Avx2Fma, uvm::detail::SimdPath::Baseline}) {
    if (!uvm::detail::simdPathSupported(path)) continue;
    const Timing kernel = timeIt(repeat, [&] {
      uvm::CellStateBatch batch = electrochem->restStates(ones, ones, ones);
      std::vector<double*> arrays;
      for (Eigen::ArrayXd& a : batch) arrays.push_back(a.data());
      for (int k = 0; k < steps; ++k) {
        uvm::detail::electrochemStepBatch(constants, arrays.data(), amps.data(), 1.0, samples, path, kernel_v.data());
      }
    });
    printRow("electrochemistry kernel alone, " + std::to_string(samples) + " cells x " + std::to_string(steps) +
                 " steps with voltages (" + (path == uvm::detail::SimdPath::Avx2Fma ? "AVX2 + FMA" : "SSE2") + ")",
             kernel, "-");
  }
  const Timing scalar =
      timeIt(std::max(1, repeat / 5), [&] { result = assessFeasibilityPerSample(pack, profile, fp, 1, no_margin); });
  printRow("same P_success, one sample at a time (reference)", scalar, "-");
  uvm::SimulationResult cell;
  const Timing single = timeIt(repeat, [&] {
    cell = uvm::simulateCell(pack.cell(), pack.cell().restState(1.0),
                             uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0), uvm::SimulationOptions{});
  });
  printRow("one cell, 2 A to end of discharge (" + std::to_string(static_cast<int>(cell.t_end_s)) + " steps)", single,
           "-", 3);
  std::printf("P_success %.4f, SoC mean %.4f, 5th percentile %.4f; electrochemistry batch kernel: %s\n",
              result.p_success, result.soc_mean, result.soc_p05,
              uvm::detail::fastestSimdPath() == uvm::detail::SimdPath::Avx2Fma ? "AVX2 + FMA, 4 cells per instruction"
                                                                              : "SSE2, 2 cells per instruction");
  return 0;
}
