/**
 * @file wind_config.h
 * @brief YAML wind files (docs/wind.md "File formats"): `type: calm | uniform | gridded | snapshots` and an
 *        optional `turbulence:` block; every key validated.
 *
 * ROS-free. Errors are WindConfigError naming the file and the key (keys nested as
 * "snapshots[1].field.speed_mps", "turbulence.sigma_mps").
 */
#pragma once

#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include <uam_vehicle_models/wind.h>
#include <uam_vehicle_models/wind_turbulence.h>

namespace uam_vehicle_models {

/// A loaded wind file: the steady or time-varying field the planner sees, and the turbulence the
/// simulator adds on top of it (TurbulentWind(field, *turbulence, stream)) if the file has a block.
struct WindModel {
  WindFieldPtr field;                            ///< never null
  std::optional<TurbulenceParams> turbulence;    ///< present iff the file has a `turbulence:` block
  std::string description;                       ///< the optional free-text `description`
  std::string source;                            ///< the file (or source name) it came from
};

/**
 * Builds a WindModel from a parsed YAML mapping.
 * @param source names the input in errors.
 * @param base_dir directory that relative `file:` paths of gridded fields resolve against ("" = the
 *                 current directory).
 * @throws WindConfigError naming @p source and the key: unknown or missing key, wrong type, non-finite or
 *         out-of-range value, unreadable or malformed CSV.
 */
WindModel windFieldFromYaml(const YAML::Node& node, const std::string& source, const std::string& base_dir = "");

/// The wind of a command line: the file @p wind_file if given, else the uniform wind "SPEED,FROM_DEG" of
/// @p uniform_text (meteorological, the same at every height) if given, else null (calm air).
/// @throws WindConfigError for a bad file or a bad or out-of-range pair (speed in [0, 60] m/s).
WindFieldPtr windFromOptions(const std::string& wind_file, const std::string& uniform_text);

/// Reads a wind YAML file (duplicate keys rejected); relative CSV paths resolve against its directory.
/// @throws WindConfigError naming the file (also if it cannot be read or is not valid YAML).
WindModel loadWindField(const std::string& path);

}  // namespace uam_vehicle_models
