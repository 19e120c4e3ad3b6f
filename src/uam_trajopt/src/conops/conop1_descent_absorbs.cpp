// CONOP 1 of docs/conops.md: nominal level cruise, free top of descent, the delay absorbed in the descent.
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>

namespace uam_trajopt
{
namespace
{
class DescentAbsorbsConop : public ConopBuilder
{
public:
  int number() const override { return 1; }
  std::string name() const override { return "descent-absorbs"; }
  std::string summary() const override { return "nominal level cruise, free TOD, delay in the descent"; }
  std::string badRequest(const MultirotorConopCheck& check) const override { return check.levelCruiseRule(); }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    kit.addCruiseThenFreeDescent(MultirotorSegment::LevelFixed);
    return kit.assemble();
  }
};
}  // namespace

std::shared_ptr<const ConopBuilder> descentAbsorbsConop() { return std::make_shared<DescentAbsorbsConop>(); }
}  // namespace uam_trajopt
