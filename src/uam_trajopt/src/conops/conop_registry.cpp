// ConopRegistry and the list of built-in CONOPs (one line each).
#include <uam_trajopt/conop.h>

#include <limits>
#include <stdexcept>

namespace uam_trajopt
{
// The built-in CONOPs: X(factory), each factory defined in its src/conops/conop<N>_<name>.cpp.
#define UAM_TRAJOPT_BUILTIN_CONOPS(X) \
  X(freeConop)                        \
  X(descentAbsorbsConop)              \
  X(fixedTodConop)                    \
  X(cruiseAbsorbsConop)               \
  X(hoverAbsorbsConop)                \
  X(splitConop)

#define UAM_TRAJOPT_DECLARE_CONOP(factory) std::shared_ptr<const ConopBuilder> factory();
UAM_TRAJOPT_BUILTIN_CONOPS(UAM_TRAJOPT_DECLARE_CONOP)
#undef UAM_TRAJOPT_DECLARE_CONOP

void registerBuiltinConops(ConopRegistry& registry)
{
#define UAM_TRAJOPT_REGISTER_CONOP(factory) registry.add(factory());
  UAM_TRAJOPT_BUILTIN_CONOPS(UAM_TRAJOPT_REGISTER_CONOP)
#undef UAM_TRAJOPT_REGISTER_CONOP
}

std::shared_ptr<const ConopRegistry> builtinConops()
{
  static const std::shared_ptr<const ConopRegistry> builtin = [] {
    auto registry = std::make_shared<ConopRegistry>();
    registerBuiltinConops(*registry);
    return registry;
  }();
  return builtin;
}

std::string ConopBuilder::badRequest(const MultirotorConopCheck&) const { return ""; }

double ConopBuilder::earliestArrivalEstimate_s(const MultirotorMission&) const
{
  return std::numeric_limits<double>::quiet_NaN();
}

void ConopRegistry::add(std::shared_ptr<const ConopBuilder> conop)
{
  if (!conop)
    throw std::invalid_argument("ConopRegistry::add: null CONOP");
  const int number = conop->number();
  if (!conops_.emplace(number, std::move(conop)).second)
    throw std::invalid_argument("ConopRegistry::add: CONOP " + std::to_string(number) + " is already registered (" +
                                conops_.at(number)->name() + ")");
}

const ConopBuilder* ConopRegistry::find(int number) const
{
  const auto it = conops_.find(number);
  return it == conops_.end() ? nullptr : it->second.get();
}

std::vector<int> ConopRegistry::numbers() const
{
  std::vector<int> n;
  for (const auto& c : conops_)
    n.push_back(c.first);
  return n;
}

std::string ConopRegistry::listing() const
{
  std::string s;
  for (const auto& c : conops_)
    s += (s.empty() ? "" : ", ") + std::to_string(c.first) + " " + c.second->name();
  return s;
}

}  // namespace uam_trajopt
