// Scheduler parameters from a YAML mapping (yaml_parameters.h) and the node's loader over it
// (loadSchedulerNodeParams(YamlParameters, ...)): rosparam typing, the shipped profile, errors naming the parameter.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include "uam_scheduler/scheduler_node.h"
#include "uam_scheduler/yaml_parameters.h"

using namespace uam_scheduler;

namespace
{
const std::string kConfig = UAM_TEST_CONFIG_DIR;

YamlParameters fromText(const std::string& text)
{
  return YamlParameters(YAML::Load(text), "test");
}
}  // namespace

TEST(YamlParameters, TypesLikeRosparam)
{
  const YamlParameters p = fromText("i: 3\nd: 2.5\nb: true\ns: ils-ta\nq: \"7\"\nl: [1, 2.5]\nn: [a, b]\nr: 2.5\n");
  int i = 0;
  double d = 0.0;
  bool b = false;
  std::string s;
  std::vector<double> l;
  std::vector<std::string> n;
  EXPECT_TRUE(p.getParam("i", d));  // an int is a double
  EXPECT_DOUBLE_EQ(d, 3.0);
  EXPECT_TRUE(p.getParam("r", i));  // a double is an int, rounded half up
  EXPECT_EQ(i, 3);
  EXPECT_TRUE(p.getParam("b", b));
  EXPECT_TRUE(b);
  EXPECT_FALSE(p.getParam("b", i));  // a bool is not an int
  EXPECT_TRUE(p.getParam("s", s));
  EXPECT_EQ(s, "ils-ta");
  EXPECT_FALSE(p.getParam("q", i));  // quoted: a string
  EXPECT_TRUE(p.getParam("q", s));
  EXPECT_EQ(s, "7");
  EXPECT_FALSE(p.getParam("i", s));  // an int is not a string
  EXPECT_TRUE(p.getParam("l", l));
  EXPECT_EQ(l, (std::vector<double>{ 1.0, 2.5 }));
  EXPECT_TRUE(p.getParam("n", n));
  EXPECT_EQ(n, (std::vector<std::string>{ "a", "b" }));
  EXPECT_FALSE(p.getParam("l", n));
  p.param("missing", i, 42);
  EXPECT_EQ(i, 42);
  EXPECT_FALSE(p.hasParam("other"));
  EXPECT_EQ(p.queried().count("missing"), 1u);
  EXPECT_EQ(p.queried().count("other"), 1u);
  EXPECT_EQ(p.queried().count("never"), 0u);
  EXPECT_THROW(YamlParameters(YAML::Load("[1, 2]"), "list"), std::runtime_error);
}

TEST(YamlParameters, SetTypesTheValueAsTheFileWould)
{
  YamlParameters p = fromText("window_k: 3\n");
  p.set("window_k", "4");
  p.set("battery_aware", "false");
  int k = 0;
  bool aware = true;
  EXPECT_TRUE(p.getParam("window_k", k));
  EXPECT_EQ(k, 4);
  EXPECT_TRUE(p.getParam("battery_aware", aware));
  EXPECT_FALSE(aware);
}

TEST(YamlParameters, NodeLoaderReadsTheShippedProfile)
{
  const std::string path = kConfig + "/scheduler/emergent.yaml";
  const YamlParameters p(YAML::LoadFile(path), path);
  const SchedulerNodeParams n = loadSchedulerNodeParams(p, 1, kConfig + "/vertiports/single_pad.yaml");
  EXPECT_EQ(n.manager.solver.method, parseMethod("ils-ta"));
  EXPECT_EQ(n.manager.solver.window_k, 3);
  EXPECT_DOUBLE_EQ(n.manager.freeze_horizon_s, 600.0);
  EXPECT_DOUBLE_EQ(n.manager.hysteresis.threshold_s, 60.0);
  EXPECT_DOUBLE_EQ(n.manager.rules.descent_time_s[0], 173.0);
  EXPECT_DOUBLE_EQ(n.manager.rules.descent_time_s[1], 151.0);
  EXPECT_DOUBLE_EQ(n.timer_period_s, 5.0);
  EXPECT_EQ(n.manager.rules.num_pads, 1);
  EXPECT_EQ(n.manager.known_vehicle_types.count("vahana"), 1u);
  EXPECT_TRUE(n.manager.battery.battery_aware);  // not in the profile: the default
  EXPECT_EQ(p.queried().count("rta_hysteresis_s"), 1u);
}

TEST(YamlParameters, NodeLoaderErrorsNameTheParameter)
{
  const std::string path = kConfig + "/scheduler/emergent.yaml";
  YamlParameters bad_k(YAML::LoadFile(path), path);
  bad_k.set("window_k", "0");
  try
  {
    loadSchedulerNodeParams(bad_k, 1, "single_pad.yaml");
    FAIL() << "window_k 0 accepted";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("window_k"), std::string::npos) << e.what();
  }
  YamlParameters pads(YAML::LoadFile(path), path);
  pads.set("num_pads", "2");  // the vertiport has one
  EXPECT_THROW(loadSchedulerNodeParams(pads, 1, "single_pad.yaml"), std::runtime_error);
}
