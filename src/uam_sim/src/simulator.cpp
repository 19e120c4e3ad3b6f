#include "uam_sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace uam_sim {

bool isNewerVersion(std::uint64_t epoch, std::uint32_t revision, std::uint64_t held_epoch,
                    std::uint32_t held_revision) {
  return epoch != held_epoch ? epoch > held_epoch : revision > held_revision;
}

TrafficSimulator::TrafficSimulator(const ScenarioConfig& scenario, std::vector<Arrival> arrivals,
                                   std::map<std::string, VehiclePerformance> vehicles, SimSettings settings)
    : scenario_(scenario), vehicles_(std::move(vehicles)), settings_(settings), now_s_(scenario.start_time_s) {
  for (Arrival& a : arrivals) {
    if (!vehicles_.count(a.vehicle_type))
      throw ScenarioError("aircraft " + a.id + ": no performance data for vehicle type '" + a.vehicle_type + "'");
    AircraftRecord rec;
    rec.arrival = std::move(a);
    const VehiclePerformance& veh = vehicles_.at(rec.arrival.vehicle_type);
    if (veh.pack && std::isfinite(rec.arrival.initial_soc)) {
      const CellSpread spread = scenario_.battery_spread
                                    ? drawCellSpread(veh.pack->params().feasibility, scenario_.seed, rec.arrival.id)
                                    : CellSpread{};
      rec.battery.emplace(veh.pack, rec.arrival.initial_soc, spread,
                          scenario_.start_time_s + rec.arrival.entry_time_s);
      if (scenario_.battery_telemetry.rate_hz > 0.0)
        rec.monitor.emplace(veh.pack, scenario_.battery_telemetry, scenario_.seed, rec.arrival.id,
                            rec.arrival.vehicle_type);
    }
    const double entry_x = rec.arrival.distance_m * std::cos(rec.arrival.bearing_rad);
    const double entry_y = rec.arrival.distance_m * std::sin(rec.arrival.bearing_rad);
    etaGroundSpeed_mps(rec, entry_x, entry_y, scenario_.start_time_s + rec.arrival.entry_time_s, veh.cruise_speed_mps);
    if (scenario_.wind.turbulence)
      rec.gust.emplace(*scenario_.wind.turbulence, records_.size(), scenario_.start_time_s + rec.arrival.entry_time_s);
    records_.push_back(std::move(rec));
  }
}

AircraftRecord* TrafficSimulator::findMutable(const std::string& id) {
  for (AircraftRecord& r : records_)
    if (r.arrival.id == id) return &r;
  return nullptr;
}

const AircraftRecord* TrafficSimulator::find(const std::string& id) const {
  for (const AircraftRecord& r : records_)
    if (r.arrival.id == id) return &r;
  return nullptr;
}

void TrafficSimulator::padPosition(int pad, double* x, double* y) const {
  const VertiportConfig& v = scenario_.vertiport;
  const int p = pad >= 0 && pad < static_cast<int>(v.pad_x_m.size()) ? pad : 0;
  *x = v.pad_x_m[p];
  *y = v.pad_y_m[p];
}

double TrafficSimulator::etaGroundSpeed_mps(const AircraftRecord& rec, double x, double y, double time_s,
                                            double airspeed) const {
  const double d = std::hypot(x, y);
  double end = 0.0;  // distance from the centroid where the cruise of the ETA ends
  if (scenario_.operations == Operations::Expanded) {
    end = scenario_.vertiport.metering_gate_radius_m;
    if (d <= end) return airspeed;  // inside the metering gate the ETA is the transition time alone
  }
  const double f = d > 0.0 ? end / d : 0.0;
  const VehiclePerformance& veh = vehicles_.at(rec.arrival.vehicle_type);
  const double max_ground = veh.vehicle_class == AircraftClass::Wingless ? veh.vmo_mps  // the optimizer's bound
                                                                         : std::numeric_limits<double>::infinity();
  return forecastGroundSpeed_mps(scenario_.wind.forecast.get(), x, y, f * x, f * y, rec.arrival.altitude_m, time_s,
                                 airspeed, rec.arrival.id, max_ground);
}

double TrafficSimulator::predictedEta(const AircraftRecord& rec, bool at_vmo) const {
  const ProfileSample& s = rec.last_sample;
  const VehiclePerformance& veh = vehicles_.at(rec.arrival.vehicle_type);
  const double ground =
      etaGroundSpeed_mps(rec, s.x_m, s.y_m, rec.last_time_s, at_vmo ? veh.vmo_mps : veh.cruise_speed_mps);
  return rec.last_time_s + timeToMf1_s(std::hypot(s.x_m, s.y_m), ground, scenario_.operations, scenario_.vertiport);
}

void TrafficSimulator::planEnergy(AircraftRecord* rec, const FlightProfile& planned) {
  rec->energy_planned_J = rec->energy_J + planned.energy_J(now_s_, planned.endTime());
}

void TrafficSimulator::sampleTelemetry(AircraftRecord* rec) {
  if (!rec->battery || !rec->monitor) return;
  rec->monitor->observeStep(*rec->battery);
  if (rec->monitor->due(*rec->battery)) telemetry_.push_back(rec->monitor->measure(*rec->battery));
}

std::vector<BatteryTelemetry> TrafficSimulator::takeTelemetry() {
  std::vector<BatteryTelemetry> out;
  out.swap(telemetry_);
  return out;
}

void TrafficSimulator::integrateTo(AircraftRecord* rec, double t, bool exact) {
  if (rec->battery) {
    const FlightProfile& profile = rec->profile;
    rec->battery->advance(t, [&profile](double time_s) { return profile.sample(time_s).power_W; }, exact,
                          [this, rec](const AircraftBattery&) { sampleTelemetry(rec); });
  }
  if (t <= rec->last_time_s) return;
  rec->energy_J += rec->profile.energy_J(rec->last_time_s, t);
  rec->last_sample = rec->profile.sample(t);
  rec->last_time_s = t;
}

void TrafficSimulator::divert(AircraftRecord* rec, const std::string& reason, std::vector<SimEvent>* events) {
  integrateTo(rec, rec->last_time_s, true);
  rec->status = AircraftStatus::Diverted;
  rec->divert_time_s = now_s_;
  rec->divert_reason = reason;
  rec->last_sample.phase = Phase::Diverted;
  SimEvent withdraw{SimEvent::Type::Withdraw, rec->arrival.id, now_s_, 0.0, reason};
  withdraw.last_revision = rec->held_revision;
  events->push_back(withdraw);
  events->push_back({SimEvent::Type::Diverted, rec->arrival.id, now_s_, 0.0, reason});
}

std::vector<SimEvent> TrafficSimulator::advance(double t) {
  std::vector<SimEvent> events;
  t = std::max(t, now_s_);
  for (AircraftRecord& rec : records_) {
    const VehiclePerformance& veh = vehicles_.at(rec.arrival.vehicle_type);
    const double entry = scenario_.start_time_s + rec.arrival.entry_time_s;
    if (rec.status == AircraftStatus::Pending && entry <= t) {
      FallbackStart start{entry, rec.arrival.distance_m * std::cos(rec.arrival.bearing_rad),
                          rec.arrival.distance_m * std::sin(rec.arrival.bearing_rad), rec.arrival.altitude_m};
      const double ground = etaGroundSpeed_mps(rec, start.x_m, start.y_m, entry, veh.cruise_speed_mps);
      const double hold_until = entry + rec.arrival.distance_m / ground + settings_.rta_wait_timeout_s;
      rec.profile = buildNominalProfile(start, 0.0, 0.0, hold_until, veh,
                                        scenario_.wind.forecast ? ground : 0.0);
      rec.status = AircraftStatus::Flying;
      rec.last_sample = rec.profile.sample(entry);
      rec.last_time_s = entry;
      rec.energy_planned_J = rec.profile.energy_J(entry, rec.profile.endTime());
      sampleTelemetry(&rec);  // the first measurement starts the onboard filter at entry
      rec.first_eta_s = rec.last_eta_s = predictedEta(rec);
      rec.last_eta_time_s = entry;
      SimEvent e{SimEvent::Type::EtaRequest, rec.arrival.id, entry, rec.first_eta_s, "entered"};
      e.last_revision = rec.held_revision;
      events.push_back(e);
    }
    if (rec.status != AircraftStatus::Flying) continue;

    const bool landing_profile = rec.source != ProfileSource::Nominal;
    if (landing_profile && rec.profile.endTime() <= t) {
      integrateTo(&rec, rec.profile.endTime(), true);
      rec.status = AircraftStatus::Landed;
      rec.landing_time_s = rec.profile.endTime();
      rec.last_sample.phase = Phase::Landed;
      batteryState(rec, &rec.soc_landing, &rec.voltage_landing_V);
      if (rec.monitor && rec.monitor->estimating()) {
        rec.soc_landing_estimate = rec.monitor->estimate().mean;
        rec.soc_landing_estimate_std = rec.monitor->estimate().std;
      }
      rec.below_reserve = rec.soc_landing < veh.reserve_soc;
      if (rec.has_assignment) rec.mf1_arrival_error_s = rec.mf1_time_s - rec.assignment.rta_s;
      events.push_back({SimEvent::Type::Landed, rec.arrival.id, rec.landing_time_s, 0.0, ""});
      continue;
    }
    integrateTo(&rec, t);
    if (!landing_profile) {
      if (rec.profile.endTime() <= t) {
        const double saved = now_s_;
        now_s_ = t;
        divert(&rec, "no RTA received within rta_wait_timeout_s", &events);
        now_s_ = saved;
        continue;
      }
      const double eta = predictedEta(rec);
      if (std::fabs(eta - rec.last_eta_s) > settings_.eta_update_threshold_s) {
        rec.last_eta_s = eta;
        rec.last_eta_time_s = t;
        SimEvent e{SimEvent::Type::EtaRequest, rec.arrival.id, t, eta, "updated"};
        e.last_revision = rec.held_revision;
        events.push_back(e);
      }
    } else if (rec.has_assignment && !rec.assignment.frozen && !rec.assignment.withdrawn &&
               rec.last_sample.phase == Phase::Descent &&
               std::fabs(rec.committed_rta_s - rec.assignment.rta_s) > settings_.rta_match_tolerance_s) {
      // The descent began before the scheduler froze the slot (an optimized trajectory may descend
      // long before its RTA at MF1): from now on the aircraft cannot take another slot, so it commits
      // to it once before the scheduler can move it.
      rec.committed_rta_s = rec.assignment.rta_s;
      events.push_back(commitEvent(rec, t, "descending: committed to its slot"));
    } else if (settings_.eta_update_period_s > 0.0 && rec.has_assignment && !rec.assignment.frozen &&
               rec.last_sample.phase != Phase::Descent && t - rec.last_eta_time_s >= settings_.eta_update_period_s &&
               std::hypot(rec.last_sample.x_m, rec.last_sample.y_m) > scenario_.vertiport.pad_zone_radius_m) {
      // Updated ETA with the aircraft's own window: earliest from flying at VMO from here, latest kept
      // from the first assignment. An aircraft that can no longer make its latest time keeps its
      // (LATE) assignment instead: no update, so the window never turns inside out.
      rec.last_eta_time_s = t;
      if (rec.latest_s <= 0.0 || predictedEta(rec, true) <= rec.latest_s) {
        rec.last_eta_s = predictedEta(rec);
        events.push_back(etaUpdateEvent(rec, t, "updated"));
      }
    }
  }
  for (AircraftRecord& rec : records_)
    if (rec.status != AircraftStatus::Pending && rec.battery && rec.battery->endOfDischarge() &&
        !rec.end_of_discharge_reported) {
      rec.end_of_discharge_reported = true;
      SimEvent e{SimEvent::Type::EndOfDischarge, rec.arrival.id, rec.battery->endOfDischargeTime_s(), 0.0,
                 "pack voltage below V_EOD"};
      e.last_revision = rec.held_revision;
      events.push_back(e);
    }
  now_s_ = t;
  return events;
}

nlohmann::json summaryToJson(const SimSummary& s) {
  nlohmann::json results = nlohmann::json::object();
  for (const AircraftResult& r : s.results)
    results[r.id] = {{"mf1_arrival_error_s", r.mf1_arrival_error_s},
                     {"energy_planned_J", r.energy_planned_J},
                     {"energy_flown_J", r.energy_flown_J}};
  return {{"aircraft", s.aircraft},
          {"landed", s.landed},
          {"diverted", s.diverted},
          {"late", s.late},
          {"not_finished", s.pending},
          {"landed_on_optimized_trajectory", s.optimized},
          {"landed_on_fallback", s.landed_on_fallback},
          {"flew_fallback", s.flew_fallback},
          {"makespan_s", s.makespan_s},
          {"mean_delay_s", s.mean_delay_s},
          {"max_delay_s", s.max_delay_s},
          {"total_energy_J", s.total_energy_J},
          {"late_ids", s.late_ids},
          {"diverted_ids", s.diverted_ids},
          {"optimized_ids", s.optimized_ids},
          {"go_arounds", s.go_arounds},
          {"landings_below_reserve", s.landings_below_reserve},
          {"end_of_discharge", s.end_of_discharge},
          {"priority_landings", s.priority_landings},
          {"min_soc_landing", s.min_soc_landing},
          {"below_reserve_ids", s.below_reserve_ids},
          {"end_of_discharge_ids", s.end_of_discharge_ids},
          {"priority_ids", s.priority_ids},
          {"battery_reserve_soc", s.reserve_soc},
          {"battery_model", s.battery_model},
          {"aircraft_results", results},
          {"mean_abs_mf1_arrival_error_s", s.mean_abs_mf1_arrival_error_s},
          {"max_abs_mf1_arrival_error_s", s.max_abs_mf1_arrival_error_s},
          {"mean_abs_energy_error_J", s.mean_abs_energy_error_J},
          {"max_abs_energy_error_J", s.max_abs_energy_error_J}};
}

bool TrafficSimulator::isNewer(const std::string& id, const Assignment& a) const {
  const AircraftRecord* rec = find(id);
  return rec && rec->status == AircraftStatus::Flying &&
         isNewerVersion(a.scheduler_epoch, a.revision, rec->held_epoch, rec->held_revision);
}

bool TrafficSimulator::assign(const std::string& id, const Assignment& a, std::vector<SimEvent>* events,
                              std::string* why) {
  AircraftRecord* rec = findMutable(id);
  if (!rec) {
    if (why) *why = "unknown aircraft";
    return false;
  }
  if (rec->status != AircraftStatus::Flying) {
    if (why) *why = rec->status == AircraftStatus::Pending ? "not yet entered" : "already landed or diverted";
    return false;
  }
  if (!isNewerVersion(a.scheduler_epoch, a.revision, rec->held_epoch, rec->held_revision)) {
    ++rec->stale_assignments;
    if (why)
      *why = "stale: epoch " + std::to_string(a.scheduler_epoch) + " revision " + std::to_string(a.revision) +
             ", holds epoch " + std::to_string(rec->held_epoch) + " revision " + std::to_string(rec->held_revision);
    return false;
  }
  ++rec->assignments_received;
  rec->held_epoch = a.scheduler_epoch;
  rec->held_revision = a.revision;
  rec->priority = a.priority;
  const bool descending = rec->has_assignment && rec->last_sample.phase == Phase::Descent;
  const bool moved = std::fabs(a.rta_s - rec->assignment.rta_s) > settings_.rta_match_tolerance_s;
  const bool go_around = descending && !a.withdrawn && moved && a.advisory == Advisory::CommitRefused;
  if (descending && !a.withdrawn && moved && !go_around) {
    // Committed to its descent: it cannot take the new slot. Keep the slot it flies and commit to it
    // again, once per refused RTA, so both agree again.
    if (std::fabs(rec->reasserted_against_rta_s - a.rta_s) > settings_.rta_match_tolerance_s) {
      rec->reasserted_against_rta_s = a.rta_s;
      events->push_back(commitEvent(*rec, now_s_, "descending: keeps its slot"));
    }
    return true;
  }
  rec->has_assignment = true;
  if (rec->latest_s <= 0.0 && a.latest_s > 0.0 && !a.withdrawn) rec->latest_s = a.latest_s;
  rec->assignment = a;
  if (a.withdrawn) {
    divert(rec, "scheduler: " + a.message, events);
    return true;
  }
  if (a.late && settings_.divert_late) {
    divert(rec, "LATE assignment (divert_late): " + a.message, events);
    return true;
  }
  if (a.late && a.battery_latest && settings_.divert_battery_late) {
    divert(rec, "LATE past the battery's latest time (divert_battery_late): " + a.message, events);
    return true;
  }
  if (go_around) {
    // Another aircraft committed to this slot first: leave the descent for the new slot.
    ++rec->go_arounds;
    rec->committed_rta_s = 0.0;
    flyFallback(rec, a);
    return true;
  }
  // Keep an optimized trajectory that already meets this RTA; never re-plan once descending.
  if (rec->source == ProfileSource::Optimized && matchesAssignment(rec->trajectory_rta_s, a)) return true;
  if (rec->last_sample.phase == Phase::Descent) return true;
  flyFallback(rec, a);
  return true;
}

void TrafficSimulator::flyFallback(AircraftRecord* rec, const Assignment& a) {
  const VehiclePerformance& veh = vehicles_.at(rec->arrival.vehicle_type);
  double px, py;
  padPosition(a.pad, &px, &py);
  integrateTo(rec, now_s_, true);
  const FallbackStart start{now_s_, rec->last_sample.x_m, rec->last_sample.y_m, rec->last_sample.z_m};
  FallbackPlan plan = buildFallbackProfile(start, px, py, a.rta_s, a.landing_time_s,
                                           scenario_.vertiport.meter_fix_altitude_m, veh);
  rec->profile = std::move(plan.profile);
  rec->mf1_time_s = plan.mf1_time_s;
  planEnergy(rec, rec->profile);
  rec->source = ProfileSource::Fallback;
  rec->flew_fallback = true;
  rec->last_sample = rec->profile.sample(now_s_);
}

SimEvent TrafficSimulator::commitEvent(const AircraftRecord& rec, double time_s, const std::string& reason) const {
  SimEvent e{SimEvent::Type::Commit, rec.arrival.id, time_s, rec.assignment.rta_s, reason};
  e.slot_rta_s = rec.assignment.rta_s;
  e.slot_pad = rec.assignment.pad;
  e.last_revision = rec.held_revision;
  return e;
}

SimEvent TrafficSimulator::etaUpdateEvent(const AircraftRecord& rec, double time_s, const std::string& reason) const {
  SimEvent e{SimEvent::Type::EtaRequest, rec.arrival.id, time_s, predictedEta(rec), reason};
  const double earliest = predictedEta(rec, true);
  if (rec.latest_s > 0.0 && earliest <= rec.latest_s) {
    e.earliest_s = earliest;
    e.latest_s = rec.latest_s;
  }
  e.last_revision = rec.held_revision;
  return e;
}

std::vector<SimEvent> TrafficSimulator::reannounce(double time_s) const {
  std::vector<SimEvent> events;
  for (const AircraftRecord& rec : records_) {
    if (rec.status != AircraftStatus::Flying) continue;
    const bool holds_slot = rec.has_assignment && !rec.assignment.withdrawn;
    if (holds_slot && (rec.assignment.frozen || rec.last_sample.phase == Phase::Descent))
      events.push_back(commitEvent(rec, time_s, "re-announced: keeps its slot"));
    else
      events.push_back(etaUpdateEvent(rec, time_s, "re-announced"));
  }
  return events;
}

bool TrafficSimulator::matchesAssignment(double rta, const Assignment& a) const {
  const double tol = settings_.rta_match_tolerance_s;
  return std::fabs(rta - a.rta_s) <= tol || (a.landing_time_s > 0.0 && std::fabs(rta - a.landing_time_s) <= tol);
}

bool TrafficSimulator::setTrajectory(const std::string& id, const FlightProfile& traj, double traj_rta,
                                     std::string* why) {
  AircraftRecord* rec = findMutable(id);
  if (!rec || rec->status != AircraftStatus::Flying) {
    if (why) *why = !rec ? "unknown aircraft" : "not flying (pending, landed or diverted)";
    return false;
  }
  if (traj.empty() || traj.endTime() <= now_s_) {
    if (why) *why = "trajectory ends before the current time";
    return false;
  }
  if (rec->has_assignment && !matchesAssignment(traj_rta, rec->assignment)) {
    if (why) *why = "stale: planned for RTA " + std::to_string(traj_rta) + ", current RTA " +
                    std::to_string(rec->assignment.rta_s);
    return false;
  }
  ++rec->trajectories_received;
  integrateTo(rec, now_s_, true);
  planEnergy(rec, traj);
  const double mf1_plan_time = rec->has_assignment ? rec->assignment.rta_s : traj_rta;
  if (scenario_.wind.calm()) {
    rec->profile = traj;
    if (mf1_plan_time >= now_s_ && mf1_plan_time <= traj.endTime()) rec->mf1_time_s = mf1_plan_time;
  } else {
    WindFlight flight = flyPlanInWind(traj, now_s_, mf1_plan_time, scenario_.wind.forecast.get(),
                                      scenario_.wind.truth.get(), rec->gust ? &*rec->gust : nullptr);
    rec->profile = std::move(flight.profile);
    if (std::isfinite(flight.mf1_time_s)) rec->mf1_time_s = flight.mf1_time_s;
  }
  rec->source = ProfileSource::Optimized;
  rec->trajectory_rta_s = traj_rta;
  rec->last_sample = rec->profile.sample(now_s_);
  return true;
}

bool TrafficSimulator::finished() const {
  return std::all_of(records_.begin(), records_.end(), [](const AircraftRecord& r) {
    return r.status == AircraftStatus::Landed || r.status == AircraftStatus::Diverted;
  });
}

AircraftSnapshot TrafficSimulator::snapshotAt(const AircraftRecord& r, double time_s) const {
  AircraftSnapshot s;
  s.record = &r;
  s.sample = r.status == AircraftStatus::Flying && time_s != r.last_time_s ? r.profile.sample(time_s) : r.last_sample;
  s.sample.time_s = time_s;
  s.distance_to_go_m = std::hypot(s.sample.x_m, s.sample.y_m);
  s.along_track_m = r.arrival.distance_m - s.distance_to_go_m;
  s.ground_speed_mps = std::hypot(s.sample.vx_mps, s.sample.vy_mps);
  s.vertical_speed_mps = s.sample.vz_mps;
  s.bearing_rad = s.distance_to_go_m > 1.0 ? std::atan2(s.sample.y_m, s.sample.x_m) : r.arrival.bearing_rad;
  batteryState(r, &s.true_state_of_charge, &s.battery_voltage_V);
  reportedStateOfCharge(r, s.true_state_of_charge, &s.state_of_charge, &s.state_of_charge_std);
  if (r.monitor) s.cell_estimate = r.monitor->cellDistribution();
  return s;
}

void TrafficSimulator::reportedStateOfCharge(const AircraftRecord& r, double true_soc, double* soc,
                                             double* soc_std) const {
  if (r.monitor && r.monitor->estimating() && r.monitor->measurements() > 0) {
    *soc = r.monitor->estimate().mean;
    *soc_std = r.monitor->estimate().std;
    return;
  }
  if (r.monitor && !r.monitor->filterFailure().empty()) {  // its filter stopped: the aircraft no longer knows
    *soc = *soc_std = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  *soc = true_soc;
  *soc_std = 0.0;
}

void TrafficSimulator::entryBatteryState(const AircraftRecord& r, double* soc, double* soc_std, double* voltage_V,
                                         uam_vehicle_models::InitialCellDistribution* cell) const {
  *soc_std = 0.0;
  if (cell) *cell = r.monitor ? r.monitor->entryCellDistribution() : uam_vehicle_models::InitialCellDistribution{};
  if (r.battery) {
    *soc = r.battery->initialStateOfCharge();
    *voltage_V = r.battery->initialPackVoltage_V();
    if (r.monitor && r.monitor->estimating() && r.monitor->measurements() > 0) {
      *soc = r.monitor->entryEstimate().mean;
      *soc_std = r.monitor->entryEstimate().std;
    }
    return;
  }
  const bool known = vehicles_.at(r.arrival.vehicle_type).battery_capacity_J > 0.0 && std::isfinite(r.arrival.initial_soc);
  *soc = known ? r.arrival.initial_soc : std::numeric_limits<double>::quiet_NaN();
  *voltage_V = std::numeric_limits<double>::quiet_NaN();
}

void TrafficSimulator::batteryState(const AircraftRecord& r, double* soc, double* voltage_V) const {
  if (r.battery) {
    *soc = r.battery->stateOfCharge();
    *voltage_V = r.battery->packVoltage_V();
    return;
  }
  const double cap = vehicles_.at(r.arrival.vehicle_type).battery_capacity_J;
  *soc = cap > 0.0 && std::isfinite(r.arrival.initial_soc) ? r.arrival.initial_soc - r.energy_J / cap
                                                           : std::numeric_limits<double>::quiet_NaN();
  *voltage_V = std::numeric_limits<double>::quiet_NaN();
}

std::vector<AircraftSnapshot> TrafficSimulator::flyingSnapshots() const {
  std::vector<AircraftSnapshot> out;
  for (const AircraftRecord& r : records_)
    if (r.status == AircraftStatus::Flying) out.push_back(snapshotAt(r, r.last_time_s));
  return out;
}

SimSummary TrafficSimulator::summary() const {
  SimSummary s;
  s.aircraft = static_cast<int>(records_.size());
  double delay_sum = 0.0;
  int assigned = 0;
  for (const AircraftRecord& r : records_) {
    s.total_energy_J += r.energy_J;
    if (r.status != AircraftStatus::Pending && r.battery && r.battery->endOfDischarge()) {
      ++s.end_of_discharge;
      s.end_of_discharge_ids.push_back(r.arrival.id);
    }
    if (r.status == AircraftStatus::Landed) {
      ++s.landed;
      if (r.below_reserve) {
        ++s.landings_below_reserve;
        s.below_reserve_ids.push_back(r.arrival.id);
      }
      if (r.priority) {
        ++s.priority_landings;
        s.priority_ids.push_back(r.arrival.id);
      }
      if (std::isfinite(r.soc_landing))
        s.min_soc_landing = std::isfinite(s.min_soc_landing) ? std::min(s.min_soc_landing, r.soc_landing) : r.soc_landing;
      s.makespan_s = std::max(s.makespan_s, r.landing_time_s - scenario_.start_time_s);
      if (r.source == ProfileSource::Optimized) {
        ++s.optimized;
        s.optimized_ids.push_back(r.arrival.id);
      }
      if (r.source == ProfileSource::Fallback) ++s.landed_on_fallback;
      s.results.push_back({r.arrival.id, r.mf1_arrival_error_s, r.energy_planned_J, r.energy_J});
    }
    if (r.status == AircraftStatus::Diverted) {
      ++s.diverted;
      s.diverted_ids.push_back(r.arrival.id);
    }
    if (r.status == AircraftStatus::Pending || r.status == AircraftStatus::Flying) ++s.pending;
    if (r.flew_fallback) ++s.flew_fallback;
    s.go_arounds += r.go_arounds;
    if (r.has_assignment && !r.assignment.withdrawn) {
      const double delay = r.assignment.rta_s - r.first_eta_s;
      delay_sum += delay;
      s.max_delay_s = assigned == 0 ? delay : std::max(s.max_delay_s, delay);
      ++assigned;
      if (r.assignment.late) {
        ++s.late;
        s.late_ids.push_back(r.arrival.id);
      }
    }
  }
  s.mean_delay_s = assigned ? delay_sum / assigned : 0.0;
  double error_sum = 0.0, energy_sum = 0.0;
  int errors = 0;
  for (const AircraftResult& r : s.results) {
    const double energy = std::fabs(r.energy_flown_J - r.energy_planned_J);
    energy_sum += energy;
    s.max_abs_energy_error_J = std::isfinite(s.max_abs_energy_error_J) ? std::max(s.max_abs_energy_error_J, energy) : energy;
    if (!std::isfinite(r.mf1_arrival_error_s)) continue;
    const double error = std::fabs(r.mf1_arrival_error_s);
    error_sum += error;
    s.max_abs_mf1_arrival_error_s = errors ? std::max(s.max_abs_mf1_arrival_error_s, error) : error;
    ++errors;
  }
  if (!s.results.empty()) s.mean_abs_energy_error_J = energy_sum / s.results.size();
  if (errors) s.mean_abs_mf1_arrival_error_s = error_sum / errors;
  for (const auto& [type, veh] : vehicles_) {
    s.reserve_soc[type] = veh.reserve_soc;
    s.battery_model[type] = veh.pack ? "pack" : veh.battery_capacity_J > 0.0 ? "energy" : "none";
  }
  return s;
}

}  // namespace uam_sim
