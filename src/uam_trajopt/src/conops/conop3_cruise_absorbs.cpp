// CONOP 3 of docs/conops.md: free-speed level cruise to above the vertiport absorbs the delay, then the
// minimum-energy vertical descent.
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>

#include <algorithm>

namespace uam_trajopt
{
namespace
{
class CruiseAbsorbsConop : public ConopBuilder
{
public:
  int number() const override { return 3; }
  std::string name() const override { return "cruise-absorbs"; }
  std::string summary() const override
  {
    return "free-speed level cruise to the vertiport, min-energy vertical descent";
  }
  std::string badRequest(const MultirotorConopCheck& check) const override { return check.levelCruiseRule(); }
  bool needsVerticalDescent() const override { return true; }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    const MultirotorMission& m = kit.mission();
    kit.addCruise(MultirotorSegment::LevelFree, m.distance_m, 0.0,
                  std::max(60.0, kit.totalTime_s() - m.vertical_descent_s));
    kit.addVerticalDescent();
    FlightOcp f = kit.assemble();
    MultirotorConopKit::stopAboveVertiport(f, 0, m);
    return f;
  }
};
}  // namespace

std::shared_ptr<const ConopBuilder> cruiseAbsorbsConop() { return std::make_shared<CruiseAbsorbsConop>(); }
}  // namespace uam_trajopt
