// uam_wind_sample command line (docs/wind.md "Command line").
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "run_command.h"
#include "test_helpers.h"

namespace {

uam_test::RunResult runWindSample(const std::string& args) {
  return uam_test::runCommand(UAM_WIND_SAMPLE_EXE, args, ::testing::TempDir() + "/uvm_wind_sample_err.txt");
}

std::string example(const std::string& name) { return "--wind " + uvm_test::configDir() + "/wind/" + name; }

TEST(WindSampleCli, PointOfTheUniformWesterlyWithTrackComponents) {
  const uam_test::RunResult r = runWindSample(example("uniform_west_10.yaml") + " --x 1000 --y -2000 --h 300 --bearing 90");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(uam_test::lastLine(r.out));
  EXPECT_NEAR(j.at("w_east_mps").get<double>(), 10.0, 1e-12);
  EXPECT_NEAR(j.at("w_north_mps").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j.at("from_deg").get<double>(), 270.0, 1e-9);
  EXPECT_NEAR(j.at("along_track_mps").get<double>(), 0.0, 1e-12);  // northbound
  EXPECT_NEAR(j.at("cross_track_mps").get<double>(), -10.0, 1e-12);  // pushed to the right (east)
  EXPECT_FALSE(j.at("turbulence").get<bool>());
}

TEST(WindSampleCli, TurbulentSeriesIsReproducibleAndDiffersByStream) {
  const std::string args = example("turbulent_urban.yaml") + " --x 0 --y 0 --h 300 --duration 10 --dt 0.5";
  const uam_test::RunResult a = runWindSample(args), b = runWindSample(args), c = runWindSample(args + " --stream 1");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  std::istringstream lines(a.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "t_s,w_east_mps,w_north_mps,w_up_mps");
  int rows = 0;
  while (std::getline(lines, line)) ++rows;
  EXPECT_EQ(rows, 21);  // t = 0, 0.5, ..., 10 s
}

TEST(WindSampleCli, BadInputIsOneLineOnStderrWithExitTwo) {
  const uam_test::RunResult missing = runWindSample("--wind /nonexistent/w.yaml --x 0 --y 0 --h 0");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("uam_wind_sample: error: /nonexistent/w.yaml: cannot read"), std::string::npos)
      << missing.err;
  const uam_test::RunResult nan = runWindSample(example("calm.yaml") + " --x nan --y 0 --h 0");
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("not a finite number"), std::string::npos) << nan.err;
}

}  // namespace
