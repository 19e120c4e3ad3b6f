/**
 * @file yaml_parameters.h
 * @brief Scheduler parameters from a YAML mapping (a scheduler profile, config/scheduler/NAME.yaml) with the
 *        lookup rules of a ROS parameter server loaded by `rosparam load`, so one parameter loader serves the
 *        node (ros::NodeHandle) and the headless run (uam_headless). ROS-free.
 *
 * Typing as rosparam: an unquoted scalar is a bool, else an int, else a double, else a string; a quoted one
 * is a string. getParam() of a double accepts an int, of an int a double (rounded half up, as roscpp does);
 * a type mismatch is "not set". Every name asked for is remembered (queried()), so a caller can tell keys
 * the loader knows from unknown ones.
 */
#pragma once

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace uam_scheduler
{
class YamlParameters
{
public:
  YamlParameters() : root_(YAML::NodeType::Map) {}
  /// Throws std::runtime_error naming `where` unless `root` is a mapping.
  YamlParameters(const YAML::Node& root, const std::string& where);

  /// Sets `key` from its YAML text ("3", "true", "ils-ta", "[1, 2]"), typed as in the file.
  void set(const std::string& key, const std::string& yaml_text);

  bool hasParam(const std::string& key) const;
  bool getParam(const std::string& key, bool& value) const;
  bool getParam(const std::string& key, int& value) const;
  bool getParam(const std::string& key, double& value) const;
  bool getParam(const std::string& key, std::string& value) const;
  bool getParam(const std::string& key, std::vector<double>& value) const;
  bool getParam(const std::string& key, std::vector<std::string>& value) const;
  /// `value` = the parameter if set with a matching type, else `fallback` (ros::NodeHandle::param()).
  template <typename T>
  void param(const std::string& key, T& value, const T& fallback) const
  {
    if (!getParam(key, value))
      value = fallback;
  }

  /// Every key asked for so far (hasParam, getParam, param).
  const std::set<std::string>& queried() const { return queried_; }
  /// The keys of the mapping.
  std::vector<std::string> keys() const;

private:
  /// The value of `key` (an undefined node when there is none); remembers the key.
  YAML::Node find(const std::string& key) const;
  YAML::Node root_;
  mutable std::set<std::string> queried_;
};

}  // namespace uam_scheduler
