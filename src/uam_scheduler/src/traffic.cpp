#include "uam_scheduler/traffic.h"

#include <cstdio>
#include <limits>
#include <random>

namespace uam_scheduler
{
std::vector<Arrival> generatePoissonTraffic(const TrafficSettings& settings)
{
  if (settings.count < 0 || !(settings.window_s > 0.0))
    throw InputError("traffic: count must be >= 0 and window_s > 0");
  std::mt19937 rng(settings.seed);
  PoissonProcess process;
  process.end_s = settings.window_s;
  process.count = settings.count;
  const std::vector<double> etas = poissonArrivalTimes(process, rng);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Arrival> arrivals(settings.count);
  for (int i = 0; i < settings.count; ++i)
  {
    char id[16];
    std::snprintf(id, sizeof id, "a%03d", i + 1);
    Arrival& a = arrivals[i];
    a.id = id;
    a.vehicle_class = uniform(rng) < settings.winged_fraction ? VehicleClass::Winged : VehicleClass::Wingless;
    a.eta_s = etas[i];
    a.earliest_s = std::numeric_limits<double>::quiet_NaN();
    a.latest_s = std::numeric_limits<double>::quiet_NaN();
  }
  TimeWindowSettings tw = settings.time_windows;
  tw.seed = settings.seed;
  computeMissingTimeWindows(arrivals, tw);
  return arrivals;
}
}  // namespace uam_scheduler
