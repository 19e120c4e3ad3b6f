// ISA density (docs/vehicle_models.md) and its derivative.
#include <gtest/gtest.h>

#include <cmath>

#include <uam_vehicle_models/atmosphere.h>

namespace uvm = uam_vehicle_models;

TEST(Atmosphere, SeaLevelAndKnownAltitudes) {
  EXPECT_DOUBLE_EQ(uvm::isaDensity(0.0), 1.225);
  // ISA table values: 500 m 1.1673, 1000 m 1.1117, 3500 m 0.8630 kg/m^3 (tolerance 5e-4 kg/m^3).
  EXPECT_NEAR(uvm::isaDensity(500.0), 1.1673, 5e-4);
  EXPECT_NEAR(uvm::isaDensity(1000.0), 1.1117, 5e-4);
  EXPECT_NEAR(uvm::isaDensity(3500.0), 0.8630, 5e-4);
  EXPECT_DOUBLE_EQ(uvm::airDensity(500.0, true), 1.225);
  EXPECT_DOUBLE_EQ(uvm::airDensity(500.0, false), uvm::isaDensity(500.0));
}

TEST(Atmosphere, DerivativeMatchesCentralDifference) {
  // Central difference with step 1 m; relative tolerance 1e-7.
  for (double h : {0.0, 5.0, 500.0, 2000.0, 3500.0, 10000.0}) {
    const double step = 1.0;
    const double fd = (uvm::isaDensity(h + step) - uvm::isaDensity(h - step)) / (2.0 * step);
    EXPECT_NEAR(uvm::isaDensityDerivative(h), fd, 1e-7 * std::fabs(fd)) << "h = " << h;
    EXPECT_LT(uvm::isaDensityDerivative(h), 0.0);
  }
  EXPECT_DOUBLE_EQ(uvm::airDensityDerivative(500.0, true), 0.0);
}

TEST(Atmosphere, AbsurdAltitudeGivesFiniteDensity) {
  EXPECT_TRUE(std::isfinite(uvm::isaDensity(1e6)));
  EXPECT_GE(uvm::isaDensity(1e6), 0.0);
}

TEST(Atmosphere, LogDerivativeIsTheDerivativeOverTheDensity) {
  for (double h : {0.0, 250.0, 500.0, 1500.0, 3000.0, 11000.0}) {
    const double expected = uvm::isaDensityDerivative(h) / uvm::isaDensity(h);
    EXPECT_NEAR(uvm::airDensityLogDerivative(h, false), expected, 1e-12 * std::fabs(expected)) << "h = " << h;
  }
  EXPECT_EQ(uvm::airDensityLogDerivative(500.0, true), 0.0);
  EXPECT_EQ(uvm::airDensityLogDerivative(1e6, false), 0.0);  // clamped base: constant density
}
