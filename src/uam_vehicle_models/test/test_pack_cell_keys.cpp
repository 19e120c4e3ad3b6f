// The cell block of a vehicle file's pack (cell_<field> keys, all or none; docs/battery.md "Power-cell packs").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <uam_vehicle_models/vehicle.h>

#include "test_helpers.h"

namespace uvm = uam_vehicle_models;

namespace {

YAML::Node ehangYaml() { return YAML::LoadFile(uvm_test::configDir() + "/vehicles/ehang184.yaml"); }

std::string rejection(const YAML::Node& node) {
  try {
    uvm::vehicleConfigFromYaml(node, "test.yaml");
  } catch (const uvm::VehicleConfigError& e) {
    return e.what();
  }
  return "";
}

void removeKeysStartingWith(YAML::Node& node, const std::string& prefix) {
  std::vector<std::string> keys;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (key.rfind(prefix, 0) == 0) keys.push_back(key);
  }
  for (const auto& key : keys) node.remove(key);
}

TEST(PackCellKeys, TheEhangFileGivesAPowerCell) {
  const uvm::VehicleConfig config = uvm_test::loadTestVehicle("ehang184");
  ASSERT_TRUE(config.pack.has_value());
  const uvm::ElectrochemCellParams& cell = config.pack->electrochem;
  const uvm::ElectrochemCellParams energy_cell;
  EXPECT_DOUBLE_EQ(cell.R_o_ohm, 0.02);
  EXPECT_DOUBLE_EQ(cell.S_n_m2, 5.0 * energy_cell.S_n_m2);
  EXPECT_DOUBLE_EQ(cell.S_p_m2, 5.0 * energy_cell.S_p_m2);
  EXPECT_DOUBLE_EQ(cell.k_n, 5.0 * energy_cell.k_n);
  EXPECT_DOUBLE_EQ(cell.k_p, 5.0 * energy_cell.k_p);
  EXPECT_DOUBLE_EQ(cell.t_Diffusion_s, energy_cell.t_Diffusion_s / 10.0);
  // the rest is Daigle & Kulkarni's cell: same charge, so the same 14.4 kWh
  EXPECT_DOUBLE_EQ(cell.q_Mobile_C, energy_cell.q_Mobile_C);
  EXPECT_EQ(cell.A_p, energy_cell.A_p);
  EXPECT_EQ(cell.A_n, energy_cell.A_n);
  EXPECT_DOUBLE_EQ(cell.t_sn_s, energy_cell.t_sn_s);
  EXPECT_NEAR(uvm::BatteryPack(*config.pack).nominalEnergy_J() / 3.6e6, 14.4, 0.01 * 14.4);
}

TEST(PackCellKeys, EveryFieldIsSetFromItsKey) {
  YAML::Node node = ehangYaml();
  node["cell_k_n"] = 5000.0;
  node["cell_aging"] = true;
  std::vector<double> a_n(13, 0.0);
  a_n[0] = 90.0;
  node["cell_A_n"] = a_n;
  const uvm::VehicleConfig config = uvm::vehicleConfigFromYaml(node, "test.yaml");
  EXPECT_DOUBLE_EQ(config.pack->electrochem.k_n, 5000.0);
  EXPECT_TRUE(config.pack->electrochem.aging);
  EXPECT_DOUBLE_EQ(config.pack->electrochem.A_n[0], 90.0);
}

TEST(PackCellKeys, ResistanceCellBlock) {
  YAML::Node node = ehangYaml();
  removeKeysStartingWith(node, "cell_");
  node["pack_cell_model"] = "resistance";
  node["cell_capacity_Ah"] = 2.5;
  node["cell_resistance_ohm"] = 0.03;
  node["cell_V_EOD_V"] = 3.0;
  node["cell_V_dropoff_V"] = 0.1;
  const uvm::VehicleConfig config = uvm::vehicleConfigFromYaml(node, "test.yaml");
  EXPECT_DOUBLE_EQ(config.pack->resistance.resistance_ohm, 0.03);
  EXPECT_DOUBLE_EQ(config.pack->resistance.capacity_Ah, 2.5);
  node["cell_k_n"] = 1.0;  // an electrochem key for a resistance cell
  const std::string message = rejection(node);
  EXPECT_NE(message.find("cell_k_n"), std::string::npos) << message;
  EXPECT_NE(message.find("resistance"), std::string::npos) << message;
}

TEST(PackCellKeys, UnknownMissingOrBadCellKeysAreRejectedByName) {
  YAML::Node typo = ehangYaml();
  typo["cell_R_0_ohm"] = 0.02;
  std::string message = rejection(typo);
  EXPECT_NE(message.find("unknown cell parameter 'cell_R_0_ohm'"), std::string::npos) << message;
  EXPECT_NE(message.find("test.yaml"), std::string::npos) << message;

  YAML::Node partial = ehangYaml();
  partial.remove("cell_tau_s");
  message = rejection(partial);
  EXPECT_NE(message.find("missing required parameter 'cell_tau_s'"), std::string::npos) << message;

  YAML::Node negative = ehangYaml();
  negative["cell_S_n_m2"] = -1.0;
  message = rejection(negative);
  EXPECT_NE(message.find("cell_S_n_m2"), std::string::npos) << message;

  YAML::Node not_a_number = ehangYaml();
  not_a_number["cell_k_p"] = "fast";
  message = rejection(not_a_number);
  EXPECT_NE(message.find("cell_k_p"), std::string::npos) << message;

  YAML::Node partial_array = ehangYaml();  // the arrays are optional, but complete when given
  partial_array["cell_A_n"] = std::vector<double>(12, 0.0);
  message = rejection(partial_array);
  EXPECT_NE(message.find("cell_A_n"), std::string::npos) << message;

  YAML::Node short_array = ehangYaml();
  short_array["cell_A_p"] = std::vector<double>{1.0, 2.0};
  message = rejection(short_array);
  EXPECT_NE(message.find("cell_A_p"), std::string::npos) << message;
}

TEST(PackCellKeys, WithoutThePackBlockTheyAreCheckedAndUnused) {
  YAML::Node node = ehangYaml();
  removeKeysStartingWith(node, "pack_");
  EXPECT_FALSE(uvm::vehicleConfigFromYaml(node, "test.yaml").pack.has_value());
  node["cell_R_0_ohm"] = 0.02;
  const std::string message = rejection(node);
  EXPECT_NE(message.find("cell_R_0_ohm"), std::string::npos) << message;
}

}  // namespace
