/**
 * @file traffic.h
 * @brief Seeded Poisson arrival traffic (docs/scheduling.md "Traffic"): the arrival process itself, shared by the
 *        simulator's airways (uam_sim/traffic.h), and scheduling instances for tests and benchmarks.
 */
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "uam_scheduler/problem.h"

namespace uam_scheduler
{
/// A Poisson arrival process on a time window: either a rate, or exactly `count` arrivals.
struct PoissonProcess
{
  double start_s = 0.0;         ///< window start [s]
  double end_s = 3600.0;        ///< window end [s]
  int count = 0;                ///< > 0: exactly this many arrivals (the process conditioned on its count)
  double rate_per_hour = 0.0;   ///< used when count == 0: mean arrivals per hour [1/h]
};

/**
 * Arrival times of `process`, sorted, drawn from `rng` (any uniform random bit generator, e.g.
 * std::mt19937 or std::mt19937_64). Count mode: `count` times uniform in [start, end) (a Poisson
 * process conditioned on its count has uniform order statistics). Rate mode: exponential gaps with
 * mean 3600 / rate_per_hour from the window start while before its end. The draws are the first
 * ones taken from `rng`, so a caller may keep drawing other per-arrival values after them.
 * Throws InputError on a negative count or rate or an empty window.
 */
template <class Rng>
std::vector<double> poissonArrivalTimes(const PoissonProcess& process, Rng& rng)
{
  if (process.count < 0 || process.rate_per_hour < 0.0 || !(process.end_s > process.start_s))
    throw InputError("Poisson process: count and rate_per_hour must be >= 0 and the window not empty");
  std::vector<double> times;
  if (process.count > 0)
  {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    times.reserve(process.count);
    for (int k = 0; k < process.count; ++k)
      times.push_back(process.start_s + unit(rng) * (process.end_s - process.start_s));
    std::sort(times.begin(), times.end());
  }
  else if (process.rate_per_hour > 0.0)
  {
    std::exponential_distribution<double> gap(process.rate_per_hour / 3600.0);
    for (double t = process.start_s + gap(rng); t < process.end_s; t += gap(rng))
      times.push_back(t);
  }
  return times;
}

/// Scheduling instance: `count` arrivals whose ETAs are the order statistics of a Poisson process on [0, window].
struct TrafficSettings
{
  int count = 10;                   ///< number of arrivals
  double window_s = 1800.0;         ///< ETAs uniform in [0, window] (Poisson process conditioned on count) [s]
  double winged_fraction = 0.5;     ///< share of winged arrivals
  uint32_t seed = 1;                ///< RNG seed (std::mt19937)
  TimeWindowSettings time_windows;  ///< E from V_cruise/VMO, L = ETA + U[900,1200]
};

/// Generate arrivals a001.. sorted by ETA (poissonArrivalTimes() in count mode, then one class draw per
/// arrival from the same std::mt19937), with earliest/latest computed per docs/scheduling.md.
std::vector<Arrival> generatePoissonTraffic(const TrafficSettings& settings);

}  // namespace uam_scheduler
