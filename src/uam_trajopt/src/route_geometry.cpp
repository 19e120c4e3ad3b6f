// RoutePolyline: arc-length placement on a lateral route; the route's length and cache key.
#include <uam_trajopt/lateral_ocp.h>
#include <uam_trajopt/route_geometry.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace uam_trajopt
{
RoutePolyline::RoutePolyline(const std::vector<Eigen::Vector2d>& points_m)
{
  for (const Eigen::Vector2d& p : points_m)
  {
    if (!p.allFinite())
      throw std::invalid_argument("route: a point is not finite");
    if (points_.empty() || (p - points_.back()).norm() >= kMinSegment_m)
      points_.push_back(p);
    else if (&p == &points_m.back())
      points_.back() = p;  // the route ends exactly where it was asked to
  }
  if (points_.size() < 2)
    throw std::invalid_argument("route: needs at least two distinct points, got " + std::to_string(points_.size()));
  cumulative_m_.assign(1, 0.0);
  for (std::size_t k = 1; k < points_.size(); ++k)
    cumulative_m_.push_back(cumulative_m_.back() + (points_[k] - points_[k - 1]).norm());
}

Eigen::Vector2d RoutePolyline::pointAt(double s_m, Eigen::Vector2d* direction) const
{
  const double s = std::clamp(std::isfinite(s_m) ? s_m : 0.0, 0.0, length_m());
  // the segment [k, k + 1] with cumulative[k] <= s < cumulative[k + 1] (the last one at the end)
  const auto it = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), s);
  const std::size_t k =
      std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cumulative_m_.begin() - 1, 0)), points_.size() - 2);
  const Eigen::Vector2d& a = points_[k];
  const Eigen::Vector2d& b = points_[k + 1];
  const double segment = cumulative_m_[k + 1] - cumulative_m_[k];
  const Eigen::Vector2d unit = (b - a) / (b - a).norm();
  if (direction)
    *direction = unit;
  if (s >= cumulative_m_[k + 1])
    return b;
  return a + (s - cumulative_m_[k]) / segment * (b - a);
}

double RoutePolyline::distanceTo_m(const Eigen::Vector2d& p_m) const
{
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < points_.size(); ++k)
    best = std::min(best, segmentDistance_m(p_m, points_[k], points_[k + 1]));
  return best;
}

double routeLength_m(const std::vector<Eigen::Vector2d>& points_m)
{
  double length = 0.0;
  for (std::size_t k = 0; k < points_m.size(); ++k)
  {
    if (!points_m[k].allFinite())
      return std::numeric_limits<double>::quiet_NaN();
    if (k > 0)
      length += (points_m[k] - points_m[k - 1]).norm();
  }
  return length;
}

std::string routeKey(const std::vector<Eigen::Vector2d>& points_m)
{
  if (points_m.empty())
    return "";
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a
  for (const Eigen::Vector2d& p : points_m)
    for (int i = 0; i < 2; ++i)
    {
      const double mm = std::isfinite(p[i]) ? std::round(p[i] * 1000.0) : 0.0;
      const auto bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(mm));
      for (int b = 0; b < 8; ++b)
      {
        hash ^= (bits >> (8 * b)) & 0xffu;
        hash *= 1099511628211ull;
      }
    }
  char text[64];
  std::snprintf(text, sizeof text, "|route:%zu:%016llx", points_m.size(), static_cast<unsigned long long>(hash));
  return text;
}
}  // namespace uam_trajopt
