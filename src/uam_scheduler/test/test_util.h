// Helpers shared by the uam_scheduler gtests.
#pragma once

#include <string>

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
}  // namespace test
}  // namespace uam_scheduler
