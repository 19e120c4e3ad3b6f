// arrival_manager_bench: answer latency and peak memory of the ArrivalManager. An initial load of N
// aircraft (one batch), then a stream of ETA updates, one request per step; the wall time of the step
// that answers an update is its answer latency. Prints one JSON line (nlohmann-json).
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "uam_scheduler/arrival_manager.h"
#include "uam_scheduler/scheduling_methods.h"

using namespace uam_scheduler;

namespace
{
/// Peak resident set size of this process [MiB] (VmHWM in /proc/self/status; -1 if unavailable).
double peakResidentMiB()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0)
      return std::stod(line.substr(6)) / 1024.0;  // kB
  return -1.0;
}

double percentile(std::vector<double> v, double q)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = static_cast<size_t>(std::min<double>(v.size() - 1, std::ceil(q * v.size()) - 1));
  return v[k];
}
}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{ "ArrivalManager answer latency and peak memory" };
  int aircraft = 1000, updates = 200, pads = 4;
  unsigned seed = 1;
  std::string ops = "expanded", method = "ils-ta";
  double spacing_s = 60.0;
  app.add_option("-n,--aircraft", aircraft, "aircraft in the initial load")->check(CLI::Range(1, 1000000));
  app.add_option("-u,--updates", updates, "ETA updates streamed after the initial load")->check(CLI::Range(1, 1000000));
  app.add_option("--ops", ops, "emergent | expanded | matrix");
  app.add_option("--pads", pads, "landing pads")->check(CLI::Range(1, 64));
  app.add_option("--method", method, "one of " + schedulingMethodNames());
  app.add_option("--spacing", spacing_s, "mean ETA spacing of the initial load [s]")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "random seed");
  CLI11_PARSE(app, argc, argv);

  try
  {
    ArrivalManagerParams p;
    p.rules.mode = parseOperationsMode(ops);
    p.rules.num_pads = pads;
    p.solver.method = parseMethod(method);
    p.freeze_horizon_s = 600.0;
    p.hysteresis.threshold_s = 60.0;
    p.max_future_s = std::max(p.max_future_s, aircraft * spacing_s + 7200.0);
    ArrivalManager manager(p, 1);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double now0 = 1.7e9;
    std::vector<double> eta(aircraft);
    const auto request = [&](int i, double now_s) {
      ArrivalRequest r;
      r.aircraft_id = "b" + std::to_string(i);
      r.vehicle_type = i % 2 ? "vahana" : "ehang184";
      r.vehicle_class = i % 2;
      r.stamp_s = now_s;
      r.eta_s = eta[i];
      return r;
    };
    for (int i = 0; i < aircraft; ++i)
    {
      eta[i] = now0 + 600.0 + unit(rng) * aircraft * spacing_s;
      manager.submit(request(i, now0), now0);
    }
    const auto wall = [] { return std::chrono::steady_clock::now(); };
    auto t0 = wall();
    manager.step(now0);
    const double initial_s = std::chrono::duration<double>(wall() - t0).count();
    std::vector<double> latency;
    latency.reserve(updates);
    double now = now0;
    for (int k = 0; k < updates; ++k)
    {
      now += 0.1;  // 10 Hz stream
      const int i = static_cast<int>(unit(rng) * aircraft) % aircraft;
      eta[i] += -60.0 + unit(rng) * 180.0;
      manager.submit(request(i, now), now);
      t0 = wall();
      const StepResult s = manager.step(now);
      latency.push_back(std::chrono::duration<double>(wall() - t0).count());
      if (s.outputs.empty())
        throw std::runtime_error("update " + std::to_string(k) + " not answered");
    }
    nlohmann::json out;
    out["aircraft"] = aircraft;
    out["updates"] = updates;
    out["ops"] = ops;
    out["pads"] = pads;
    out["method"] = method;
    out["initial_step_s"] = initial_s;
    out["latency_median_s"] = percentile(latency, 0.5);
    out["latency_p99_s"] = percentile(latency, 0.99);
    out["latency_max_s"] = percentile(latency, 1.0);
    out["peak_rss_mib"] = peakResidentMiB();
    out["late"] = manager.lateCount();
    out["tracked"] = manager.trackedCount();
    std::cout << out.dump() << std::endl;
  }
  catch (const std::exception& e)
  {
    std::cout << nlohmann::json{ { "error", e.what() } }.dump() << std::endl;
    return 2;
  }
  return 0;
}
