// Strict YAML loading: duplicate keys anywhere in the tree are errors naming source, key and lines.
#include <gtest/gtest.h>

#include <fstream>

#include <uam_vehicle_models/yaml_util.h>

namespace uvm = uam_vehicle_models;

namespace {
std::string duplicateError(const std::string& text) {
  try {
    uvm::loadYamlStrict(text, "cfg.yaml");
  } catch (const uvm::YamlDuplicateKeyError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(YamlStrict, DuplicateTopLevelKeyNamesKeyAndBothLines) {
  EXPECT_EQ(duplicateError("a: 1\nb: 2\na: 3\n"), "cfg.yaml line 3: duplicate key 'a' (first at line 1)");
}

TEST(YamlStrict, DuplicateKeysAreFoundAtAnyDepth) {
  EXPECT_EQ(duplicateError("vertiport:\n  pads: 2\n  radius_m: 30\n  pads: 3\n"),
            "cfg.yaml line 4: duplicate key 'pads' (first at line 2)");
  EXPECT_EQ(duplicateError("airways:\n  - name: n\n    count: 3\n  - name: s\n    count: 4\n    count: 5\n"),
            "cfg.yaml line 6: duplicate key 'count' (first at line 5)");
  EXPECT_EQ(duplicateError("m: {x: 1, y: 2, x: 3}\n"), "cfg.yaml line 1: duplicate key 'x' (first at line 1)");
}

TEST(YamlStrict, EqualKeysInDifferentMappingsAndValuesAreFine) {
  const YAML::Node node = uvm::loadYamlStrict(
      "airways:\n  - name: n\n    count: 3\n  - name: s\n    count: 4\nname: top\nlist: [name, name]\n", "cfg.yaml");
  EXPECT_EQ(node["airways"][1]["count"].as<int>(), 4);
  EXPECT_EQ(node["name"].as<std::string>(), "top");
}

TEST(YamlStrict, FileLoaderNamesThePathAndReportsMissingFiles) {
  const std::string path = ::testing::TempDir() + "/uvm_strict_dup.yaml";
  std::ofstream(path) << "k: 1\nk: 2\n";
  try {
    uvm::loadYamlFileStrict(path);
    ADD_FAILURE() << "duplicate accepted";
  } catch (const uvm::YamlDuplicateKeyError& e) {
    EXPECT_EQ(std::string(e.what()), path + " line 2: duplicate key 'k' (first at line 1)");
  }
  EXPECT_THROW(uvm::loadYamlFileStrict(::testing::TempDir() + "/uvm_no_such_file.yaml"), YAML::BadFile);
}
