// CONOP 0 of docs/conops.md: level cruise at free speed, free top of descent, free descent; the
// relaxation of every other CONOP.
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>

#include <algorithm>

namespace uam_trajopt
{
namespace
{
class FreeConop : public ConopBuilder
{
public:
  int number() const override { return 0; }
  std::string name() const override { return "free"; }
  std::string summary() const override
  {
    return "level cruise at free speed, free TOD and descent (relaxation of all others)";
  }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    // Guess: the cruise at the mean speed D / T, then a steep descent at the VRS-safe rate (the optimum's
    // shape: its top of descent lies 1.7-1.9 km before the fix at 21-30 min on the default geometry). The
    // mesh follows the guessed durations, so the cruise gets its share of the intervals.
    const MultirotorMission& m = kit.mission();
    const double T = kit.totalTime_s(), drop_m = m.initial_altitude_m - m.final_altitude_m;
    const double rate_mps = std::max(0.1, kit.model().maxVrsSafeDescentRate(m.final_altitude_m));
    const double t_descent = std::clamp(1.2 * drop_m / rate_mps, 10.0, 0.5 * T);
    const double v_mean = m.distance_m / std::max(1.0, T);
    const double x_tod = std::max(0.5 * m.distance_m, m.distance_m - v_mean * t_descent);
    kit.addCruise(MultirotorSegment::LevelFree, x_tod, v_mean, T - t_descent);
    kit.addFreeDescent(x_tod, v_mean, t_descent);
    return kit.assemble();
  }
};
}  // namespace

std::shared_ptr<const ConopBuilder> freeConop() { return std::make_shared<FreeConop>(); }
}  // namespace uam_trajopt
