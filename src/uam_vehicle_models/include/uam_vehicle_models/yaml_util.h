/**
 * @file yaml_util.h
 * @brief Strict YAML loading for every configuration file of the project (vehicles, vertiport,
 *        scenarios): a key given twice in one mapping, anywhere in the tree, is an error.
 *
 * ROS-free. yaml-cpp alone keeps one of the duplicates silently; these loaders check the event
 * stream first and throw YamlDuplicateKeyError naming the file, the key and both lines.
 */
#pragma once

#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace uam_vehicle_models {

/// A mapping repeats a key.
class YamlDuplicateKeyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses YAML text (source names it in errors). Throws YamlDuplicateKeyError for a repeated key
/// ("SOURCE line L: duplicate key 'K' (first at line M)") and YAML::Exception for a syntax error.
YAML::Node loadYamlStrict(const std::string& text, const std::string& source);

/// Reads and parses a YAML file like loadYamlStrict(); throws YAML::BadFile if it cannot be read.
YAML::Node loadYamlFileStrict(const std::string& path);

/// loadYamlFileStrict() with every failure thrown as @p Error (constructible from a message):
/// "PATH: UNREADABLE" when the file cannot be read, the duplicate-key message, "PATH: YAML syntax error: ...".
template <class Error>
YAML::Node loadYamlFileStrictOr(const std::string& path, const std::string& unreadable) {
  try {
    return loadYamlFileStrict(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": " + unreadable);
  } catch (const YamlDuplicateKeyError& e) {
    throw Error(e.what());
  } catch (const YAML::Exception& e) {
    throw Error(path + ": YAML syntax error: " + e.what());
  }
}

}  // namespace uam_vehicle_models
