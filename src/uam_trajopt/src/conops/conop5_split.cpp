// CONOP 5 of docs/conops.md: 3 deg top of descent, the delay split equally between cruise and descent.
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>

#include <algorithm>
#include <limits>

namespace uam_trajopt
{
namespace
{
/// The cruise to the TOD at the nominal speed [s].
double nominalCruise_s(const MultirotorMission& m)
{
  return (m.distance_m - std::min(m.fixedTodDistance(), m.distance_m)) / std::max(1.0, m.nominal_speed_mps);
}

class SplitConop : public ConopBuilder
{
public:
  int number() const override { return 5; }
  std::string name() const override { return "split"; }
  std::string summary() const override { return "3 deg TOD, delay split equally between cruise and descent"; }
  std::string badRequest(const MultirotorConopCheck& check) const override { return check.fixedTodRules(); }
  bool earliestArrivalFirst() const override { return true; }
  bool needsFastestTodDescent() const override { return true; }
  /// The nominal times without delay: neither side of the split can absorb a negative one (the descent is at
  /// its fastest).
  double earliestArrivalEstimate_s(const MultirotorMission& m) const override
  {
    return m.fastest_tod_descent_s > 0.0 ? nominalCruise_s(m) + m.fastest_tod_descent_s :
                                           std::numeric_limits<double>::quiet_NaN();
  }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    const MultirotorMission& m = kit.mission();
    const double d3 = kit.fixedTodDistance_m(), T = kit.totalTime_s(), x_tod = m.distance_m - d3;
    // nominal times (docs/conops.md "Nominal time and delay"): the cruise at the nominal speed, the descent its
    // fastest feasible flight from the TOD (the descending-flow bound makes it far longer than d3 / V_nom);
    // the delay beyond them is split equally
    const double t_nc = nominalCruise_s(m);
    const double t_nd = m.fastest_tod_descent_s > 0.0 ? m.fastest_tod_descent_s : d3 / std::max(1.0, m.nominal_speed_mps);
    const double delay_half = 0.5 * (T - t_nc - t_nd);
    kit.addCruise(MultirotorSegment::LevelFree, x_tod, m.initial_speed_mps, std::max(10.0, t_nc + delay_half));
    kit.addFixedTodDescent(std::max(60.0, t_nd + delay_half));
    FlightOcp f = kit.assemble();
    // equal split of the delay: (T_cruise - t_nc) - (T_hold + T_descent - t_nd) = 0, the cruise's resumption
    // after a hold (a Cruise phase) on the cruise side
    LinearEventConstraint split;
    for (size_t i = 0; i < f.problem.phases.size(); ++i)
      split.terms.push_back(
          {static_cast<int>(i), EndpointKind::Duration, 0, f.kinds[i] == FlightPhase::Cruise ? 1.0 : -1.0});
    split.lower = split.upper = t_nc - t_nd;
    split.scale = std::max(1.0, T);
    f.problem.events.push_back(split);
    return f;
  }
};
}  // namespace

std::shared_ptr<const ConopBuilder> splitConop() { return std::make_shared<SplitConop>(); }
}  // namespace uam_trajopt
