#include "uam_sim/ros_conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uam_sim {

namespace {
constexpr double kMaxRosTime_s = 4294967295.0;
bool finite(double v) { return std::isfinite(v); }
}  // namespace

ros::Time safeRosTime(double t_s) {
  if (!(t_s > 0.0)) return ros::Time(0, 0);
  if (t_s >= kMaxRosTime_s) return ros::Time(static_cast<uint32_t>(kMaxRosTime_s), 0);
  return ros::Time(t_s);
}

std::string badTime(const char* field, double t_s, double now_s, double window_s) {
  if (t_s <= 0.0) return std::string(field) + " is zero";
  if (std::fabs(t_s - now_s) > window_s)
    return std::string(field) + " " + std::to_string(t_s) + " s is more than " + std::to_string(window_s) +
           " s from the current time " + std::to_string(now_s) + " s";
  return "";
}

uam_msgs::VehicleState toVehicleState(const AircraftSnapshot& s) {
  uam_msgs::VehicleState m;
  m.header.stamp = safeRosTime(s.sample.time_s);
  m.header.frame_id = "vertiport";
  m.aircraft_id = s.record->arrival.id;
  m.vehicle_type = s.record->arrival.vehicle_type;
  m.phase = static_cast<uint8_t>(s.sample.phase);
  m.distance_to_go = s.distance_to_go_m;
  m.along_track = s.along_track_m;
  m.altitude = s.sample.z_m;
  m.ground_speed = s.ground_speed_mps;
  m.vertical_speed = s.vertical_speed_mps;
  m.approach_bearing = s.bearing_rad;
  m.position.x = s.sample.x_m;
  m.position.y = s.sample.y_m;
  m.position.z = s.sample.z_m;
  m.velocity.x = s.sample.vx_mps;
  m.velocity.y = s.sample.vy_mps;
  m.velocity.z = s.sample.vz_mps;
  m.power = s.sample.power_W;
  m.energy_used = s.record->energy_J;
  m.state_of_charge = s.state_of_charge;
  m.state_of_charge_std = s.state_of_charge_std;
  m.battery_voltage = s.battery_voltage_V;
  m.battery_cell_state = s.cell_estimate.mean;
  m.battery_cell_state_covariance = s.cell_estimate.covariance;
  return m;
}

uam_msgs::EtaRequest toEtaRequest(const TrafficSimulator& sim, const AircraftRecord& rec, const SimEvent& e) {
  uam_msgs::EtaRequest r;
  r.header.stamp = safeRosTime(e.time_s);
  r.header.frame_id = "vertiport";
  r.aircraft_id = rec.arrival.id;
  r.vehicle_type = rec.arrival.vehicle_type;
  r.vehicle_class = rec.arrival.vehicle_class == AircraftClass::Winged ? uam_msgs::EtaRequest::CLASS_WINGED
                                                                       : uam_msgs::EtaRequest::CLASS_WINGLESS;
  const bool withdraw = e.type == SimEvent::Type::Withdraw;
  const bool commit = e.type == SimEvent::Type::Commit;
  r.action = withdraw ? uam_msgs::EtaRequest::ACTION_WITHDRAW
                      : commit ? uam_msgs::EtaRequest::ACTION_COMMIT : uam_msgs::EtaRequest::ACTION_UPDATE;
  r.eta = safeRosTime(withdraw ? rec.last_eta_s : e.eta_s);
  if (e.latest_s > 0.0) {  // the aircraft's own window (updates); zero = the scheduler computes it
    r.earliest = safeRosTime(e.earliest_s);
    r.latest = safeRosTime(e.latest_s);
  }
  if (commit) {
    r.slot_rta = safeRosTime(e.slot_rta_s);
    r.slot_pad = static_cast<uint32_t>(std::max(0, e.slot_pad));
  }
  r.last_revision = e.last_revision;
  r.state = toVehicleState(sim.snapshotAt(rec, e.time_s));
  if (e.reason == "entered") {  // the entry state exactly (the record may be a tick ahead)
    r.state.energy_used = 0.0;
    uam_vehicle_models::InitialCellDistribution cell;
    sim.entryBatteryState(rec, &r.state.state_of_charge, &r.state.state_of_charge_std, &r.state.battery_voltage,
                          &cell);
    r.state.battery_cell_state = cell.mean;
    r.state.battery_cell_state_covariance = cell.covariance;
  }
  return r;
}

uam_msgs::VehicleState toLandingMessage(const TrafficSimulator& sim, const AircraftRecord& rec, const SimEvent& e) {
  const AircraftSnapshot snap = sim.snapshotAt(rec, e.time_s);
  uam_msgs::VehicleState m = toVehicleState(snap);
  m.state_of_charge = snap.true_state_of_charge;  // the sim's record of the outcome: the pack's truth
  m.state_of_charge_std = 0.0;
  m.battery_cell_state.clear();
  m.battery_cell_state_covariance.clear();
  m.phase = e.type == SimEvent::Type::Landed ? uam_msgs::VehicleState::PHASE_LANDED
                                             : uam_msgs::VehicleState::PHASE_DIVERTED;
  return m;
}

std::string toAssignment(const uam_msgs::RtaAssignment& m, double now_s, double max_time_offset_s, Assignment* a) {
  if (m.aircraft_id.empty()) return "empty aircraft_id";
  if (m.status > uam_msgs::RtaAssignment::STATUS_REJECTED) return "unknown status " + std::to_string(m.status);
  if (m.advisory > uam_msgs::RtaAssignment::ADVISORY_COMMIT_REFUSED)
    return "unknown advisory " + std::to_string(m.advisory);
  a->late = m.status == uam_msgs::RtaAssignment::STATUS_LATE;
  a->withdrawn =
      m.status == uam_msgs::RtaAssignment::STATUS_WITHDRAWN || m.status == uam_msgs::RtaAssignment::STATUS_REJECTED;
  a->rta_s = m.rta.toSec();
  a->landing_time_s = m.landing_time.toSec();
  a->latest_s = m.latest.toSec();
  a->battery_latest = m.latest_source == uam_msgs::RtaAssignment::LATEST_BATTERY;
  if (!a->withdrawn) {
    const double window = max_time_offset_s;
    std::string why = badTime("rta", a->rta_s, now_s, window);
    if (why.empty() && a->landing_time_s != 0.0) why = badTime("landing_time", a->landing_time_s, now_s, window);
    if (why.empty() && a->landing_time_s != 0.0 && a->landing_time_s < a->rta_s) why = "landing_time before rta";
    if (why.empty() && a->latest_s != 0.0) why = badTime("latest", a->latest_s, now_s, window);
    if (why.empty() && !(finite(m.delay) && finite(m.lateness))) why = "delay or lateness is not finite";
    if (!why.empty()) return why;
  }
  a->pad = static_cast<int>(std::min<uint32_t>(m.pad, 1u << 30));
  a->message = m.message;
  a->frozen = m.frozen;
  a->scheduler_epoch = m.scheduler_epoch;
  a->revision = m.revision;
  a->advisory = static_cast<Advisory>(m.advisory);
  a->priority = m.priority;
  return "";
}

std::string checkTrajectory(const uam_msgs::Trajectory4D& m, double now_s, double max_time_offset_s) {
  if (m.aircraft_id.empty()) return "empty aircraft_id";
  const double window = max_time_offset_s;
  std::string why = badTime("header.stamp", m.header.stamp.toSec(), now_s, window);
  if (why.empty()) why = badTime("rta", m.rta.toSec(), now_s, window);
  if (!why.empty()) return why;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const auto& p = m.points[i];
    for (double v : {p.position.x, p.position.y, p.position.z, p.velocity.x, p.velocity.y, p.velocity.z, p.power,
                     p.time_from_start.toSec()})
      if (!finite(v)) return "point " + std::to_string(i) + " has a NaN or Inf value";
    if (std::fabs(p.time_from_start.toSec()) > window) return "point " + std::to_string(i) + " time out of range";
  }
  return "";
}

std::vector<ProfileSample> trajectorySamples(const uam_msgs::Trajectory4D& m) {
  std::vector<ProfileSample> samples;
  samples.reserve(m.points.size());
  const double t0 = m.header.stamp.toSec();
  for (const auto& p : m.points) {
    ProfileSample s;
    s.time_s = t0 + p.time_from_start.toSec();
    s.x_m = p.position.x;
    s.y_m = p.position.y;
    s.z_m = p.position.z;
    s.vx_mps = p.velocity.x;
    s.vy_mps = p.velocity.y;
    s.vz_mps = p.velocity.z;
    s.power_W = p.power;
    s.phase = p.phase >= 1 && p.phase <= 4 ? static_cast<Phase>(p.phase) : Phase::Unknown;
    if (!samples.empty() && s.time_s <= samples.back().time_s) continue;  // duplicate collocation time
    samples.push_back(s);
  }
  return samples;
}

sensor_msgs::BatteryState toBatteryState(const BatteryTelemetry& m, bool truth) {
  constexpr double kKelvinAtZeroCelsius = 273.15;
  sensor_msgs::BatteryState b;
  b.header.stamp = safeRosTime(m.time_s);
  b.header.frame_id = m.aircraft_id;
  b.serial_number = m.aircraft_id;
  b.location = m.vehicle_type;
  b.voltage = static_cast<float>(truth ? m.true_pack_voltage_V : m.pack_voltage_V);
  b.current = static_cast<float>(-(truth ? m.true_pack_current_A : m.pack_current_A));
  b.temperature = static_cast<float>((truth ? m.true_temperature_K : m.temperature_K) - kKelvinAtZeroCelsius);
  b.charge = std::numeric_limits<float>::quiet_NaN();
  b.capacity = b.design_capacity = static_cast<float>(m.capacity_Ah);
  b.percentage = static_cast<float>(truth ? m.true_soc : m.soc_estimate);
  b.power_supply_status = sensor_msgs::BatteryState::POWER_SUPPLY_STATUS_DISCHARGING;
  b.power_supply_health = m.end_of_discharge ? sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_DEAD
                                             : sensor_msgs::BatteryState::POWER_SUPPLY_HEALTH_GOOD;
  b.power_supply_technology = sensor_msgs::BatteryState::POWER_SUPPLY_TECHNOLOGY_LION;
  b.present = true;
  if (!truth) b.cell_voltage.assign(m.cell_voltages_V.begin(), m.cell_voltages_V.end());
  return b;
}

}  // namespace uam_sim
