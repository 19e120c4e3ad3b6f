// Cell models, pack and the reference integration convention (docs/battery.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include <yaml-cpp/yaml.h>

#include <uam_vehicle_models/battery_pack.h>
#include <uam_vehicle_models/text_input.h>
#include <uam_vehicle_models/vehicle.h>

#include "test_helpers.h"

namespace uvm = uam_vehicle_models;

namespace {

/// Points of a constant-current run at the listed times, and the run's result.
struct RecordedRun {
  std::map<int, uvm::SimulationPoint> at;
  uvm::SimulationResult result;
};

RecordedRun runConstantCurrent(const uvm::CellModel& cell, double current_A, std::vector<int> times = {}) {
  RecordedRun run;
  run.result = uvm::simulateCell(cell, cell.restState(1.0), uvm::LoadProfile::constant(uvm::LoadKind::Current, current_A),
                                 uvm::SimulationOptions{}, [&](const uvm::SimulationPoint& p) {
                                   for (int t : times) {
                                     if (p.t_s == t) run.at[t] = p;
                                   }
                                   return true;
                                 });
  return run;
}

}  // namespace

// The reference values of docs/battery.md at the default parameters, dt = 1 s, to the digits shown there
// (tolerance half a unit of the last digit).
TEST(ElectrochemCell, ReproducesTheReferenceValues) {
  const auto cell = uvm::makeElectrochemCell();
  EXPECT_NEAR(cell->voltage_V(cell->restState(1.0)), 4.191350, 5e-7);

  const RecordedRun two = runConstantCurrent(*cell, 2.0, {200, 1000});
  ASSERT_EQ(two.at.size(), 2u);
  EXPECT_NEAR(two.at.at(200).voltage_V, 3.850641, 5e-7);
  EXPECT_NEAR(two.at.at(1000).voltage_V, 3.656230, 5e-7);
  EXPECT_NEAR(two.at.at(1000).soc, 0.736842, 5e-7);
  EXPECT_EQ(two.result.reason, uvm::StopReason::EndOfDischarge);
  EXPECT_DOUBLE_EQ(two.result.t_end_s, 3572.0);
  EXPECT_LT(two.result.v_end_V, 3.0);
  EXPECT_DOUBLE_EQ(runConstantCurrent(*cell, 1.0).result.t_end_s, 7322.0);
  EXPECT_DOUBLE_EQ(runConstantCurrent(*cell, 4.0).result.t_end_s, 1679.0);
}

TEST(ElectrochemCell, TemperatureAfter200sAt2A) {
  const auto cell = uvm::makeElectrochemCell();
  uvm::SimulationOptions options;
  options.end_time_s = 200.0;
  const uvm::SimulationResult r =
      uvm::simulateCell(*cell, cell->restState(1.0), uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0), options);
  EXPECT_EQ(r.reason, uvm::StopReason::End);
  EXPECT_DOUBLE_EQ(r.t_end_s, 200.0);
  EXPECT_NEAR(cell->temperature_K(r.final_state), 293.23421, 5e-6);
  EXPECT_NEAR(r.v_end_V, 3.850641, 5e-7);
}

TEST(ElectrochemCell, BatchStepEqualsScalarStep) {
  for (const auto& cell : {uvm::makeElectrochemCell(), uvm::makeResistanceCell()}) {
    Eigen::ArrayXd charge(3), capacity(3), resistance(3), current(3);
    charge << 1.0, 0.8, 0.5;
    capacity << 1.0, 0.9, 1.1;
    resistance << 1.0, 1.2, 0.8;
    current << 2.0, -1.0, 4.0;
    uvm::CellStateBatch batch = cell->restStates(charge, capacity, resistance);
    std::vector<uvm::CellState> single;
    for (int k = 0; k < 3; ++k) single.push_back(cell->restState(charge[k], capacity[k], resistance[k]));
    for (int step = 0; step < 300; ++step) {
      cell->stepBatch(batch, current, 1.0);
      for (int k = 0; k < 3; ++k) cell->step(single[k], current[k], 1.0);
    }
    const Eigen::ArrayXd v = cell->voltages_V(batch);
    const Eigen::ArrayXd soc = cell->statesOfCharge(batch, v);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(v[k], cell->voltage_V(single[k]), 1e-12) << cell->kind() << " " << k;
      EXPECT_NEAR(soc[k], cell->stateOfCharge(single[k], v[k]), 1e-12) << cell->kind() << " " << k;
      for (std::size_t j = 0; j < batch.size(); ++j) {
        EXPECT_NEAR(batch[j][k], single[k][j], 1e-9 * (1.0 + std::fabs(single[k][j]))) << cell->stateNames()[j];
      }
    }
  }
}

TEST(ElectrochemCell, RestStateChargeFractionAndScales) {
  const auto cell = uvm::makeElectrochemCell();
  const uvm::CellState half = cell->restState(0.5, 1.1, 2.0);
  ASSERT_EQ(half.size(), cell->stateNames().size());
  // q_n / q_nMax = 0.5 with q_Mobile 1.1 x 7600 C; the total charge is q_Max (x_nMax + x_pMin).
  const double q_max = 1.1 * 7600.0 / 0.6;
  EXPECT_NEAR((half[0] + half[1]) / (q_max * 0.6), 0.5, 1e-12);
  EXPECT_NEAR(half[0] + half[1] + half[2] + half[3], q_max * (0.6 + 0.4), 1e-9);
  EXPECT_DOUBLE_EQ(half[8], 1.1 * 7600.0);
  EXPECT_DOUBLE_EQ(half[10], 2.0 * 0.117215);
  // Below the full voltage, above V_EOD; the SoC is the charge fraction at rest (voltage term above 1).
  const double v = cell->voltage_V(half);
  EXPECT_LT(v, 4.191350);
  EXPECT_GT(v, 3.1);
  EXPECT_NEAR(cell->stateOfCharge(half, v), 0.5, 1e-12);
}

TEST(ElectrochemCell, PowerLoadUsesThePreviousVoltageAndTheMidpoint) {
  const auto cell = uvm::makeElectrochemCell();
  const double v0 = cell->voltage_V(cell->restState(1.0));
  std::vector<uvm::SimulationPoint> points;
  uvm::SimulationOptions options;
  options.end_time_s = 3.0;
  // 8 W until 0.4 s, 6 W from then on: with dt = 1 s the first step (midpoint 0.5 s) already draws 6 W.
  uvm::LoadProfile load{uvm::LoadKind::Power, {0.0, 0.4}, {8.0, 6.0}};
  uvm::simulateCell(*cell, cell->restState(1.0), load, options, [&](const uvm::SimulationPoint& p) {
    points.push_back(p);
    return true;
  });
  ASSERT_EQ(points.size(), 4u);
  EXPECT_DOUBLE_EQ(points[1].current_A, 6.0 / v0);
  EXPECT_DOUBLE_EQ(points[2].current_A, 6.0 / points[1].voltage_V);
  EXPECT_DOUBLE_EQ(points[3].current_A, 6.0 / points[2].voltage_V);
}

TEST(ElectrochemCell, AgeingCyclesToEndOfLife) {
  uvm::ElectrochemCellParams params;
  params.aging = true;
  const auto cell = uvm::makeElectrochemCell(params);
  uvm::SimulationOptions options;
  options.until = uvm::StopAt::EndOfLife;
  options.cycle_low = 0.2;
  options.cycle_high = 0.9;
  int switches = 0;
  double previous_current = 0.0;
  const uvm::SimulationResult r = uvm::simulateCell(
      *cell, cell->restState(1.0), uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0), options,
      [&](const uvm::SimulationPoint& p) {
        if (p.current_A * previous_current < 0.0) ++switches;
        if (p.current_A != 0.0) previous_current = p.current_A;
        return true;
      });
  // |i| = 2 A throughout: q_Mobile = 7600 - 0.01 * 2 t, below 5320 C after 114000 s.
  EXPECT_EQ(r.reason, uvm::StopReason::EndOfLife);
  EXPECT_GE(r.t_end_s, 114000.0);
  EXPECT_LE(r.t_end_s, 114001.0);
  EXPECT_LT(r.final_state[8], 5320.0);
  EXPECT_NEAR(r.final_state[8], 7600.0 - 0.02 * r.t_end_s, 1e-6);
  EXPECT_NEAR(r.final_state[9], 7e6 + 0.02 * r.t_end_s, 1e-3);
  EXPECT_NEAR(r.final_state[10], 0.117215 + 2e-6 * r.t_end_s, 1e-9);
  EXPECT_DOUBLE_EQ(r.eol_end, 0.0);
  EXPECT_FALSE(r.below_eod);
  EXPECT_GT(switches, 20);  // charged and discharged repeatedly
  // Without ageing the same run has no end of life: it ends at the time limit.
  const auto fresh = uvm::makeElectrochemCell();
  options.end_time_s = 20000.0;
  const uvm::SimulationResult f = uvm::simulateCell(*fresh, fresh->restState(1.0),
                                                    uvm::LoadProfile::constant(uvm::LoadKind::Current, 2.0), options);
  EXPECT_EQ(f.reason, uvm::StopReason::End);
  EXPECT_DOUBLE_EQ(f.eol_end, 1.0);
}

TEST(ResistanceCell, SameInterfaceSimpleNumbers) {
  uvm::ResistanceCellParams params;
  params.capacity_Ah = 2.0;
  params.resistance_ohm = 0.1;
  const auto cell = uvm::makeResistanceCell(params);
  EXPECT_EQ(cell->kind(), "resistance");
  EXPECT_DOUBLE_EQ(cell->voltage_V(cell->restState(1.0)), 4.2);
  uvm::SimulationOptions options;
  options.end_time_s = 720.0;
  const uvm::SimulationResult r =
      uvm::simulateCell(*cell, cell->restState(1.0), uvm::LoadProfile::constant(uvm::LoadKind::Current, 1.0), options);
  // 1 A for 0.2 h out of 2 Ah: charge fraction 0.9; v = OCV(0.9) - 1 A x 0.1 ohm.
  EXPECT_NEAR(r.final_state[0], 0.9, 1e-12);
  EXPECT_NEAR(r.v_end_V, uvm::cellOpenCircuitVoltage(0.9) - 0.1, 1e-12);
  EXPECT_NEAR(r.soc_end, 0.9, 1e-12);
  EXPECT_TRUE(std::isnan(cell->temperature_K(r.final_state)));
  // End of discharge: a larger current empties it sooner.
  EXPECT_LT(runConstantCurrent(*cell, 4.0).result.t_end_s, runConstantCurrent(*cell, 2.0).result.t_end_s);
  EXPECT_EQ(runConstantCurrent(*cell, 2.0).result.reason, uvm::StopReason::EndOfDischarge);
}

TEST(BatteryPack, ScalesLoadsVoltagesAndEnergy) {
  uvm::PackParams p;
  p.series_cells = 10;
  p.parallel_cells = 4;
  p.cell_capacity_scale = 0.5;
  p.drivetrain_efficiency = 0.8;
  const uvm::BatteryPack pack(p);
  EXPECT_DOUBLE_EQ(pack.equivalentParallelCells(), 2.0);
  EXPECT_DOUBLE_EQ(pack.cellCurrent_A(6.0), 3.0);
  EXPECT_DOUBLE_EQ(pack.cellPower_W(160.0), 160.0 / (0.8 * 10 * 2));
  EXPECT_DOUBLE_EQ(pack.packVoltage_V(4.0), 40.0);
  EXPECT_DOUBLE_EQ(pack.nominalEnergy_J(), 10 * 2 * 7600.0 * 3.7);
  const uvm::LoadProfile cell_load = pack.cellLoad(uvm::LoadProfile::constant(uvm::LoadKind::Power, 160.0, 10.0));
  EXPECT_DOUBLE_EQ(cell_load.at(5.0), 10.0);
  EXPECT_EQ(cell_load.kind, uvm::LoadKind::Power);
}

TEST(BatteryPack, VehicleFilesCarryTheirPacks) {
  const uvm::VehicleConfig ehang = uvm_test::loadTestVehicle("ehang184");
  ASSERT_TRUE(ehang.pack.has_value());
  EXPECT_NEAR(uvm::BatteryPack(*ehang.pack).nominalEnergy_J() / 3.6e6, 14.4, 0.01 * 14.4);
  const uvm::VehicleConfig phantom = uvm_test::loadTestVehicle("phantom4");
  ASSERT_TRUE(phantom.pack.has_value());
  const uvm::BatteryPack phantom_pack(*phantom.pack);
  EXPECT_NEAR(phantom_pack.nominalEnergy_J() / 3600.0, 81.3, 0.001 * 81.3);  // 5350 mAh x 15.2 V
  EXPECT_EQ(phantom.pack->series_cells, 4);
  ASSERT_TRUE(uvm_test::loadTestVehicle("vahana").pack.has_value());
  for (const char* name : {"ehang184", "vahana", "phantom4"}) {
    const uvm::PackParams pack = *uvm_test::loadTestVehicle(name).pack;
    EXPECT_EQ(pack.cell_model, "electrochem") << name;
    EXPECT_EQ(pack.feasibility.monte_carlo_samples, 500) << name;
    EXPECT_DOUBLE_EQ(pack.feasibility.required_probability, 0.95) << name;
  }
}

TEST(BatteryPack, LoaderRejectsPartialAndUnknownPackKeys) {
  const std::string file = uvm_test::configDir() + "/vehicles/ehang184.yaml";
  {
    YAML::Node node = YAML::LoadFile(file);
    node.remove("pack_parallel_cells");
    try {
      uvm::vehicleConfigFromYaml(node, "partial.yaml");
      ADD_FAILURE() << "accepted a partial pack block";
    } catch (const uvm::VehicleConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("pack_parallel_cells"), std::string::npos) << e.what();
    }
  }
  {
    YAML::Node node = YAML::LoadFile(file);
    node["pack_cell_model"] = "lead_acid";
    try {
      uvm::vehicleConfigFromYaml(node, "bad_model.yaml");
      ADD_FAILURE() << "accepted an unknown cell model";
    } catch (const uvm::VehicleConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("pack_cell_model"), std::string::npos) << e.what();
    }
  }
  {
    YAML::Node node = YAML::LoadFile(file);
    node["pack_drivetrain_efficiency"] = 1.5;
    EXPECT_THROW(uvm::vehicleConfigFromYaml(node, "eta.yaml"), uvm::VehicleConfigError);
  }
  {
    YAML::Node node = YAML::LoadFile(file);
    node["pack_serie_cells"] = 3;
    EXPECT_THROW(uvm::vehicleConfigFromYaml(node, "typo.yaml"), uvm::VehicleConfigError);
  }
  {  // without any pack_ key: no pack, no error
    YAML::Node node = YAML::LoadFile(file);
    std::vector<std::string> keys;
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      if (key.rfind("pack_", 0) == 0) keys.push_back(key);
    }
    EXPECT_EQ(keys.size(), 14u);
    for (const auto& key : keys) node.remove(key);
    EXPECT_FALSE(uvm::vehicleConfigFromYaml(node, "no_pack.yaml").pack.has_value());
  }
}

TEST(BatteryPack, ValidationNamesTheField) {
  const auto expectRejected = &uvm_test::expectRejectedNamingField<uvm::BatteryPack, uvm::PackParams>;
  uvm::PackParams p;
  p.series_cells = 0;
  expectRejected(p, "pack_series_cells");
  p = {};
  p.drivetrain_efficiency = 0.0;
  expectRejected(p, "pack_drivetrain_efficiency");
  p = {};
  p.electrochem.q_Mobile_C = -1.0;
  expectRejected(p, "cell_q_Mobile_C");
  p = {};
  p.electrochem.t_o_s = std::nan("");
  expectRejected(p, "cell_t_o_s");
  p = {};
  p.feasibility.reserve_soc = 1.0;
  expectRejected(p, "pack_reserve_soc");
  p = {};
  p.cell_model = "resistance";
  p.resistance.capacity_Ah = 0.0;
  expectRejected(p, "cell_capacity_Ah");
}

TEST(LoadProfile, CsvIsPiecewiseConstantAndChecked) {
  const std::string path = ::testing::TempDir() + "/uvm_profile.csv";
  {
    std::ofstream out(path);
    out << "t_s,power_W\n0,10\n60,20\n120,20\n";
  }
  const uvm::LoadProfile p = uvm::readLoadProfileCsv(path);
  EXPECT_EQ(p.kind, uvm::LoadKind::Power);
  EXPECT_DOUBLE_EQ(p.at(0.0), 10.0);
  EXPECT_DOUBLE_EQ(p.at(59.9), 10.0);
  EXPECT_DOUBLE_EQ(p.at(60.0), 20.0);
  EXPECT_DOUBLE_EQ(p.end_s(), 120.0);
  {
    std::ofstream out(path);
    out << "t_s,current_A\n0,1\n0,2\n";
  }
  try {
    uvm::readLoadProfileCsv(path);
    ADD_FAILURE() << "accepted a repeated time";
  } catch (const uvm::TextInputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << "t_s,current_A,power_W\n0,1,2\n";
  }
  EXPECT_THROW(uvm::readLoadProfileCsv(path), uvm::TextInputError);
  EXPECT_THROW(uvm::readLoadProfileCsv(path + ".missing"), uvm::TextInputError);
  EXPECT_THROW(uvm::validateLoadProfile(uvm::LoadProfile{uvm::LoadKind::Current, {0.0}, {NAN}}), std::invalid_argument);
  // Steps above 1 s break the reference convention.
  const auto cell = uvm::makeElectrochemCell();
  uvm::SimulationOptions options;
  options.dt_s = 2.0;
  EXPECT_THROW(uvm::simulateCell(*cell, cell->restState(1.0), p, options), std::invalid_argument);
}

// The battery_* pack of BatteryModel behind the CellModel interface: same nominal energy, and the same SoC
// along a constant-power discharge within 1e-4 (RK4 on the exact current vs Euler with P / v_prev).
TEST(BatteryPack, BatteryModelPackAsResistanceCells) {
  const uvm::VehicleConfig ehang = uvm_test::loadTestVehicle("ehang184");
  ASSERT_TRUE(ehang.battery.has_value());
  const uvm::BatteryModel model(*ehang.battery);
  const uvm::BatteryPack pack(uvm::resistancePackParams(*ehang.battery));
  EXPECT_EQ(pack.cell().kind(), "resistance");
  EXPECT_NEAR(pack.nominalEnergy_J(), model.nominalEnergy_J(), 1e-9 * model.nominalEnergy_J());
  EXPECT_DOUBLE_EQ(pack.packVoltage_V(pack.cell().endOfDischargeVoltage_V()), ehang.battery->cutoff_voltage_V);
  const double power = 36e3, duration = 600.0;
  uvm::BatteryState state = model.nominalState();
  const uvm::DischargeResult reference = model.discharge({{0.0, power}, {duration, power}}, state, 1.0);
  uvm::SimulationOptions options;
  options.end_time_s = duration;
  const uvm::SimulationResult r =
      uvm::simulateCell(pack.cell(), pack.cell().restState(state.initial_soc),
                        pack.cellLoad(uvm::LoadProfile::constant(uvm::LoadKind::Power, power)), options);
  ASSERT_TRUE(reference.feasible);
  EXPECT_NEAR(r.final_state[0], reference.final_soc, 1e-4);
  EXPECT_EQ(pack.params().feasibility.monte_carlo_samples, ehang.battery->monte_carlo_samples);
}
