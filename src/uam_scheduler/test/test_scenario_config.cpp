// Scenario -> scheduler profile + vertiport (scenario_config.h): the shipped scenarios and every inconsistency.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "uam_scheduler/scenario_config.h"

using namespace uam_scheduler;
namespace fs = std::filesystem;

namespace
{
const std::string kConfig = UAM_TEST_CONFIG_DIR;

std::string readFile(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A private config/ with the shipped profiles and vertiports plus extra files; scenarios go in its scenarios/.
class ScenarioConfigTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = ::testing::TempDir() + "/uam_scenario_config_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const char* sub : { "scheduler", "vertiports" })
      fs::copy(kConfig + "/" + sub, dir_ + "/" + sub, fs::copy_options::recursive);
    fs::create_directories(dir_ + "/scenarios");
  }
  std::string write(const std::string& relative, const std::string& text)
  {
    const std::string path = dir_ + "/" + relative;
    std::ofstream(path) << text;
    return path;
  }
  std::string scenario(const std::string& profile, const std::string& vertiport, const std::string& extra = "")
  {
    return write("scenarios/s.yaml", "name: s\nscheduler_profile: " + profile + "\nvertiport: " + vertiport + "\n" +
                                         extra + "airways: []\n");
  }
  /// The error of loading `path`; fails the test when it loads.
  std::string errorOf(const std::string& path)
  {
    try
    {
      loadScenarioSchedulerConfig(path, dir_);
    }
    catch (const InputError& e)
    {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded";
    return "";
  }
  std::string dir_;
};

void expectContains(const std::string& text, const std::string& needle)
{
  EXPECT_NE(text.find(needle), std::string::npos) << "'" << needle << "' not in: " << text;
}
}  // namespace

// Every shipped scenario names an existing profile and vertiport whose operations and pad count agree.
TEST(ScenarioConfig, EveryShippedScenarioIsConsistent)
{
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(kConfig + "/scenarios"))
  {
    if (entry.path().extension() != ".yaml")
      continue;
    const ScenarioSchedulerConfig c = loadScenarioSchedulerConfig(entry.path().string(), kConfig);
    EXPECT_TRUE(fs::is_regular_file(c.profile_path)) << entry.path();
    EXPECT_TRUE(fs::is_regular_file(c.vertiport_path)) << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
  const ScenarioSchedulerConfig e = loadScenarioSchedulerConfig(kConfig + "/scenarios/emergent.yaml", kConfig);
  EXPECT_EQ(e.operations, OperationsMode::Emergent);
  EXPECT_EQ(e.num_pads, 1);
  EXPECT_EQ(e.profile_path, kConfig + "/scheduler/emergent.yaml");
  EXPECT_EQ(e.vertiport_path, kConfig + "/vertiports/single_pad.yaml");
  const ScenarioSchedulerConfig x = loadScenarioSchedulerConfig(kConfig + "/scenarios/expanded.yaml", kConfig);
  EXPECT_EQ(x.operations, OperationsMode::EarlyExpanded);
  EXPECT_EQ(x.num_pads, 4);
  EXPECT_EQ(x.vertiport_path, kConfig + "/vertiports/four_pads.yaml");
}

// The shipped profiles do not repeat the pad count: it is the vertiport's alone.
TEST(ScenarioConfig, ShippedProfilesCarryNoPadCount)
{
  for (const char* profile : { "emergent", "expanded" })
    EXPECT_EQ(readFile(kConfig + "/scheduler/" + profile + ".yaml").find("\nnum_pads:"), std::string::npos) << profile;
}

TEST_F(ScenarioConfigTest, UnknownProfileOrVertiportNamesTheKeyAndFile)
{
  const std::string bad_profile = errorOf(scenario("nonesuch", "single_pad"));
  expectContains(bad_profile, "scenarios/s.yaml: scheduler_profile 'nonesuch'");
  expectContains(bad_profile, "scheduler/nonesuch.yaml");
  const std::string bad_vertiport = errorOf(scenario("emergent", "nowhere"));
  expectContains(bad_vertiport, "scenarios/s.yaml: vertiport 'nowhere'");
  expectContains(bad_vertiport, "vertiports/nowhere.yaml");
  expectContains(errorOf(write("scenarios/s.yaml", "vertiport: single_pad\n")), "required key 'scheduler_profile'");
}

TEST_F(ScenarioConfigTest, ExpandedOperationsOnOnePadAndEmergentOnFourAreErrors)
{
  const std::string one_pad = errorOf(scenario("expanded", "single_pad"));
  expectContains(one_pad, "early expanded operations need at least two pads, the vertiport has 1");
  expectContains(one_pad, "scheduler/expanded.yaml");
  expectContains(one_pad, "vertiports/single_pad.yaml");
  expectContains(errorOf(scenario("emergent", "four_pads")), "emergent operations have exactly one pad, the vertiport has 4");
}

TEST_F(ScenarioConfigTest, ProfilePadCountDisagreeingWithTheVertiportIsAnError)
{
  write("scheduler/old.yaml", readFile(dir_ + "/scheduler/expanded.yaml") + "num_pads: 3\n");
  const std::string e = errorOf(scenario("old", "four_pads"));
  expectContains(e, "scheduler/old.yaml: num_pads 3 disagrees with");
  expectContains(e, "vertiports/four_pads.yaml (4 pads)");
  write("scheduler/same.yaml", readFile(dir_ + "/scheduler/expanded.yaml") + "num_pads: 4\n");
  EXPECT_EQ(loadScenarioSchedulerConfig(scenario("same", "four_pads"), dir_).num_pads, 4);
}

TEST_F(ScenarioConfigTest, OperationsOrPadCountInTheScenarioAreErrors)
{
  expectContains(errorOf(scenario("emergent", "single_pad", "operations: emergent\n")),
                 "key 'operations' does not belong in a scenario");
  expectContains(errorOf(scenario("emergent", "single_pad", "num_pads: 1\n")),
                 "key 'num_pads' does not belong in a scenario");
}

TEST_F(ScenarioConfigTest, VertiportPadCountFromPositionsOrNumPads)
{
  EXPECT_EQ(readVertiportPadCount(write("vertiports/three.yaml", "layout: explicit\npad_positions: [[0, 0], [30, 0], [60, 0]]\n")), 3);
  EXPECT_EQ(readVertiportPadCount(dir_ + "/vertiports/four_pads.yaml"), 4);
  EXPECT_THROW(readVertiportPadCount(write("vertiports/zero.yaml", "num_pads: 0\n")), InputError);
  EXPECT_THROW(readVertiportPadCount(dir_ + "/vertiports/missing.yaml"), InputError);
}

TEST(ScenarioConfig, PadCountRules)
{
  EXPECT_NO_THROW(checkPadCount(OperationsMode::Emergent, 1, "x"));
  EXPECT_NO_THROW(checkPadCount(OperationsMode::EarlyExpanded, 2, "x"));
  EXPECT_NO_THROW(checkPadCount(OperationsMode::Matrix, 1, "x"));
  EXPECT_THROW(checkPadCount(OperationsMode::Emergent, 2, "x"), InputError);
  EXPECT_THROW(checkPadCount(OperationsMode::EarlyExpanded, 1, "x"), InputError);
  EXPECT_THROW(checkPadCount(OperationsMode::Matrix, 65, "x"), InputError);
}
