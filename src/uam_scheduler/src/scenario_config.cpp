#include "uam_scheduler/scenario_config.h"

#include <stdexcept>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <uam_vehicle_models/yaml_util.h>

namespace uam_scheduler
{
namespace
{
constexpr int kMaxPads = 64;

YAML::Node loadYaml(const std::string& path, const std::string& context)
{
  try
  {
    return uam_vehicle_models::loadYamlFileStrict(path);
  }
  catch (const YAML::BadFile&)
  {
    throw InputError(context + "cannot open '" + path + "'");
  }
  catch (const uam_vehicle_models::YamlDuplicateKeyError& e)
  {
    throw InputError(e.what());
  }
  catch (const YAML::Exception& e)
  {
    throw InputError(path + ": YAML syntax error: " + e.what());
  }
}

std::string scalar(const YAML::Node& node, const std::string& key, const std::string& path)
{
  const YAML::Node v = node[key];
  if (!v)
    throw InputError(path + ": required key '" + key + "' is missing");
  if (!v.IsScalar() || v.Scalar().empty())
    throw InputError(path + ": key '" + key + "' must be a name");
  return v.Scalar();
}

/// <config_dir>/<kind>/<name>.yaml, loaded; an unknown name is an error naming the scenario key.
YAML::Node loadNamed(const std::string& scenario_path, const std::string& key, const std::string& name,
                     const std::string& dir, std::string* path)
{
  *path = dir + "/" + name + ".yaml";
  return loadYaml(*path, scenario_path + ": " + key + " '" + name + "': ");
}

int padCount(const YAML::Node& vertiport, const std::string& path)
{
  int pads = 1;
  if (const YAML::Node positions = vertiport["pad_positions"])
  {
    if (!positions.IsSequence())
      throw InputError(path + ": pad_positions must be a list of [x, y]");
    pads = static_cast<int>(positions.size());
  }
  else if (const YAML::Node n = vertiport["num_pads"])
  {
    try
    {
      pads = n.as<int>();
    }
    catch (const YAML::Exception&)
    {
      throw InputError(path + ": num_pads must be an integer");
    }
  }
  if (pads < 1 || pads > kMaxPads)
    throw InputError(path + ": num_pads must be in 1.." + std::to_string(kMaxPads) + " (got " + std::to_string(pads) +
                     ")");
  return pads;
}

}  // namespace

void checkPadCount(OperationsMode mode, int num_pads, const std::string& context)
{
  if (num_pads < 1 || num_pads > kMaxPads)
    throw InputError(context + ": " + std::to_string(num_pads) + " pads (1.." + std::to_string(kMaxPads) + ")");
  if (mode == OperationsMode::Emergent && num_pads != 1)
    throw InputError(context + ": emergent operations have exactly one pad, the vertiport has " +
                     std::to_string(num_pads) + " (use operations: expanded for several pads)");
  if (mode == OperationsMode::EarlyExpanded && num_pads < 2)
    throw InputError(context + ": early expanded operations need at least two pads, the vertiport has " +
                     std::to_string(num_pads) + " (use operations: emergent for one pad)");
}

int readVertiportPadCount(const std::string& vertiport_path)
{
  return padCount(loadYaml(vertiport_path, ""), vertiport_path);
}

ScenarioSchedulerConfig loadScenarioSchedulerConfig(const std::string& scenario_path, const std::string& config_dir)
{
  ScenarioSchedulerConfig c;
  c.scenario_path = scenario_path;
  const YAML::Node scenario = loadYaml(scenario_path, "scenario: ");
  for (const char* misplaced : { "operations", "num_pads" })
    if (scenario[misplaced])
      throw InputError(scenario_path + ": key '" + misplaced + "' does not belong in a scenario: " +
                       (std::string(misplaced) == "operations" ? "operations is the scheduler profile's key "
                                                                 "(config/scheduler/<scheduler_profile>.yaml)" :
                                                                 "num_pads is the vertiport's key "
                                                                 "(config/vertiports/<vertiport>.yaml)"));
  const std::string profile_name = scalar(scenario, "scheduler_profile", scenario_path);
  const std::string vertiport_name = scalar(scenario, "vertiport", scenario_path);
  const YAML::Node profile =
      loadNamed(scenario_path, "scheduler_profile", profile_name, config_dir + "/scheduler", &c.profile_path);
  const YAML::Node vertiport =
      loadNamed(scenario_path, "vertiport", vertiport_name, config_dir + "/vertiports", &c.vertiport_path);
  try
  {
    c.operations = parseOperationsMode(scalar(profile, "operations", c.profile_path));
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(c.profile_path + ": " + e.what());
  }
  c.num_pads = padCount(vertiport, c.vertiport_path);
  if (const YAML::Node stale = profile["num_pads"])
  {
    int profile_pads = 0;
    try
    {
      profile_pads = stale.as<int>();
    }
    catch (const YAML::Exception&)
    {
      throw InputError(c.profile_path + ": num_pads must be an integer");
    }
    if (profile_pads != c.num_pads)
      throw InputError(c.profile_path + ": num_pads " + std::to_string(profile_pads) + " disagrees with " +
                       c.vertiport_path + " (" + std::to_string(c.num_pads) +
                       " pads); the pad count belongs in the vertiport file only");
  }
  checkPadCount(c.operations, c.num_pads,
                scenario_path + ": scheduler_profile '" + profile_name + "' (" + c.profile_path + ", operations " +
                    toString(c.operations) + ") with vertiport '" + vertiport_name + "' (" + c.vertiport_path + ")");
  return c;
}

}  // namespace uam_scheduler
