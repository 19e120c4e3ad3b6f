// uam_battery_bench: wall times of the battery models (benchmarks/battery_bench.sh, docs/battery.md).
//   rosrun uam_vehicle_models uam_battery_bench [--repeat N] [--samples N] [--steps N]
// Prints one table row per case (median and best of the repeats) against the 20 ms Monte Carlo target.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/feasibility.h>

namespace uvm = uam_vehicle_models;

namespace {

struct Timing {
  double median_ms, best_ms;
};

Timing timeIt(int repeat, const std::function<void()>& f) {
  std::vector<double> ms;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms.front()};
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

  std::printf("| case | median [ms] | best [ms] | target [ms] |\n|---|---|---|---|\n");
  const Timing mc = timeIt(repeat, [&] { result = assessFeasibility(pack, profile, fp, 1, no_margin); });
  std::printf("| Monte Carlo P_success, %d samples x %d steps (vectorized) | %.2f | %.2f | 20 |\n", samples, steps,
              mc.median_ms, mc.best_ms);
  const Timing mc_margin = timeIt(repeat, [&] { result = assessFeasibility(pack, profile, fp, 1); });
  std::printf("| same + margin (hover until every sample fails, margin %.0f s) | %.2f | %.2f | - |\n", result.margin_s,
              mc_margin.median_ms, mc_margin.best_ms);
  const Timing scalar = timeIt(std::max(1, repeat / 5), [&] { result = assessFeasibilityPerSample(pack, profile, fp, 1, no_margin); });
  std::printf("| same P_success, one sample at a time (reference) | %.2f | %.2f | - |\n", scalar.median_ms,
              scalar.best_ms);
  uvm::SimulationResult cell;
  const Timing single = timeIt(repeat, [&] {
    cell = uvm::simulateCell(pack.cell(), pack.cell().restState(1.0),
                             uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0), uvm::SimulationOptions{});
  });
  std::printf("| one cell, 2 A to end of discharge (%.0f steps) | %.3f | %.3f | - |\n", cell.t_end_s, single.median_ms,
              single.best_ms);
  std::printf("P_success %.4f, SoC mean %.4f, 5th percentile %.4f\n", result.p_success, result.soc_mean,
              result.soc_p05);
  return 0;
}
