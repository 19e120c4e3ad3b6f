// CONOP 0 of docs/conops.md: cruise and descent free, the relaxation of every other CONOP.
#include <uam_trajopt/conop.h>
#include <uam_trajopt/multirotor_ocp.h>

namespace uam_trajopt
{
namespace
{
class FreeConop : public ConopBuilder
{
public:
  int number() const override { return 0; }
  std::string name() const override { return "free"; }
  std::string summary() const override { return "cruise and descent free (relaxation of all others)"; }
  FlightOcp build(MultirotorConopKit& kit) const override
  {
    kit.addCruiseThenFreeDescent(MultirotorSegment::Free);
    return kit.assemble();
  }
};
}  // namespace

std::shared_ptr<const ConopBuilder> freeConop() { return std::make_shared<FreeConop>(); }
}  // namespace uam_trajopt
