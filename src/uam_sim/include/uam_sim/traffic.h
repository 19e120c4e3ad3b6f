/// @file traffic.h
/// Arrival traffic: seeded Poisson generation per airway and class, and the traffic
/// CSV (id,class,entry_time_s,distance_m,bearing_deg,altitude_m[,vehicle_type,initial_soc]).
/// ROS-free.
#pragma once

#include <string>
#include <vector>

#include <uam_scheduler/traffic.h>

#include "uam_sim/scenario.h"

namespace uam_sim {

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
uam_scheduler::PoissonProcess arrivalProcess(const AirwayConfig& airway);

/// Seeded Poisson traffic for every airway of the scenario (std::mt19937_64 seeded with
/// {seed, airway index}, so adding an airway does not change the others). The entry times are
/// uam_scheduler::poissonArrivalTimes() (the one Poisson process of the project): rate mode,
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
