// uam_schedule command line: typed options, ranges, one-line errors with exit code 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_command.h"  // uam_vehicle_models/test

#include <sys/wait.h>

namespace
{
using uam_test::lastLine;
using uam_test::RunResult;

RunResult runSchedule(const std::string& args)
{
  return uam_test::runCommand(UAM_SCHEDULE_EXE, args, ::testing::TempDir() + "/uam_schedule_err.txt");
}

const std::string kEmergent = std::string(UAM_TEST_DATA_DIR) + "/emergent_12.csv";
}  // namespace

TEST(ScheduleCli, BadOptionsGiveOneLineAndExitCode2)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
    { kEmergent + " --pads 2.7", "--pads: '2.7' is not an integer" },
    { kEmergent + " --pads 65", "--pads: '65' is outside [1, 64]" },
    { kEmergent + " --k 0", "--k: '0' is outside [1, 10]" },
    { kEmergent + " --min-separation nan", "--min-separation: 'nan' is not a finite number" },
    { kEmergent + " --pad-clear -5", "--pad-clear: '-5' is outside [0, 3600] s" },
    { kEmergent + " --time-limit 1e9", "--time-limit: '1e9' is outside [0, 86400] s" },
    { kEmergent + " --separation winged=1e5", "--separation winged: 1e5 s is outside [0, 3600] s" },
    { kEmergent + " --method fastest", "unknown method 'fastest'" },
    { kEmergent + " --pads", "--pads" },
    { "", "no input file" },
    { "/nonexistent/arrivals.csv", "cannot open '/nonexistent/arrivals.csv'" },
  };
  for (const auto& c : cases)
  {
    const RunResult r = runSchedule(c.first);
    EXPECT_EQ(r.exit_code, 2) << c.first;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.first << ": " << r.err;
    EXPECT_EQ(r.err.rfind("uam_schedule: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.second), std::string::npos) << c.first << ": " << r.err;
    EXPECT_EQ(lastLine(r.out).rfind("{\"error\":\"", 0), 0u) << c.first << ": " << r.out;
  }
}

TEST(ScheduleCli, ErrorLineIsJsonForAFileNameWithQuoteBackslashNewlineAndTab)
{
  const std::string name = ::testing::TempDir() + "/no\"such\\file\nwith\ttab.csv";
  const RunResult r = runSchedule("'" + name + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(lastLine(r.out))) << r.out;
  const std::string message = j.at("error").get<std::string>();
  // oneLine() turns the newline into "; "; quote, backslash and tab come back as they were.
  EXPECT_NE(message.find("no\"such\\file; with\ttab.csv"), std::string::npos) << message;
}

TEST(ScheduleCli, TypedOptionsStillScheduleTheEmergentCase)
{
  // emergent_12.csv, one pad, FCFS with the default separations given explicitly: 1807.94 s, one late.
  const RunResult r = runSchedule(kEmergent + " --method fcfs --pads 1 --k 3 --separation winged=151 "
                                              "--separation wingless=173");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(lastLine(r.out).find("\"makespan\":1807.94"), std::string::npos) << lastLine(r.out);
  EXPECT_NE(lastLine(r.out).find("\"late\":1,"), std::string::npos) << lastLine(r.out);
  const RunResult help = runSchedule("--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* needle : { "--pads INT:[1, 64]", "[0, 3600] s", "--time-limit", "[s]", "--orlib" })
    EXPECT_NE(help.out.find(needle), std::string::npos) << needle;
}

TEST(ScheduleCli, CsvWithByteOrderMarkIsRead)
{
  const std::string path = ::testing::TempDir() + "/uam_schedule_bom.csv";
  std::ofstream(path) << "\xEF\xBB\xBFid,type,eta\r\na,winged,100\r\nb,wingless,110\r\n";
  const RunResult r = runSchedule(path + " --method fcfs");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(lastLine(r.out).find("\"n\":2"), std::string::npos) << r.out;
}
