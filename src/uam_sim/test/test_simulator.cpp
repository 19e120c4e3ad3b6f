// The ROS-free simulator with a scripted scheduler.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "uam_sim/simulator.h"
#include "sim_test_vehicle.h"

using namespace uam_sim;

namespace {
VehiclePerformance ehang() { return uam_sim_test::simpleEhang(); }

ScenarioConfig scenario() {
  ScenarioConfig s;
  s.start_time_s = 1000.0;
  layoutPads(&s.vertiport);
  return s;
}

/// A profile sample at time t [s], along-track x [m] (y = 0), altitude z [m], phase and power [W].
ProfileSample at(double t, double x, double z, Phase phase = Phase::Cruise, double power_W = 0.0) {
  ProfileSample p;
  p.time_s = t;
  p.x_m = x;
  p.z_m = z;
  p.phase = phase;
  p.power_W = power_W;
  return p;
}

Arrival arrival(const std::string& id, double entry, double distance) {
  Arrival a;
  a.id = id;
  a.vehicle_type = "ehang184";
  a.entry_time_s = entry;
  a.distance_m = distance;
  a.altitude_m = 500.0;
  a.bearing_rad = 0.0;
  a.initial_soc = 0.9;
  return a;
}

TrafficSimulator make(std::vector<Arrival> arrivals, SimSettings settings = {}) {
  return TrafficSimulator(scenario(), std::move(arrivals), {{"ehang184", ehang()}}, settings);
}

int count(const std::vector<SimEvent>& ev, SimEvent::Type type) {
  int n = 0;
  for (const SimEvent& e : ev) n += e.type == type;
  return n;
}
/// Aircraft "a" entered at 1000 s, 5 km out, assigned RTA 1300 s / landing 1460 s, flown to 1010 s.
Assignment assignedAt1010(TrafficSimulator* sim) {
  sim->advance(1000.0);
  Assignment as;
  as.rta_s = 1300.0;
  as.landing_time_s = 1460.0;
  as.revision = 1;
  std::vector<SimEvent> ev;
  sim->assign("a", as, &ev, nullptr);
  sim->advance(1010.0);
  return as;
}

/// The same assignment as @p a with the next revision (the scheduler sends it again).
Assignment nextRevision(Assignment a) {
  ++a.revision;
  return a;
}

std::vector<SimEvent> ofType(const std::vector<SimEvent>& ev, SimEvent::Type type) {
  std::vector<SimEvent> out;
  for (const SimEvent& e : ev)
    if (e.type == type) out.push_back(e);
  return out;
}
}  // namespace

TEST(Simulator, RequestsEtaOnEntryAndLandsOnTheRta) {
  TrafficSimulator sim = make({arrival("a", 10.0, 10000.0), arrival("b", 50.0, 5000.0)});
  auto ev = sim.advance(1005.0);
  EXPECT_TRUE(ev.empty());
  ev = sim.advance(1011.0);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].type, SimEvent::Type::EtaRequest);
  EXPECT_EQ(ev[0].aircraft_id, "a");
  EXPECT_DOUBLE_EQ(ev[0].time_s, 1010.0);         // the entry time, not the tick
  EXPECT_DOUBLE_EQ(ev[0].eta_s, 1010.0 + 400.0);  // 10 km at 25 m/s
  ASSERT_EQ(sim.flyingSnapshots().size(), 1u);
  EXPECT_NEAR(sim.flyingSnapshots()[0].distance_to_go_m, 10000.0 - 25.0, 1e-6);

  Assignment as;
  as.rta_s = 1500.0;
  as.revision = 1;
  std::vector<SimEvent> none;
  ASSERT_TRUE(sim.assign("a", as, &none, nullptr));
  EXPECT_TRUE(none.empty());
  std::string why;
  EXPECT_FALSE(sim.assign("b", as, &none, &why));  // not entered yet
  EXPECT_EQ(why, "not yet entered");
  EXPECT_FALSE(sim.assign("zzz", as, &none, &why));

  int landed = 0;
  double landing = 0.0;
  for (double t = 1012.0; t <= 1800.0 && landed == 0; t += 1.0)
    for (const SimEvent& e : sim.advance(t))
      if (e.type == SimEvent::Type::Landed && e.aircraft_id == "a") {
        ++landed;
        landing = e.time_s;
      }
  EXPECT_EQ(landed, 1);
  EXPECT_NEAR(landing, 1500.0 + 160.0, 1e-6);  // MF1 at the RTA, then the fastest descent
  const AircraftRecord* a = sim.find("a");
  EXPECT_TRUE(a->flew_fallback);
  // Energy: 1 s nominal cruise (40 kW) + cruise to MF1 (40 kW) + 160 s descent (36 kW); tolerance 0.1 kJ.
  EXPECT_NEAR(a->energy_J, 40000.0 * 490.0 + 36000.0 * 160.0, 100.0);
  EXPECT_FALSE(sim.finished());  // b still flying
}

TEST(Simulator, DivertsWithoutRtaAfterTimeoutAndWithdraws) {
  SimSettings settings;
  settings.rta_wait_timeout_s = 100.0;
  settings.eta_update_threshold_s = 10.0;
  TrafficSimulator sim = make({arrival("a", 0.0, 2500.0)}, settings);
  std::vector<SimEvent> all;
  for (double t = 1000.0; t <= 1300.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t)) all.push_back(e);
  EXPECT_EQ(count(all, SimEvent::Type::Withdraw), 1);
  EXPECT_EQ(count(all, SimEvent::Type::Diverted), 1);
  EXPECT_TRUE(sim.finished());
  EXPECT_EQ(sim.summary().diverted, 1);
  // Holding at MF1 (from 1100 s): the predicted ETA stays "now", so updates come every threshold (10 s).
  EXPECT_GE(count(all, SimEvent::Type::EtaRequest), 1 + 8);
}

TEST(Simulator, ReannouncesEtaPeriodicallyUntilFrozen) {
  SimSettings settings;
  settings.eta_update_period_s = 60.0;
  TrafficSimulator sim = make({arrival("a", 0.0, 10000.0)}, settings);
  sim.advance(1000.0);
  Assignment as;
  as.rta_s = 1500.0;  // 10 km in 500 s: 20 m/s instead of the nominal 25 m/s
  as.revision = 1;
  std::vector<SimEvent> ev;
  sim.assign("a", as, &ev, nullptr);
  std::vector<SimEvent> updates;
  for (double t = 1001.0; t <= 1200.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t))
      if (e.type == SimEvent::Type::EtaRequest) updates.push_back(e);
  ASSERT_EQ(updates.size(), 3u);  // at 1060, 1120, 1180 s
  EXPECT_DOUBLE_EQ(updates[0].time_s, 1060.0);
  // Nominal ETA from the current position: 1060 + (10000 - 20 * 60) / 25 s (1e-6 s: interpolation rounding).
  EXPECT_NEAR(updates[0].eta_s, 1060.0 + (10000.0 - 1200.0) / 25.0, 1e-6);
  EXPECT_DOUBLE_EQ(updates[0].latest_s, 0.0);  // no latest time known yet: the scheduler computes the window
  EXPECT_DOUBLE_EQ(sim.find("a")->latest_s, 0.0);
  as.frozen = true;
  as.latest_s = 2400.0;
  as.revision = 2;
  sim.assign("a", as, &ev, nullptr);
  EXPECT_DOUBLE_EQ(sim.find("a")->latest_s, 2400.0);  // kept from the first assignment that gives one
  as.latest_s = 2600.0;
  as.revision = 3;
  sim.assign("a", as, &ev, nullptr);
  EXPECT_DOUBLE_EQ(sim.find("a")->latest_s, 2400.0);
  as.frozen = false;  // unfrozen again: updates carry earliest (at VMO 33 m/s) and the kept latest
  as.revision = 4;
  sim.assign("a", as, &ev, nullptr);
  std::vector<SimEvent> windowed;
  for (double t = 1401.0; t <= 1470.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t))
      if (e.type == SimEvent::Type::EtaRequest) windowed.push_back(e);
  ASSERT_EQ(windowed.size(), 2u);  // overdue at 1401 s, then 60 s later
  EXPECT_DOUBLE_EQ(windowed[0].time_s, 1401.0);
  EXPECT_DOUBLE_EQ(windowed[1].time_s, 1461.0);
  const double d = 10000.0 - 20.0 * (windowed[0].time_s - 1000.0);
  EXPECT_NEAR(windowed[0].earliest_s, windowed[0].time_s + d / 33.0, 1e-6);
  EXPECT_DOUBLE_EQ(windowed[0].latest_s, 2400.0);
  int after_freeze = 0;
  for (double t = 1201.0; t <= 1400.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t)) after_freeze += e.type == SimEvent::Type::EtaRequest;
  EXPECT_EQ(after_freeze, 0);
}

TEST(Simulator, LateAssignmentLandsLateOrDiverts) {
  Assignment late;
  late.rta_s = 1900.0;
  late.late = true;
  late.revision = 1;
  {
    TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)});
    sim.advance(1000.0);
    std::vector<SimEvent> ev;
    ASSERT_TRUE(sim.assign("a", late, &ev, nullptr));
    for (double t = 1000.0; t <= 2200.0; t += 5.0) sim.advance(t);
    EXPECT_TRUE(sim.finished());
    const SimSummary s = sim.summary();
    EXPECT_EQ(s.landed, 1);
    EXPECT_EQ(s.late, 1);
    ASSERT_EQ(s.late_ids.size(), 1u);
    EXPECT_NEAR(s.mean_delay_s, 1900.0 - (1000.0 + 200.0), 1e-9);
  }
  {
    SimSettings settings;
    settings.divert_late = true;
    TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)}, settings);
    sim.advance(1000.0);
    std::vector<SimEvent> ev;
    ASSERT_TRUE(sim.assign("a", late, &ev, nullptr));
    EXPECT_EQ(count(ev, SimEvent::Type::Withdraw), 1);
    EXPECT_TRUE(sim.finished());
  }
  // LATE past the battery's latest time: diverted by default (divert_battery_late), landed late without it
  Assignment battery_late = late;
  battery_late.battery_latest = true;
  for (const bool divert : {true, false}) {
    SimSettings settings;
    settings.divert_battery_late = divert;
    TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)}, settings);
    sim.advance(1000.0);
    std::vector<SimEvent> ev;
    ASSERT_TRUE(sim.assign("a", battery_late, &ev, nullptr));
    for (double t = 1000.0; t <= 2200.0; t += 5.0) sim.advance(t);
    EXPECT_TRUE(sim.finished());
    EXPECT_EQ(sim.summary().diverted, divert ? 1 : 0);
    EXPECT_EQ(sim.summary().landed, divert ? 0 : 1);
    if (divert) EXPECT_NE(sim.find("a")->divert_reason.find("battery"), std::string::npos);
  }
}

TEST(Simulator, OptimizedTrajectoryReplacesFallbackAndIsKeptOnSameRta) {
  TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)});
  const Assignment as = assignedAt1010(&sim);
  std::vector<SimEvent> ev;
  // A straight-in trajectory from (4750, 0, 500) at 1010 s to the meter fix at 1460 s.
  const std::vector<ProfileSample> pts = {at(1010.0, 4750.0, 500.0, Phase::Cruise, 30000.0),
                                         at(1460.0, 0.0, 5.0, Phase::Cruise, 30000.0)};
  std::string stale;
  EXPECT_FALSE(sim.setTrajectory("a", FlightProfile(pts, "old"), 1250.0, &stale));  // planned for another RTA
  EXPECT_EQ(stale.rfind("stale", 0), 0u) << stale;
  ASSERT_TRUE(sim.setTrajectory("a", FlightProfile(pts, "opt"), 1460.0, nullptr));  // RTA read as the landing
  ASSERT_TRUE(sim.assign("a", nextRevision(as), &ev, nullptr));  // same RTA again: keeps the optimized profile
  EXPECT_EQ(sim.find("a")->source, ProfileSource::Optimized);
  double landing = 0.0;
  for (double t = 1011.0; t <= 1600.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t))
      if (e.type == SimEvent::Type::Landed) landing = e.time_s;
  EXPECT_DOUBLE_EQ(landing, 1460.0);
  const SimSummary s = sim.summary();
  EXPECT_EQ(s.optimized, 1);
  EXPECT_EQ(s.optimized_ids, std::vector<std::string>{"a"});
  EXPECT_EQ(s.flew_fallback, 1);
  EXPECT_NEAR(s.makespan_s, 460.0, 1e-9);
  std::string why;
  EXPECT_FALSE(sim.setTrajectory("a", FlightProfile(pts, "late"), 1460.0, &why));  // landed
}

TEST(Simulator, DescendingAircraftKeepsItsSlotAndReassertsItOnce) {
  TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)});
  const Assignment as = assignedAt1010(&sim);
  std::vector<SimEvent> ev;
  // An optimized trajectory that is descending from 1020 s on (top of descent right after the start).
  const std::vector<ProfileSample> pts = {at(1010.0, 4750.0, 500.0), at(1020.0, 4650.0, 495.0, Phase::Descent),
                                         at(1460.0, 0.0, 5.0, Phase::Descent)};
  ASSERT_TRUE(sim.setTrajectory("a", FlightProfile(pts, "opt"), 1460.0, nullptr));
  // The descent begins while the slot is not frozen: one commit to the slot says so.
  std::vector<SimEvent> requests;
  for (double t = 1011.0; t <= 1100.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t)) requests.push_back(e);
  const std::vector<SimEvent> pins = ofType(requests, SimEvent::Type::Commit);
  ASSERT_EQ(pins.size(), 1u);
  EXPECT_TRUE(ofType(requests, SimEvent::Type::EtaRequest).empty());
  EXPECT_DOUBLE_EQ(pins[0].time_s, 1020.0);
  EXPECT_DOUBLE_EQ(pins[0].slot_rta_s, 1300.0);
  EXPECT_EQ(pins[0].slot_pad, 0);
  EXPECT_EQ(pins[0].last_revision, 1u);

  Assignment moved = nextRevision(as);  // the scheduler moves the aircraft 150 s later anyway
  moved.rta_s = 1450.0;
  moved.landing_time_s = 1610.0;
  ev.clear();
  ASSERT_TRUE(sim.assign("a", moved, &ev, nullptr));
  ASSERT_EQ(ev.size(), 1u);  // it cannot take the new slot and says so: a commit to its own
  EXPECT_EQ(ev[0].type, SimEvent::Type::Commit);
  EXPECT_DOUBLE_EQ(ev[0].eta_s, 1300.0);
  EXPECT_DOUBLE_EQ(ev[0].slot_rta_s, 1300.0);
  EXPECT_EQ(ev[0].last_revision, 2u);
  EXPECT_DOUBLE_EQ(sim.find("a")->assignment.rta_s, 1300.0);
  EXPECT_EQ(sim.find("a")->source, ProfileSource::Optimized);
  ev.clear();
  ASSERT_TRUE(sim.assign("a", nextRevision(moved), &ev, nullptr));  // the same move again: no second request
  EXPECT_TRUE(ev.empty());
  Assignment agreed = as;  // the scheduler agrees again
  agreed.revision = 4;
  ASSERT_TRUE(sim.assign("a", agreed, &ev, nullptr));
  EXPECT_TRUE(ev.empty());

  double landing = 0.0;
  for (double t = 1101.0; t <= 1700.0 && landing == 0.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t))
      if (e.type == SimEvent::Type::Landed) landing = e.time_s;
  EXPECT_DOUBLE_EQ(landing, 1460.0);  // the slot it flew, not the one it could not take
}

TEST(Simulator, DescentOfAnUnfrozenSlotIsAnnouncedOnceAFrozenOneIsNot) {
  for (const bool frozen : {false, true}) {
    SimSettings no_updates;
    no_updates.eta_update_period_s = 0.0;  // only the announcement of the descent is an ETA request here
    TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)}, no_updates);
    sim.advance(1000.0);
    Assignment as;  // fallback: level to MF1 at 1300 s, then the descent
    as.rta_s = 1300.0;
    as.landing_time_s = 1460.0;
    as.frozen = frozen;
    as.revision = 1;
    std::vector<SimEvent> ev;
    ASSERT_TRUE(sim.assign("a", as, &ev, nullptr));
    std::vector<SimEvent> requests;
    for (double t = 1001.0; t <= 1500.0; t += 1.0)
      for (const SimEvent& e : sim.advance(t))
        if (e.type == SimEvent::Type::EtaRequest || e.type == SimEvent::Type::Commit) requests.push_back(e);
    if (frozen) {
      EXPECT_TRUE(requests.empty());
    } else {
      ASSERT_EQ(requests.size(), 1u);
      EXPECT_EQ(requests[0].type, SimEvent::Type::Commit);
      EXPECT_NEAR(requests[0].time_s, 1300.0, 1.0 + 1e-9);  // the first tick in the descent (1 s ticks)
      EXPECT_DOUBLE_EQ(requests[0].slot_rta_s, 1300.0);
      EXPECT_DOUBLE_EQ(requests[0].earliest_s, 0.0);  // no window: the commit carries the slot
      EXPECT_DOUBLE_EQ(requests[0].latest_s, 0.0);
    }
  }
}

TEST(Simulator, UnknownVehicleTypeIsAnError) {
  Arrival a = arrival("a", 0.0, 5000.0);
  a.vehicle_type = "zeppelin";
  EXPECT_THROW(make({a}), ScenarioError);
}

TEST(Simulator, StaleAssignmentIsIgnored) {
  TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)});
  sim.advance(1000.0);
  Assignment held;
  held.rta_s = 1300.0;
  held.scheduler_epoch = 7;
  held.revision = 2;
  std::vector<SimEvent> ev;
  ASSERT_TRUE(sim.assign("a", held, &ev, nullptr));
  Assignment older = held;  // an earlier revision delivered late
  older.revision = 1;
  older.rta_s = 1400.0;
  std::string why;
  EXPECT_FALSE(sim.isNewer("a", older));
  EXPECT_FALSE(sim.assign("a", older, &ev, &why));
  EXPECT_EQ(why.rfind("stale", 0), 0u) << why;
  Assignment same = held;  // the same revision again (/uam/rta and /uam/schedule both carry it)
  same.rta_s = 1400.0;
  EXPECT_FALSE(sim.assign("a", same, &ev, &why));
  Assignment old_epoch = held;  // a larger revision of an older scheduler instance
  old_epoch.scheduler_epoch = 6;
  old_epoch.revision = 9;
  old_epoch.rta_s = 1400.0;
  EXPECT_FALSE(sim.assign("a", old_epoch, &ev, &why));
  EXPECT_TRUE(ev.empty());
  EXPECT_DOUBLE_EQ(sim.find("a")->assignment.rta_s, 1300.0);
  EXPECT_EQ(sim.find("a")->stale_assignments, 3);
  EXPECT_EQ(sim.find("a")->assignments_received, 1);

  Assignment restarted = held;  // a restarted scheduler: newer epoch, its revision counts on from ours
  restarted.scheduler_epoch = 8;
  restarted.revision = 1;
  restarted.rta_s = 1350.0;
  EXPECT_TRUE(sim.isNewer("a", restarted));
  ASSERT_TRUE(sim.assign("a", restarted, &ev, nullptr));
  EXPECT_DOUBLE_EQ(sim.find("a")->assignment.rta_s, 1350.0);
  EXPECT_EQ(sim.find("a")->held_epoch, 8u);
  EXPECT_EQ(sim.find("a")->held_revision, 1u);
  const std::vector<SimEvent> re = sim.reannounce(1000.0);
  ASSERT_EQ(re.size(), 1u);
  EXPECT_EQ(re[0].last_revision, 1u);  // requests carry the revision the aircraft holds
}

TEST(Simulator, ReannouncementCommitsFrozenAndDescendingSlotsAndUpdatesTheOthers) {
  SimSettings no_updates;
  no_updates.eta_update_period_s = 0.0;
  TrafficSimulator sim = make({arrival("frozen", 0.0, 5000.0), arrival("windowed", 0.0, 10000.0),
                               arrival("unassigned", 0.0, 10000.0), arrival("descending", 0.0, 5000.0),
                               arrival("pending", 500.0, 5000.0), arrival("diverted", 0.0, 5000.0)},
                              no_updates);
  sim.advance(1000.0);
  std::vector<SimEvent> ev;
  Assignment frozen;
  frozen.rta_s = 1300.0;
  frozen.landing_time_s = 1460.0;
  frozen.frozen = true;
  frozen.revision = 3;
  ASSERT_TRUE(sim.assign("frozen", frozen, &ev, nullptr));
  Assignment windowed;
  windowed.rta_s = 1500.0;  // 10 km in 500 s: 20 m/s
  windowed.latest_s = 2400.0;
  windowed.revision = 1;
  ASSERT_TRUE(sim.assign("windowed", windowed, &ev, nullptr));
  Assignment descending = frozen;
  descending.frozen = false;
  descending.revision = 2;
  ASSERT_TRUE(sim.assign("descending", descending, &ev, nullptr));
  const std::vector<ProfileSample> pts = {at(1000.0, 5000.0, 500.0), at(1020.0, 4900.0, 495.0, Phase::Descent),
                                         at(1460.0, 0.0, 5.0, Phase::Descent)};
  ASSERT_TRUE(sim.setTrajectory("descending", FlightProfile(pts, "opt"), 1460.0, nullptr));
  Assignment withdrawn;
  withdrawn.withdrawn = true;
  withdrawn.revision = 1;
  ASSERT_TRUE(sim.assign("diverted", withdrawn, &ev, nullptr));
  for (double t = 1001.0; t <= 1030.0; t += 1.0) sim.advance(t);

  const std::vector<SimEvent> re = sim.reannounce(1030.0);
  std::map<std::string, SimEvent> by_id;
  for (const SimEvent& e : re) by_id.emplace(e.aircraft_id, e);
  ASSERT_EQ(re.size(), 4u);  // every flying aircraft once; the pending and the diverted one say nothing
  ASSERT_EQ(by_id.size(), 4u);
  const SimEvent& f = by_id.at("frozen");
  EXPECT_EQ(f.type, SimEvent::Type::Commit);
  EXPECT_DOUBLE_EQ(f.slot_rta_s, 1300.0);
  EXPECT_EQ(f.slot_pad, 0);
  EXPECT_EQ(f.last_revision, 3u);
  EXPECT_DOUBLE_EQ(f.time_s, 1030.0);
  const SimEvent& d = by_id.at("descending");
  EXPECT_EQ(d.type, SimEvent::Type::Commit);
  EXPECT_DOUBLE_EQ(d.slot_rta_s, 1300.0);
  EXPECT_EQ(d.last_revision, 2u);
  const SimEvent& w = by_id.at("windowed");  // current ETA (nominal 25 m/s) and its window (VMO 33 m/s, latest)
  EXPECT_EQ(w.type, SimEvent::Type::EtaRequest);
  const double w_to_go = 10000.0 - 20.0 * 30.0;
  EXPECT_NEAR(w.eta_s, 1030.0 + w_to_go / 25.0, 1e-6);
  EXPECT_NEAR(w.earliest_s, 1030.0 + w_to_go / 33.0, 1e-6);
  EXPECT_DOUBLE_EQ(w.latest_s, 2400.0);
  EXPECT_EQ(w.last_revision, 1u);
  const SimEvent& u = by_id.at("unassigned");  // nominal cruise: ETA only, the scheduler computes the window
  EXPECT_EQ(u.type, SimEvent::Type::EtaRequest);
  EXPECT_NEAR(u.eta_s, 1030.0 + (10000.0 - 25.0 * 30.0) / 25.0, 1e-6);
  EXPECT_DOUBLE_EQ(u.latest_s, 0.0);
  EXPECT_EQ(u.last_revision, 0u);
}

TEST(Simulator, RefusedCommitLeavesTheDescentForTheNewSlot) {
  TrafficSimulator sim = make({arrival("a", 0.0, 5000.0)});
  const Assignment as = assignedAt1010(&sim);
  const std::vector<ProfileSample> pts = {at(1010.0, 4750.0, 500.0), at(1020.0, 4650.0, 495.0, Phase::Descent),
                                         at(1460.0, 0.0, 5.0, Phase::Descent)};
  ASSERT_TRUE(sim.setTrajectory("a", FlightProfile(pts, "opt"), 1460.0, nullptr));
  for (double t = 1011.0; t <= 1030.0; t += 1.0) sim.advance(t);
  ASSERT_EQ(sim.find("a")->last_sample.phase, Phase::Descent);

  Assignment refused = nextRevision(as);  // another aircraft committed to 1300 s first
  refused.rta_s = 1450.0;
  refused.landing_time_s = 1610.0;
  refused.advisory = Advisory::CommitRefused;
  std::vector<SimEvent> ev;
  ASSERT_TRUE(sim.assign("a", refused, &ev, nullptr));
  EXPECT_TRUE(ev.empty());  // no re-asserted commit
  const AircraftRecord* a = sim.find("a");
  EXPECT_DOUBLE_EQ(a->assignment.rta_s, 1450.0);
  EXPECT_EQ(a->source, ProfileSource::Fallback);
  EXPECT_NE(a->last_sample.phase, Phase::Descent);
  EXPECT_EQ(a->go_arounds, 1);
  EXPECT_NEAR(a->last_sample.x_m, 4650.0 - 4650.0 * 10.0 / 440.0, 1e-6);  // from its current state

  std::vector<SimEvent> commits;
  double landing = 0.0;
  for (double t = 1031.0; t <= 1700.0 && landing == 0.0; t += 1.0)
    for (const SimEvent& e : sim.advance(t)) {
      if (e.type == SimEvent::Type::Commit) commits.push_back(e);
      if (e.type == SimEvent::Type::Landed) landing = e.time_s;
    }
  EXPECT_NEAR(landing, 1610.0, 1e-6);  // the new slot's landing
  ASSERT_EQ(commits.size(), 1u);       // its new descent (unfrozen slot) commits to the new slot
  EXPECT_DOUBLE_EQ(commits[0].slot_rta_s, 1450.0);
  EXPECT_EQ(sim.summary().go_arounds, 1);
}

TEST(Simulator, SummaryJsonIsValidWithNanAndControlCharacters) {
  SimSummary s;
  s.aircraft = 2;
  s.mean_delay_s = std::numeric_limits<double>::quiet_NaN();
  s.total_energy_J = std::numeric_limits<double>::infinity();
  s.late_ids = {"line\nbreak", "quote\"back\\slash\ttab"};
  const std::string text = summaryToJson(s).dump();
  const nlohmann::json parsed = nlohmann::json::parse(text);  // throws on invalid JSON
  EXPECT_TRUE(parsed.at("mean_delay_s").is_null());
  EXPECT_TRUE(parsed.at("total_energy_J").is_null());
  EXPECT_EQ(parsed.at("aircraft"), 2);
  EXPECT_EQ(parsed.at("late_ids").at(0), "line\nbreak");
  EXPECT_EQ(parsed.at("late_ids").at(1), "quote\"back\\slash\ttab");
}
