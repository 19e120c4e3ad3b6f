// Wind fields (docs/wind.md): conventions, power-law shear, gridded trilinear, snapshots, turbulence, YAML files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <uam_vehicle_models/wind.h>
#include <uam_vehicle_models/wind_config.h>
#include <uam_vehicle_models/wind_turbulence.h>

#include "test_helpers.h"

namespace uvm = uam_vehicle_models;

namespace {

constexpr double kExact = 1e-12;  // round-off of a few floating-point operations on values of order 10

/// Runs @p action, expects an exception of type E whose message contains every one of @p parts.
template <class E>
void expectThrowNaming(const std::function<void()>& action, const std::vector<std::string>& parts) {
  try {
    action();
    ADD_FAILURE() << "no exception; expected one naming " << parts.front();
  } catch (const E& e) {
    for (const std::string& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

void expectVectorNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance,
                      const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], tolerance) << what << " component " << c;
}

uvm::WindFieldPtr uniformWind(double speed_mps, double from_deg) {
  uvm::PowerLawWindParams p;
  p.speed_mps = speed_mps;
  p.from_deg = from_deg;
  return std::make_shared<uvm::PowerLawWind>(p);
}

// ---- meteorological convention and track components ----

TEST(WindConvention, MeteorologicalFromDirection) {
  expectVectorNear(uvm::windFromMeteorological(10.0, 270.0), {10.0, 0.0, 0.0}, kExact, "10 m/s from 270");
  expectVectorNear(uvm::windFromMeteorological(10.0, 0.0), {0.0, -10.0, 0.0}, kExact, "10 m/s from 0");
  expectVectorNear(uvm::windFromMeteorological(10.0, 90.0), {-10.0, 0.0, 0.0}, kExact, "10 m/s from 90");
  const double s = 10.0 / std::sqrt(2.0);
  expectVectorNear(uvm::windFromMeteorological(10.0, 225.0), {s, s, 0.0}, kExact, "10 m/s from 225");
  for (double from_deg : {0.0, 45.0, 90.0, 180.0, 225.0, 270.0, 359.0})
    EXPECT_NEAR(uvm::windFromDeg(uvm::windFromMeteorological(7.0, from_deg)), from_deg, 1e-9) << from_deg;
  EXPECT_EQ(uvm::windFromDeg(Eigen::Vector3d::Zero()), 0.0);
}

TEST(WindConvention, AlongAndCrossTrackForKnownBearings) {
  const auto westerly = uniformWind(10.0, 270.0);  // air moving east at 10 m/s
  // Bearing is ENU, counter-clockwise from east; cross-track is positive to the left of the track.
  EXPECT_NEAR(uvm::alongTrack_mps(*westerly, 0, 0, 300, 0, 0.0), 10.0, kExact);  // eastbound: tailwind
  EXPECT_NEAR(uvm::crossTrack_mps(*westerly, 0, 0, 300, 0, 0.0), 0.0, kExact);
  EXPECT_NEAR(uvm::alongTrack_mps(*westerly, 0, 0, 300, 0, M_PI), -10.0, kExact);  // westbound: headwind
  EXPECT_NEAR(uvm::alongTrack_mps(*westerly, 0, 0, 300, 0, 0.5 * M_PI), 0.0, kExact);
  EXPECT_NEAR(uvm::crossTrack_mps(*westerly, 0, 0, 300, 0, 0.5 * M_PI), -10.0, kExact);  // northbound: pushed right
  EXPECT_NEAR(uvm::crossTrack_mps(*westerly, 0, 0, 300, 0, -0.5 * M_PI), 10.0, kExact);  // southbound: pushed left
  const double b = M_PI / 3.0;
  EXPECT_NEAR(uvm::alongTrack_mps(*westerly, 0, 0, 300, 0, b), 5.0, kExact);
  EXPECT_NEAR(uvm::crossTrack_mps(*westerly, 0, 0, 300, 0, b), -10.0 * std::sin(b), kExact);
}

// ---- power-law shear ----

TEST(WindShear, RatioOfTwoHeightsIsPowerOfTheirRatio) {
  uvm::PowerLawWindParams p;
  p.speed_mps = 8.0;
  p.from_deg = 225.0;
  p.reference_height_m = 100.0;
  p.shear_exponent = 1.0 / 7.0;
  const uvm::PowerLawWind wind(p);
  EXPECT_NEAR(wind.windAt(0, 0, 100.0, 0).norm(), 8.0, kExact);
  for (const auto& heights : std::vector<std::pair<double, double>>{{50, 100}, {300, 20}, {1000, 7.5}, {0.5, 800}}) {
    const double ratio = wind.windAt(0, 0, heights.first, 0).norm() / wind.windAt(0, 0, heights.second, 0).norm();
    EXPECT_NEAR(ratio, std::pow(heights.first / heights.second, p.shear_exponent), kExact)
        << heights.first << " m / " << heights.second << " m";
  }
  const Eigen::Vector3d direction = wind.windAt(0, 0, 400.0, 0).normalized();
  expectVectorNear(direction, {std::sqrt(0.5), std::sqrt(0.5), 0.0}, kExact, "direction constant with height");
  expectVectorNear(wind.windAt(0, 0, 0.0, 0), Eigen::Vector3d::Zero(), 0.0, "zero at the ground");
  expectVectorNear(wind.windAt(0, 0, -20.0, 0), Eigen::Vector3d::Zero(), 0.0, "zero below the ground");
}

TEST(WindShear, FloorHeightHoldsTheValueBelowIt) {
  uvm::PowerLawWindParams p;
  p.speed_mps = 8.0;
  p.reference_height_m = 100.0;
  p.shear_exponent = 0.14;
  p.floor_height_m = 10.0;
  const uvm::PowerLawWind wind(p);
  const double at_floor = 8.0 * std::pow(0.1, 0.14);
  EXPECT_NEAR(wind.windAt(0, 0, 10.0, 0).norm(), at_floor, kExact);
  EXPECT_NEAR(wind.windAt(0, 0, 3.0, 0).norm(), at_floor, kExact);
  EXPECT_NEAR(wind.windAt(0, 0, -5.0, 0).norm(), at_floor, kExact);
}

TEST(WindShear, ZeroExponentIsUniformAtEveryHeight) {
  const auto wind = uniformWind(10.0, 270.0);
  for (double h : {-50.0, 0.0, 1.0, 250.0, 3000.0})
    expectVectorNear(wind->windAt(1e4, -3e3, h, 42.0), {10.0, 0.0, 0.0}, kExact, "h = " + std::to_string(h));
}

TEST(WindShear, RejectsOutOfRangeParameters) {
  const auto expectRejected = [](const std::function<void(uvm::PowerLawWindParams&)>& spoil, const std::string& field) {
    uvm::PowerLawWindParams p;
    spoil(p);
    expectThrowNaming<std::invalid_argument>([&] { uvm::PowerLawWind wind(p); }, {field});
  };
  expectRejected([](auto& p) { p.speed_mps = -1.0; }, "speed_mps");
  expectRejected([](auto& p) { p.from_deg = NAN; }, "from_deg");
  expectRejected([](auto& p) { p.reference_height_m = 0.0; }, "reference_height_m");
  expectRejected([](auto& p) { p.shear_exponent = -0.1; }, "shear_exponent");
  expectRejected([](auto& p) { p.floor_height_m = INFINITY; }, "floor_height_m");
}

// ---- gridded ----

using FieldFunction = std::function<Eigen::Vector3d(double, double, double)>;

/// CSV of @p f on the grid x0 + i dx (nx nodes) etc., rows shuffled with a fixed seed; @p skip_row drops one.
std::string gridCsv(const FieldFunction& f, std::vector<double> xs, std::vector<double> ys, std::vector<double> hs,
                    int skip_row = -1) {
  std::vector<std::string> rows;
  for (double h : hs)
    for (double y : ys)
      for (double x : xs) {
        const Eigen::Vector3d w = f(x, y, h);
        std::ostringstream row;
        row.precision(17);
        row << x << "," << y << "," << h << "," << w[0] << "," << w[1] << "," << w[2];
        rows.push_back(row.str());
      }
  std::mt19937 rng(11);
  std::shuffle(rows.begin(), rows.end(), rng);
  std::string text = "x_m,y_m,h_m,w_east_mps,w_north_mps,w_up_mps\n";
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (static_cast<int>(r) != skip_row) text += rows[r] + "\n";
  return text;
}

uvm::WindGrid parseGrid(const std::string& text) {
  std::istringstream in(text);
  return uvm::parseWindGridCsv(in, "test.csv");
}

const std::vector<double> kXs = {-4000, -2000, 0, 2000, 4000, 6000};
const std::vector<double> kYs = {-1000, 500, 2000, 3500};
const std::vector<double> kHs = {0, 250, 500};

Eigen::Vector3d affineField(double x, double y, double h) {
  return {3.0 + 1e-3 * x - 2e-4 * y + 4e-3 * h, -1.5 + 5e-4 * x + 1e-3 * y - 2e-3 * h, 0.2 - 1e-5 * x + 3e-4 * h};
}

Eigen::Vector3d curvedField(double x, double y, double h) {
  return {5.0 * std::sin(x / 3000.0) + 1e-6 * y * h, std::cos(y / 1500.0) * h / 100.0, 0.01 * std::sqrt(h + 1.0)};
}

TEST(WindGrid, ExactAtEveryNode) {
  const uvm::GriddedWind wind(parseGrid(gridCsv(curvedField, kXs, kYs, kHs)));
  ASSERT_EQ(wind.grid().x_m, kXs);
  ASSERT_EQ(wind.grid().y_m, kYs);
  ASSERT_EQ(wind.grid().h_m, kHs);
  for (double h : kHs)
    for (double y : kYs)
      for (double x : kXs) expectVectorNear(wind.windAt(x, y, h, 0), curvedField(x, y, h), kExact, "node");
}

TEST(WindGrid, TrilinearReproducesAnAffineFieldAtRandomPoints) {
  const uvm::GriddedWind wind(parseGrid(gridCsv(affineField, kXs, kYs, kHs)));
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> ux(kXs.front(), kXs.back()), uy(kYs.front(), kYs.back()),
      uh(kHs.front(), kHs.back());
  for (int n = 0; n < 1000; ++n) {
    const double x = ux(rng), y = uy(rng), h = uh(rng);
    expectVectorNear(wind.windAt(x, y, h, 0), affineField(x, y, h), 1e-11, "random point");
  }
}

TEST(WindGrid, TrilinearWeightsAtACellCentre) {
  // A field that is not affine: the cell centre is the mean of the cell's eight corners.
  const uvm::GriddedWind wind(parseGrid(gridCsv(curvedField, kXs, kYs, kHs)));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (double x : {0.0, 2000.0})
    for (double y : {500.0, 2000.0})
      for (double h : {250.0, 500.0}) mean += curvedField(x, y, h) / 8.0;
  expectVectorNear(wind.windAt(1000.0, 1250.0, 375.0, 0), mean, kExact, "cell centre");
}

TEST(WindGrid, ClampPolicyUsesTheNearestBoundaryValue) {
  const uvm::GriddedWind wind(parseGrid(gridCsv(curvedField, kXs, kYs, kHs)), uvm::OutsideGrid::Clamp);
  expectVectorNear(wind.windAt(9000.0, 2000.0, 250.0, 0), curvedField(6000.0, 2000.0, 250.0), kExact, "beyond x max");
  expectVectorNear(wind.windAt(-1e6, -1e6, 5000.0, 0), curvedField(-4000.0, -1000.0, 500.0), kExact, "beyond a corner");
  expectVectorNear(wind.windAt(1000.0, 1250.0, -30.0, 0), wind.windAt(1000.0, 1250.0, 0.0, 0), kExact, "below h min");
}

TEST(WindGrid, ErrorPolicyThrowsOutOfRangeNamingThePoint) {
  const uvm::GriddedWind wind(parseGrid(gridCsv(curvedField, kXs, kYs, kHs)), uvm::OutsideGrid::Error);
  EXPECT_NO_THROW(wind.windAt(6000.0, 3500.0, 500.0, 0));  // the box is closed
  expectThrowNaming<std::out_of_range>([&] { wind.windAt(6500.0, 0.0, 100.0, 0); }, {"(6500, 0, 100) m", "outside"});
  expectThrowNaming<std::out_of_range>([&] { wind.windAt(0.0, 0.0, 501.0, 0); }, {"(0, 0, 501) m"});
  expectThrowNaming<std::invalid_argument>([&] { wind.windAt(NAN, 0.0, 100.0, 0); }, {"not finite"});
}

TEST(WindGrid, OneHeightLevelIsConstantInHeightAndUpDefaultsToZero) {
  const std::string text =
      "# comment lines and any column order are accepted\n"
      "w_north_mps,x_m,y_m,h_m,w_east_mps\n"
      "1,0,0,100,2\n2,1000,0,100,4\n3,0,1000,100,6\n4,1000,1000,100,8\n";
  const uvm::GriddedWind wind(parseGrid(text));
  expectVectorNear(wind.windAt(500.0, 500.0, 700.0, 0), {5.0, 2.5, 0.0}, kExact, "centre, any height");
  expectVectorNear(wind.windAt(250.0, 0.0, 0.0, 0), {2.5, 1.25, 0.0}, kExact, "edge");
}

TEST(WindGrid, MalformedCsvRejectedNamingTheProblem) {
  const auto expectRejected = [](const std::string& text, const std::vector<std::string>& parts) {
    expectThrowNaming<uvm::WindConfigError>([&] { parseGrid(text); }, parts);
  };
  const std::string good = gridCsv(affineField, kXs, kYs, kHs);
  expectRejected(gridCsv(affineField, kXs, kYs, kHs, 17), {"test.csv", "missing node"});
  expectRejected(gridCsv(affineField, {0, 1000, 2500, 3500}, kYs, kHs), {"test.csv", "irregular spacing of x_m"});
  expectRejected(gridCsv(affineField, kXs, kYs, {0, 100, 300}), {"test.csv", "irregular spacing of h_m"});
  std::string with_nan = good;
  with_nan.replace(with_nan.find('\n', with_nan.find('\n') + 1) + 1, 0, "0,0,0,nan,1,0\n");  // third line
  expectRejected(with_nan, {"test.csv line 3", "w_east_mps", "not a finite number"});
  expectRejected("x,y,h,u,v\n0,0,0,1,1\n", {"test.csv", "header lacks the column 'x_m'"});
  expectRejected("0,0,0,1,1\n1000,0,0,1,1\n", {"test.csv", "the header line must be x_m,y_m,h_m"});
  expectRejected("0,1000,250,1,2\n", {"test.csv", "header lacks the column 'x_m'"});
  expectRejected("x_m,y_m,h_m,w_east_mps,w_north_mps,speed\n0,0,0,1,1,1\n", {"test.csv", "unknown column 'speed'"});
  expectRejected(good + "0,500,250,1,1,0\n", {"test.csv line", "duplicate node (0, 500, 250) m"});
  expectRejected("x_m,y_m,h_m,w_east_mps,w_north_mps\n", {"test.csv", "no grid nodes"});
  expectRejected("x_m,y_m,h_m,w_east_mps,w_north_mps\n0,0,abc,1,1\n", {"test.csv line 2", "h_m", "not a number"});
  expectThrowNaming<uvm::WindConfigError>([] { uvm::loadWindGridCsv("/nonexistent/wind.csv"); },
                                          {"/nonexistent/wind.csv", "cannot read"});
}

// ---- snapshots ----

TEST(WindSnapshots, LinearInTimeAndHeldOutside) {
  const auto a = uniformWind(5.0, 270.0);   // (5, 0, 0)
  const auto b = uniformWind(10.0, 0.0);    // (0, -10, 0)
  const auto c = uniformWind(4.0, 90.0);    // (-4, 0, 0)
  const uvm::SnapshotWind wind({{0.0, a}, {100.0, b}, {300.0, c}});
  expectVectorNear(wind.windAt(0, 0, 100, -50.0), {5.0, 0.0, 0.0}, kExact, "held before the first");
  expectVectorNear(wind.windAt(0, 0, 100, 0.0), {5.0, 0.0, 0.0}, kExact, "at the first");
  expectVectorNear(wind.windAt(0, 0, 100, 25.0), {3.75, -2.5, 0.0}, kExact, "a quarter of the way to the second");
  expectVectorNear(wind.windAt(0, 0, 100, 100.0), {0.0, -10.0, 0.0}, kExact, "at the second");
  expectVectorNear(wind.windAt(0, 0, 100, 250.0), {-3.0, -2.5, 0.0}, kExact, "three quarters to the third");
  expectVectorNear(wind.windAt(0, 0, 100, 1e6), {-4.0, 0.0, 0.0}, kExact, "held after the last");
}

TEST(WindSnapshots, RejectsBadLists) {
  const auto a = uniformWind(5.0, 270.0);
  expectThrowNaming<std::invalid_argument>([] { uvm::SnapshotWind w({}); }, {"empty"});
  expectThrowNaming<std::invalid_argument>([&] { uvm::SnapshotWind w({{0.0, a}, {0.0, a}}); },
                                          {"snapshot 1 time_s", "previous"});
  expectThrowNaming<std::invalid_argument>([&] { uvm::SnapshotWind w({{0.0, a}, {10.0, nullptr}}); },
                                          {"snapshot 1", "no field"});
}

// ---- turbulence ----

uvm::TurbulenceParams testTurbulence(std::uint64_t seed) {
  uvm::TurbulenceParams p;
  p.seed = seed;
  p.bias_mps = {0.5, -0.3, 0.1};
  p.sigma_mps = {1.5, 1.0, 0.5};
  p.tau_s = {20.0, 10.0, 5.0};
  return p;
}

std::vector<Eigen::Vector3d> gustSeries(uvm::TurbulentWind& wind, int samples, double dt_s) {
  std::vector<Eigen::Vector3d> series;
  series.reserve(samples);
  for (int n = 0; n < samples; ++n) series.push_back(wind.advance(n * dt_s));
  return series;
}

TEST(WindTurbulence, SameSeedSameSeriesDifferentSeedsOrStreamsDiffer) {
  const auto calm = std::make_shared<uvm::CalmWind>();
  uvm::TurbulentWind a(calm, testTurbulence(7)), b(calm, testTurbulence(7)), c(calm, testTurbulence(8)),
      d(calm, testTurbulence(7), 1);
  const auto sa = gustSeries(a, 500, 0.5), sb = gustSeries(b, 500, 0.5), sc = gustSeries(c, 500, 0.5),
             sd = gustSeries(d, 500, 0.5);
  int differ_seed = 0, differ_stream = 0;
  for (int n = 0; n < 500; ++n) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(sa[n][k], sb[n][k]) << "sample " << n;
    differ_seed += sa[n] != sc[n];
    differ_stream += sa[n] != sd[n];
  }
  EXPECT_EQ(differ_seed, 500);
  EXPECT_EQ(differ_stream, 500);
}

TEST(WindTurbulence, SampleIsBasePlusBiasPlusGust) {
  uvm::TurbulentWind wind(uniformWind(10.0, 270.0), testTurbulence(3));
  for (double t : {0.0, 1.0, 1.0, 2.5, 60.0}) {
    const Eigen::Vector3d w = wind.sample(100.0, 200.0, 300.0, t);
    expectVectorNear(w, Eigen::Vector3d(10.0, 0.0, 0.0) + testTurbulence(3).bias_mps + wind.gust(), kExact,
                     "t = " + std::to_string(t));
    EXPECT_EQ(wind.time(), t);
  }
  const Eigen::Vector3d held = wind.gust();
  wind.advance(60.0);  // dt = 0 keeps the state
  for (int k = 0; k < 3; ++k) EXPECT_EQ(wind.gust()[k], held[k]);
  expectThrowNaming<std::invalid_argument>([&] { wind.advance(59.0); }, {"59", "earlier", "60"});
  expectThrowNaming<std::invalid_argument>([&] { wind.advance(NAN); }, {"not finite"});
}

TEST(WindTurbulence, GustNotAdvancedWhenTheBaseFieldThrows) {
  uvm::WindGrid grid;
  grid.x_m = {0.0, 1000.0};
  grid.y_m = {0.0};
  grid.h_m = {0.0};
  grid.wind_mps = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)};
  uvm::TurbulentWind wind(std::make_shared<uvm::GriddedWind>(grid, uvm::OutsideGrid::Error), testTurbulence(5));
  wind.sample(500.0, 0.0, 0.0, 1.0);
  EXPECT_THROW(wind.sample(5000.0, 0.0, 0.0, 2.0), std::out_of_range);
  EXPECT_EQ(wind.time(), 1.0);
}

// Long-series statistics of the exact discretization (N = 200000 samples, phi = exp(-dt/tau) <= 0.952): the
// effective number of independent samples N (1 - phi) / (1 + phi) is >= 5000, so the standard error of the
// sample std is <= 1 % of sigma, that of the lag-1 autocorrelation about sqrt((1 - phi^2) / N) <= 0.001 and
// that of the mean <= 0.015 sigma; the tolerances 5 %, 0.01 and 0.1 sigma are five or more standard errors.
void expectGaussMarkovStatistics(double dt_s) {
  const uvm::TurbulenceParams p = testTurbulence(12345);
  uvm::TurbulentWind wind(std::make_shared<uvm::CalmWind>(), p);
  constexpr int kSamples = 200000;
  const auto series = gustSeries(wind, kSamples, dt_s);
  for (int k = 0; k < 3; ++k) {
    double mean = 0.0;
    for (const auto& g : series) mean += g[k] / kSamples;
    double variance = 0.0, lag1 = 0.0;
    for (int n = 0; n < kSamples; ++n) {
      variance += (series[n][k] - mean) * (series[n][k] - mean) / kSamples;
      if (n > 0) lag1 += (series[n][k] - mean) * (series[n - 1][k] - mean) / (kSamples - 1);
    }
    const double phi = std::exp(-dt_s / p.tau_s[k]);
    EXPECT_NEAR(std::sqrt(variance), p.sigma_mps[k], 0.05 * p.sigma_mps[k]) << "component " << k << ", dt " << dt_s;
    EXPECT_NEAR(lag1 / variance, phi, 0.01) << "component " << k << ", dt " << dt_s;
    EXPECT_NEAR(mean, 0.0, 0.1 * p.sigma_mps[k]) << "component " << k << ", dt " << dt_s;
  }
}

TEST(WindTurbulence, SampleStdAndLag1AutocorrelationMatchSigmaAndExpMinusDtOverTau) {
  expectGaussMarkovStatistics(1.0);
  expectGaussMarkovStatistics(3.0);
}

TEST(WindTurbulence, RejectsOutOfRangeParameters) {
  const auto calm = std::make_shared<uvm::CalmWind>();
  uvm::TurbulenceParams p = testTurbulence(1);
  p.sigma_mps[1] = -0.1;
  expectThrowNaming<std::invalid_argument>([&] { uvm::TurbulentWind w(calm, p); }, {"sigma_mps (north)", ">= 0"});
  p = testTurbulence(1);
  p.tau_s[2] = 0.0;
  expectThrowNaming<std::invalid_argument>([&] { uvm::TurbulentWind w(calm, p); }, {"tau_s (up)", "> 0"});
  p = testTurbulence(1);
  p.bias_mps[0] = NAN;
  expectThrowNaming<std::invalid_argument>([&] { uvm::TurbulentWind w(calm, p); }, {"bias_mps (east)", "finite"});
  expectThrowNaming<std::invalid_argument>([&] { uvm::TurbulentWind w(nullptr, testTurbulence(1)); }, {"no base"});
}

// ---- YAML files ----

std::string windConfigDir() { return uvm_test::configDir() + "/wind"; }

/// A scratch directory for YAML / CSV files of one test.
class WindYaml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("uvm_wind_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  /// Loads YAML @p text from a file and expects a WindConfigError naming the file and every part.
  void expectRejected(const std::string& text, const std::vector<std::string>& parts) const {
    const std::string path = write("bad.yaml", text);
    std::vector<std::string> all = parts;
    all.push_back(path);
    expectThrowNaming<uvm::WindConfigError>([&] { uvm::loadWindField(path); }, all);
  }
  std::filesystem::path dir_;
};

TEST(WindExamples, EveryExampleLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(windConfigDir())) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(uvm::loadWindField(entry.path().string())) << entry.path();
    ++loaded;
  }
  EXPECT_GE(loaded, 5);
}

TEST(WindExamples, ExamplesGiveTheirStatedWinds) {
  const auto calm = uvm::loadWindField(windConfigDir() + "/calm.yaml");
  expectVectorNear(calm.field->windAt(1e4, 2e3, 300, 0), Eigen::Vector3d::Zero(), 0.0, "calm");
  EXPECT_FALSE(calm.turbulence);

  const auto west = uvm::loadWindField(windConfigDir() + "/uniform_west_10.yaml");
  expectVectorNear(west.field->windAt(-2e4, 5e3, 800, 100), {10.0, 0.0, 0.0}, kExact, "uniform west 10");

  const auto sheared = uvm::loadWindField(windConfigDir() + "/sheared.yaml");
  const double s = 8.0 / std::sqrt(2.0);
  expectVectorNear(sheared.field->windAt(0, 0, 100, 0), {s, s, 0.0}, 1e-9, "sheared at 100 m");
  EXPECT_NEAR(sheared.field->windAt(0, 0, 400, 0).norm(), 8.0 * std::pow(4.0, 1.0 / 7.0), 1e-9);

  const auto urban = uvm::loadWindField(windConfigDir() + "/urban_grid.yaml");
  const auto grid = uvm::loadWindGridCsv(windConfigDir() + "/urban_grid.csv");
  EXPECT_EQ(grid.x_m.front(), -26000.0);
  EXPECT_EQ(grid.x_m.back(), 26000.0);
  EXPECT_EQ(grid.x_m.size(), 27u);
  EXPECT_EQ(grid.h_m.back(), 1000.0);
  double strongest = 0.0, weakest = 1e9;
  for (std::size_t n = 0; n < grid.wind_mps.size(); ++n) {
    strongest = std::max(strongest, grid.wind_mps[n].norm());
    weakest = std::min(weakest, grid.wind_mps[n].norm());
  }
  EXPECT_GE(strongest, 12.0);  // the channel
  EXPECT_LE(strongest, 15.0);
  EXPECT_GE(weakest, 3.9);  // the background westerly, 4 m/s at the ground
  expectVectorNear(urban.field->windAt(grid.x_m[3], grid.y_m[20], grid.h_m[2], 0), grid.value(3, 20, 2), kExact,
                   "urban grid node");
  // make_urban_grid.py, values written to 1e-4 m/s: the channel axis 20 deg north of east through (0, -4 km) at
  // 14 m/s below 500 m; far from it the background westerly, 6 m/s at 1000 m.
  const double band_rad = 20.0 * M_PI / 180.0;
  expectVectorNear(urban.field->windAt(0.0, -4000.0, 250.0, 0), {14.0 * std::cos(band_rad), 14.0 * std::sin(band_rad), 0.0},
                   1e-4, "channel axis");
  expectVectorNear(urban.field->windAt(0.0, 20000.0, 1000.0, 0), {6.0, 0.0, 0.0}, 1e-4, "background aloft");

  const auto turbulent = uvm::loadWindField(windConfigDir() + "/turbulent_urban.yaml");
  ASSERT_TRUE(turbulent.turbulence);
  EXPECT_EQ(turbulent.turbulence->seed, 7u);
  expectVectorNear(turbulent.turbulence->sigma_mps, {1.5, 1.5, 0.8}, 0.0, "sigma");
  expectVectorNear(turbulent.turbulence->tau_s, {10.0, 10.0, 10.0}, 0.0, "tau");
  expectVectorNear(turbulent.field->windAt(1234.0, -5678.0, 321.0, 0), urban.field->windAt(1234.0, -5678.0, 321.0, 0),
                   0.0, "same grid");
}

TEST_F(WindYaml, RelativeCsvResolvesAgainstTheYamlDirectoryAndErrorPolicyApplies) {
  std::filesystem::create_directories(dir_ / "grids");
  write("grids/g.csv", "x_m,y_m,h_m,w_east_mps,w_north_mps\n0,0,0,1,0\n100,0,0,3,0\n");
  const std::string path = write("g.yaml", "type: gridded\nfile: grids/g.csv\noutside: error\n");
  const auto model = uvm::loadWindField(path);
  expectVectorNear(model.field->windAt(25.0, 0.0, 0.0, 0), {1.5, 0.0, 0.0}, kExact, "interpolated");
  EXPECT_THROW(model.field->windAt(101.0, 0.0, 0.0, 0), std::out_of_range);
  const auto clamped = uvm::loadWindField(write("c.yaml", "type: gridded\nfile: grids/g.csv\n"));
  expectVectorNear(clamped.field->windAt(101.0, 0.0, 0.0, 0), {3.0, 0.0, 0.0}, kExact, "clamp is the default");
}

TEST_F(WindYaml, SnapshotsAndTurbulenceFromYaml) {
  write("g.csv", "x_m,y_m,h_m,w_east_mps,w_north_mps,w_up_mps\n0,0,0,2,0,0\n0,0,100,2,0,1\n");
  const std::string path = write("s.yaml",
                                 "type: snapshots\n"
                                 "snapshots:\n"
                                 "  - {time_s: 0, field: {type: uniform, speed_mps: 10, from_deg: 0}}\n"
                                 "  - {time_s: 600, field: {type: gridded, file: g.csv}}\n"
                                 "  - {time_s: 1200, field: {type: calm}}\n"
                                 "turbulence: {seed: 3, sigma_mps: 0.5, tau_s: [10, 10, 4]}\n");
  const auto model = uvm::loadWindField(path);
  expectVectorNear(model.field->windAt(0, 0, 100, 300), {1.0, -5.0, 0.5}, kExact, "half way from the first");
  expectVectorNear(model.field->windAt(0, 0, 100, 900), {1.0, 0.0, 0.5}, kExact, "half way to calm");
  ASSERT_TRUE(model.turbulence);
  expectVectorNear(model.turbulence->sigma_mps, {0.5, 0.5, 0.5}, 0.0, "a scalar sigma applies to every component");
  expectVectorNear(model.turbulence->bias_mps, Eigen::Vector3d::Zero(), 0.0, "bias defaults to zero");
  EXPECT_EQ(model.turbulence->tau_s[2], 4.0);
}

TEST_F(WindYaml, BadFilesRejectedNamingTheKeyAndTheFile) {
  expectRejected("type: uniform\nspeed_mps: 5\nfrom_deg: 270\nspeed_mp: 6\n", {"key 'speed_mp'", "unknown"});
  expectRejected("type: calm\nturbulence: {seed: 1, sigma_mps: 1, tau_s: 5, sigma: 2}\n",
                 {"key 'turbulence.sigma'", "unknown"});
  expectRejected("type: snapshots\nsnapshots:\n  - {time_s: 0, field: {type: calm, wind: 3}}\n",
                 {"key 'snapshots[0].field.wind'", "unknown"});
  expectRejected("type: snapshots\nsnapshots:\n  - {time_s: 0, field: {type: calm}, when: 3}\n",
                 {"key 'snapshots[0].when'", "unknown"});
  expectRejected("type: uniform\nspeed_mps: .nan\nfrom_deg: 270\n", {"key 'speed_mps'", "finite"});
  expectRejected("type: uniform\nspeed_mps: nan\nfrom_deg: 270\n", {"key 'speed_mps'", "finite"});
  expectRejected("type: uniform\nspeed_mps: fast\nfrom_deg: 270\n", {"key 'speed_mps'", "must be a number"});
  expectRejected("type: uniform\nspeed_mps: -2\nfrom_deg: 270\n", {"speed_mps", ">= 0"});
  expectRejected("type: uniform\nspeed_mps: 5\n", {"key 'from_deg'", "missing"});
  expectRejected("type: uniform\nspeed_mps: 5\nfrom_deg: 270\nshear_exponent: 0.14\n",
                 {"key 'reference_height_m'", "missing"});
  expectRejected("speed_mps: 5\n", {"key 'type'", "missing"});
  expectRejected("type: breeze\n", {"key 'type'", "breeze"});
  expectRejected("type: gridded\nfile: none.csv\n", {"key 'file'", "missing file", "none.csv"});
  expectRejected("type: gridded\nfile: g.csv\noutside: wrap\n", {"key 'outside'", "wrap"});
  expectRejected("type: calm\nturbulence: {seed: 1, sigma_mps: [1, -1, 1], tau_s: 5}\n",
                 {"turbulence.sigma_mps (north)", ">= 0"});
  expectRejected("type: calm\nturbulence: {seed: 1, sigma_mps: [1, 1], tau_s: 5}\n",
                 {"key 'turbulence.sigma_mps'", "[east, north, up]"});
  expectRejected("type: calm\nturbulence: {seed: -4, sigma_mps: 1, tau_s: 5}\n", {"key 'turbulence.seed'"});
  expectRejected("type: calm\nturbulence: {sigma_mps: 1, tau_s: 5}\n", {"key 'turbulence.seed'", "missing"});
  expectRejected("type: snapshots\nsnapshots:\n  - {time_s: 10, field: {type: calm}}\n  - {time_s: 5, field: {type: calm}}\n",
                 {"key 'snapshots[1].time_s'", "later"});
  expectRejected("type: snapshots\nsnapshots:\n  - {time_s: 0, field: {type: snapshots}}\n",
                 {"key 'snapshots[0].field.type'"});
  expectRejected("type: calm\ntype: uniform\n", {"duplicate key 'type'"});
  write("broken.csv", "x_m,y_m,h_m,w_east_mps,w_north_mps\n0,0,0,1,0\n100,0,0,inf,0\n");
  expectRejected("type: gridded\nfile: broken.csv\n", {"key 'file'", "broken.csv line 3", "not a finite number"});
  expectThrowNaming<uvm::WindConfigError>([&] { uvm::loadWindField((dir_ / "absent.yaml").string()); },
                                          {"absent.yaml", "cannot read"});
}

TEST(WindYamlNode, FromANodeWithoutAFile) {
  const auto model = uvm::windFieldFromYaml(YAML::Load("{type: uniform, speed_mps: 3, from_deg: 180}"), "inline");
  expectVectorNear(model.field->windAt(0, 0, 50, 0), {0.0, 3.0, 0.0}, kExact, "3 m/s from the south");
  EXPECT_EQ(model.source, "inline");
}

}  // namespace
