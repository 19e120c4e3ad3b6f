/**
 * @file scenario_config.h
 * @brief The scheduler's part of a scenario (docs/scheduling.md "Configuration"): a scenario file
 *        (config/scenarios/NAME.yaml) names its scheduler profile (`scheduler_profile`,
 *        config/scheduler/NAME.yaml, which holds `operations`) and its vertiport (`vertiport`,
 *        config/vertiports/NAME.yaml, which holds the pad count). ROS-free.
 */
#pragma once

#include <string>

#include "uam_scheduler/problem.h"

namespace uam_scheduler
{
/// Files and values a scenario gives the scheduler, checked for consistency.
struct ScenarioSchedulerConfig
{
  std::string scenario_path;   ///< the scenario file
  std::string profile_path;    ///< <config_dir>/scheduler/<scheduler_profile>.yaml
  std::string vertiport_path;  ///< <config_dir>/vertiports/<vertiport>.yaml
  OperationsMode operations = OperationsMode::Emergent;  ///< the profile's `operations`
  int num_pads = 1;            ///< the vertiport's pad count
};

/**
 * Reads the scenario's `scheduler_profile` and `vertiport` names and the files they name. Throws
 * InputError naming the files and keys when a name is missing or has no file, when the scenario repeats `operations` or `num_pads` (they live in the profile and
 * in the vertiport), when the profile carries a `num_pads` other than the vertiport's, or when the pad
 * count does not suit the operations (checkPadCount()).
 */
ScenarioSchedulerConfig loadScenarioSchedulerConfig(const std::string& scenario_path, const std::string& config_dir);

/// Pad count of a vertiport file: `num_pads` (default 1), or the number of `pad_positions` when given.
/// Throws InputError naming the file when it cannot be read or the count is not in 1..64.
int readVertiportPadCount(const std::string& vertiport_path);

/**
 * Throws InputError (message starts with `context`) unless `num_pads` suits `mode`: emergent operations
 * have exactly one pad (the trailer descends after the leader has landed on it), early expanded operations
 * at least two (MF1 separation t_v / N between pads; with one pad use emergent), matrix any 1..64.
 */
void checkPadCount(OperationsMode mode, int num_pads, const std::string& context);

}  // namespace uam_scheduler
