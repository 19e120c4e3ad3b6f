// Adapter uam_vehicle_models -> VehiclePerformance on the shipped vehicle files.
#include <gtest/gtest.h>

#include "uam_sim/vehicle_performance.h"

using namespace uam_sim;

TEST(VehiclePerformance, EhangAndVahanaFromConfig) {
  const std::string dir = UAM_SIM_TEST_CONFIG_DIR;
  const auto e = performanceFromVehicleConfig(uam_vehicle_models::loadVehicleConfig("ehang184", dir), 500.0, 5.0, 0.5);
  EXPECT_EQ(e.vehicle_class, AircraftClass::Wingless);
  EXPECT_NEAR(e.cruise_speed_mps, 27.78, 1e-9);  // docs/vehicle_models.md (EHang 184)
  EXPECT_NEAR(e.vmo_mps, 33.33, 1e-9);
  EXPECT_NEAR(e.min_speed_mps, 13.89, 1e-9);
  // docs/vehicle_models.md: 500 -> 5 m "a little over 160 s" (dissertation 165 s); band 155..175 s.
  EXPECT_GT(e.descent_time_s, 155.0);
  EXPECT_LT(e.descent_time_s, 175.0);
  // Level trim at cruise (docs/vehicle_models.md: 39.3 kW at sea level; lower density at 500 m changes it a little): 30..50 kW.
  EXPECT_GT(e.cruise_power_W(27.78), 30e3);
  EXPECT_LT(e.cruise_power_W(27.78), 50e3);
  const auto v = performanceFromVehicleConfig(uam_vehicle_models::loadVehicleConfig("vahana", dir), 500.0, 5.0, 0.5);
  EXPECT_EQ(v.vehicle_class, AircraftClass::Winged);
  EXPECT_NEAR(v.min_speed_mps, 45.5, 1e-9);  // 1.3 V_stall
  EXPECT_NEAR(v.cruise_speed_mps, 45.5, 1e-9);
  EXPECT_GT(v.descent_time_s, 140.0);        // docs/vehicle_models.md (Vahana): about 150 s (dissertation 151 s)
  EXPECT_LT(v.descent_time_s, 160.0);
  EXPECT_GT(v.cruise_power_W(45.5), 0.0);
  // Battery from the vehicle file (EHang 184: 100 cells x 3.7 V x 38.9 Ah = 14.4 kWh); 1 % tolerance.
  EXPECT_NEAR(e.battery_capacity_J / 3.6e6, 14.4, 0.144);
}

TEST(VehiclePerformance, PackAndReserveFromConfig) {
  const std::string dir = UAM_SIM_TEST_CONFIG_DIR;
  for (const char* name : {"ehang184", "vahana", "phantom4"}) {
    const auto config = uam_vehicle_models::loadVehicleConfig(name, dir);
    const auto p = performanceFromVehicleConfig(config, 500.0, 5.0, 0.5);
    ASSERT_TRUE(config.pack.has_value()) << name;
    ASSERT_TRUE(p.pack) << name;
    EXPECT_EQ(p.pack->params().series_cells, config.pack->series_cells) << name;
    EXPECT_DOUBLE_EQ(p.reserve_soc, config.pack->feasibility.reserve_soc) << name;
  }
}
