/// @file route_geometry.h
/// @brief A lateral route as a polyline in the vertiport's ENU frame (x east, y north [m]): its length, the point
/// and direction at an arc length, and a cache key (docs/lateral_route.md "Routed arrivals"). ROS-free.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace uam_trajopt
{
/// A polyline route flown from its first point to its last. Consecutive points closer than kMinSegment_m are
/// merged, so every segment has a direction.
class RoutePolyline
{
public:
  /// Segments shorter than this are dropped [m].
  static constexpr double kMinSegment_m = 1e-6;

  /// @throws std::invalid_argument for fewer than two distinct points or a non-finite coordinate.
  explicit RoutePolyline(const std::vector<Eigen::Vector2d>& points_m);

  /// Total ground-track length [m].
  double length_m() const { return cumulative_m_.back(); }
  /// The points kept (first and last as given).
  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  /// Point at arc length @p s_m from the start [m], clamped to [0, length_m()]; @p direction receives the unit
  /// direction of travel of the segment holding it (the later segment at a vertex).
  Eigen::Vector2d pointAt(double s_m, Eigen::Vector2d* direction = nullptr) const;
  /// Horizontal distance from @p p_m to the polyline [m].
  double distanceTo_m(const Eigen::Vector2d& p_m) const;

private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_m_;  ///< arc length at each point [m]
};

/// Length of the polyline @p points_m [m] (0 for fewer than two points; NaN if a coordinate is not finite).
double routeLength_m(const std::vector<Eigen::Vector2d>& points_m);

/// Identifies a route in cache keys: "|route:" with its point count and a 64-bit hash of its coordinates rounded to
/// the millimetre; empty for no route.
std::string routeKey(const std::vector<Eigen::Vector2d>& points_m);
}  // namespace uam_trajopt
