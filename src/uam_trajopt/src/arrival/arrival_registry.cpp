// ArrivalModelRegistry and the list of built-in arrival models (one line each).
#include <uam_trajopt/arrival_model.h>

#include <sstream>
#include <stdexcept>

namespace uam_trajopt
{
// The built-in arrival models: X(factory), each factory defined in its src/arrival/<type>_arrival.cpp.
#define UAM_TRAJOPT_BUILTIN_ARRIVAL_MODELS(X) \
  X(multirotorArrivalModel)                   \
  X(tiltWingArrivalModel)

#define UAM_TRAJOPT_DECLARE_MODEL(factory) std::shared_ptr<const ArrivalModel> factory();
UAM_TRAJOPT_BUILTIN_ARRIVAL_MODELS(UAM_TRAJOPT_DECLARE_MODEL)
#undef UAM_TRAJOPT_DECLARE_MODEL

void registerBuiltinArrivalModels(ArrivalModelRegistry& registry)
{
#define UAM_TRAJOPT_REGISTER_MODEL(factory) registry.add(factory());
  UAM_TRAJOPT_BUILTIN_ARRIVAL_MODELS(UAM_TRAJOPT_REGISTER_MODEL)
#undef UAM_TRAJOPT_REGISTER_MODEL
}

std::shared_ptr<const ArrivalModelRegistry> builtinArrivalModels()
{
  static const std::shared_ptr<const ArrivalModelRegistry> builtin = [] {
    auto registry = std::make_shared<ArrivalModelRegistry>();
    registerBuiltinArrivalModels(*registry);
    return registry;
  }();
  return builtin;
}

void ArrivalModelRegistry::add(std::shared_ptr<const ArrivalModel> model)
{
  if (!model)
    throw std::invalid_argument("ArrivalModelRegistry::add: null model");
  const std::string type = model->type();
  if (!models_.emplace(type, std::move(model)).second)
    throw std::invalid_argument("ArrivalModelRegistry::add: vehicle type '" + type + "' is already registered");
}

const ArrivalModel* ArrivalModelRegistry::find(const std::string& type) const
{
  const auto it = models_.find(type);
  return it == models_.end() ? nullptr : it->second.get();
}

std::string ArrivalModelRegistry::listing() const
{
  std::string s;
  for (const auto& m : models_)
    s += (s.empty() ? "" : ", ") + m.first;
  return s;
}

void describeArrival(TrajectoryResult& result, double distance_m, double initial_altitude_m, double final_altitude_m,
                     double cruise_speed_mps)
{
  result.distance_m = distance_m;
  result.initial_altitude_m = initial_altitude_m;
  result.final_altitude_m = final_altitude_m;
  result.cruise_speed_mps = cruise_speed_mps;
}

std::string geometryKey(const std::string& prefix, const std::vector<double>& values)
{
  std::ostringstream s;
  s.precision(12);
  s << prefix;
  for (double v : values)
    s << '|' << v;
  return s.str();
}

}  // namespace uam_trajopt
