// Seeded Poisson traffic and the traffic CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <random>

#include "uam_sim/traffic.h"

using namespace uam_sim;

namespace {
ScenarioConfig twoAirways(double rate_or_count, bool count_mode) {
  ScenarioConfig s;
  s.seed = 5;
  AirwayConfig a;
  a.name = "a";
  a.vehicle_type = "ehang184";
  a.vehicle_class = AircraftClass::Wingless;
  a.bearing_rad = 0.3;
  a.bearing_spread_rad = 0.1;
  a.window_start_s = 100.0;
  a.window_end_s = 3700.0;
  a.initial_soc_min = 0.7;
  a.initial_soc_max = 0.9;
  if (count_mode) a.count = static_cast<int>(rate_or_count); else a.rate_per_hour = rate_or_count;
  AirwayConfig b = a;
  b.name = "b";
  b.vehicle_type = "vahana";
  b.vehicle_class = AircraftClass::Winged;
  b.bearing_rad = 2.0;
  s.airways = {a, b};
  return s;
}
}  // namespace

TEST(Traffic, CountModeGivesExactCountsInWindowSortedWithIds) {
  const ScenarioConfig s = twoAirways(7, true);
  const std::vector<Arrival> t = generateTraffic(s);
  ASSERT_EQ(t.size(), 14u);
  int winged = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_GE(t[i].entry_time_s, 100.0);
    EXPECT_LT(t[i].entry_time_s, 3700.0);
    if (i) EXPECT_LE(t[i - 1].entry_time_s, t[i].entry_time_s);
    const double centre = t[i].vehicle_class == AircraftClass::Winged ? 2.0 : 0.3;
    EXPECT_LE(std::fabs(t[i].bearing_rad - centre), 0.1 + 1e-12);
    EXPECT_GE(t[i].initial_soc, 0.7);
    EXPECT_LE(t[i].initial_soc, 0.9);
    winged += t[i].vehicle_class == AircraftClass::Winged;
  }
  EXPECT_EQ(winged, 7);
  EXPECT_EQ(t.front().id, "UAM001");
  EXPECT_EQ(t.back().id, "UAM014");
}

TEST(Traffic, SameSeedSameTrafficOtherSeedDifferent) {
  ScenarioConfig s = twoAirways(30, false);
  const auto a = generateTraffic(s), b = generateTraffic(s);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].entry_time_s, b[i].entry_time_s);
  s.seed = 6;
  const auto c = generateTraffic(s);
  EXPECT_TRUE(c.size() != a.size() || c[0].entry_time_s != a[0].entry_time_s);
}

// The entry times of each airway are the one Poisson process (poissonArrivalTimes, whose statistics
// the PoissonProcess tests check) drawn from std::mt19937_64 seeded with {seed, airway index},
// bit for bit, in rate and in count mode.
TEST(Traffic, EntryTimesAreThePoissonProcessOfEachAirway) {
  for (const bool count_mode : {false, true}) {
    const ScenarioConfig s = twoAirways(count_mode ? 7 : 30, count_mode);
    const std::vector<Arrival> t = generateTraffic(s);
    for (std::uint32_t i = 0; i < s.airways.size(); ++i) {
      const AirwayConfig& w = s.airways[i];
      std::seed_seq seq{s.seed, i};
      std::mt19937_64 rng(seq);
      const PoissonProcess p = arrivalProcess(w);
      EXPECT_EQ(p.count, count_mode ? 7 : 0);
      EXPECT_DOUBLE_EQ(p.rate_per_hour, count_mode ? 0.0 : 30.0);
      EXPECT_DOUBLE_EQ(p.start_s, 100.0);
      EXPECT_DOUBLE_EQ(p.end_s, 3700.0);
      const std::vector<double> expected = poissonArrivalTimes(p, rng);
      std::vector<double> got;
      for (const Arrival& a : t)
        if (a.vehicle_class == w.vehicle_class) got.push_back(a.entry_time_s);
      EXPECT_EQ(got, expected) << w.name << (count_mode ? " count" : " rate");
      EXPECT_GT(got.size(), 0u);
    }
  }
}

TEST(Traffic, CsvRoundTrip) {
  const ScenarioConfig s = twoAirways(4, true);
  const auto t = generateTraffic(s);
  const std::string path = ::testing::TempDir() + "/traffic.csv";
  writeTrafficCsv(path, t);
  const auto r = readTrafficCsv(path, s);
  ASSERT_EQ(r.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(r[i].id, t[i].id);
    EXPECT_EQ(r[i].vehicle_type, t[i].vehicle_type);
    EXPECT_EQ(r[i].vehicle_class, t[i].vehicle_class);
    EXPECT_DOUBLE_EQ(r[i].entry_time_s, t[i].entry_time_s);
    EXPECT_NEAR(r[i].bearing_rad, t[i].bearing_rad, 1e-14);
    EXPECT_DOUBLE_EQ(r[i].initial_soc, t[i].initial_soc);
  }
}

TEST(Traffic, CsvMinimalColumnsAndErrors) {
  const ScenarioConfig s = twoAirways(1, true);
  const std::string path = ::testing::TempDir() + "/min.csv";
  std::ofstream(path) << "id,class,entry_time_s,distance_m,bearing_deg,altitude_m\n"
                      << "x2,winged,50,20000,90,500\nx1,wingless,10,15000,180,400\n";
  const auto r = readTrafficCsv(path, s);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, "x1");  // sorted by entry time
  EXPECT_EQ(r[0].vehicle_type, "ehang184");
  EXPECT_EQ(r[1].vehicle_type, "vahana");
  EXPECT_NEAR(r[0].bearing_rad, M_PI, 1e-12);
  EXPECT_TRUE(std::isnan(r[0].initial_soc));

  auto expectError = [&](const std::string& body, const std::string& needle) {
    std::ofstream(path) << "id,class,entry_time_s,distance_m,bearing_deg,altitude_m\n" << body;
    try {
      readTrafficCsv(path, s);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError("a,winged,1,20000,0,500\na,winged,2,20000,0,500\n", "row 3: duplicate id 'a'");
  expectError("a,winged,x,20000,0,500\n", "row 2: field 'entry_time_s'");
  expectError("a,boat,1,20000,0,500\n", "unknown vehicle class 'boat'");
  expectError("a,winged,1,20000,0\n", "missing field 'altitude_m'");
  expectError("a,winged,1,-5,0,500\n", "'distance_m'");
  std::ofstream(path) << "id,class,entry_time_s\n";
  EXPECT_THROW(readTrafficCsv(path, s), ScenarioError);
}

TEST(Traffic, CsvWithByteOrderMarkAndCrlfIsRead) {
  const ScenarioConfig s = twoAirways(1, true);
  const std::string path = ::testing::TempDir() + "/bom.csv";
  std::ofstream(path) << "\xEF\xBB\xBFid,class,entry_time_s,distance_m,bearing_deg,altitude_m\r\n"
                      << "x1,wingless,10,15000,180,400\r\n";
  const auto r = readTrafficCsv(path, s);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].id, "x1");
  EXPECT_DOUBLE_EQ(r[0].altitude_m, 400.0);
}

TEST(Traffic, CsvNumbersAreStrictAndErrorsNameTheColumn) {
  const ScenarioConfig s = twoAirways(1, true);
  const std::string path = ::testing::TempDir() + "/strict.csv";
  auto errorOf = [&](const std::string& row) -> std::string {
    std::ofstream(path) << "id,class,entry_time_s,distance_m,bearing_deg,altitude_m\n" << row;
    try {
      readTrafficCsv(path, s);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(errorOf("a,winged,1,20000,0,500m\n"),
            path + " row 2: field 'altitude_m' is not a number ('500m', field 6)");
  EXPECT_EQ(errorOf("a,winged,inf,20000,0,500\n"),
            path + " row 2: field 'entry_time_s' is not a finite number ('inf', field 3)");
  EXPECT_EQ(errorOf("a,winged,1,20000,,500\n"), path + " row 2: missing field 'bearing_deg'");
  EXPECT_NE(errorOf("a,winged,2e6,20000,0,500\n").find("row 2: field 'entry_time_s' must be <= "), std::string::npos);
}

namespace {
PoissonProcess window(double start_s, double end_s, int count, double rate_per_hour) {
  PoissonProcess p;
  p.start_s = start_s;
  p.end_s = end_s;
  p.count = count;
  p.rate_per_hour = rate_per_hour;
  return p;
}
}  // namespace

// Count mode: exactly `count` times, sorted, inside [start, end); same generator state, same times.
TEST(PoissonProcess, CountModeGivesExactCountSortedInWindow) {
  std::mt19937_64 rng(5), again(5);
  const std::vector<double> t = poissonArrivalTimes(window(100.0, 3700.0, 7, 0.0), rng);
  ASSERT_EQ(t.size(), 7u);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_GE(t[i], 100.0);
    EXPECT_LT(t[i], 3700.0);
    if (i) EXPECT_LE(t[i - 1], t[i]);
  }
  EXPECT_EQ(poissonArrivalTimes(window(100.0, 3700.0, 7, 0.0), again), t);
}

// Rate mode over 200 seeds x 2 airways x 1 h at 30/h (the generators generateTraffic() seeds per airway:
// std::mt19937_64 with {seed, airway index}): mean count per airway-hour 30, standard error of the
// mean sqrt(30/400) = 0.27, tolerance 1.0 (about 3.7 standard errors); exponential gaps on the second
// airway: coefficient of variation 1 (tolerance 0.1), mean 3600/30 s, slightly below as the window
// truncates the gaps (tolerance 8 s).
TEST(PoissonProcess, RateModeMatchesOnAverageWithExponentialGaps) {
  double total = 0.0, gap_sum = 0.0, gap_sq = 0.0;
  int gaps = 0;
  for (std::uint32_t seed = 1; seed <= 200; ++seed)
    for (std::uint32_t airway = 0; airway < 2; ++airway) {
      std::seed_seq seq{seed, airway};
      std::mt19937_64 rng(seq);
      const std::vector<double> t = poissonArrivalTimes(window(100.0, 3700.0, 0, 30.0), rng);
      total += t.size();
      for (std::size_t i = 1; airway == 1 && i < t.size(); ++i) {
        gap_sum += t[i] - t[i - 1];
        gap_sq += std::pow(t[i] - t[i - 1], 2);
        ++gaps;
      }
      for (double x : t) {
        EXPECT_GE(x, 100.0);
        EXPECT_LT(x, 3700.0);
      }
    }
  EXPECT_NEAR(total / 400.0, 30.0, 1.0);
  const double mean = gap_sum / gaps, var = gap_sq / gaps - mean * mean;
  EXPECT_NEAR(std::sqrt(var) / mean, 1.0, 0.1);
  EXPECT_NEAR(mean, 120.0, 8.0);
}

// Bad processes are errors, not empty traffic; neither count nor rate gives no arrivals.
TEST(PoissonProcess, BadInputIsAnError) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(poissonArrivalTimes(window(0.0, 100.0, -1, 0.0), rng), ScenarioError);
  EXPECT_THROW(poissonArrivalTimes(window(0.0, 100.0, 0, -3.0), rng), ScenarioError);
  EXPECT_THROW(poissonArrivalTimes(window(50.0, 50.0, 3, 0.0), rng), ScenarioError);
  EXPECT_TRUE(poissonArrivalTimes(window(0.0, 100.0, 0, 0.0), rng).empty());
}
