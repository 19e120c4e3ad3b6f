// Shared flight types: phase names and mesh sizing.
#include <uam_trajopt/flight_types.h>

#include <algorithm>
#include <cmath>

namespace uam_trajopt
{
const char* phaseName(FlightPhase phase)
{
  switch (phase)
  {
    case FlightPhase::Cruise: return "cruise";
    case FlightPhase::Transition: return "transition";
    case FlightPhase::Hover: return "hover";
    case FlightPhase::Descent: return "descent";
  }
  return "cruise";
}

int MeshSizes::intervalsFor(double duration_s, size_t phase) const
{
  if (phase < fixed.size())
    return fixed[phase];
  const int n = static_cast<int>(std::ceil(duration_s / std::max(1e-3, target_interval_s)));
  return std::max(min_intervals, std::min(max_intervals, n));
}
}  // namespace uam_trajopt
