#include <uam_vehicle_models/wind_config.h>

#include <uam_vehicle_models/text_input.h>
#include <uam_vehicle_models/yaml_util.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace uam_vehicle_models {

namespace {

/// Reads the keys of one YAML mapping, naming the file and the key path in every error.
class KeyReader {
 public:
  KeyReader(const YAML::Node& node, std::string source, std::string prefix)
      : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!node_.IsMap()) fail(prefix_.empty() ? "the file" : prefix_, "must be a mapping");
  }

  [[noreturn]] void fail(const std::string& key_path, const std::string& problem) const {
    throw WindConfigError(source_ + ": " + key_path + " " + problem);
  }
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  [[noreturn]] void failKey(const std::string& key, const std::string& problem) const { fail("key '" + path(key) + "'", problem); }

  bool has(const std::string& key) {
    known_.insert(key);
    return static_cast<bool>(node_[key]);
  }
  YAML::Node require(const std::string& key) {
    if (!has(key)) failKey(key, "is missing");
    return node_[key];
  }


  double number(const std::string& key) { return scalarNumber(require(key), path(key)); }
  double number(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

  std::string text(const std::string& key) {
    const YAML::Node value = require(key);
    if (!value.IsScalar()) failKey(key, "must be a string");
    return value.Scalar();
  }

  /// A scalar (all three components) or a list [east, north, up].
  Eigen::Vector3d vector3(const std::string& key) {
    const YAML::Node value = require(key);
    if (value.IsScalar()) return Eigen::Vector3d::Constant(scalarNumber(value, path(key)));
    if (!value.IsSequence() || value.size() != 3) failKey(key, "must be a number or a list [east, north, up]");
    Eigen::Vector3d v;
    for (int c = 0; c < 3; ++c) v[c] = scalarNumber(value[c], path(key) + "[" + std::to_string(c) + "]");
    return v;
  }

  double scalarNumber(const YAML::Node& value, const std::string& key_path) const {
    if (!value.IsScalar()) fail("key '" + key_path + "'", "must be a number");
    double parsed = 0.0;
    NumberParse outcome = parseNumber(value.Scalar(), parsed);
    if (outcome == NumberParse::NotANumber) {
      double yaml_value = 0.0;  // YAML spellings .nan, .inf
      if (YAML::convert<double>::decode(value, yaml_value) && !std::isfinite(yaml_value)) outcome = NumberParse::NotFinite;
    }
    if (outcome == NumberParse::NotFinite) fail("key '" + key_path + "'", "must be finite (got '" + value.Scalar() + "')");
    if (outcome != NumberParse::Ok) fail("key '" + key_path + "'", "must be a number (got '" + value.Scalar() + "')");
    return parsed;
  }

  /// Throws for any key of the mapping not read with has()/require().
  void rejectUnknownKeys() const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (known_.count(key)) continue;
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      failKey(key, "is unknown (known here: " + list + ")");
    }
  }

  const std::string& source() const { return source_; }

 private:
  const YAML::Node node_;  // const: lookups of absent keys leave the caller's tree unchanged
  std::string source_;
  std::string prefix_;
  std::set<std::string> known_;
};

/// Runs a validate() and rethrows its std::invalid_argument as a WindConfigError with the source and key prefix.
template <class Params>
void validateIn(const KeyReader& keys, const std::string& prefix, const Params& params) {
  try {
    validate(params);
  } catch (const std::invalid_argument& e) {
    throw WindConfigError(keys.source() + ": " + (prefix.empty() ? "" : prefix + ".") + e.what());
  }
}

WindFieldPtr uniformField(KeyReader& keys, const std::string& prefix) {
  PowerLawWindParams p;
  p.speed_mps = keys.number("speed_mps");
  p.from_deg = keys.number("from_deg");
  p.shear_exponent = keys.number("shear_exponent", 0.0);
  if (p.shear_exponent != 0.0 && !keys.has("reference_height_m"))
    keys.failKey("reference_height_m", "is missing (required with a non-zero shear_exponent)");
  p.reference_height_m = keys.number("reference_height_m", p.reference_height_m);
  p.floor_height_m = keys.number("floor_height_m", p.floor_height_m);
  validateIn(keys, prefix, p);
  return std::make_shared<PowerLawWind>(p);
}

WindFieldPtr griddedField(KeyReader& keys, const std::string& base_dir) {
  namespace fs = std::filesystem;
  fs::path file = keys.text("file");
  if (file.is_relative() && !base_dir.empty()) file = fs::path(base_dir) / file;
  OutsideGrid outside = OutsideGrid::Clamp;
  if (keys.has("outside")) {
    const std::string text = keys.text("outside");
    try {
      outside = outsideGridFromString(text);
    } catch (const std::invalid_argument&) {
      keys.failKey("outside", "must be 'clamp' or 'error' (got '" + text + "')");
    }
  }
  if (!fs::exists(file)) keys.failKey("file", "names a missing file " + file.string());
  try {
    return std::make_shared<GriddedWind>(loadWindGridCsv(file.string()), outside);
  } catch (const WindConfigError& e) {
    keys.failKey("file", std::string("is not a valid wind grid: ") + e.what());
  }
}

WindFieldPtr fieldFromKeys(KeyReader& keys, const std::string& prefix, const std::string& base_dir, bool top_level);

WindFieldPtr snapshotsField(KeyReader& keys, const std::string& base_dir) {
  const YAML::Node list = keys.require("snapshots");
  const std::string list_path = keys.path("snapshots");
  if (!list.IsSequence() || list.size() == 0) keys.failKey("snapshots", "must be a non-empty list");
  std::vector<WindSnapshot> snapshots;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string entry_path = list_path + "[" + std::to_string(k) + "]";
    KeyReader entry(list[k], keys.source(), entry_path);
    WindSnapshot snapshot;
    snapshot.time_s = entry.number("time_s");
    if (k > 0 && !(snapshot.time_s > snapshots.back().time_s))
      entry.failKey("time_s", "must be later than the previous snapshot's (" + std::to_string(snapshots.back().time_s) + " s)");
    KeyReader field(entry.require("field"), keys.source(), entry.path("field"));
    snapshot.field = fieldFromKeys(field, entry.path("field"), base_dir, false);
    field.rejectUnknownKeys();
    entry.rejectUnknownKeys();
    snapshots.push_back(snapshot);
  }
  return std::make_shared<SnapshotWind>(std::move(snapshots));
}

WindFieldPtr fieldFromKeys(KeyReader& keys, const std::string& prefix, const std::string& base_dir, bool top_level) {
  const std::string type = keys.text("type");
  if (type == "calm") return std::make_shared<CalmWind>();
  if (type == "uniform") return uniformField(keys, prefix);
  if (type == "gridded") return griddedField(keys, base_dir);
  if (type == "snapshots" && top_level) return snapshotsField(keys, base_dir);
  keys.failKey("type", "must be " + std::string(top_level ? "calm, uniform, gridded or snapshots" : "calm, uniform or gridded") +
                           " (got '" + type + "')");
}

TurbulenceParams turbulenceFromKeys(KeyReader& keys) {
  TurbulenceParams p;
  const YAML::Node seed = keys.require("seed");
  long long seed_value = -1;
  if (!seed.IsScalar() || !parseInteger(seed.Scalar(), seed_value) || seed_value < 0)
    keys.failKey("seed", "must be an integer >= 0");
  p.seed = static_cast<std::uint64_t>(seed_value);
  p.sigma_mps = keys.vector3("sigma_mps");
  p.tau_s = keys.vector3("tau_s");
  if (keys.has("bias_mps")) p.bias_mps = keys.vector3("bias_mps");
  validateIn(keys, "turbulence", p);
  return p;
}

}  // namespace

WindModel windFieldFromYaml(const YAML::Node& node, const std::string& source, const std::string& base_dir) {
  KeyReader keys(node, source, "");
  WindModel model;
  model.source = source;
  if (keys.has("description")) model.description = keys.text("description");
  model.field = fieldFromKeys(keys, "", base_dir, true);
  if (keys.has("turbulence")) {
    KeyReader turbulence(keys.require("turbulence"), source, "turbulence");
    model.turbulence = turbulenceFromKeys(turbulence);
    turbulence.rejectUnknownKeys();
  }
  keys.rejectUnknownKeys();
  return model;
}

WindFieldPtr windFromOptions(const std::string& wind_file, const std::string& uniform_text) {
  if (!wind_file.empty()) return loadWindField(wind_file).field;
  if (uniform_text.empty()) return nullptr;
  const std::size_t comma = uniform_text.find(',');
  double speed = 0.0, from_deg = 0.0;
  if (comma == std::string::npos || !parseFiniteNumber(uniform_text.substr(0, comma), speed) ||
      !parseFiniteNumber(uniform_text.substr(comma + 1), from_deg))
    throw WindConfigError("uniform wind '" + uniform_text + "': expected SPEED,FROM_DEG (m/s, deg from north)");
  if (speed < 0.0 || speed > 60.0)
    throw WindConfigError("uniform wind '" + uniform_text + "': speed must be in [0, 60] m/s");
  PowerLawWindParams params;
  params.speed_mps = speed;
  params.from_deg = from_deg;
  params.shear_exponent = 0.0;  // the same wind at every height
  return std::make_shared<PowerLawWind>(params);
}

WindModel loadWindField(const std::string& path) {
  const YAML::Node node = loadYamlFileStrictOr<WindConfigError>(path, "cannot read the wind file");
  return windFieldFromYaml(node, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace uam_vehicle_models
