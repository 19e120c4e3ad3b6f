// CSV / OR-Library readers: clear errors naming the line or field; output formats.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "uam_scheduler/io.h"

using namespace uam_scheduler;

namespace
{
std::string errorOf(const std::string& csv)
{
  std::istringstream in(csv);
  try
  {
    std::vector<Arrival> a = readArrivalsCsv(in, "t.csv");
    computeMissingTimeWindows(a, TimeWindowSettings{});
    buildProblem(a, SeparationRules{});
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Io, CsvErrorsNameTheLine)
{
  const std::string header = "id,type,eta,earliest,latest\n";
  EXPECT_NE(errorOf(header + "a,winged,10,5,100\nb,glider,10,5,100\n").find("t.csv line 3 (id 'b'): unknown vehicle class"),
            std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,nan,5,100\n").find("t.csv line 2: column 'eta' is not a finite number"),
            std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,abc,5,100\n").find("t.csv line 2: column 'eta' is not a number"),
            std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,10,-5,100\n").find("row 1 (id 'a'): earliest is negative"), std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,10,50,40\n").find("row 1 (id 'a'): earliest (50"), std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,10,5,100\na,wingless,20,5,100\n").find("row 2 (id 'a'): duplicate id"),
            std::string::npos);
  EXPECT_NE(errorOf("id,type\n").find("lacks the column 'eta'"), std::string::npos);
  EXPECT_NE(errorOf("").find("empty file"), std::string::npos);
  EXPECT_EQ(errorOf(header + "a,winged,10,,\n"), "");  // empty earliest/latest: computed
}

TEST(Io, OrlibReaderChecksLength)
{
  std::istringstream truncated("2 10\n 1 2 3 4 10 10 99999 3\n");
  EXPECT_THROW(readOrlib(truncated, 1), InputError);
  std::istringstream ok("2 10\n 0 5 10 50 1 2 99999 7\n 0 6 12 60 3 4 8 99999\n");
  const Problem p = readOrlib(ok, 2);
  ASSERT_EQ(p.size(), 2);
  EXPECT_DOUBLE_EQ(p.arrivals[1].earliest_s, 6.0);
  EXPECT_DOUBLE_EQ(p.arrivals[1].target(), 12.0);
  EXPECT_DOUBLE_EQ(p.arrivals[1].penalty_late_per_s, 4.0);
  EXPECT_DOUBLE_EQ(p.sepSamePad(0, 1), 7.0);
  EXPECT_DOUBLE_EQ(p.sepSamePad(1, 0), 8.0);
  EXPECT_DOUBLE_EQ(p.sepAny(0, 1), 0.0);  // different runways: no separation
}

TEST(Io, OutputsCarryTheContractFields)
{
  std::istringstream in("id,type,eta,earliest,latest\na,winged,10,5,100\nb,wingless,20,5,30\n");
  const Problem p = buildProblem(readArrivalsCsv(in), SeparationRules{});
  SolverOptions o;
  o.method = Method::Fcfs;
  const Schedule s = solve(p, o);
  std::ostringstream csv;
  writeScheduleCsv(csv, p, s);
  EXPECT_EQ(csv.str().substr(0, csv.str().find('\n')), "id,position,rta,pad,status");
  EXPECT_NE(csv.str().find("b,2,156.000,0,LATE"), std::string::npos) << csv.str();  // 5 + 151 > 30
  const std::string json = scheduleSummaryJson(p, s);
  for (const char* key : { "\"makespan\":156", "\"solve_time_s\":", "\"method\":\"fcfs\"", "\"n\":2", "\"late\":1",
                           "\"cost\":156", "\"late_ids\":[\"b\"]" })
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
}

TEST(Io, SummaryJsonKeepsQuotesBackslashesControlCharactersAndWritesNonFiniteAsNull)
{
  // Ids with a quote, a backslash, a newline and a tab; a NaN gap and an infinite bound.
  const std::string odd_a = "a\"q\\b\nc", odd_b = "t\tb";
  std::istringstream in("id,type,eta,earliest,latest\nx,winged,10,5,100\ny,wingless,20,5,30\n");
  std::vector<Arrival> arrivals = readArrivalsCsv(in);
  arrivals[0].id = odd_a;
  arrivals[1].id = odd_b;
  const Problem p = buildProblem(arrivals, SeparationRules{});
  SolverOptions o;
  o.method = Method::Fcfs;
  Schedule s = solve(p, o);
  s.gap = std::nan("");
  s.lower_bound = INFINITY;
  const std::string line = scheduleSummaryJson(p, s);
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  const nlohmann::json j = nlohmann::json::parse(line);
  EXPECT_EQ(j.at("sequence"), nlohmann::json::array({ odd_a, odd_b }));
  EXPECT_EQ(j.at("late_ids"), nlohmann::json::array({ odd_b }));  // 5 + 151 > 30
  EXPECT_TRUE(j.at("gap").is_null());
  EXPECT_TRUE(j.at("lower_bound").is_null());
  EXPECT_DOUBLE_EQ(j.at("makespan").get<double>(), 156.0);
  EXPECT_EQ(j.at("late").get<int>(), 1);
  EXPECT_EQ(j.at("proven_optimal").get<bool>(), false);
  std::vector<std::string> keys;
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(line);
  for (const auto& item : ordered.items())
    keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{ "method", "objective", "n", "pads", "makespan", "cost", "late",
                                              "total_lateness_s", "lower_bound", "gap", "proven_optimal",
                                              "solve_time_s", "late_ids", "sequence" }));
}

TEST(Io, CsvAcceptsByteOrderMarkAndCrlf)
{
  // A spreadsheet export: UTF-8 byte order mark before "id", CRLF line ends.
  std::istringstream in("\xEF\xBB\xBFid,type,eta,earliest,latest\r\na,winged,10,5,100\r\nb,wingless,20.5,6,110\r\n");
  const std::vector<Arrival> a = readArrivalsCsv(in, "bom.csv");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].id, "a");
  EXPECT_EQ(a[1].id, "b");
  EXPECT_DOUBLE_EQ(a[1].eta_s, 20.5);
  EXPECT_DOUBLE_EQ(a[1].latest_s, 110.0);
}

TEST(Io, CsvNumbersAreParsedInFullAndErrorsNameTheColumn)
{
  const std::string header = "id,type,eta,earliest,latest,priority\n";
  EXPECT_NE(errorOf(header + "a,winged,10,5,100,2.7\n").find("t.csv line 2: column 'priority' is not an integer ('2.7', column 6)"),
            std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,0x10,5,100,0\n").find("t.csv line 2: column 'eta' is not a number ('0x10', column 3)"),
            std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,10,5,1e999,0\n").find("t.csv line 2: column 'latest' is not a finite number ('1e999', column 5)"),
            std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,10 s,5,100,0\n").find("column 'eta' is not a number ('10 s', column 3)"),
            std::string::npos);
  EXPECT_NE(errorOf(header + "a,winged,10,5,100,-1\n").find("t.csv line 2: column 'priority' must be in 0..1000000"),
            std::string::npos);
  EXPECT_NE(errorOf("id,type,eta,eta\n").find("column 'eta' appears twice in the header"), std::string::npos);
  EXPECT_EQ(errorOf(header + "a,winged,+10,5e0,1.0E2,3\n"), "");
}

TEST(Io, OrlibReaderRejectsNonFiniteNumbers)
{
  std::istringstream bad("2 10\n 0 5 10 50 1 2 99999 nan\n 0 6 12 60 3 4 8 99999\n");
  try
  {
    readOrlib(bad, 1, "airland.txt");
    FAIL() << "expected InputError";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("airland.txt: number 10 is not a finite number ('nan')"), std::string::npos)
        << e.what();
  }
}

// A uam_sim traffic CSV is a scheduling instance: ETA = entry_time_s bit for bit, class from `class`,
// the other columns ignored, earliest / latest left to be computed.
TEST(Io, TrafficCsvGivesEtaFromEntryTime)
{
  std::istringstream in("id,class,entry_time_s,distance_m,bearing_deg,altitude_m,vehicle_type,initial_soc\n"
                        "UAM001,wingless,12.345678901234567,20000,0,500,ehang184,0.9\n"
                        "UAM002,winged,1799.0000000000002,20000,90,500,vahana,0.8\n");
  const std::vector<Arrival> a = readTrafficCsv(in, "t.csv");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].id, "UAM001");
  EXPECT_EQ(a[0].vehicle_class, VehicleClass::Wingless);
  EXPECT_EQ(a[0].eta_s, 12.345678901234567);
  EXPECT_EQ(a[1].vehicle_class, VehicleClass::Winged);
  EXPECT_EQ(a[1].eta_s, 1799.0000000000002);
  EXPECT_TRUE(std::isnan(a[0].earliest_s));
  EXPECT_TRUE(std::isnan(a[1].latest_s));
  std::istringstream bad("id,class,entry_time_s\nX,flying,3\n");
  try
  {
    readTrafficCsv(bad, "bad.csv");
    FAIL() << "no error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("flying"), std::string::npos) << e.what();
  }
}
