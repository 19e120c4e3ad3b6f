// CONOP 2 of docs/conops.md: nominal level cruise to the 3 deg top of descent, free descent; the delay beyond the
// fastest descent waits in a hold at cruise altitude before the TOD.
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>

#include <limits>

#include <algorithm>

namespace uam_trajopt
{
namespace
{
class FixedTodConop : public ConopBuilder
{
public:
  int number() const override { return 2; }
  std::string name() const override { return "fixed-tod"; }
  std::string summary() const override { return "nominal level cruise to the 3 deg TOD, free descent"; }
  std::string badRequest(const MultirotorConopCheck& check) const override { return check.fixedTodRules(); }
  bool earliestArrivalFirst() const override { return true; }
  bool needsFastestTodDescent() const override { return true; }  // for the estimate
  /// The nominal cruise to the TOD, then the fastest descent from it.
  double earliestArrivalEstimate_s(const MultirotorMission& m) const override
  {
    return m.fastest_tod_descent_s > 0.0 ? m.cruiseToFixedTodTime_s() + m.fastest_tod_descent_s :
                                           std::numeric_limits<double>::quiet_NaN();
  }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    const MultirotorMission& m = kit.mission();
    const double x_tod = m.distance_m - kit.fixedTodDistance_m(), t_cruise = kit.cruiseToFixedTodTime_s();
    kit.addCruise(MultirotorSegment::LevelFixed, x_tod, m.initial_speed_mps, t_cruise);
    kit.addFixedTodDescent(std::max(60.0, kit.totalTime_s() - t_cruise));
    return kit.assemble();
  }
};
}  // namespace

std::shared_ptr<const ConopBuilder> fixedTodConop() { return std::make_shared<FixedTodConop>(); }
}  // namespace uam_trajopt
