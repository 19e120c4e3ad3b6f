// --set overrides of the headless run (scenario_overrides.h) on the shipped emergent scenario.
#include <gtest/gtest.h>

#include <filesystem>

#include "uam_sim/scenario.h"
#include "uam_sim/scenario_overrides.h"

using namespace uam_sim;

namespace {
const std::string kConfig = UAM_SIM_TEST_CONFIG_DIR;
const std::string kEmergent = kConfig + "/scenarios/emergent.yaml";

std::string freshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/overrides_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

ScenarioConfig loadWith(const std::vector<std::pair<std::string, std::string>>& sets, const std::string& name,
                        EffectiveScenario* out = nullptr) {
  const EffectiveScenario e = writeEffectiveScenario(kEmergent, kConfig, sets, {"scheduler.", "sim."}, freshDir(name));
  if (out) *out = e;
  return loadScenarioFile(e.scenario_path, e.config_dir);
}

std::string errorOf(const std::vector<std::pair<std::string, std::string>>& sets) {
  try {
    loadWith(sets, "error");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ScenarioOverrides, ParseNeedsKeyAndEquals) {
  EXPECT_EQ(parseOverride("a.b=3"), std::make_pair(std::string("a.b"), std::string("3")));
  EXPECT_EQ(parseOverride("seed="), std::make_pair(std::string("seed"), std::string("")));
  EXPECT_THROW(parseOverride("seed"), ScenarioError);
  EXPECT_THROW(parseOverride("=3"), ScenarioError);
}

TEST(ScenarioOverrides, NoOverrideLoadsTheSameScenario) {
  const ScenarioConfig original = loadScenarioFile(kEmergent, kConfig);
  const ScenarioConfig copy = loadWith({}, "none");
  EXPECT_EQ(copy.name, original.name);
  EXPECT_EQ(copy.seed, original.seed);
  ASSERT_EQ(copy.airways.size(), original.airways.size());
  EXPECT_EQ(copy.airways[1].count, original.airways[1].count);
  EXPECT_DOUBLE_EQ(copy.airways[1].bearing_rad, original.airways[1].bearing_rad);
  EXPECT_EQ(copy.vertiport.num_pads, 1);
}

TEST(ScenarioOverrides, KeysReachScenarioAirwaysTrafficAndVertiport) {
  EffectiveScenario e;
  const ScenarioConfig s = loadWith({{"seed", "5"},
                                     {"airways.1.count", "7"},
                                     {"traffic.rate_per_hour", "80"},
                                     {"airways.0.count", "2"},
                                     {"vertiport.pad_zone_radius_m", "70"},
                                     {"battery_telemetry.rate_hz", "0.5"},
                                     {"scheduler.method", "fcfs"},
                                     {"sim.divert_late", "true"}},
                                    "keys", &e);
  EXPECT_EQ(s.seed, 5u);
  // traffic.rate_per_hour puts every airway in rate mode (its count goes); a later count puts airway 0 back
  EXPECT_EQ(s.airways[0].count, 2);
  EXPECT_DOUBLE_EQ(s.airways[0].rate_per_hour, 0.0);
  EXPECT_EQ(s.airways[1].count, 0);
  EXPECT_DOUBLE_EQ(s.airways[1].rate_per_hour, 80.0);
  EXPECT_DOUBLE_EQ(s.vertiport.pad_zone_radius_m, 70.0);
  EXPECT_DOUBLE_EQ(s.battery_telemetry.rate_hz, 0.5);
  // scheduler.* (but num_pads) and sim.* are the caller's, in order
  ASSERT_EQ(e.rest.size(), 2u);
  EXPECT_EQ(e.rest[0].first, "scheduler.method");
  EXPECT_EQ(e.rest[1].first, "sim.divert_late");
  EXPECT_EQ(e.profile_name, "emergent");
  EXPECT_TRUE(std::filesystem::exists(e.config_dir + "/vehicles/ehang184.yaml"));  // linked
}

// The wind block and the route keys: a named field, "" = calm, the route planner and the no-fly file.
TEST(ScenarioOverrides, WindAndRouteKeysReachTheScenario) {
  const ScenarioConfig windy = loadWith({{"wind.forecast", "uniform_west_10"}, {"wind.truth", "sheared"},
                                         {"route_planner", "mdp"}, {"no_fly", "no_fly_downtown"}},
                                        "wind");
  EXPECT_EQ(std::filesystem::path(windy.wind.forecast_file).filename(), "uniform_west_10.yaml");
  EXPECT_EQ(std::filesystem::path(windy.wind.truth_file).filename(), "sheared.yaml");
  ASSERT_TRUE(windy.wind.forecast);
  EXPECT_NEAR(windy.wind.forecast->windAt(0.0, 0.0, 500.0, 0.0).x(), 10.0, 1e-9);  // a westerly blows east
  EXPECT_EQ(windy.route_planner, "mdp");
  EXPECT_EQ(std::filesystem::path(windy.no_fly_file).filename(), "no_fly_downtown.yaml");
  const ScenarioConfig calm = loadWith({{"wind.forecast", ""}, {"wind.truth", ""}}, "calm");
  EXPECT_TRUE(calm.wind.calm());
  EXPECT_NE(errorOf({{"wind.direction", "270"}}).find("'wind.direction'"), std::string::npos);
  EXPECT_NE(errorOf({{"route_planner", "dijkstra"}}).find("route_planner"), std::string::npos);
}

TEST(ScenarioOverrides, SchedulerNumPadsIsTheVertiportsPadCount) {
  // single_pad is a point layout: two pads is the vertiport loader's error
  const std::string why = errorOf({{"scheduler.num_pads", "2"}});
  EXPECT_NE(why.find("pad"), std::string::npos) << why;
}

TEST(ScenarioOverrides, UnknownKeysNameThemselves) {
  for (const char* key : {"no_such_key", "traffic.no_such_key", "airways.0.no_such_key", "vertiport.no_such_key",
                          "battery_telemetry.no_such_key", "trajectory.x"}) {
    const std::string why = errorOf({{key, "1"}});
    EXPECT_NE(why.find("unknown key '" + std::string(key) + "'"), std::string::npos) << key << ": " << why;
  }
  const std::string why = errorOf({{"airways.9.count", "1"}});
  EXPECT_NE(why.find("unknown key 'airways.9.count'"), std::string::npos) << why;
  EXPECT_NE(why.find("0..1"), std::string::npos) << why;
}

TEST(ScenarioOverrides, BadValueIsAnError) {
  EXPECT_NE(errorOf({{"seed", "[1"}}), "");
  EXPECT_NE(errorOf({{"airways.0.count", "many"}}), "");  // the loader's own check of the field
}
