// CONOP 4 of docs/conops.md: nominal level cruise, deceleration to a hover above the vertiport at
// cruise altitude that absorbs the delay, then the minimum-energy vertical descent.
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>

#include <algorithm>

namespace uam_trajopt
{
namespace
{
class HoverAbsorbsConop : public ConopBuilder
{
public:
  int number() const override { return 4; }
  std::string name() const override { return "hover-absorbs"; }
  std::string summary() const override { return "nominal cruise, hover at the TOD, min-energy vertical descent"; }
  std::string badRequest(const MultirotorConopCheck& check) const override { return check.levelCruiseRule(); }
  bool needsVerticalDescent() const override { return true; }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    const MultirotorMission& m = kit.mission();
    const double D = m.distance_m, h0 = m.initial_altitude_m, V0 = m.initial_speed_mps;
    const double x_dec = std::max(0.0, D - 0.5 * V0 * m.transition_s);
    const double t_cruise = x_dec / std::max(1.0, V0);
    kit.addCruise(MultirotorSegment::LevelFixed, x_dec, V0, t_cruise);
    MultirotorPhaseBuild tr;
    tr.kind = FlightPhase::Transition;
    tr.shape = MultirotorSegment::LevelFree;
    tr.altitude_m = h0;
    tr.duration_lower = tr.duration_upper = tr.guess_duration = m.transition_s;
    tr.guess_start = Eigen::Vector4d(x_dec, h0, V0, 0.0);
    tr.guess_end = Eigen::Vector4d(D, h0, 0.0, 0.0);
    kit.add(tr);
    kit.addPadHover(h0, kit.totalTime_s() - t_cruise - m.transition_s - m.vertical_descent_s);
    kit.addVerticalDescent();
    FlightOcp f = kit.assemble();
    MultirotorConopKit::stopAboveVertiport(f, 1, m);  // the transition ends stopped above the pad
    return f;
  }
};
}  // namespace

std::shared_ptr<const ConopBuilder> hoverAbsorbsConop() { return std::make_shared<HoverAbsorbsConop>(); }
}  // namespace uam_trajopt
