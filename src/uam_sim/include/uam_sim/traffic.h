/// @file traffic.h
/// Arrival traffic (docs/scheduling.md "Traffic"): the Poisson arrival process, seeded generation per
/// airway and class, and the traffic CSV
/// (id,class,entry_time_s,distance_m,bearing_deg,altitude_m[,vehicle_type,initial_soc]). ROS-free.
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "uam_sim/scenario.h"

namespace uam_sim {

/// A Poisson arrival process on a time window: either a rate, or exactly `count` arrivals.
struct PoissonProcess {
  double start_s = 0.0;        ///< window start [s]
  double end_s = 3600.0;       ///< window end [s]
  int count = 0;               ///< > 0: exactly this many arrivals (the process conditioned on its count)
  double rate_per_hour = 0.0;  ///< used when count == 0: mean arrivals per hour [1/h]
};

/// Arrival times of @p process, sorted, drawn from @p rng (any uniform random bit generator, e.g.
/// std::mt19937_64). Count mode: `count` times uniform in [start, end) (a Poisson process conditioned
/// on its count has uniform order statistics). Rate mode: exponential gaps with mean
/// 3600 / rate_per_hour from the window start while before its end. The draws are the first ones
/// taken from @p rng, so a caller may keep drawing other per-arrival values after them.
/// Throws ScenarioError on a negative count or rate or an empty window.
template <class Rng>
std::vector<double> poissonArrivalTimes(const PoissonProcess& process, Rng& rng) {
  if (process.count < 0 || process.rate_per_hour < 0.0 || !(process.end_s > process.start_s))
    throw ScenarioError("Poisson process: count and rate_per_hour must be >= 0 and the window not empty");
  std::vector<double> times;
  if (process.count > 0) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    times.reserve(process.count);
    for (int k = 0; k < process.count; ++k)
      times.push_back(process.start_s + unit(rng) * (process.end_s - process.start_s));
    std::sort(times.begin(), times.end());
  } else if (process.rate_per_hour > 0.0) {
    std::exponential_distribution<double> gap(process.rate_per_hour / 3600.0);
    for (double t = process.start_s + gap(rng); t < process.end_s; t += gap(rng)) times.push_back(t);
  }
  return times;
}

/// One arriving aircraft as it enters the terminal planning horizon.
struct Arrival {
  std::string id;
  std::string vehicle_type;
  AircraftClass vehicle_class = AircraftClass::Wingless;
  double entry_time_s = 0.0;   ///< time after the scenario start at which it enters the horizon [s]
  double distance_m = 0.0;     ///< along-track distance to the vertiport at entry [m]
  double bearing_rad = 0.0;    ///< direction vertiport -> aircraft, ENU (0 = east, CCW) [rad]
  double altitude_m = 0.0;     ///< cruise altitude above the pad [m]
  double initial_soc = 0.9;    ///< battery state of charge at entry [-] (NaN = unknown)
};

/// The arrival process of one airway (its window and its count or rate).
PoissonProcess arrivalProcess(const AirwayConfig& airway);

/// Seeded Poisson traffic for every airway of the scenario (std::mt19937_64 seeded with
/// {seed, airway index}, so adding an airway does not change the others). The entry times are
/// poissonArrivalTimes() (the one Poisson process of the project): rate mode,
/// exponential inter-arrival times with mean 3600/rate_per_hour inside the window; count mode,
/// exactly `count` arrivals uniform in the window (a Poisson process conditioned on its count);
/// then bearing and initial state of charge per arrival from the same generator.
/// Result sorted by entry time; ids <prefix>001, <prefix>002, ... in that order.
std::vector<Arrival> generateTraffic(const ScenarioConfig& scenario);

/// Writes the traffic CSV (header line, bearing in degrees, full precision).
void writeTrafficCsv(const std::string& path, const std::vector<Arrival>& arrivals);

/// Largest entry time a traffic CSV may give [s] (about 11.6 days after the scenario start).
constexpr double kMaxEntryTime_s = 1.0e6;

/// Reads a traffic CSV (columns located by header name; vehicle_type and initial_soc optional).
/// A missing vehicle_type is taken from the first airway of the scenario with the same class.
/// A UTF-8 byte order mark and CRLF line ends are accepted; numbers must be finite and fill their
/// field; entry_time_s in [0, kMaxEntryTime_s].
/// Throws ScenarioError naming the file, row and field (with its column number) of any bad value
/// or duplicate id.
std::vector<Arrival> readTrafficCsv(const std::string& path, const ScenarioConfig& scenario);

}  // namespace uam_sim
