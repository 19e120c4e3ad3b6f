// Shared command-line conventions: typed, range-checked options, one-line errors with exit code 2.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <uam_vehicle_models/cli_util.h>

namespace cli = uam_vehicle_models::cli;

namespace {
struct Parsed {
  int code;
  std::string err, out;
};

/// Parses @p args with an app holding an integer --pads in 1..64 and a length --altitude in [0, 20000] m.
Parsed parseWith(std::vector<std::string> args, int* pads = nullptr, double* altitude = nullptr) {
  int pads_value = 1;
  double altitude_value = 0.0;
  CLI::App app("test tool", "tool");
  app.add_option("--pads", pads_value, "landing pads [count]")->check(cli::integerRange(1, 64));
  app.add_option("--altitude", altitude_value, "altitude [m]")->check(cli::finiteRange(0.0, 20000.0, "m"));
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(&a[0]);
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const int code = cli::parse(app, static_cast<int>(argv.size()), argv.data());
  Parsed p{code, testing::internal::GetCapturedStderr(), testing::internal::GetCapturedStdout()};
  if (pads) *pads = pads_value;
  if (altitude) *altitude = altitude_value;
  return p;
}
}  // namespace

TEST(CliUtil, IntegerOptionGivenAFractionIsAnError) {
  const Parsed p = parseWith({"--pads", "2.7"});
  EXPECT_EQ(p.code, 2);
  EXPECT_EQ(p.err, "tool: error: --pads: '2.7' is not an integer\n");
}

TEST(CliUtil, RangesAndFinitenessAreChecked) {
  EXPECT_EQ(parseWith({"--pads", "0"}).err, "tool: error: --pads: '0' is outside [1, 64]\n");
  EXPECT_EQ(parseWith({"--altitude", "-1e6"}).err, "tool: error: --altitude: '-1e6' is outside [0, 20000] m\n");
  EXPECT_EQ(parseWith({"--altitude", "nan"}).err, "tool: error: --altitude: 'nan' is not a finite number\n");
  EXPECT_EQ(parseWith({"--altitude", "12abc"}).code, 2);
  EXPECT_EQ(parseWith({"--bogus"}).code, 2);
}

TEST(CliUtil, ValidValuesAreParsedAndHelpListsUnits) {
  int pads = 0;
  double altitude = -1.0;
  const Parsed ok = parseWith({"--pads", "3", "--altitude", "1500.5"}, &pads, &altitude);
  EXPECT_EQ(ok.code, -1);
  EXPECT_EQ(ok.err, "");
  EXPECT_EQ(pads, 3);
  EXPECT_DOUBLE_EQ(altitude, 1500.5);
  const Parsed help = parseWith({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("[0, 20000] m"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("[1, 64]"), std::string::npos) << help.out;
}

TEST(CliUtil, MultiLineMessagesBecomeOneLine) {
  EXPECT_EQ(cli::oneLine("first\nsecond\r\n"), "first; second");
}
