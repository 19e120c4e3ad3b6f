// Each simulated aircraft's own battery pack: drained by the power it flies with the reference
// integration convention (simulateCell), landing SoC and voltage, reserve, end of discharge, spread.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "uam_sim/simulator.h"

using namespace uam_sim;
namespace vm = uam_vehicle_models;

namespace {
constexpr double kStart_s = 1000.0;

ScenarioConfig scenario(bool battery_spread = false, std::uint32_t seed = 42) {
  ScenarioConfig s;
  s.start_time_s = kStart_s;
  s.seed = seed;
  s.battery_spread = battery_spread;
  layoutPads(&s.vertiport);
  return s;
}

/// Default electrochemistry cells, @p series x @p parallel, drivetrain efficiency 0.9, reserve 0.2.
vm::PackParams packParams(int series = 100, int parallel = 20) {
  vm::PackParams p;
  p.cell_model = "electrochem";
  p.series_cells = series;
  p.parallel_cells = parallel;
  p.drivetrain_efficiency = 0.9;
  p.feasibility.reserve_soc = 0.2;
  return p;
}

/// A multirotor flying every phase at @p cruise_W (cruise) and @p hover_W (hold, hover, descent).
VehiclePerformance vehicle(double cruise_W, double hover_W, const vm::PackParams* pack) {
  VehiclePerformance v;
  v.vehicle_type = "evtol";
  v.cruise_speed_mps = 25.0;
  v.vmo_mps = 33.0;
  v.min_speed_mps = 12.5;
  v.descent_time_s = 160.0;
  v.hover_power_W = hover_W;
  v.cruise_power_W = [cruise_W](double) { return cruise_W; };
  v.battery_capacity_J = 400e6;
  if (pack) {
    v.pack = std::make_shared<const vm::BatteryPack>(*pack);
    v.reserve_soc = pack->feasibility.reserve_soc;
  }
  return v;
}

Arrival arrival(const std::string& id, double distance_m, double initial_soc) {
  Arrival a;
  a.id = id;
  a.vehicle_type = "evtol";
  a.entry_time_s = 0.0;
  a.distance_m = distance_m;
  a.altitude_m = 500.0;
  a.initial_soc = initial_soc;
  return a;
}

TrafficSimulator make(std::vector<Arrival> arrivals, const VehiclePerformance& v, ScenarioConfig s = scenario()) {
  return TrafficSimulator(s, std::move(arrivals), {{v.vehicle_type, v}}, SimSettings{});
}

Assignment assignment(double rta_s, double landing_s, std::uint32_t revision = 1) {
  Assignment a;
  a.rta_s = rta_s;
  a.landing_time_s = landing_s;
  a.revision = revision;
  return a;
}

/// Advances in 1 s ticks from the current time to @p until_s; returns every event.
std::vector<SimEvent> run(TrafficSimulator* sim, double until_s, double tick_s = 1.0) {
  std::vector<SimEvent> all;
  for (double t = sim->now() + tick_s; t <= until_s + 1e-9; t += tick_s)
    for (const SimEvent& e : sim->advance(t)) all.push_back(e);
  return all;
}

/// simulateCell() for one cell of @p pack from rest at @p charge under the constant profile power @p power_W,
/// ending at @p duration_s (dt 1 s).
vm::SimulationResult reference(const vm::BatteryPack& pack, double charge, double power_W, double duration_s) {
  vm::SimulationOptions options;
  options.dt_s = 1.0;
  options.end_time_s = duration_s;
  return vm::simulateCell(pack.cell(), pack.cell().restState(charge),
                          vm::LoadProfile::constant(vm::LoadKind::Power, pack.cellPower_W(power_W)), options);
}
}  // namespace

TEST(SimBattery, ConstantPowerHoverDrainsThePackAsSimulateCell) {
  // 5 km at 25 m/s (200 s), then hovering at MF1 without an RTA: 12 kW throughout.
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  ScenarioConfig no_filter = scenario();
  no_filter.battery_telemetry.onboard_estimation = false;  // the aircraft reports its pack's true SoC
  TrafficSimulator sim = make({arrival("a", 5000.0, 0.9)}, v, no_filter);
  // Irregular ticks (0.37 s): the pack still steps on whole seconds from the entry.
  for (double t = kStart_s; t <= kStart_s + 600.0; t += 0.37) sim.advance(t);
  const AircraftRecord& a = *sim.find("a");
  ASSERT_TRUE(a.battery.has_value());
  const double last_tick_s = sim.now();
  EXPECT_DOUBLE_EQ(a.battery->time_s(), kStart_s + std::floor(last_tick_s - kStart_s));
  const vm::SimulationResult ref = reference(*v.pack, 0.9, 12000.0, a.battery->time_s() - kStart_s);
  ASSERT_EQ(ref.reason, vm::StopReason::End);
  EXPECT_NEAR(a.battery->stateOfCharge(), ref.soc_end, 1e-9);
  EXPECT_NEAR(a.battery->cellVoltage_V(), ref.v_end_V, 1e-9);
  EXPECT_NEAR(a.battery->packVoltage_V(), 100.0 * ref.v_end_V, 1e-7);
  EXPECT_LT(a.battery->stateOfCharge(), 0.9 - 0.1);  // 12 kW for 599 s on 2000 cells: about 0.13 of the charge
  EXPECT_FALSE(a.battery->endOfDischarge());

  // The entry request carries the rest state it entered with.
  double soc0 = 0.0, soc0_std = -1.0, v0 = 0.0;
  sim.entryBatteryState(a, &soc0, &soc0_std, &v0);
  EXPECT_DOUBLE_EQ(soc0_std, 0.0);
  const vm::CellState rest = v.pack->cell().restState(0.9);
  EXPECT_NEAR(soc0, 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(v0, 100.0 * v.pack->cell().voltage_V(rest));
  EXPECT_GT(v0, a.battery->packVoltage_V());
  // The snapshot (and so every VehicleState) carries the pack's SoC, std 0 and the pack voltage.
  const AircraftSnapshot s = sim.flyingSnapshots().at(0);
  EXPECT_DOUBLE_EQ(s.state_of_charge, a.battery->stateOfCharge());
  EXPECT_DOUBLE_EQ(s.true_state_of_charge, a.battery->stateOfCharge());
  EXPECT_DOUBLE_EQ(s.state_of_charge_std, 0.0);
  EXPECT_DOUBLE_EQ(s.battery_voltage_V, a.battery->packVoltage_V());
}

TEST(SimBattery, LandingStepsExactlyToTheLandingTime) {
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  TrafficSimulator sim = make({arrival("a", 5000.0, 0.9)}, v);
  run(&sim, 1010.0);
  std::vector<SimEvent> ev;
  ASSERT_TRUE(sim.assign("a", assignment(1300.4, 1460.7), &ev, nullptr));
  run(&sim, 1500.0);
  const AircraftRecord& a = *sim.find("a");
  ASSERT_EQ(a.status, AircraftStatus::Landed);
  EXPECT_NEAR(a.landing_time_s, 1460.7, 1e-9);
  const vm::SimulationResult ref = reference(*v.pack, 0.9, 12000.0, a.landing_time_s - kStart_s);
  EXPECT_NEAR(a.battery->time_s(), a.landing_time_s, 1e-9);
  EXPECT_NEAR(a.soc_landing, ref.soc_end, 1e-9);
  EXPECT_NEAR(a.voltage_landing_V, 100.0 * ref.v_end_V, 1e-7);
  // Landed: nothing drains it any more.
  run(&sim, 1600.0);
  EXPECT_DOUBLE_EQ(sim.find("a")->battery->stateOfCharge(), a.soc_landing);
}

TEST(SimBattery, TickRateDoesNotChangeTheLandingSoc) {
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(10000.0, 14000.0, &params);
  double soc[2];
  for (int k = 0; k < 2; ++k) {
    TrafficSimulator sim = make({arrival("a", 5000.0, 0.9)}, v);
    run(&sim, 1010.0, k == 0 ? 1.0 : 0.5);
    std::vector<SimEvent> ev;
    sim.assign("a", assignment(1400.0, 1560.0), &ev, nullptr);
    run(&sim, 1600.0, k == 0 ? 0.7 : 1.3);
    ASSERT_EQ(sim.find("a")->status, AircraftStatus::Landed);
    soc[k] = sim.find("a")->soc_landing;
  }
  EXPECT_NEAR(soc[0], soc[1], 1e-12);
}

TEST(SimBattery, LongerDelayLandsWithLowerSoc) {
  // Hovering (18 kW) costs more than cruising (15 kW): the later RTA holds longer before it cruises in.
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(15000.0, 18000.0, &params);
  TrafficSimulator sim = make({arrival("early", 5000.0, 0.9), arrival("delayed", 5000.0, 0.9)}, v);
  run(&sim, 1010.0);
  std::vector<SimEvent> ev;
  ASSERT_TRUE(sim.assign("early", assignment(1300.0, 1460.0), &ev, nullptr));
  ASSERT_TRUE(sim.assign("delayed", assignment(1700.0, 1860.0), &ev, nullptr));
  run(&sim, 1900.0);
  const AircraftRecord& early = *sim.find("early");
  const AircraftRecord& delayed = *sim.find("delayed");
  ASSERT_EQ(early.status, AircraftStatus::Landed);
  ASSERT_EQ(delayed.status, AircraftStatus::Landed);
  EXPECT_GT(delayed.energy_J, early.energy_J);
  // 400 s more in the air at 15..18 kW on a 2000-cell pack (56 MJ nominal): about 7 MJ more, at least 0.1 less SoC.
  EXPECT_LT(delayed.soc_landing, early.soc_landing - 0.1);
  EXPECT_LT(delayed.voltage_landing_V, early.voltage_landing_V);
  EXPECT_GT(delayed.soc_landing, 0.0);
  const SimSummary s = sim.summary();
  EXPECT_DOUBLE_EQ(s.min_soc_landing, delayed.soc_landing);
  EXPECT_EQ(s.battery_model.at("evtol"), "pack");
}

TEST(SimBattery, VehicleWithoutPackFallsBackToEnergyCounting) {
  const VehiclePerformance v = vehicle(12000.0, 12000.0, nullptr);
  TrafficSimulator sim = make({arrival("a", 5000.0, 0.9)}, v);
  run(&sim, 1010.0);
  EXPECT_FALSE(sim.find("a")->battery.has_value());
  const AircraftSnapshot s = sim.flyingSnapshots().at(0);
  EXPECT_NEAR(s.state_of_charge, 0.9 - s.record->energy_J / 400e6, 1e-15);
  EXPECT_TRUE(std::isnan(s.battery_voltage_V));
  double soc0 = 0.0, soc0_std = -1.0, v0 = 0.0;
  sim.entryBatteryState(*s.record, &soc0, &soc0_std, &v0);
  EXPECT_DOUBLE_EQ(soc0, 0.9);
  EXPECT_DOUBLE_EQ(soc0_std, 0.0);
  EXPECT_TRUE(std::isnan(v0));
  std::vector<SimEvent> ev;
  sim.assign("a", assignment(1300.0, 1460.0), &ev, nullptr);
  run(&sim, 1500.0);
  const AircraftRecord& a = *sim.find("a");
  ASSERT_EQ(a.status, AircraftStatus::Landed);
  EXPECT_NEAR(a.soc_landing, 0.9 - a.energy_J / 400e6, 1e-15);
  EXPECT_TRUE(std::isnan(a.voltage_landing_V));
  EXPECT_FALSE(a.below_reserve);  // no reserve known
  const SimSummary sum = sim.summary();
  EXPECT_EQ(sum.battery_model.at("evtol"), "energy");
  EXPECT_TRUE(std::isnan(sum.reserve_soc.at("evtol")));
  EXPECT_EQ(sum.end_of_discharge, 0);

  // A pack vehicle whose aircraft has no known initial SoC: no pack state, SoC and voltage unknown.
  const vm::PackParams params = packParams();
  TrafficSimulator unknown = make({arrival("u", 5000.0, std::numeric_limits<double>::quiet_NaN())},
                                  vehicle(12000.0, 12000.0, &params));
  run(&unknown, 1010.0);
  EXPECT_FALSE(unknown.find("u")->battery.has_value());
  EXPECT_TRUE(std::isnan(unknown.flyingSnapshots().at(0).state_of_charge));
  EXPECT_TRUE(std::isnan(unknown.flyingSnapshots().at(0).battery_voltage_V));
}

TEST(SimBattery, LandingBelowReserveIsFlagged) {
  // 12 kW for 460 s on 2000 cells (about 1.8 A per cell) uses about 0.11 of the charge: 0.25 lands below 0.2.
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  TrafficSimulator sim = make({arrival("low", 5000.0, 0.25), arrival("full", 5000.0, 0.9)}, v);
  sim.advance(kStart_s);
  std::vector<SimEvent> ev;
  sim.assign("low", assignment(1300.0, 1460.0), &ev, nullptr);
  sim.assign("full", assignment(1300.0, 1460.0), &ev, nullptr);
  run(&sim, 1500.0);
  const AircraftRecord& low = *sim.find("low");
  const AircraftRecord& full = *sim.find("full");
  ASSERT_EQ(low.status, AircraftStatus::Landed);
  EXPECT_LT(low.soc_landing, 0.2);
  EXPECT_GT(low.soc_landing, 0.1);
  EXPECT_TRUE(low.below_reserve);
  EXPECT_GT(full.soc_landing, 0.2);
  EXPECT_FALSE(full.below_reserve);
  EXPECT_FALSE(low.battery->endOfDischarge());
  const SimSummary s = sim.summary();
  EXPECT_EQ(s.landings_below_reserve, 1);
  EXPECT_EQ(s.below_reserve_ids, std::vector<std::string>{"low"});
  EXPECT_DOUBLE_EQ(s.min_soc_landing, low.soc_landing);
  EXPECT_DOUBLE_EQ(s.reserve_soc.at("evtol"), 0.2);
  const nlohmann::json j = summaryToJson(s);
  EXPECT_EQ(j.at("landings_below_reserve"), 1);
  EXPECT_DOUBLE_EQ(j.at("min_soc_landing").get<double>(), low.soc_landing);
  EXPECT_DOUBLE_EQ(j.at("battery_reserve_soc").at("evtol").get<double>(), 0.2);
  EXPECT_EQ(j.at("battery_model").at("evtol"), "pack");
}

TEST(SimBattery, EndOfDischargeIsRecordedAndTheAircraftKeepsFlying) {
  // 12 kW on 100s2p default cells (about 18 A per cell, 8.6C): the voltage falls below V_EOD within minutes.
  const vm::PackParams params = packParams(100, 2);
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  TrafficSimulator sim = make({arrival("a", 5000.0, 0.9)}, v);
  const std::vector<SimEvent> ev = run(&sim, 1400.0);
  std::vector<SimEvent> eod;
  for (const SimEvent& e : ev)
    if (e.type == SimEvent::Type::EndOfDischarge) eod.push_back(e);
  ASSERT_EQ(eod.size(), 1u);
  const AircraftRecord& a = *sim.find("a");
  EXPECT_TRUE(a.battery->endOfDischarge());
  EXPECT_DOUBLE_EQ(eod[0].time_s, a.battery->endOfDischargeTime_s());
  // simulateCell stops at the same step (dt 1 s), with the same voltage.
  const vm::SimulationResult ref = reference(*v.pack, 0.9, 12000.0, 1e6);
  ASSERT_EQ(ref.reason, vm::StopReason::EndOfDischarge);
  EXPECT_NEAR(a.battery->endOfDischargeTime_s() - kStart_s, ref.t_end_s, 1e-9);
  EXPECT_EQ(a.status, AircraftStatus::Flying);
  EXPECT_DOUBLE_EQ(a.battery->stateOfCharge(), 0.0);
  const double voltage = a.battery->packVoltage_V();
  std::vector<SimEvent> none;
  sim.assign("a", assignment(1600.0, 1760.0), &none, nullptr);
  const std::vector<SimEvent> later = run(&sim, 1800.0);
  for (const SimEvent& e : later) EXPECT_NE(e.type, SimEvent::Type::EndOfDischarge);
  EXPECT_EQ(sim.find("a")->status, AircraftStatus::Landed);
  EXPECT_DOUBLE_EQ(sim.find("a")->soc_landing, 0.0);
  EXPECT_DOUBLE_EQ(sim.find("a")->voltage_landing_V, voltage);  // no more current drawn
  const SimSummary s = sim.summary();
  EXPECT_EQ(s.end_of_discharge, 1);
  EXPECT_EQ(s.end_of_discharge_ids, std::vector<std::string>{"a"});
  EXPECT_EQ(s.landings_below_reserve, 1);
}

TEST(SimBattery, PriorityLandingsCountTheNewestAssignment) {
  const VehiclePerformance v = vehicle(12000.0, 12000.0, nullptr);
  TrafficSimulator sim = make({arrival("p", 5000.0, 0.9), arrival("n", 5000.0, 0.9), arrival("d", 5000.0, 0.9)}, v);
  run(&sim, 1010.0);
  std::vector<SimEvent> ev;
  Assignment first = assignment(1300.0, 1460.0, 1);
  sim.assign("p", first, &ev, nullptr);
  Assignment priority = assignment(1300.0, 1460.0, 2);
  priority.priority = true;
  sim.assign("p", priority, &ev, nullptr);
  Assignment was_priority = assignment(1300.0, 1460.0, 1);
  was_priority.priority = true;
  sim.assign("n", was_priority, &ev, nullptr);
  sim.assign("n", assignment(1300.0, 1460.0, 2), &ev, nullptr);
  // "d" descends on an optimized trajectory from 1020 s: a moved priority RTA is refused (it keeps its
  // slot), yet it is the newest assignment, so its priority counts.
  sim.assign("d", assignment(1300.0, 1460.0, 1), &ev, nullptr);
  ProfileSample top, descending, pad;
  top.time_s = 1010.0, top.x_m = 4750.0, top.z_m = 500.0, top.power_W = 12000.0;
  descending = top, descending.time_s = 1020.0, descending.x_m = 4650.0, descending.phase = Phase::Descent;
  pad = descending, pad.time_s = 1460.0, pad.x_m = 0.0, pad.z_m = 5.0;
  ASSERT_TRUE(sim.setTrajectory("d", FlightProfile({top, descending, pad}, "opt"), 1460.0, nullptr));
  run(&sim, 1030.0);
  Assignment moved = assignment(1450.0, 1610.0, 2);
  moved.priority = true;
  ASSERT_TRUE(sim.assign("d", moved, &ev, nullptr));
  EXPECT_DOUBLE_EQ(sim.find("d")->assignment.rta_s, 1300.0);
  run(&sim, 1500.0);
  ASSERT_EQ(sim.find("d")->status, AircraftStatus::Landed);
  const SimSummary s = sim.summary();
  EXPECT_EQ(s.priority_landings, 2);
  EXPECT_EQ(s.priority_ids, (std::vector<std::string>{"p", "d"}));
}

TEST(SimBattery, CellSpreadIsDeterministicPerSeedAndAircraft) {
  vm::FeasibilityParams f;
  f.capacity_std_fraction = 0.03;
  f.resistance_std_fraction = 0.1;
  const CellSpread a = drawCellSpread(f, 42, "UAM001");
  const CellSpread again = drawCellSpread(f, 42, "UAM001");
  EXPECT_EQ(a.capacity_scale, again.capacity_scale);
  EXPECT_EQ(a.resistance_scale, again.resistance_scale);
  EXPECT_NE(a.capacity_scale, drawCellSpread(f, 42, "UAM002").capacity_scale);
  EXPECT_NE(a.capacity_scale, drawCellSpread(f, 43, "UAM001").capacity_scale);
  EXPECT_NE(a.capacity_scale, 1.0);
  EXPECT_GT(a.capacity_scale, 1.0 - 6 * 0.03);  // within 6 sigma
  EXPECT_LT(a.capacity_scale, 1.0 + 6 * 0.03);
  f.capacity_std_fraction = 0.0;
  f.resistance_std_fraction = 0.0;
  EXPECT_EQ(drawCellSpread(f, 42, "UAM001").capacity_scale, 1.0);
  EXPECT_EQ(drawCellSpread(f, 42, "UAM001").resistance_scale, 1.0);

  // In the sim: the switch gives each aircraft its own cells, the same for a seed and id whatever the
  // other traffic, and changes the landing SoC; off, every pack is nominal.
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  const auto landing = [&](std::vector<Arrival> arrivals, bool spread, std::uint32_t seed, CellSpread* cells) {
    TrafficSimulator sim = make(std::move(arrivals), v, scenario(spread, seed));
    sim.advance(kStart_s);
    std::vector<SimEvent> ev;
    for (const AircraftRecord& r : sim.records()) sim.assign(r.arrival.id, assignment(1300.0, 1460.0), &ev, nullptr);
    run(&sim, 1500.0);
    *cells = sim.find("b")->battery->spread();
    return sim.find("b")->soc_landing;
  };
  CellSpread with_a, alone, other_seed, off;
  const double soc_with_a = landing({arrival("a", 5000.0, 0.9), arrival("b", 5000.0, 0.9)}, true, 42, &with_a);
  const double soc_alone = landing({arrival("b", 5000.0, 0.9)}, true, 42, &alone);
  const double soc_other_seed = landing({arrival("b", 5000.0, 0.9)}, true, 7, &other_seed);
  const double soc_off = landing({arrival("b", 5000.0, 0.9)}, false, 42, &off);
  EXPECT_EQ(with_a.capacity_scale, alone.capacity_scale);
  EXPECT_EQ(with_a.resistance_scale, alone.resistance_scale);
  EXPECT_EQ(soc_with_a, soc_alone);
  EXPECT_NE(alone.capacity_scale, other_seed.capacity_scale);
  EXPECT_NE(soc_alone, soc_other_seed);
  EXPECT_EQ(off.capacity_scale, 1.0);
  EXPECT_EQ(off.resistance_scale, 1.0);
  const CellSpread expected = drawCellSpread(params.feasibility, 42, "b");
  EXPECT_EQ(alone.capacity_scale, expected.capacity_scale);
  EXPECT_NE(soc_alone, soc_off);
}

TEST(SimBattery, SummaryJsonHasTheBatteryKeys) {
  const nlohmann::json j = summaryToJson(SimSummary{});
  for (const char* key : {"landings_below_reserve", "end_of_discharge", "priority_landings", "min_soc_landing",
                          "below_reserve_ids", "end_of_discharge_ids", "priority_ids", "battery_reserve_soc",
                          "battery_model", "diverted"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j.at("min_soc_landing").is_number());  // NaN until dumped (then null)
  EXPECT_NE(j.dump().find("\"min_soc_landing\":null"), std::string::npos);
}

// ---- telemetry and the onboard filter (battery_telemetry.h) ----

namespace {
/// Hovers aircraft "a" (5 km out, SoC 0.9, 12 kW throughout) for @p duration_s in irregular 0.37 s ticks and
/// returns every telemetry sample.
std::vector<BatteryTelemetry> hoverTelemetry(TrafficSimulator* sim, double duration_s) {
  std::vector<BatteryTelemetry> all;
  for (double t = kStart_s; t <= kStart_s + duration_s; t += 0.37) {
    sim->advance(t);
    for (BatteryTelemetry& m : sim->takeTelemetry()) all.push_back(std::move(m));
  }
  return all;
}
}  // namespace

TEST(SimBatteryTelemetry, SamplesThePackOnItsStepGridWithSeededNoise) {
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  TrafficSimulator sim = make({arrival("a", 5000.0, 0.9)}, v);
  const std::vector<BatteryTelemetry> m = hoverTelemetry(&sim, 600.0);
  const AircraftRecord& a = *sim.find("a");
  // one sample at entry, then one per whole second of the pack (1 Hz default)
  ASSERT_EQ(m.size(), static_cast<std::size_t>(a.battery->time_s() - kStart_s) + 1);
  double sum_dv = 0.0, sum_dv2 = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    EXPECT_DOUBLE_EQ(m[k].time_s, kStart_s + static_cast<double>(k));
    ASSERT_EQ(m[k].cell_voltages_V.size(), 100u);
    EXPECT_EQ(m[k].aircraft_id, "a");
    const double v_true = m[k].true_pack_voltage_V / 100.0;
    double pack = 0.0;
    for (double vc : m[k].cell_voltages_V) {
      sum_dv += vc - v_true;
      sum_dv2 += (vc - v_true) * (vc - v_true);
      pack += vc;
      ++n;
    }
    EXPECT_NEAR(m[k].pack_voltage_V, pack, 1e-9);
  }
  // cell-voltage noise: mean 0 and std 0.01 V (60000 draws: std of the mean 4e-5 V, of the std about 0.3 %)
  EXPECT_NEAR(sum_dv / n, 0.0, 2e-4);
  EXPECT_NEAR(std::sqrt(sum_dv2 / n), 0.01, 0.0005);
  // the last sample's truth is the pack now; the current is the pack's over its last step (about 12 kW / 0.9 / V)
  EXPECT_DOUBLE_EQ(m.back().true_soc, a.battery->stateOfCharge());
  EXPECT_NEAR(m.back().true_pack_current_A, 12000.0 / 0.9 / a.battery->packVoltage_V(), 0.5);
  EXPECT_EQ(m.front().true_pack_current_A, 0.0);  // entry: at rest

  // same seed, same numbers; another seed, other noise
  TrafficSimulator again = make({arrival("a", 5000.0, 0.9)}, v);
  const std::vector<BatteryTelemetry> m2 = hoverTelemetry(&again, 600.0);
  ASSERT_EQ(m2.size(), m.size());
  EXPECT_EQ(m2.back().cell_voltages_V, m.back().cell_voltages_V);
  EXPECT_EQ(m2.back().soc_estimate, m.back().soc_estimate);
  TrafficSimulator other = make({arrival("a", 5000.0, 0.9)}, v, scenario(false, 43));
  const std::vector<BatteryTelemetry> m3 = hoverTelemetry(&other, 600.0);
  EXPECT_NE(m3.back().cell_voltages_V, m.back().cell_voltages_V);
  EXPECT_DOUBLE_EQ(m3.back().true_soc, m.back().true_soc);  // the pack itself does not depend on the noise

  // 0.2 Hz: every 5 s
  ScenarioConfig slow = scenario();
  slow.battery_telemetry.rate_hz = 0.2;
  TrafficSimulator s5 = make({arrival("a", 5000.0, 0.9)}, v, slow);
  const std::vector<BatteryTelemetry> m5 = hoverTelemetry(&s5, 600.0);
  ASSERT_GT(m5.size(), 100u);
  for (std::size_t k = 1; k < m5.size(); ++k) EXPECT_DOUBLE_EQ(m5[k].time_s - m5[k - 1].time_s, 5.0);
  // rate 0: no telemetry, and the aircraft reports the truth
  ScenarioConfig off = scenario();
  off.battery_telemetry.rate_hz = 0.0;
  TrafficSimulator s0 = make({arrival("a", 5000.0, 0.9)}, v, off);
  EXPECT_TRUE(hoverTelemetry(&s0, 100.0).empty());
  EXPECT_FALSE(s0.find("a")->monitor.has_value());
  EXPECT_TRUE(s0.flyingSnapshots().at(0).cell_estimate.empty());
  EXPECT_DOUBLE_EQ(s0.flyingSnapshots().at(0).state_of_charge, s0.find("a")->battery->stateOfCharge());
}

TEST(SimBatteryTelemetry, AircraftReportTheirFilterEstimateWhichTracksTheTruth) {
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  ScenarioConfig s = scenario();
  s.battery_telemetry.initial_soc_std = 0.05;  // the guess is drawn 0.05 (1 sigma) around the true 0.9
  TrafficSimulator sim = make({arrival("a", 5000.0, 0.9)}, v, s);
  const std::vector<BatteryTelemetry> m = hoverTelemetry(&sim, 900.0);
  const AircraftRecord& a = *sim.find("a");
  ASSERT_TRUE(a.monitor.has_value());
  ASSERT_TRUE(a.monitor->estimating()) << a.monitor->filterFailure();
  // entry: the filter's first estimate (its guess after one voltage update), which the entry request carries
  double soc0 = 0.0, soc0_std = 0.0, v0 = 0.0;
  vm::InitialCellDistribution cell0;
  sim.entryBatteryState(a, &soc0, &soc0_std, &v0, &cell0);
  ASSERT_EQ(cell0.mean.size(), 8u);
  ASSERT_EQ(cell0.covariance.size(), 64u);
  EXPECT_NO_THROW(vm::validateInitialCellDistribution(cell0));
  EXPECT_DOUBLE_EQ(soc0, m.front().soc_estimate);
  EXPECT_DOUBLE_EQ(soc0_std, m.front().soc_estimate_std);
  EXPECT_GT(soc0_std, 0.0);
  EXPECT_LE(soc0_std, 0.05);
  // after 300 s the estimate is within 0.02 and 3 sigma of the truth at every sample
  int checked = 0;
  for (const BatteryTelemetry& k : m) {
    if (k.time_s < kStart_s + 300.0) continue;
    ASSERT_TRUE(std::isfinite(k.soc_estimate));
    EXPECT_LT(std::fabs(k.soc_estimate - k.true_soc), 0.02) << "t = " << k.time_s - kStart_s;
    EXPECT_LT(std::fabs(k.soc_estimate - k.true_soc), 3.0 * k.soc_estimate_std + 1e-3) << "t = " << k.time_s - kStart_s;
    ++checked;
  }
  EXPECT_GT(checked, 500);
  // the snapshot (every VehicleState) carries the estimate and its std; the truth stays beside it
  const AircraftSnapshot snap = sim.flyingSnapshots().at(0);
  EXPECT_DOUBLE_EQ(snap.state_of_charge, a.monitor->estimate().mean);
  EXPECT_DOUBLE_EQ(snap.state_of_charge_std, a.monitor->estimate().std);
  EXPECT_DOUBLE_EQ(snap.true_state_of_charge, a.battery->stateOfCharge());
  EXPECT_GT(snap.state_of_charge_std, 0.0);
  // and the filter's full cell state for the assessment's Monte Carlo: what the filter holds now
  ASSERT_EQ(snap.cell_estimate.mean.size(), 8u);
  EXPECT_DOUBLE_EQ(snap.cell_estimate.mean[0], a.monitor->cellDistribution().mean[0]);
  EXPECT_EQ(snap.cell_estimate.covariance, a.monitor->cellDistribution().covariance);
  EXPECT_NE(snap.cell_estimate.mean, cell0.mean);

  // landing: the record keeps the estimate at landing beside the true SoC
  std::vector<SimEvent> ev;
  ASSERT_TRUE(sim.assign("a", assignment(kStart_s + 1000.0, kStart_s + 1160.0), &ev, nullptr));
  run(&sim, kStart_s + 1300.0);
  ASSERT_EQ(a.status, AircraftStatus::Landed);
  EXPECT_TRUE(std::isfinite(a.soc_landing_estimate));
  EXPECT_LT(std::fabs(a.soc_landing_estimate - a.soc_landing), 3.0 * a.soc_landing_estimate_std + 1e-3);
}

// An entry time that is not a whole second puts the pack's 1 s grid on values like 1123.456 + k, whose differences
// are 1 s plus round-off (1.0000000000002 s): the filter's prediction still takes steps of at most 1 s and keeps
// estimating over a long flight.
TEST(SimBatteryTelemetry, SampleIntervalsWithRoundOffKeepTheFilterRunning) {
  const vm::PackParams params = packParams();
  const VehiclePerformance v = vehicle(12000.0, 12000.0, &params);
  Arrival a = arrival("a", 5000.0, 0.9);
  a.entry_time_s = 123.456;
  TrafficSimulator sim = make({a}, v);
  std::vector<BatteryTelemetry> m;
  for (double t = kStart_s; t <= kStart_s + 3000.0; t += 0.37) {
    sim.advance(t);
    for (BatteryTelemetry& k : sim.takeTelemetry()) m.push_back(std::move(k));
  }
  ASSERT_GT(m.size(), 1000u);
  const AircraftRecord& rec = *sim.find("a");
  ASSERT_TRUE(rec.monitor.has_value());
  EXPECT_TRUE(rec.monitor->estimating()) << rec.monitor->filterFailure();
  EXPECT_TRUE(std::isfinite(m.back().soc_estimate));
}

TEST(SimBatteryTelemetry, ScenarioBlockIsValidated) {
  BatteryTelemetryParams p;
  EXPECT_NO_THROW(validateBatteryTelemetryParams(p));
  p.rate_hz = 2.0;
  EXPECT_THROW(validateBatteryTelemetryParams(p), std::invalid_argument);
  p = BatteryTelemetryParams{};
  p.voltage_noise_std_V = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validateBatteryTelemetryParams(p), std::invalid_argument);
  p = BatteryTelemetryParams{};
  p.initial_soc_std = 0.6;
  try {
    validateBatteryTelemetryParams(p);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("battery_telemetry.initial_soc_std"), std::string::npos) << e.what();
  }
}
