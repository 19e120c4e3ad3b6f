#include <uam_vehicle_models/yaml_util.h>

#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>

namespace uam_vehicle_models {
namespace {

// Follows the event stream; in every mapping, each scalar key is remembered with its line.
class DuplicateKeyFinder : public YAML::EventHandler {
 public:
  explicit DuplicateKeyFinder(const std::string& source) : source_(source) {}

  void OnDocumentStart(const YAML::Mark&) override { frames_.clear(); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    node(mark, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark, nullptr);
    frames_.push_back(Frame{false, true, {}});
  }
  void OnSequenceEnd() override { frames_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark, nullptr);
    frames_.push_back(Frame{true, true, {}});
  }
  void OnMapEnd() override { frames_.pop_back(); }

 private:
  struct Frame {
    bool is_map;
    bool expecting_key;
    std::map<std::string, int> key_line;
  };

  void node(const YAML::Mark& mark, const std::string* scalar) {
    if (frames_.empty() || !frames_.back().is_map) return;
    Frame& f = frames_.back();
    const bool is_key = f.expecting_key;
    f.expecting_key = !f.expecting_key;
    if (!is_key || scalar == nullptr) return;
    const int line = mark.line + 1;
    const auto inserted = f.key_line.emplace(*scalar, line);
    if (!inserted.second)
      throw YamlDuplicateKeyError(source_ + " line " + std::to_string(line) + ": duplicate key '" + *scalar +
                                  "' (first at line " + std::to_string(inserted.first->second) + ")");
  }

  std::string source_;
  std::vector<Frame> frames_;
};

}  // namespace

YAML::Node loadYamlStrict(const std::string& text, const std::string& source) {
  std::istringstream events(text);
  YAML::Parser parser(events);
  DuplicateKeyFinder finder(source);
  while (parser.HandleNextDocument(finder)) {
  }
  return YAML::Load(text);
}

YAML::Node loadYamlFileStrict(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw YAML::BadFile(path);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw YAML::BadFile(path);
  return loadYamlStrict(text.str(), path);
}

}  // namespace uam_vehicle_models
