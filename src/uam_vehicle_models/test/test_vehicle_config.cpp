// Vehicle YAML loading, validation messages, type-independent helpers and the uam_vehicle_info CLI.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <uam_vehicle_models/atmosphere.h>
#include <uam_vehicle_models/vehicle.h>

#include "test_helpers.h"
#include "run_command.h"

namespace uvm = uam_vehicle_models;

namespace {

YAML::Node vehicleYaml(const std::string& name) {
  return YAML::LoadFile(uvm_test::configDir() + "/vehicles/" + name + ".yaml");
}

/// Expects vehicleConfigFromYaml to throw VehicleConfigError whose message contains every @p needle.
void expectRejected(const YAML::Node& node, const std::vector<std::string>& needles) {
  try {
    uvm::vehicleConfigFromYaml(node, "test.yaml");
    ADD_FAILURE() << "accepted a bad config (expected: " << needles.front() << ")";
  } catch (const uvm::VehicleConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("test.yaml"), std::string::npos) << message;
    for (const auto& needle : needles) EXPECT_NE(message.find(needle), std::string::npos) << message;
  }
}

}  // namespace

class VehicleFiles : public ::testing::TestWithParam<const char*> {};

TEST_P(VehicleFiles, LoadsAndMatchesTheSpec) {
  const uvm::VehicleConfig config = uvm_test::loadTestVehicle(GetParam());
  EXPECT_EQ(config.name, GetParam());
  EXPECT_NE(config.source.find(std::string(GetParam()) + ".yaml"), std::string::npos);
  EXPECT_GT(uvm::mass_kg(config), 0.0);
  EXPECT_GT(uvm::cruiseSpeed_mps(config), 0.0);
  EXPECT_GE(uvm::vmo_mps(config), uvm::cruiseSpeed_mps(config));
  EXPECT_GT(uvm::hoverPower_W(config, 0.0), 0.0);
  const uvm::MissionDefaults d = uvm::missionDefaults(config);
  EXPECT_GE(d.cruise_altitude_m, d.final_altitude_m);
  const double t = uvm::verticalDescentTime_s(config, 500.0, 5.0);
  EXPECT_NEAR(t, 495.0 / uvm::maxVrsSafeDescentRate_mps(config, 0.0), 0.05 * t);  // ISA varies the rate by < 5 %
  // Every required key is really required: dropping any one is rejected with its name.
  const YAML::Node full = vehicleYaml(GetParam());
  for (const auto& entry : full) {
    const std::string key = entry.first.as<std::string>();
    if (key == "description" || key == "abs_smoothing_mps" || key == "mission_cruise_altitude_m") continue;  // optional
    YAML::Node copy = YAML::Clone(full);
    copy.remove(key);
    expectRejected(copy, {"missing required parameter '" + key + "'"});
  }
  // The optional key keeps the documented default.
  YAML::Node no_eps = YAML::Clone(full);
  no_eps.remove("abs_smoothing_mps");
  const uvm::VehicleConfig defaulted = uvm::vehicleConfigFromYaml(no_eps, "test.yaml");
  const double eps = defaulted.isMultirotor() ? defaulted.multirotor().abs_smoothing_mps
                                              : defaulted.tiltWing().abs_smoothing_mps;
  EXPECT_DOUBLE_EQ(eps, 0.01);
}

INSTANTIATE_TEST_SUITE_P(AllVehicles, VehicleFiles, ::testing::Values("ehang184", "vahana", "phantom4"),
                         uvm_test::vehicleNameParam);

TEST(VehicleConfig, SpecValuesOfEachVehicle) {
  const uvm::VehicleConfig ehang = uvm_test::loadTestVehicle("ehang184");
  ASSERT_TRUE(ehang.isMultirotor());
  EXPECT_EQ(ehang.type, "multirotor");
  EXPECT_EQ(ehang.vehicle_class, uvm::VehicleClass::Wingless);
  const uvm::MultirotorParams& e = ehang.multirotor();
  EXPECT_DOUBLE_EQ(e.mass_kg, 240.0);
  EXPECT_EQ(e.num_rotors, 8);
  EXPECT_TRUE(e.coaxial);
  EXPECT_DOUBLE_EQ(e.rotor_radius_m, 0.8);
  EXPECT_DOUBLE_EQ(e.flat_plate_front_m2, 2.11);
  EXPECT_DOUBLE_EQ(e.flat_plate_top_m2, 1.47);
  EXPECT_DOUBLE_EQ(e.max_power_W, 152000.0);
  EXPECT_DOUBLE_EQ(e.thrust_max_N, 4800.0);
  EXPECT_DOUBLE_EQ(e.vmo_mps, 33.33);
  EXPECT_DOUBLE_EQ(e.default_distance_m, 20000.0);
  EXPECT_THROW(ehang.tiltWing(), uvm::VehicleConfigError);

  const uvm::VehicleConfig vahana = uvm_test::loadTestVehicle("vahana");
  ASSERT_TRUE(vahana.isTiltWing());
  EXPECT_EQ(vahana.vehicle_class, uvm::VehicleClass::Winged);
  const uvm::TiltWingParams& v = vahana.tiltWing();
  EXPECT_DOUBLE_EQ(v.mass_kg, 752.2);
  EXPECT_DOUBLE_EQ(v.wing_area_m2, 8.93);
  EXPECT_DOUBLE_EQ(v.cd0_wing + v.cd0_fuselage, 0.051);
  EXPECT_DOUBLE_EQ(v.rotor_radius_m, 0.95);
  EXPECT_DOUBLE_EQ(v.cruise_speed_min_mps, 45.5);
  EXPECT_DOUBLE_EQ(v.vmo_mps, 80.0);
  EXPECT_DOUBLE_EQ(uvm::cruiseSpeed_mps(vahana), 45.5);
  EXPECT_THROW(vahana.multirotor(), uvm::VehicleConfigError);

  const uvm::VehicleConfig phantom = uvm_test::loadTestVehicle("phantom4");
  const uvm::MultirotorParams& p = phantom.multirotor();
  EXPECT_FALSE(p.coaxial);
  EXPECT_EQ(p.num_rotors, 4);
  EXPECT_DOUBLE_EQ(p.mass_kg, 1.41);
  EXPECT_DOUBLE_EQ(p.altitude_max_m, 121.92);
  EXPECT_DOUBLE_EQ(p.climb_rate_max_mps, 6.0);
  EXPECT_DOUBLE_EQ(p.descent_rate_max_mps, 4.0);
}

TEST(VehicleConfig, RejectsNonPhysicalAndMalformedValues) {
  const YAML::Node ehang = vehicleYaml("ehang184");
  const auto with = [&](const std::string& key, const std::string& value) {
    YAML::Node copy = YAML::Clone(ehang);
    copy[key] = YAML::Load(value);
    return copy;
  };
  expectRejected(with("mass_kg", "-240"), {"mass_kg", "non-physical"});
  expectRejected(with("rotor_radius_m", "0"), {"rotor_radius_m"});
  expectRejected(with("flat_plate_top_m2", "-1"), {"flat_plate_top_m2"});
  expectRejected(with("ground_speed_min_mps", "30"), {"ground_speed_min_mps", "ground_speed_max_mps"});
  expectRejected(with("mass_kg", "heavy"), {"mass_kg", "a finite number", "heavy"});
  expectRejected(with("mass_kg", ".nan"), {"mass_kg"});
  expectRejected(with("num_rotors", "8.5"), {"num_rotors", "an integer"});
  expectRejected(with("coaxial", "maybe"), {"coaxial", "true or false"});
  expectRejected(with("type", "blimp"), {"type", "blimp"});
  expectRejected(with("vehicle_class", "winged"), {"vehicle_class"});
  expectRejected(with("vehicle_class", "flying"), {"vehicle_class", "flying"});
  expectRejected(with("rotor_radus_m", "0.8"), {"unknown parameter 'rotor_radus_m'"});
  expectRejected(YAML::Load("[1, 2]"), {"map"});

  const YAML::Node vahana = vehicleYaml("vahana");
  YAML::Node bad = YAML::Clone(vahana);
  bad["span_m"] = 0.0;
  expectRejected(bad, {"span_m"});
  bad = YAML::Clone(vahana);
  bad["pitch_max_deg"] = 25.0;  // a multirotor key in a tilt-wing file
  expectRejected(bad, {"unknown parameter 'pitch_max_deg'", "tiltwing"});
}

TEST(VehicleConfig, FileErrorsNameTheFile) {
  EXPECT_THROW(uvm::loadVehicleConfigFile("/nonexistent/dir/x.yaml"), uvm::VehicleConfigError);
  try {
    uvm::loadVehicleConfig("no_such_vehicle", uvm_test::configDir());
    ADD_FAILURE() << "unknown vehicle accepted";
  } catch (const uvm::VehicleConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no_such_vehicle"), std::string::npos) << message;
    EXPECT_NE(message.find("ehang184"), std::string::npos) << message;  // lists the available ones
  }
  EXPECT_THROW(uvm::loadVehicleConfig("../vehicles/ehang184", uvm_test::configDir()), uvm::VehicleConfigError);
  // Syntax error and name / file-name mismatch, in a temporary config dir.
  const std::string dir = ::testing::TempDir() + "/uvm_config_test";
  ASSERT_EQ(std::system(("mkdir -p " + dir + "/vehicles").c_str()), 0);
  std::ofstream(dir + "/vehicles/broken.yaml") << "name: broken\n  type: [unclosed\n";
  std::ofstream(dir + "/vehicles/renamed.yaml") << YAML::Dump(vehicleYaml("ehang184")) << "\n";
  try {
    uvm::loadVehicleConfig("broken", dir);
    ADD_FAILURE() << "syntax error accepted";
  } catch (const uvm::VehicleConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.yaml"), std::string::npos) << e.what();
  }
  try {
    uvm::loadVehicleConfig("renamed", dir);
    ADD_FAILURE() << "name mismatch accepted";
  } catch (const uvm::VehicleConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does not match"), std::string::npos) << e.what();
  }
}

TEST(VehicleConfig, DefaultConfigDirHonoursTheEnvironment) {
  const char* old = std::getenv("UAM_CONFIG_DIR");
  const std::string saved = old ? old : "";
  setenv("UAM_CONFIG_DIR", "/tmp/somewhere", 1);
  EXPECT_EQ(uvm::defaultConfigDir(), "/tmp/somewhere");
  unsetenv("UAM_CONFIG_DIR");
  std::ifstream probe(uvm::defaultConfigDir() + "/vehicles/ehang184.yaml");
  EXPECT_TRUE(probe.good()) << uvm::defaultConfigDir();
  if (old) setenv("UAM_CONFIG_DIR", saved.c_str(), 1);
}

TEST(VehicleConfig, ClassNames) {
  EXPECT_EQ(uvm::vehicleClassName(uvm::VehicleClass::Winged), "winged");
  EXPECT_EQ(uvm::parseVehicleClass("wingless"), uvm::VehicleClass::Wingless);
  EXPECT_THROW(uvm::parseVehicleClass("Winged"), std::invalid_argument);
}

// ---- CLI ----

namespace {
using uam_test::lastLine;
using uam_test::RunResult;

RunResult runCli(const std::string& args) {
  return uam_test::runCommand(UAM_VEHICLE_INFO_EXE, args, ::testing::TempDir() + "/uvm_cli_err.txt");
}

/// Numeric value of "key" in a JSON object; NaN if null, throws if absent or if the text is not JSON.
double jsonNumber(const std::string& json, const std::string& key) {
  const nlohmann::json value = nlohmann::json::parse(json).at(key);
  return value.is_null() ? std::nan("") : value.get<double>();
}
}  // namespace

TEST(VehicleInfoCli, EhangJsonMatchesTheLibrary) {
  // --altitude 0: the ISA at h = 0 is the sea-level atmosphere of the published numbers
  const RunResult r = runCli("--vehicle ehang184 --altitude 0 --config-dir " + uvm_test::configDir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = lastLine(r.out);
  ASSERT_EQ(json.front(), '{');
  ASSERT_EQ(json.back(), '}');
  EXPECT_DOUBLE_EQ(jsonNumber(json, "mass_kg"), 240.0);
  EXPECT_NEAR(jsonNumber(json, "hover_power_W"), 36.4e3, 0.05e3);
  EXPECT_NEAR(jsonNumber(json, "speed_mps"), 27.78, 1e-9);  // default: nominal cruise speed
  EXPECT_NEAR(jsonNumber(json, "theta_deg"), 23.0, 0.05);
  EXPECT_NEAR(jsonNumber(json, "thrust_N"), 2557.0, 1.5);
  EXPECT_NEAR(jsonNumber(json, "power_W"), 39.3e3, 0.1e3);
  EXPECT_NEAR(jsonNumber(json, "induced_W"), 11.5e3, 0.05e3);
  EXPECT_NEAR(jsonNumber(json, "parasite_W"), 27.7e3, 0.05e3);
  EXPECT_NEAR(jsonNumber(json, "max_level_speed_6deg_mps"), 13.8, 0.05);
  EXPECT_NEAR(jsonNumber(json, "max_descent_rate_mps"), 3.06, 0.005);
  // the 500 -> 5 m descent integrates the ISA rate over the altitudes it passes (159.8 s, test_multirotor.cpp)
  EXPECT_NEAR(jsonNumber(json, "vertical_descent_time_500_to_5_s"), 159.8, 0.05);
  EXPECT_GT(jsonNumber(json, "min_power_speed_mps"), 5.0);
  // The default operating point is the cruise altitude (500 m) in the ISA: hover power and the VRS-safe rate scale
  // with sqrt(rho(0) / rho(500 m)) (momentum theory, docs/vehicle_models.md).
  const RunResult cruise = runCli("--vehicle ehang184 --config-dir " + uvm_test::configDir());
  ASSERT_EQ(cruise.exit_code, 0) << cruise.err;
  const std::string at500 = lastLine(cruise.out);
  const double scale = std::sqrt(uvm::isaDensity(0.0) / uvm::isaDensity(500.0));
  EXPECT_DOUBLE_EQ(jsonNumber(at500, "altitude_m"), 500.0);
  EXPECT_NEAR(jsonNumber(at500, "hover_power_W"), jsonNumber(json, "hover_power_W") * scale, 1e-6 * 36.4e3);
  EXPECT_NEAR(jsonNumber(at500, "max_descent_rate_mps"), jsonNumber(json, "max_descent_rate_mps") * scale, 1e-9);
  EXPECT_LT(jsonNumber(at500, "parasite_W"), jsonNumber(json, "parasite_W"));  // thinner air, less drag
  // --speed changes the trim.
  const RunResult slow = runCli("--vehicle ehang184 --speed 10 --config-dir " + uvm_test::configDir());
  ASSERT_EQ(slow.exit_code, 0) << slow.err;
  EXPECT_NEAR(jsonNumber(lastLine(slow.out), "speed_mps"), 10.0, 1e-12);
  EXPECT_LT(jsonNumber(lastLine(slow.out), "theta_deg"), 5.0);
}

TEST(VehicleInfoCli, TiltWingUsesCruiseTrimAndNulls) {
  const RunResult r = runCli("--vehicle vahana --config-dir " + uvm_test::configDir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = lastLine(r.out);
  EXPECT_NEAR(jsonNumber(json, "vertical_descent_time_500_to_5_s"), 151.0, 1.0);
  EXPECT_TRUE(std::isnan(jsonNumber(json, "max_level_speed_6deg_mps")));
  EXPECT_TRUE(std::isnan(jsonNumber(json, "min_power_speed_mps")));
  EXPECT_GT(jsonNumber(json, "theta_deg"), 0.0);  // angle of attack
  EXPECT_NEAR(jsonNumber(json, "power_W"), jsonNumber(json, "induced_W") + jsonNumber(json, "parasite_W"), 1e-3);
}

TEST(VehicleInfoCli, BadInputGivesOneLineErrorAndExitCode2) {
  for (const std::string args : {"--vehicle no_such_vehicle", "", "--vehicle ehang184 --speed fast",
                                 "--vehicle ehang184 --speed -3", "--vehicle ehang184 --bogus 1", "--vehicle",
                                 "--vehicle vahana --speed 10"}) {
    const RunResult r = runCli(args + " --config-dir " + uvm_test::configDir());
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args;
  }
}

TEST(VehicleInfoCli, OutOfRangeNumbersAreRejectedWithTheLimit) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--vehicle ehang184 --altitude -1e6", "--altitude: '-1e6' is outside [0, 20000] m"},
      {"--vehicle ehang184 --altitude 25000", "--altitude: '25000' is outside [0, 20000] m"},
      {"--vehicle ehang184 --altitude nan", "--altitude: 'nan' is not a finite number"},
      {"--vehicle ehang184 --speed inf", "--speed: 'inf' is not a finite number"},
      {"--vehicle ehang184 --speed 500", "--speed: '500' is outside [0, 200] m/s"}};
  for (const auto& c : cases) {
    const RunResult r = runCli(c.first + " --config-dir " + uvm_test::configDir());
    EXPECT_EQ(r.exit_code, 2) << c.first;
    EXPECT_EQ(r.err, "uam_vehicle_info: error: " + c.second + "\n") << c.first;
    EXPECT_TRUE(r.out.empty()) << c.first << ": " << r.out;
  }
  const RunResult top = runCli("--vehicle ehang184 --altitude 20000 --config-dir " + uvm_test::configDir());
  EXPECT_EQ(top.exit_code, 0) << top.err;
  EXPECT_NEAR(jsonNumber(lastLine(top.out), "altitude_m"), 20000.0, 1e-9);
}

TEST(VehicleInfoCli, HelpListsUnitsAndLimits) {
  const RunResult r = runCli("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* needle : {"--vehicle", "--speed", "[0, 200] m/s", "--altitude", "[0, 20000] m", "--config-dir"})
    EXPECT_NE(r.out.find(needle), std::string::npos) << needle << " in " << r.out;
}

TEST(VehicleConfig, DuplicateKeyInAFileIsAnErrorNamingKeyAndLine) {
  // A copy of ehang184.yaml with mass_kg given a second time at the end.
  std::ifstream original(uvm_test::configDir() + "/vehicles/ehang184.yaml");
  std::stringstream text;
  text << original.rdbuf();
  const std::string body = text.str();
  const int lines = static_cast<int>(std::count(body.begin(), body.end(), '\n'));
  const std::string path = ::testing::TempDir() + "/uvm_duplicate_mass.yaml";
  std::ofstream(path) << body << (body.back() == '\n' ? "" : "\n") << "mass_kg: 9999\n";
  try {
    uvm::loadVehicleConfigFile(path);
    ADD_FAILURE() << "a duplicate key was accepted";
  } catch (const uvm::VehicleConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("duplicate key 'mass_kg'"), std::string::npos) << message;
    EXPECT_NE(message.find("line " + std::to_string(lines + (body.back() == '\n' ? 1 : 2))), std::string::npos)
        << message;
  }
}
