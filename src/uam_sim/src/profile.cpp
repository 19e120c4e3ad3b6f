#include "uam_sim/profile.h"

#include <algorithm>
#include <cmath>

namespace uam_sim {

FlightProfile::FlightProfile(std::vector<ProfileSample> samples, const std::string& source)
    : samples_(std::move(samples)) {
  if (samples_.empty()) throw ScenarioError(source + ": profile has no samples");
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const ProfileSample& s = samples_[i];
    for (double v : {s.time_s, s.x_m, s.y_m, s.z_m, s.vx_mps, s.vy_mps, s.vz_mps, s.power_W})
      if (!std::isfinite(v)) throw ScenarioError(source + ": sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(s.time_s > samples_[i - 1].time_s))
      throw ScenarioError(source + ": sample " + std::to_string(i) + " does not increase in time");
  }
}

ProfileSample FlightProfile::sample(double t) const {
  if (t <= samples_.front().time_s) return samples_.front();
  if (t >= samples_.back().time_s) return samples_.back();
  const auto hi = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double v, const ProfileSample& s) { return v < s.time_s; });
  const ProfileSample& b = *hi;
  const ProfileSample& a = *(hi - 1);
  const double w = (t - a.time_s) / (b.time_s - a.time_s);
  auto mix = [w](double u, double v) { return u + w * (v - u); };
  ProfileSample s;
  s.time_s = t;
  s.x_m = mix(a.x_m, b.x_m);
  s.y_m = mix(a.y_m, b.y_m);
  s.z_m = mix(a.z_m, b.z_m);
  s.vx_mps = mix(a.vx_mps, b.vx_mps);
  s.vy_mps = mix(a.vy_mps, b.vy_mps);
  s.vz_mps = mix(a.vz_mps, b.vz_mps);
  s.power_W = mix(a.power_W, b.power_W);
  s.phase = a.phase;
  return s;
}

double FlightProfile::energy_J(double from_s, double to_s) const {
  if (samples_.empty() || !(to_s > from_s)) return 0.0;
  double energy = 0.0, t_prev = from_s, p_prev = sample(from_s).power_W;
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t_prev,
                             [](double v, const ProfileSample& k) { return v < k.time_s; });
  for (; it != samples_.end() && it->time_s < to_s; ++it) {
    energy += 0.5 * (p_prev + it->power_W) * (it->time_s - t_prev);
    t_prev = it->time_s;
    p_prev = it->power_W;
  }
  return energy + 0.5 * (p_prev + sample(to_s).power_W) * (to_s - t_prev);
}

double timeToMf1_s(double d, double v, Operations ops, const VertiportConfig& vp) {
  d = std::max(0.0, d);
  if (ops == Operations::Emergent) return d / v;
  const double r = vp.metering_gate_radius_m;
  return d > r ? (d - r) / v + vp.transition_time_s : vp.transition_time_s * d / r;
}

namespace {

double cruisePower(const VehiclePerformance& veh, double speed) {
  return veh.cruise_power_W ? veh.cruise_power_W(speed) : veh.hover_power_W;
}

/// Appends a constant-velocity segment from the last sample to (x, y, z) lasting duration_s.
/// The segment's first sample carries the segment's velocity, so interpolation inside is exact.
void appendLeg(std::vector<ProfileSample>* out, double x, double y, double z, double duration_s, double power_W,
               Phase phase) {
  if (duration_s <= 1e-9) return;
  ProfileSample start = out->back();
  ProfileSample end;
  end.time_s = start.time_s + duration_s;
  end.x_m = x;
  end.y_m = y;
  end.z_m = z;
  end.vx_mps = (x - start.x_m) / duration_s;
  end.vy_mps = (y - start.y_m) / duration_s;
  end.vz_mps = (z - start.z_m) / duration_s;
  end.power_W = power_W;
  end.phase = phase;
  if (out->size() == 1) {  // the profile's first sample already moves with the first leg
    out->front().vx_mps = end.vx_mps;
    out->front().vy_mps = end.vy_mps;
    out->front().vz_mps = end.vz_mps;
    out->front().power_W = power_W;
    out->front().phase = phase;
    start = out->front();
  }
  // Re-label the segment start with this leg's velocity (a tiny time offset keeps time strictly increasing).
  ProfileSample lead = start;
  lead.time_s = start.time_s + std::min(1e-3, 0.5 * duration_s);
  const double w = (lead.time_s - start.time_s) / duration_s;
  lead.x_m += w * (x - start.x_m);
  lead.y_m += w * (y - start.y_m);
  lead.z_m += w * (z - start.z_m);
  lead.vx_mps = end.vx_mps;
  lead.vy_mps = end.vy_mps;
  lead.vz_mps = end.vz_mps;
  lead.power_W = power_W;
  lead.phase = phase;
  out->push_back(lead);
  out->push_back(end);
}

/// Ends the profile at rest: the last leg keeps its velocity until 1 ms before the end.
void restAtEnd(std::vector<ProfileSample>* s) {
  ProfileSample& end = s->back();
  const ProfileSample& prev = (*s)[s->size() - 2];
  const double dt = std::min(1e-3, 0.5 * (end.time_s - prev.time_s));
  ProfileSample tail = end;
  tail.time_s -= dt;
  tail.x_m -= end.vx_mps * dt;
  tail.y_m -= end.vy_mps * dt;
  tail.z_m -= end.vz_mps * dt;
  end.vx_mps = end.vy_mps = end.vz_mps = 0.0;
  s->insert(s->end() - 1, tail);
}

ProfileSample startSample(const FallbackStart& start, const VehiclePerformance& veh) {
  ProfileSample s;
  s.time_s = start.time_s;
  s.x_m = start.x_m;
  s.y_m = start.y_m;
  s.z_m = start.altitude_m;
  s.power_W = cruisePower(veh, veh.cruise_speed_mps);
  s.phase = Phase::Cruise;
  return s;
}

}  // namespace

FallbackPlan buildFallbackProfile(const FallbackStart& start, double pad_x, double pad_y, double rta_s,
                                  double landing_time_s, double mf_alt, const VehiclePerformance& veh) {
  FallbackPlan plan;
  std::vector<ProfileSample> s{startSample(start, veh)};
  const double d = std::hypot(pad_x - start.x_m, pad_y - start.y_m);
  const double available = rta_s - start.time_s;
  double speed = veh.vmo_mps;
  if (d > 1e-6) {
    speed = available > 0.0 ? d / available : veh.vmo_mps;
    speed = std::min(veh.vmo_mps, speed);
    if (speed < veh.min_speed_mps) {
      speed = veh.min_speed_mps;
      plan.hold_s = available - d / speed;
      appendLeg(&s, start.x_m, start.y_m, start.altitude_m, plan.hold_s, veh.hover_power_W, Phase::Hover);
    }
    appendLeg(&s, pad_x, pad_y, start.altitude_m, d / speed, cruisePower(veh, speed), Phase::Cruise);
  } else if (available > 0.0) {
    plan.hold_s = available;  // already above the pad: hover until the RTA
    appendLeg(&s, pad_x, pad_y, start.altitude_m, available, veh.hover_power_W, Phase::Hover);
  }
  plan.cruise_speed_mps = d > 1e-6 ? speed : 0.0;
  plan.mf1_time_s = s.back().time_s;
  const double descent = std::max(veh.descent_time_s, landing_time_s > 0.0 ? landing_time_s - plan.mf1_time_s : 0.0);
  if (start.altitude_m > mf_alt) appendLeg(&s, pad_x, pad_y, mf_alt, descent, veh.hover_power_W, Phase::Descent);
  // Arrive with zero velocity: the final sample is the meter fix at rest.
  if (s.size() == 1) {
    ProfileSample end = s.back();
    end.time_s += 1e-3;
    s.push_back(end);
  }
  restAtEnd(&s);
  plan.landing_time_s = s.back().time_s;
  plan.profile = FlightProfile(std::move(s), "fallback profile");
  return plan;
}

FlightProfile buildNominalProfile(const FallbackStart& start, double pad_x, double pad_y, double hold_until_s,
                                  const VehiclePerformance& veh, double ground_speed_mps) {
  std::vector<ProfileSample> s{startSample(start, veh)};
  const double d = std::hypot(pad_x - start.x_m, pad_y - start.y_m);
  const double ground = ground_speed_mps > 0.0 ? ground_speed_mps : veh.cruise_speed_mps;
  appendLeg(&s, pad_x, pad_y, start.altitude_m, d / ground, cruisePower(veh, veh.cruise_speed_mps), Phase::Cruise);
  const double hold = std::max(1e-3, hold_until_s - s.back().time_s);
  appendLeg(&s, pad_x, pad_y, start.altitude_m, hold, veh.hover_power_W, Phase::Hover);
  restAtEnd(&s);
  return FlightProfile(std::move(s), "nominal profile");
}

}  // namespace uam_sim
