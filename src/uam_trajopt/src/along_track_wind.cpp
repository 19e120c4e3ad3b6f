// The along-track tailwind profile of a forecast wind field (docs/conops.md "Wind").
#include <uam_trajopt/along_track_wind.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;

AlongTrackWind alongTrackWindOf(std::shared_ptr<const um::WindField> field, double approach_bearing_rad,
                                double distance_m)
{
  AlongTrackWind wind;
  if (!field)
    return wind;
  if (!std::isfinite(approach_bearing_rad) || !std::isfinite(distance_m))
    throw std::invalid_argument("alongTrackWindOf: bearing and distance must be finite");
  const Eigen::Vector2d out(std::cos(approach_bearing_rad), std::sin(approach_bearing_rad));
  const Eigen::Vector2d mid = 0.5 * distance_m * out, track = -out;  // flying from the start toward the vertiport
  const auto tail = [field, mid, track](double h) {
    return Eigen::Vector2d(field->windAt(mid.x(), mid.y(), h, 0.0).head<2>()).dot(track);
  };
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

}  // namespace uam_trajopt
