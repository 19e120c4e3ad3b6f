// Decision-step route planner in wind (route_mdp.h; Taye & Wei, upper layer; docs/lateral_route.md "MDP planner").
#include <uam_trajopt/route_mdp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSimStep_s = 1.0;           // forward-simulation step of a rollout [s]
constexpr double kDestinationUnit_m = 1000.0;  // the destination reward decays per this distance [m]
// the energy term counts w_E per 0.1 % of the straight calm route's energy (route energy estimate: flown + rollout +
// the energy-per-distance model to go)
constexpr double kEnergyUnits = 1000.0;

void require(bool ok, const std::string& field, const std::string& what)
{
  if (!ok)
    throw std::invalid_argument("route planner: " + field + " " + what);
}

struct Aircraft
{
  Eigen::Vector2d p;
  double v = 0.0, psi = 0.0;
};

/// Position of an earlier route at time t (linear between its samples; held at its last sample).
Eigen::Vector2d positionAt(const MdpRoute& r, double t)
{
  const auto& s = r.samples;
  if (s.empty())
    return Eigen::Vector2d(kInf, kInf);
  if (t <= s.front().t)
    return Eigen::Vector2d(s.front().x, s.front().y);
  for (std::size_t k = 1; k < s.size(); ++k)
    if (t <= s[k].t)
    {
      const double a = (t - s[k - 1].t) / std::max(1e-9, s[k].t - s[k - 1].t);
      return Eigen::Vector2d(s[k - 1].x + a * (s[k].x - s[k - 1].x), s[k - 1].y + a * (s[k].y - s[k - 1].y));
    }
  return Eigen::Vector2d(s.back().x, s.back().y);
}

/// True if segments ab and cd cross.
bool segmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d)
{
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

/// Shortest ground distance to the fix around the no-fly zones (each zone grown by the margin): a visibility graph
/// over the corners of the grown zones (circles as circumscribed 16-gons), distances to the fix by Dijkstra once;
/// a query joins the point to every corner (and the fix) it sees. The energy-to-go of the planner uses it.
class DistanceToGo
{
public:
  DistanceToGo(const NoFlyZones& zones, double margin_m, const Eigen::Vector2d& fix) : fix_(fix)
  {
    const int sides = 16;
    for (const NoFlyCircle& c : zones.circles)
    {
      std::vector<Eigen::Vector2d> poly;
      const double r = (c.radius_m + margin_m) / std::cos(M_PI / sides) * 1.01;  // circumscribed, a little out
      for (int k = 0; k < sides; ++k)
        poly.emplace_back(c.center_x_m + r * std::cos(2.0 * M_PI * k / sides),
                          c.center_y_m + r * std::sin(2.0 * M_PI * k / sides));
      polygons_.push_back(poly);
    }
    for (const NoFlyPolygon& z : zones.polygons)
    {
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const auto& v : z.vertices_m)
        centre += v / static_cast<double>(z.vertices_m.size());
      std::vector<Eigen::Vector2d> poly;
      for (const auto& v : z.vertices_m)  // each corner moved out along its direction from the centre
        poly.push_back(v + (v - centre).normalized() * (margin_m * 1.5 + 1.0));
      polygons_.push_back(poly);
    }
    for (const auto& poly : polygons_)
    {
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      for (const auto& v : poly)
        centre += v / static_cast<double>(poly.size());
      double inner = kInf;
      for (const auto& v : poly)
        inner = std::min(inner, (v - centre).norm());
      centres_.push_back(centre);
      inner_radii_.push_back(inner);
      for (const auto& v : poly)
        nodes_.push_back(v);
    }
    // Dijkstra from the fix over the visible node pairs
    const std::size_t n = nodes_.size();
    to_fix_.assign(n, kInf);
    std::vector<bool> done(n, false);
    for (std::size_t i = 0; i < n; ++i)
      if (visible(nodes_[i], fix_))
        to_fix_[i] = (nodes_[i] - fix_).norm();
    for (std::size_t it = 0; it < n; ++it)
    {
      std::size_t u = n;
      for (std::size_t i = 0; i < n; ++i)
        if (!done[i] && std::isfinite(to_fix_[i]) && (u == n || to_fix_[i] < to_fix_[u]))
          u = i;
      if (u == n)
        break;
      done[u] = true;
      for (std::size_t v = 0; v < n; ++v)
        if (!done[v] && visible(nodes_[u], nodes_[v]))
          to_fix_[v] = std::min(to_fix_[v], to_fix_[u] + (nodes_[u] - nodes_[v]).norm());
    }
  }

  /// Shortest distance from p to the fix [m]; the straight line when no zone is in the way.
  double operator()(const Eigen::Vector2d& p) const
  {
    if (visible(p, fix_))
      return (p - fix_).norm();
    double best = kInf;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (std::isfinite(to_fix_[i]) && visible(p, nodes_[i]))
        best = std::min(best, (p - nodes_[i]).norm() + to_fix_[i]);
    return std::isfinite(best) ? best : (p - fix_).norm();
  }

private:
  /// True if segment ab crosses no grown zone's interior (touching a corner is allowed).
  bool visible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const
  {
    for (std::size_t z = 0; z < polygons_.size(); ++z)
    {
      const auto& poly = polygons_[z];
      const std::size_t m = poly.size();
      for (std::size_t k = 0; k < m; ++k)
      {
        const Eigen::Vector2d& c = poly[k];
        const Eigen::Vector2d& d = poly[(k + 1) % m];
        if ((c - a).norm() < 1e-6 || (c - b).norm() < 1e-6 || (d - a).norm() < 1e-6 || (d - b).norm() < 1e-6)
          continue;
        if (segmentsCross(a, b, c, d))
          return false;
      }
      // a segment between two corners of one polygon through its inside (a diagonal)
      if (segmentDistance_m(centres_[z], a, b) < 0.5 * inner_radii_[z])
        return false;
    }
    return true;
  }

  Eigen::Vector2d fix_;
  std::vector<std::vector<Eigen::Vector2d>> polygons_;
  std::vector<Eigen::Vector2d> centres_;  ///< per grown zone
  std::vector<double> inner_radii_;       ///< per grown zone: its centre's distance to the nearest corner [m]
  std::vector<Eigen::Vector2d> nodes_;
  std::vector<double> to_fix_;
};

double wrap(double a)
{
  while (a > M_PI)
    a -= 2.0 * M_PI;
  while (a < -M_PI)
    a += 2.0 * M_PI;
  return a;
}
}  // namespace

MdpRoute planMdpRoute(const um::MultirotorModel& model, const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m,
                      const HorizontalWindField& wind_in, const NoFlyZones& zones, const std::vector<MdpRoute>& earlier,
                      const LateralRouteOptions& o, const RouteMdpParams& q)
{
  const auto cpu_start = std::chrono::steady_clock::now();
  require(from_m.allFinite() && to_m.allFinite(), "from/to", "must be finite");
  const double distance = (to_m - from_m).norm();
  require(distance >= 1.0, "from/to", "must be at least 1 m apart");
  require(q.decision_step_s > 0.0 && q.horizon_s >= q.decision_step_s, "decision_step_s/horizon_s",
          "must satisfy 0 < decision step <= horizon");
  require(q.turn_rate_levels >= 1 && q.turn_rate_levels % 2 == 1, "turn_rate_levels", "must be odd and >= 1");
  require(q.speed_levels >= 1 && q.speed_levels % 2 == 1, "speed_levels", "must be odd and >= 1");
  require(q.max_turn_rate_rad_s > 0.0 && q.speed_change_mps2 >= 0.0, "max_turn_rate_rad_s/speed_change_mps2",
          "must be > 0 / >= 0");
  require(q.destination_decay > 0.0 && q.destination_decay < 1.0 && q.aircraft_decay > 0.0 && q.aircraft_decay < 1.0,
          "destination_decay/aircraft_decay", "must be in (0, 1)");
  require(q.separation_m >= 0.0 && q.arrival_radius_m > 0.0 && q.max_time_s > 0.0,
          "separation_m/arrival_radius_m/max_time_s", "must be >= 0 / > 0 / > 0");
  for (const Eigen::Vector2d* end : {&from_m, &to_m})
    require(noFlyClearance_m(*end, zones.circles, zones.polygons) > 0.0, end == &from_m ? "from" : "to",
            "lies in a no-fly zone");
  const um::MultirotorParams& p = model.params();
  const double vmax = o.speed_max_mps > 0.0 ? o.speed_max_mps : std::min(p.ground_speed_max_mps, p.vmo_mps);
  const HorizontalWindField wind = wind_in ? wind_in : uniformHorizontalWind(0.0, 0.0);
  const double h = o.altitude_m;
  const auto power = [&](double v) { return model.levelTrim(v, h).power_W; };

  double v_best = 0.0;
  const double straight_energy_J = straightCruiseEnergy_J(model, distance, h, o.speed_min_mps, vmax, &v_best);
  // energy per metre still to go at a point: the best constant airspeed against the wind along the course there
  // (the energy-per-distance model the shaped energy term uses)
  // energy per metre at the best airspeed against a wind (along, cross) of the course (the energy-per-distance
  // model of the shaped energy term); the trim power on a 0.5 m/s grid of airspeeds
  std::vector<double> speeds, powers;
  for (double v = o.speed_min_mps; v <= vmax + 1e-9; v += 0.5)
  {
    speeds.push_back(v);
    powers.push_back(power(v));
  }
  const auto energyPerMetre = [&](double along, double cross) {
    double best = kInf;
    for (std::size_t k = 0; k < speeds.size(); ++k)
      if (speeds[k] > std::fabs(cross))
      {
        const double ground = along + std::sqrt(speeds[k] * speeds[k] - cross * cross);
        if (ground > 0.5)
          best = std::min(best, powers[k] / ground);
      }
    return best;
  };
  const DistanceToGo distanceToGo(zones, o.no_fly_margin_m, to_m);
  // energy to go: the shortest way around the zones, at the energy per metre of the wind sampled every 1 km on the
  // direct line to the fix
  const auto energyToGo_J = [&](const Eigen::Vector2d& pos) {
    const double left = (to_m - pos).norm();
    if (left < 1e-6)
      return 0.0;
    const Eigen::Vector2d course = (to_m - pos) / left, side(-course.y(), course.x());
    const int pieces = std::max(1, static_cast<int>(std::ceil(left / 1000.0)));
    double per_metre = 0.0;
    for (int k = 0; k < pieces; ++k)
    {
      const Eigen::Vector2d at = pos + (k + 0.5) / pieces * (to_m - pos);
      const Eigen::Vector2d w = wind(at.x(), at.y()).velocity_mps;
      const double e = energyPerMetre(w.dot(course), w.dot(side));
      per_metre += (std::isfinite(e) ? e : 1e3 * straight_energy_J / distance) / pieces;
    }
    return per_metre * distanceToGo(pos);
  };
  const Eigen::Vector2d course0 = (to_m - from_m) / distance, side0(-course0.y(), course0.x());

  Aircraft a;
  a.p = from_m;
  a.v = o.initial_speed_mps ? *o.initial_speed_mps : v_best;
  a.psi = o.initial_heading_rad ? *o.initial_heading_rad : std::atan2(course0.y(), course0.x());
  MdpRoute route;
  route.min_no_fly_clearance_m = kInf;
  route.min_separation_m = kInf;
  double t = 0.0;
  const auto record = [&](const Aircraft& s, double time, double energy) {
    LateralRoutePoint pt;
    pt.t = time;
    pt.x = s.p.x();
    pt.y = s.p.y();
    pt.airspeed = s.v;
    pt.heading = s.psi;
    pt.power = power(s.v);
    pt.energy = energy;
    pt.no_fly_clearance = noFlyClearanceOfCheckedZones_m(s.p, zones.circles, zones.polygons);
    const Eigen::Vector2d g = s.v * Eigen::Vector2d(std::cos(s.psi), std::sin(s.psi)) + wind(s.p.x(), s.p.y()).velocity_mps;
    pt.ground_speed = g.norm();
    route.min_no_fly_clearance_m = std::min(route.min_no_fly_clearance_m, pt.no_fly_clearance);
    for (const MdpRoute& other : earlier)
      route.min_separation_m = std::min(route.min_separation_m, (positionAt(other, time) - s.p).norm());
    route.samples.push_back(pt);
  };
  record(a, 0.0, 0.0);

  // one simulation step of the point mass in the wind under (turn rate, airspeed change)
  const auto step = [&](Aircraft& s, double rate, double accel, double dt, double& energy, double& length) {
    s.v = std::clamp(s.v + accel * dt, o.speed_min_mps, vmax);
    s.psi = wrap(s.psi + rate * dt);
    const Eigen::Vector2d g = s.v * Eigen::Vector2d(std::cos(s.psi), std::sin(s.psi)) + wind(s.p.x(), s.p.y()).velocity_mps;
    s.p += g * dt;
    energy += power(s.v) * dt;
    length += g.norm() * dt;
  };
  const double margin = o.no_fly_margin_m;
  while ((a.p - to_m).norm() > q.arrival_radius_m)
  {
    if (t > q.max_time_s)
    {
      route.message = "no arrival within max_time_s";
      break;
    }
    double best_score = -kInf;
    int best_i = -1, best_j = -1;
    for (int i = 0; i < q.turn_rate_levels; ++i)
      for (int j = 0; j < q.speed_levels; ++j)
      {
        const double rate = q.turn_rate_levels == 1 ? 0.0
                                                    : q.max_turn_rate_rad_s * (2.0 * i / (q.turn_rate_levels - 1) - 1.0);
        const double accel = q.speed_levels == 1 ? 0.0 : q.speed_change_mps2 * (j - (q.speed_levels - 1) / 2);
        // rollout: the action held over the horizon
        Aircraft s = a;
        double energy = 0.0, length = 0.0, penalty = 0.0, wind_term = 0.0;
        bool valid = true, arrived = false;
        for (double tau = 0.0; tau < q.horizon_s - 1e-9 && !arrived; tau += kSimStep_s)
        {
          step(s, rate, accel, kSimStep_s, energy, length);
          if (noFlyClearanceOfCheckedZones_m(s.p, zones.circles, zones.polygons) < margin)
          {
            valid = false;
            break;
          }
          for (const MdpRoute& other : earlier)
          {
            const double d = (positionAt(other, t + tau + kSimStep_s) - s.p).norm();
            if (d < q.separation_m)
            {
              valid = false;
              break;
            }
            // reward source of the other aircraft: its reachable set over the horizon (distance within the
            // separation plus what both can fly in the time left), with decay beyond the separation
            const double reach = q.separation_m + 2.0 * vmax * (q.horizon_s - tau);
            if (d < reach)
              penalty += (q.aircraft_penalty_per_s * kSimStep_s + q.aircraft_penalty) *
                         std::pow(q.aircraft_decay, (d - q.separation_m) / kDestinationUnit_m);
          }
          if (!valid)
            break;
          const Eigen::Vector2d w = wind(s.p.x(), s.p.y()).velocity_mps;
          const Eigen::Vector2d heading(std::cos(s.psi), std::sin(s.psi));
          const double wn = w.norm();
          const double cos_chi = wn > 1e-9 ? w.dot(heading) / wn : 0.0;  // chi: wind against heading
          wind_term += -(q.wind_bias - q.wind_gain * cos_chi) * wn / std::max(1.0, s.v) * kSimStep_s / q.horizon_s;
          arrived = (s.p - to_m).norm() <= q.arrival_radius_m;
        }
        if (!valid)
          continue;
        // V = destination reward with decay + shaped terms (normalized by the straight calm route)
        const double left_m = (to_m - s.p).norm();
        const double deviation_m = std::fabs((s.p - from_m).dot(side0));
        const double total_energy = (route.samples.back().energy + energy + energyToGo_J(s.p)) / straight_energy_J;
        const double score = q.destination_reward * std::pow(q.destination_decay, left_m / kDestinationUnit_m) -
                             q.weight_length * length / distance - q.weight_deviation * deviation_m / distance -
                             q.weight_energy * kEnergyUnits * total_energy + q.weight_wind * wind_term - penalty;
        if (score > best_score)
        {
          best_score = score;
          best_i = i;
          best_j = j;
        }
      }
    if (best_i < 0)
    {
      route.message = "every action leads into a no-fly zone or too close to another aircraft";
      break;
    }
    const double rate =
        q.turn_rate_levels == 1 ? 0.0 : q.max_turn_rate_rad_s * (2.0 * best_i / (q.turn_rate_levels - 1) - 1.0);
    const double accel = q.speed_levels == 1 ? 0.0 : q.speed_change_mps2 * (best_j - (q.speed_levels - 1) / 2);
    double energy = route.samples.back().energy, length = 0.0;
    for (double tau = 0.0; tau < q.decision_step_s - 1e-9; tau += kSimStep_s)
    {
      step(a, rate, accel, kSimStep_s, energy, length);
      t += kSimStep_s;
      route.length_m += length;
      length = 0.0;
      record(a, t, energy);
      if ((a.p - to_m).norm() <= q.arrival_radius_m)
        break;
    }
  }
  route.reached = (a.p - to_m).norm() <= q.arrival_radius_m;
  route.duration_s = t;
  route.energy_J = route.samples.back().energy;
  route.planning_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - cpu_start).count();
  return route;
}
}  // namespace uam_trajopt
