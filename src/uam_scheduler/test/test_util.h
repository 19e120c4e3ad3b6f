// Helpers shared by the uam_scheduler gtests.
#pragma once

#include <string>
#include <vector>

#include "uam_scheduler/io.h"
#include "uam_scheduler/problem.h"

namespace uam_scheduler
{
namespace test
{
/// One arrival: id, class, ETA, earliest and latest time at MF1 [s].
inline Arrival arrival(const std::string& id, VehicleClass vehicle_class, double eta_s, double earliest_s,
                       double latest_s)
{
  Arrival a;
  a.id = id;
  a.vehicle_class = vehicle_class;
  a.eta_s = eta_s;
  a.earliest_s = earliest_s;
  a.latest_s = latest_s;
  return a;
}

/// Seeded Poisson instance of `count` arrivals with ETAs in [0, window_s] (test/data/poisson/, one file per
/// count, window and seed; earliest and latest times given).
inline std::vector<Arrival> poissonInstance(int count, double window_s, uint32_t seed)
{
  return readArrivalsCsvFile(std::string(UAM_TEST_DATA_DIR) + "/poisson/n" + std::to_string(count) + "_w" +
                             std::to_string(static_cast<long>(window_s)) + "_s" + std::to_string(seed) + ".csv");
}
}  // namespace test
}  // namespace uam_scheduler
