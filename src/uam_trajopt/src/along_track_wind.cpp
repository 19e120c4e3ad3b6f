// The along-track tailwind profile of a forecast wind field (docs/conops.md "Wind").
#include <uam_trajopt/along_track_wind.h>
#include <uam_trajopt/route_geometry.h>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <memory>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;

AlongTrackWind alongTrackWindOfRoute(std::shared_ptr<const um::WindField> field,
                                     const std::vector<Eigen::Vector2d>& route_m)
{
  AlongTrackWind wind;
  if (!field)
    return wind;
  const RoutePolyline route(route_m);
  struct Segment
  {
    Eigen::Vector2d midpoint, direction;
    double weight;  // L_i / sum L
  };
  std::vector<Segment> segments;
  const std::vector<Eigen::Vector2d>& p = route.points();
  for (std::size_t k = 0; k + 1 < p.size(); ++k)
  {
    const double length = (p[k + 1] - p[k]).norm();
    segments.push_back({ 0.5 * (p[k] + p[k + 1]), (p[k + 1] - p[k]) / length, length / route.length_m() });
  }
  if (segments.size() == 1)
    segments[0].weight = 1.0;
  const auto mean = [field, segments](double h) {
    double w = 0.0;
    for (const Segment& s : segments)
      w += s.weight * Eigen::Vector2d(field->windAt(s.midpoint.x(), s.midpoint.y(), h, 0.0).head<2>()).dot(s.direction);
    return w;
  };
  std::function<double(double)> tail = mean;
  if (segments.size() > 1)
  {
    // a many-segment mean costs one wind evaluation per segment: tabulate it every metre up to kTableTop_m (exact at
    // the knots, cubic Hermite between them on fourth-order slopes) for the solver's many evaluations; above, the
    // mean itself
    constexpr double kTableTop_m = 3000.0;
    const int n = static_cast<int>(kTableTop_m) + 1;
    auto value = std::make_shared<std::vector<double>>(n), slope = std::make_shared<std::vector<double>>(n);
    std::vector<double>& y = *value;
    for (int k = 0; k < n; ++k)
      y[k] = mean(k);
    for (int k = 0; k < n; ++k)
      (*slope)[k] = k >= 2 && k + 2 < n ? (y[k - 2] - 8.0 * y[k - 1] + 8.0 * y[k + 1] - y[k + 2]) / 12.0
                    : k >= 1 && k + 1 < n ? 0.5 * (y[k + 1] - y[k - 1])
                    : k == 0             ? y[1] - y[0]
                                         : y[k] - y[k - 1];
    tail = [mean, value, slope, kTableTop_m](double h) {
      if (!(h >= 0.0 && h < kTableTop_m))
        return mean(h);
      const std::size_t k = static_cast<std::size_t>(h);
      const double t = h - static_cast<double>(k);
      const std::vector<double>& v = *value;
      const std::vector<double>& m = *slope;
      if (t == 0.0)
        return v[k];
      const double t2 = t * t, t3 = t2 * t;
      return (2.0 * t3 - 3.0 * t2 + 1.0) * v[k] + (t3 - 2.0 * t2 + t) * m[k] + (3.0 * t2 - 2.0 * t3) * v[k + 1] +
             (t3 - t2) * m[k + 1];
    };
  }
  wind.tailwind = [tail](double h, double* d_dh) {
    if (d_dh)
      *d_dh = (tail(h + 1.0) - tail(std::max(0.0, h - 1.0))) / (h + 1.0 - std::max(0.0, h - 1.0));
    return tail(h);
  };
  std::ostringstream key;
  key.precision(6);
  key << "|wind";
  for (double h = 0.0; h <= 3000.0; h += 250.0)
    key << ':' << tail(h);
  wind.key = key.str();
  return wind;
}

AlongTrackWind alongTrackWindOf(std::shared_ptr<const um::WindField> field, double approach_bearing_rad,
                                double distance_m)
{
  if (!field)
    return AlongTrackWind();
  if (!std::isfinite(approach_bearing_rad) || !std::isfinite(distance_m))
    throw std::invalid_argument("alongTrackWindOf: bearing and distance must be finite");
  const Eigen::Vector2d start = distance_m * Eigen::Vector2d(std::cos(approach_bearing_rad), std::sin(approach_bearing_rad));
  return alongTrackWindOfRoute(std::move(field), { start, Eigen::Vector2d::Zero() });
}

}  // namespace uam_trajopt
