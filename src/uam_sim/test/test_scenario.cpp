// Scenario / vertiport YAML loading and pad layout.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "uam_sim/scenario.h"

using namespace uam_sim;

namespace {
const std::string kConfig = UAM_SIM_TEST_CONFIG_DIR;

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kMinimalScenario = R"(scheduler_profile: emergent
name: t
vertiport: single_pad
airways:
  - vehicle_type: ehang184
    vehicle_class: wingless
    count: 3
    bearing_deg: 90
)";
/// Loading @p text as a scenario fails with a ScenarioError whose message contains @p needle.
void expectScenarioError(const std::string& text, const std::string& needle) {
  try {
    loadScenarioFile(writeTemp("bad.yaml", text), kConfig);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Scenario, LoadsShippedScenarios) {
  const ScenarioConfig e = loadScenarioFile(kConfig + "/scenarios/emergent.yaml", kConfig);
  EXPECT_EQ(e.operations, Operations::Emergent);
  EXPECT_EQ(e.vertiport.num_pads, 1);
  ASSERT_EQ(e.airways.size(), 2u);
  EXPECT_EQ(e.airways[0].count + e.airways[1].count, 10);
  EXPECT_NEAR(e.airways[1].bearing_rad, M_PI / 2.0, 1e-12);
  const ScenarioConfig x = loadScenarioFile(kConfig + "/scenarios/expanded.yaml", kConfig);
  EXPECT_EQ(x.operations, Operations::Expanded);
  EXPECT_EQ(x.vertiport.num_pads, 4);
  EXPECT_EQ(x.airways[0].count + x.airways[1].count, 100);
}

// Every shipped scenario loads: its scheduler profile and vertiport exist, its airways are valid.
TEST(Scenario, EveryShippedScenarioLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kConfig + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const ScenarioConfig s = loadScenarioFile(entry.path().string(), kConfig);
    EXPECT_FALSE(s.airways.empty()) << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
  const ScenarioConfig x = loadScenarioFile(kConfig + "/scenarios/expanded.yaml", kConfig);
  EXPECT_EQ(x.scheduler_profile, "expanded");
  EXPECT_EQ(x.vertiport_name, "four_pads");
}

// operations comes from the named profile; an unknown name or a key that lives elsewhere is an error
// naming the scenario file and the key.
TEST(Scenario, ProfileAndVertiportAreNamedOnce) {
  std::string expanded = kMinimalScenario;
  expanded.replace(expanded.find("scheduler_profile: emergent"), 27, "scheduler_profile: expanded");
  EXPECT_EQ(loadScenarioFile(writeTemp("x.yaml", expanded), kConfig).operations, Operations::Expanded);
  auto errorOf = [](const std::string& name, const std::string& text) -> std::string {
    const std::string path = writeTemp(name, text);
    try {
      loadScenarioFile(path, kConfig);
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
      return e.what();
    }
    ADD_FAILURE() << name << " loaded";
    return "";
  };
  std::string unknown = kMinimalScenario;
  unknown.replace(unknown.find("scheduler_profile: emergent"), 27, "scheduler_profile: fastest");
  const std::string e = errorOf("unknown_profile.yaml", unknown);
  EXPECT_NE(e.find("scheduler_profile 'fastest': no file"), std::string::npos) << e;
  EXPECT_NE(e.find("scheduler/fastest.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("available: emergent, expanded"), std::string::npos) << e;
  EXPECT_NE(errorOf("ops.yaml", std::string(kMinimalScenario) + "operations: emergent\n").find("'operations' does not belong"),
            std::string::npos);
  EXPECT_NE(errorOf("pads.yaml", std::string(kMinimalScenario) + "num_pads: 1\n").find("'num_pads' does not belong"),
            std::string::npos);
  std::string no_profile = kMinimalScenario;
  no_profile.erase(no_profile.find("scheduler_profile: emergent"), 27);
  EXPECT_NE(errorOf("no_profile.yaml", no_profile).find("'scheduler_profile' is missing"), std::string::npos);
}

TEST(Scenario, DefaultsForOptionalFields) {
  const ScenarioConfig s = loadScenarioFile(writeTemp("min.yaml", kMinimalScenario), kConfig);
  EXPECT_EQ(s.airways[0].name, "airway0");
  EXPECT_DOUBLE_EQ(s.airways[0].start_distance_m, 20000.0);
  EXPECT_DOUBLE_EQ(s.airways[0].cruise_altitude_m, 500.0);
  EXPECT_GT(s.start_time_s, 0.0);
}

TEST(Scenario, BatterySpreadSwitchDefaultsOff) {
  EXPECT_FALSE(loadScenarioFile(writeTemp("min.yaml", kMinimalScenario), kConfig).battery_spread);
  const std::string on = std::string("battery_spread: true\n") + kMinimalScenario;
  EXPECT_TRUE(loadScenarioFile(writeTemp("spread.yaml", on), kConfig).battery_spread);
  const std::string bad = std::string("battery_spread: sometimes\n") + kMinimalScenario;
  try {
    loadScenarioFile(writeTemp("bad_spread.yaml", bad), kConfig);
    FAIL() << "a non-boolean battery_spread must be an error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("battery_spread"), std::string::npos) << e.what();
  }
}

TEST(Scenario, BatteryTelemetryBlockFillsItsParamsAndRejectsBadValues) {
  const ScenarioConfig d = loadScenarioFile(writeTemp("min.yaml", kMinimalScenario), kConfig);
  EXPECT_DOUBLE_EQ(d.battery_telemetry.rate_hz, BatteryTelemetryParams{}.rate_hz);
  EXPECT_TRUE(d.battery_telemetry.onboard_estimation);
  const std::string on = std::string("battery_telemetry:\n  rate_hz: 0.5\n  voltage_noise_std_V: 0.02\n"
                                     "  current_noise_std_A: 2.0\n  temperature_noise_std_K: 0.1\n"
                                     "  onboard_estimation: false\n  initial_soc_std: 0.03\n") +
                         kMinimalScenario;
  const BatteryTelemetryParams t = loadScenarioFile(writeTemp("telemetry.yaml", on), kConfig).battery_telemetry;
  EXPECT_DOUBLE_EQ(t.rate_hz, 0.5);
  EXPECT_DOUBLE_EQ(t.voltage_noise_std_V, 0.02);
  EXPECT_DOUBLE_EQ(t.current_noise_std_A, 2.0);
  EXPECT_DOUBLE_EQ(t.temperature_noise_std_K, 0.1);
  EXPECT_FALSE(t.onboard_estimation);
  EXPECT_DOUBLE_EQ(t.initial_soc_std, 0.03);
  expectScenarioError(std::string("battery_telemetry:\n  rate_hz: 5\n") + kMinimalScenario, "battery_telemetry.rate_hz");
  expectScenarioError(std::string("battery_telemetry:\n  voltage_noise_std_V: -0.01\n") + kMinimalScenario, "battery_telemetry.voltage_noise_std_V");
  expectScenarioError(std::string("battery_telemetry:\n  noise: 1\n") + kMinimalScenario, "unknown key 'noise'");
  expectScenarioError(std::string("battery_telemetry: 3\n") + kMinimalScenario, "battery_telemetry must be a map");
}

TEST(Scenario, ErrorsNameTheField) {
  std::string no_type = kMinimalScenario;
  no_type.replace(no_type.find("vehicle_type: ehang184"), 22, "foo: 1");
  expectScenarioError(no_type, "vehicle_type");
  std::string both = std::string(kMinimalScenario) + "    rate_per_hour: 3\n";
  expectScenarioError(both, "exactly one of rate_per_hour");
  std::string bad_class = kMinimalScenario;
  bad_class.replace(bad_class.find("wingless"), 8, "flying");
  expectScenarioError(bad_class, "unknown vehicle class 'flying'");
  std::string bad_number = kMinimalScenario;
  bad_number.replace(bad_number.find("bearing_deg: 90"), 15, "bearing_deg: east");
  expectScenarioError(bad_number, "'bearing_deg'");
  std::string bad_vp = kMinimalScenario;
  bad_vp.replace(bad_vp.find("single_pad"), 10, "nowhere");
  expectScenarioError(bad_vp, "nowhere.yaml");
  expectScenarioError("name: x\n", "'vertiport'");
}

TEST(Vertiport, PolygonLayoutIsRegular) {
  for (int n = 2; n <= 6; ++n) {
    VertiportConfig v;
    v.layout = "polygon";
    v.num_pads = n;
    v.pad_radius_m = 30.0;
    layoutPads(&v);
    ASSERT_EQ(v.pad_x_m.size(), static_cast<std::size_t>(n));
    double cx = 0, cy = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(std::hypot(v.pad_x_m[i], v.pad_y_m[i]), 30.0, 1e-9);
      cx += v.pad_x_m[i];
      cy += v.pad_y_m[i];
    }
    EXPECT_NEAR(cx, 0.0, 1e-9);  // centroid under MF1
    EXPECT_NEAR(cy, 0.0, 1e-9);
  }
  VertiportConfig line;
  line.layout = "line";
  line.num_pads = 3;
  line.pad_radius_m = 20.0;
  layoutPads(&line);
  EXPECT_DOUBLE_EQ(line.pad_x_m[0], -20.0);
  EXPECT_DOUBLE_EQ(line.pad_x_m[1], 0.0);
  EXPECT_DOUBLE_EQ(line.pad_x_m[2], 20.0);
  VertiportConfig bad;
  bad.layout = "point";
  bad.num_pads = 2;
  EXPECT_THROW(layoutPads(&bad), ScenarioError);
}

TEST(Vertiport, PadsKeepTheMinimumSpacing) {
  // the shipped 4-pad vertiport keeps 61 m (200 ft) between pads
  const VertiportConfig four = loadVertiportFile(kConfig + "/vertiports/four_pads.yaml");
  double closest = 1e9;
  for (int i = 0; i < four.num_pads; ++i)
    for (int j = i + 1; j < four.num_pads; ++j)
      closest = std::min(closest, std::hypot(four.pad_x_m[i] - four.pad_x_m[j], four.pad_y_m[i] - four.pad_y_m[j]));
  EXPECT_GE(closest, 61.0);
  EXPECT_DOUBLE_EQ(four.min_pad_spacing_m, 61.0);
  // a square of radius 30 m (42.4 m sides) is refused, naming the pads and the distance
  const std::string tight = writeTemp("tight.yaml", "name: tight\nlayout: polygon\nnum_pads: 4\npad_radius_m: 30.0\n");
  try {
    loadVertiportFile(tight);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tight.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("pads 0 and 1 are 42.42"), std::string::npos) << what;
    EXPECT_NE(what.find("min_pad_spacing_m 61"), std::string::npos) << what;
  }
  // the minimum is configurable; explicit positions are checked too
  EXPECT_NO_THROW(loadVertiportFile(writeTemp("small.yaml", "name: small\nlayout: polygon\nnum_pads: 4\n"
                                                            "pad_radius_m: 30.0\nmin_pad_spacing_m: 40.0\n")));
  EXPECT_THROW(loadVertiportFile(writeTemp("explicit.yaml", "name: e\nlayout: explicit\n"
                                                            "pad_positions: [[0, 0], [60, 0]]\n")),
               ScenarioError);
  EXPECT_THROW(loadVertiportFile(writeTemp("negative.yaml", "name: n\nmin_pad_spacing_m: -1\n")), ScenarioError);
}

TEST(Scenario, DuplicateKeysAndNonFiniteNumbersAreErrors) {
  // An airway with its count given twice: yaml-cpp alone would keep one silently.
  const std::string twice = std::string(kMinimalScenario) + "    count: 5\n";
  const std::string path = writeTemp("dup.yaml", twice);
  try {
    loadScenarioFile(path, kConfig);
    ADD_FAILURE() << "duplicate key accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), path + " line 9: duplicate key 'count' (first at line 7)");
  }
  std::string nan_bearing = kMinimalScenario;
  nan_bearing.replace(nan_bearing.find("bearing_deg: 90"), 15, "bearing_deg: .nan");
  try {
    loadScenarioFile(writeTemp("nan.yaml", nan_bearing), kConfig);
    ADD_FAILURE() << "NaN bearing accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("line 8: field 'bearing_deg' must be a finite number"), std::string::npos)
        << e.what();
  }
}

TEST(Vertiport, DuplicateKeyIsAnErrorNamingFileKeyAndLine) {
  std::ifstream original(kConfig + "/vertiports/single_pad.yaml");
  std::stringstream text;
  text << original.rdbuf();
  std::string body = text.str();
  if (!body.empty() && body.back() != '\n') body += '\n';
  const std::string path = writeTemp("dup_vertiport.yaml", body + "name: again\n");
  try {
    loadVertiportFile(path);
    ADD_FAILURE() << "duplicate key accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(path + " line "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("duplicate key 'name'"), std::string::npos) << e.what();
  }
}
