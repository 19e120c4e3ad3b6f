// uam_battery command line (docs/battery.md "Command line").
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_command.h"
#include "test_helpers.h"

namespace {

uam_test::RunResult runBattery(const std::string& args) {
  return uam_test::runCommand(UAM_BATTERY_EXE, args + " --config-dir " + uvm_test::configDir(),
                              ::testing::TempDir() + "/uvm_battery_err.txt");
}

}  // namespace

TEST(BatteryCli, TwoAmpereReferenceRunAndTrace) {
  const std::string trace = ::testing::TempDir() + "/uvm_battery_trace.csv";
  const uam_test::RunResult r = runBattery("--cell electrochem --current 2 --dt 1 --trace " + trace);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(uam_test::lastLine(r.out));
  EXPECT_DOUBLE_EQ(j.at("t_end_s").get<double>(), 3572.0);
  EXPECT_EQ(j.at("reason"), "eod");
  EXPECT_NEAR(j.at("v0_V").get<double>(), 4.191350, 5e-7);
  EXPECT_LT(j.at("v_end_V").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j.at("soc_end").get<double>(), 0.0);
  // The trace: header, the start and one row per step; row t = 200 s carries the reference voltage.
  std::ifstream in(trace);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,current_A,voltage_V,soc,temperature_K");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    if (line.rfind("200,", 0) == 0) {
      std::stringstream cells(line);
      std::string t, i, v;
      std::getline(cells, t, ',');
      std::getline(cells, i, ',');
      std::getline(cells, v, ',');
      EXPECT_DOUBLE_EQ(std::stod(i), 2.0);
      EXPECT_NEAR(std::stod(v), 3.850641, 5e-7);
    }
  }
  EXPECT_EQ(rows, 3573);
}

TEST(BatteryCli, BadInputIsOneLineAndExitTwo) {
  for (const char* args : {"--cell electrochem --current 2 --power 5", "--cell lead_acid --current 2",
                           "--cell electrochem", "--cell electrochem --current 2 --dt 2",
                           "--cell electrochem --profile /nonexistent/profile.csv",
                           "--cell electrochem --current 2 --until eol", "--cell electrochem --current nan",
                           "--vehicle no_such_vehicle --current 2",
                           "--cell electrochem --current 2 --monte-carlo 10 --duration 60",
                           "--cell electrochem --current 2 --cycle 0.9,0.1"}) {
    const uam_test::RunResult r = runBattery(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("uam_battery: error: ", 0), 0u) << r.err;
  }
}

TEST(BatteryCli, VehicleMonteCarloDecision) {
  // Phantom 4 pack (81.3 Wh, reserve 0.5): 80 W for 5 min is a go, for 30 min a hold.
  const uam_test::RunResult go = runBattery("--vehicle phantom4 --power 80 --duration 300 --monte-carlo 200 --seed 4");
  ASSERT_EQ(go.exit_code, 0) << go.err;
  const nlohmann::json g = nlohmann::json::parse(uam_test::lastLine(go.out));
  EXPECT_EQ(g.at("decision"), "go");
  EXPECT_EQ(g.at("samples"), 200);
  EXPECT_GE(g.at("p_success").get<double>(), 0.95);
  EXPECT_GT(g.at("margin_s").get<double>(), 0.0);
  EXPECT_LE(g.at("soc_p05").get<double>(), g.at("soc_mean").get<double>());
  EXPECT_EQ(g.at("series_cells"), 4);
  const uam_test::RunResult hold = runBattery("--vehicle phantom4 --power 80 --duration 1800 --monte-carlo 200 --seed 4");
  ASSERT_EQ(hold.exit_code, 0) << hold.err;
  const nlohmann::json h = nlohmann::json::parse(uam_test::lastLine(hold.out));
  EXPECT_EQ(h.at("decision"), "hold");
  EXPECT_DOUBLE_EQ(h.at("margin_s").get<double>(), 0.0);
}
