// Test helper: an EHang 184 request with docs/conops.md default geometry.
#pragma once

#include <uam_trajopt/trajectory_planner.h>

namespace uam_trajopt_test
{
/// EHang 184 request for `conop` with time to arrival `rta_s` [s]; every other field default.
inline uam_trajopt::TrajectoryRequest ehang(int conop, double rta_s)
{
  uam_trajopt::TrajectoryRequest r;
  r.vehicle_type = "ehang184";
  r.conop = conop;
  r.time_to_arrival_s = rta_s;
  return r;
}
}  // namespace uam_trajopt_test
