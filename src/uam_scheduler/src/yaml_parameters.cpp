#include "uam_scheduler/yaml_parameters.h"

#include <cmath>
#include <stdexcept>

namespace uam_scheduler
{
namespace
{
enum class Kind
{
  None,
  Bool,
  Int,
  Double,
  String,
  List
};

/// The rosparam type of a YAML node (yaml_parameters.h).
Kind kindOf(const YAML::Node& node)
{
  if (!node.IsDefined() || node.IsNull())
    return Kind::None;
  if (node.IsSequence())
    return Kind::List;
  if (!node.IsScalar())
    return Kind::None;
  if (node.Tag() == "!")  // quoted
    return Kind::String;
  bool b;
  int i;
  double d;
  if (YAML::convert<bool>::decode(node, b))
    return Kind::Bool;
  if (YAML::convert<int>::decode(node, i))
    return Kind::Int;
  if (YAML::convert<double>::decode(node, d))
    return Kind::Double;
  return Kind::String;
}

bool asDouble(const YAML::Node& node, double& value)
{
  const Kind k = kindOf(node);
  if (k != Kind::Int && k != Kind::Double)
    return false;
  value = node.as<double>();
  return true;
}
}  // namespace

YamlParameters::YamlParameters(const YAML::Node& root, const std::string& where) : root_(YAML::Clone(root))
{
  if (!root_.IsMap())
    throw std::runtime_error(where + ": scheduler parameters are a mapping of parameter names");
}

void YamlParameters::set(const std::string& key, const std::string& yaml_text)
{
  root_[key] = YAML::Load(yaml_text);
}

YAML::Node YamlParameters::find(const std::string& key) const
{
  queried_.insert(key);
  for (const auto& entry : root_)
    if (entry.first.as<std::string>() == key)
      return entry.second;
  return YAML::Node(YAML::NodeType::Undefined);
}

bool YamlParameters::hasParam(const std::string& key) const
{
  return find(key).IsDefined();
}

bool YamlParameters::getParam(const std::string& key, bool& value) const
{
  const YAML::Node n = find(key);
  if (kindOf(n) != Kind::Bool)
    return false;
  value = n.as<bool>();
  return true;
}

bool YamlParameters::getParam(const std::string& key, int& value) const
{
  const YAML::Node n = find(key);
  double d = 0.0;
  if (kindOf(n) == Kind::Int)
  {
    value = n.as<int>();
    return true;
  }
  if (kindOf(n) != Kind::Double || !asDouble(n, d) || !std::isfinite(d))
    return false;
  value = static_cast<int>(std::fmod(d, 1.0) < 0.5 ? std::floor(d) : std::ceil(d));
  return true;
}

bool YamlParameters::getParam(const std::string& key, double& value) const
{
  return asDouble(find(key), value);
}

bool YamlParameters::getParam(const std::string& key, std::string& value) const
{
  const YAML::Node n = find(key);
  if (kindOf(n) != Kind::String)
    return false;
  value = n.Scalar();
  return true;
}

bool YamlParameters::getParam(const std::string& key, std::vector<double>& value) const
{
  const YAML::Node n = find(key);
  if (kindOf(n) != Kind::List)
    return false;
  std::vector<double> out;
  for (const YAML::Node& item : n)
  {
    double d = 0.0;
    if (!asDouble(item, d))
      return false;
    out.push_back(d);
  }
  value = out;
  return true;
}

bool YamlParameters::getParam(const std::string& key, std::vector<std::string>& value) const
{
  const YAML::Node n = find(key);
  if (kindOf(n) != Kind::List)
    return false;
  std::vector<std::string> out;
  for (const YAML::Node& item : n)
  {
    if (kindOf(item) != Kind::String)
      return false;
    out.push_back(item.Scalar());
  }
  value = out;
  return true;
}

std::vector<std::string> YamlParameters::keys() const
{
  std::vector<std::string> out;
  for (const auto& entry : root_)
    out.push_back(entry.first.as<std::string>());
  return out;
}

}  // namespace uam_scheduler
