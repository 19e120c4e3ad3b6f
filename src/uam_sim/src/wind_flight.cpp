#include "uam_sim/wind_flight.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace uam_sim {

namespace vm = uam_vehicle_models;

namespace {
constexpr double kEtaPiece_m = 500.0;

/// Rate d tau / d t of @p plan at plan time @p tau_s flown at time @p t_s. The planned ground speed and track
/// are those of the plan's segment from tau on (its positions are what is flown, interpolated linearly).
double progressRate(const FlightProfile& plan, double tau_s, double t_s, const vm::WindField* forecast,
                    const vm::WindField* truth, GustSeries* gust) {
  const auto& samples = plan.samples();
  auto hi = std::upper_bound(samples.begin(), samples.end(), tau_s,
                             [](double v, const ProfileSample& k) { return v < k.time_s; });
  if (hi == samples.begin() || hi == samples.end()) return 1.0;
  const ProfileSample& a = *(hi - 1);
  const ProfileSample& b = *hi;
  if (a.phase == Phase::Transition || a.phase == Phase::Hover) return 1.0;  // flown over the ground
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  const double g = std::hypot(dx, dy) / (b.time_s - a.time_s);
  if (g <= kMinGroundSpeed_mps) return 1.0;
  const Eigen::Vector3d track(dx / std::hypot(dx, dy), dy / std::hypot(dx, dy), 0.0);
  const ProfileSample p = plan.sample(tau_s);
  const double w_forecast = forecast ? forecast->windAt(p.x_m, p.y_m, p.z_m, tau_s).dot(track) : 0.0;
  Eigen::Vector3d w_true = truth ? truth->windAt(p.x_m, p.y_m, p.z_m, t_s) : Eigen::Vector3d::Zero();
  if (gust) w_true += gust->at(t_s);
  return std::max(kMinPlanProgress, 1.0 + (w_true.dot(track) - w_forecast) / g);
}
}  // namespace

double forecastGroundSpeed_mps(const vm::WindField* forecast, double x0, double y0, double x1, double y1, double h,
                               double t, double airspeed, const std::string& aircraft_id, double max_ground) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  if (!forecast || length <= 0.0) return airspeed;
  const double bearing = std::atan2(y1 - y0, x1 - x0);
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / kEtaPiece_m)));
  const double piece = length / pieces;
  double time = 0.0;
  bool windy = false;
  for (int i = 0; i < pieces; ++i) {
    const double f = (i + 0.5) / pieces;
    const double x = x0 + f * (x1 - x0), y = y0 + f * (y1 - y0);
    const double tailwind = vm::alongTrack_mps(*forecast, x, y, h, t, bearing);
    const double ground = std::min(airspeed + tailwind, max_ground);
    if (!(ground > kMinGroundSpeed_mps)) {
      std::ostringstream msg;
      msg << "aircraft " << aircraft_id << ": ground speed " << ground << " m/s <= " << kMinGroundSpeed_mps
          << " m/s in the forecast wind at (" << x << ", " << y << ", " << h << ") m (airspeed " << airspeed
          << " m/s, tailwind " << tailwind << " m/s): it cannot reach the vertiport";
      throw ScenarioError(msg.str());
    }
    windy = windy || ground != airspeed;
    time += piece / ground;
  }
  return windy ? length / time : airspeed;
}

GustSeries::GustSeries(const vm::TurbulenceParams& params, std::uint64_t stream, double start_s)
    : process_(std::make_shared<vm::CalmWind>(), params, stream), bias_mps_(params.bias_mps), start_s_(start_s) {}

Eigen::Vector3d GustSeries::at(double t) {
  const double k = std::max(0.0, (t - start_s_) / kWindFlightStep_s);
  const std::size_t lo = static_cast<std::size_t>(std::floor(k));
  while (grid_.size() < lo + 2) grid_.push_back(process_.advance(start_s_ + grid_.size() * kWindFlightStep_s));
  const double w = k - static_cast<double>(lo);
  return bias_mps_ + (1.0 - w) * grid_[lo] + w * grid_[lo + 1];
}

WindFlight flyPlanInWind(const FlightProfile& plan, double start_s, double mf1_plan_time_s,
                         const vm::WindField* forecast, const vm::WindField* truth, GustSeries* gust) {
  WindFlight out;
  const double end = plan.endTime();
  std::vector<double> stops;  // plan times every step ends on
  for (const ProfileSample& s : plan.samples())
    if (s.time_s > start_s) stops.push_back(s.time_s);
  if (mf1_plan_time_s > start_s && mf1_plan_time_s < end) stops.push_back(mf1_plan_time_s);
  std::sort(stops.begin(), stops.end());
  std::vector<ProfileSample> flown;
  double tau = std::max(start_s, plan.startTime()), t = tau;
  if (mf1_plan_time_s == tau) out.mf1_time_s = t;
  auto emit = [&flown](ProfileSample s, double time_s, double rate) {
    s.time_s = time_s;
    s.vx_mps *= rate;
    s.vy_mps *= rate;
    s.vz_mps *= rate;
    if (!flown.empty() && !(time_s > flown.back().time_s)) flown.pop_back();
    flown.push_back(s);
  };
  std::size_t next = 0;
  while (tau < end) {
    while (next < stops.size() && stops[next] <= tau) ++next;
    const ProfileSample p = plan.sample(tau);
    const double rate = progressRate(plan, tau, t, forecast, truth, gust);
    emit(p, t, rate);
    const double stop = next < stops.size() ? stops[next] : end;
    const double to_stop_s = (stop - tau) / rate;
    if (to_stop_s <= kWindFlightStep_s) {
      t += to_stop_s;
      tau = stop;
      if (stop == mf1_plan_time_s) out.mf1_time_s = t;
    } else {
      t += kWindFlightStep_s;
      tau += rate * kWindFlightStep_s;
    }
  }
  emit(plan.sample(end), t, 1.0);
  if (flown.size() < 2) {  // nothing left to fly: the plan's end at rest
    ProfileSample last = flown.back();
    last.time_s += 1e-3;
    flown.push_back(last);
  }
  out.profile = FlightProfile(std::move(flown), "plan flown in the wind");
  return out;
}

}  // namespace uam_sim
