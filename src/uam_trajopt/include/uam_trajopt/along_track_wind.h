/// @file along_track_wind.h
/// @brief The forecast wind along an arrival's track as a function of altitude (docs/conops.md "Wind"), shared by
/// the multirotor and the tilt-wing arrival OCPs.
#pragma once

#include <uam_vehicle_models/wind.h>

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace uam_trajopt
{
/// The wind along an arrival's track as a function of altitude (docs/conops.md "Wind"): the tailwind component
/// [m/s] (positive pushes the aircraft toward the fix; a headwind is negative) and its altitude derivative [1/s].
/// The arrival OCPs fly the aerodynamics (drag, lift, rotor inflow, power) at the airspeed V_x - W(h).
struct AlongTrackWind
{
  /// W(h) [m/s]; writes dW/dh [1/s] if the pointer is non-null. Empty: calm air.
  std::function<double(double altitude_m, double* d_dh)> tailwind;
  /// Identifies the profile in cache keys (empty for calm air).
  std::string key;
  bool calm() const { return !tailwind; }
  /// W(h) and dW/dh (0 in calm air).
  double at(double altitude_m, double* d_dh = nullptr) const
  {
    if (!tailwind)
    {
      if (d_dh)
        *d_dh = 0.0;
      return 0.0;
    }
    return tailwind(altitude_m, d_dh);
  }
};

/// The tailwind profile of @p field along a lateral route @p route_m (ENU polyline [m], flown from its first point to
/// its last): the length-weighted mean over its segments of the wind at the segment's midpoint dotted with the
/// segment's direction, W(h) = sum_i L_i w(m_i, h) . u_i / sum_i L_i; dW/dh by central differences (1 m); calm for a
/// null field. Its key samples W every 250 m from 0 to 3000 m.
/// @throws std::invalid_argument for a route RoutePolyline refuses (route_geometry.h).
AlongTrackWind alongTrackWindOfRoute(std::shared_ptr<const uam_vehicle_models::WindField> field,
                                     const std::vector<Eigen::Vector2d>& route_m);

/// alongTrackWindOfRoute() of the straight track from @p distance_m out on @p approach_bearing_rad (from the
/// vertiport to the start, ENU) to the vertiport: one segment, W(h) = w(midpoint, h) . track direction.
AlongTrackWind alongTrackWindOf(std::shared_ptr<const uam_vehicle_models::WindField> field, double approach_bearing_rad,
                                double distance_m);

}  // namespace uam_trajopt
