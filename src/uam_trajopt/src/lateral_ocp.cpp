// Minimum-energy lateral route in wind (docs/lateral_route.md; Pradeep 2019, appendix eqs. .1-.11).
#include <uam_trajopt/lateral_ocp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
// point w = [x, y, V_T, psi, theta, phi | dtheta/dt, dphi/dt | v_i]: pitch and bank are states driven by their
// rates (continuous attitude, no control ringing; as the arrival model of multirotor_ocp.h)
constexpr int kX = 0, kY = 1, kV = 2, kPsi = 3, kTheta = 4, kPhi = 5, kThetaRate = 6, kPhiRate = 7, kVi = 8;
constexpr int kStates = 6, kControls = 2, kAlgebraic = 1;

/// Wind components and their Jacobian at a point, as S (double, or Jet2 through the chain rule of the sampled
/// value, Jacobian and Hessians; third derivatives taken as 0).
void windAt(const HorizontalWindField& field, const double& x, const double& y, double w[2], double J[2][2])
{
  const HorizontalWindSample s = field(x, y);
  for (int i = 0; i < 2; ++i)
  {
    w[i] = s.velocity_mps(i);
    for (int j = 0; j < 2; ++j)
      J[i][j] = s.jacobian(i, j);
  }
}

/// r = a * x + b * y + linear part of the Taylor expansion; helper of the Jet2 windAt.
Jet2 linearIn(double value, double a, const Jet2& x, double b, const Jet2& y)
{
  const int n = std::max(x.size(), y.size());
  Jet2 r(value, n);
  if (x.size())
  {
    r.g += a * x.g;
    r.H += a * x.H;
  }
  if (y.size())
  {
    r.g += b * y.g;
    r.H += b * y.H;
  }
  return r;
}

void windAt(const HorizontalWindField& field, const Jet2& x, const Jet2& y, Jet2 w[2], Jet2 J[2][2])
{
  const HorizontalWindSample s = field(x.v, y.v);
  const Jet2::Gradient gx = x.size() ? x.g : Jet2::Gradient::Zero(y.size());
  const Jet2::Gradient gy = y.size() ? y.g : Jet2::Gradient::Zero(x.size());
  for (int i = 0; i < 2; ++i)
  {
    const Eigen::Matrix2d& Hi = s.hessian[i];
    w[i] = linearIn(s.velocity_mps(i), s.jacobian(i, 0), x, s.jacobian(i, 1), y);
    if (w[i].size())
      w[i].H += Hi(0, 0) * gx * gx.transpose() + Hi(1, 1) * gy * gy.transpose() +
                Hi(0, 1) * (gx * gy.transpose() + gy * gx.transpose());
    for (int j = 0; j < 2; ++j)
      J[i][j] = linearIn(s.jacobian(i, j), Hi(j, 0), x, Hi(j, 1), y);
  }
}

/// A convex polygon as outward half-planes n_e . p <= d_e inside (unit normals).
struct HalfPlanes
{
  std::vector<Eigen::Vector2d> normals;
  std::vector<double> offsets;
};

HalfPlanes halfPlanesOf(const NoFlyPolygon& poly)
{
  const auto& v = poly.vertices_m;
  const size_t n = v.size();
  if (n < 3)
    throw std::invalid_argument("no-fly polygon '" + poly.name + "': needs at least 3 vertices, has " +
                                std::to_string(n));
  double orientation = 0.0;
  for (size_t i = 0; i < n; ++i)
  {
    if (!v[i].allFinite())
      throw std::invalid_argument("no-fly polygon '" + poly.name + "': vertex " + std::to_string(i) + " not finite");
    const Eigen::Vector2d e1 = v[(i + 1) % n] - v[i], e2 = v[(i + 2) % n] - v[(i + 1) % n];
    const double cross = e1.x() * e2.y() - e1.y() * e2.x();
    if (std::fabs(cross) < 1e-9 * std::max(1.0, e1.squaredNorm() + e2.squaredNorm()) || cross * orientation < 0.0)
      throw std::invalid_argument("no-fly polygon '" + poly.name + "': not strictly convex at vertex " +
                                  std::to_string((i + 1) % n) + " (split it into convex polygons)");
    orientation = cross;
  }
  HalfPlanes hp;
  for (size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector2d e = v[(i + 1) % n] - v[i];
    // outward normal: right of the edge for a counter-clockwise polygon, left for a clockwise one
    Eigen::Vector2d normal = orientation > 0 ? Eigen::Vector2d(e.y(), -e.x()) : Eigen::Vector2d(-e.y(), e.x());
    normal.normalize();
    hp.normals.push_back(normal);
    hp.offsets.push_back(normal.dot(v[i]));
  }
  return hp;
}


/// The lateral model (lateral_ocp.h) with the vehicle's constants at the route altitude.
struct LateralModel
{
  double mass_kg, weight_N, drag_per_v2, vh_per_sqrt_thrust, induced_factor;
  double rate_weight;  ///< w in L = P + w ((dtheta/dt)^2 + (dphi/dt)^2) [W s^2/rad^2]
  HorizontalWindField wind;
  std::vector<NoFlyCircle> circles;  ///< radii already inflated by the margin
  std::vector<HalfPlanes> polygons;
  double polygon_sharpness, polygon_min;  ///< LSE >= polygon_min per polygon (ln(m)/k + margin)

  int numPathConstraints() const { return 2 + static_cast<int>(circles.size() + polygons.size()); }

  template <class S>
  void operator()(const S* w, S* out) const
  {
    using std::cos;
    using std::exp;
    using std::log;
    using std::sin;
    const S &V = w[kV], &psi = w[kPsi], &theta = w[kTheta], &phi = w[kPhi], &vi = w[kVi];
    const S thrust = weight_N / (cos(phi) * cos(theta));  // lift balance T cos(phi) cos(theta) = m g
    const S drag = drag_per_v2 * V * V;
    S wind_v[2], wind_J[2][2];
    windAt(wind, w[kX], w[kY], wind_v, wind_J);
    const S cpsi = cos(psi), spsi = sin(psi);
    const S xdot = V * cpsi + wind_v[0], ydot = V * spsi + wind_v[1];
    const S wxdot = wind_J[0][0] * xdot + wind_J[0][1] * ydot, wydot = wind_J[1][0] * xdot + wind_J[1][1] * ydot;
    out[0] = xdot;
    out[1] = ydot;
    out[2] = (thrust * cos(phi) * sin(theta) - drag) / mass_kg - wxdot * cpsi - wydot * spsi;
    out[3] = (thrust * sin(phi) / mass_kg + wxdot * spsi - wydot * cpsi) / V;
    out[4] = w[kThetaRate];
    out[5] = w[kPhiRate];
    // momentum theory at the airspeed (docs/vehicle_models.md): V sin(alpha) = V_T cos(phi) sin(theta)
    const S v_sin_alpha = V * cos(phi) * sin(theta);
    const double c2 = vh_per_sqrt_thrust * vh_per_sqrt_thrust;
    out[kStates] = vi * vi * (V * V + 2.0 * vi * v_sin_alpha + vi * vi) - c2 * c2 * thrust * thrust;
    const S power = induced_factor * thrust * vi + thrust * v_sin_alpha;
    out[kStates + 1] = power;
    int k = kStates + 2;
    for (const NoFlyCircle& c : circles)
    {
      const S dx = w[kX] - c.center_x_m, dy = w[kY] - c.center_y_m;
      out[k++] = (dx * dx + dy * dy) / (c.radius_m * c.radius_m) - 1.0;
    }
    for (const HalfPlanes& hp : polygons)
    {
      // smooth maximum of the signed half-plane distances (log-sum-exp, shifted by the largest for range)
      double largest = -kInf;
      for (size_t e = 0; e < hp.normals.size(); ++e)
        largest = std::max(largest, jet2Value(hp.normals[e].x() * w[kX] + hp.normals[e].y() * w[kY]) - hp.offsets[e]);
      S sum = S(0.0);
      for (size_t e = 0; e < hp.normals.size(); ++e)
        sum = sum + exp(polygon_sharpness *
                        (hp.normals[e].x() * w[kX] + hp.normals[e].y() * w[kY] - hp.offsets[e] - largest));
      out[k++] = largest + log(sum) / polygon_sharpness;
    }
    out[k] = power + rate_weight * (w[kThetaRate] * w[kThetaRate] + w[kPhiRate] * w[kPhiRate]);  // L
  }
};

void require(bool ok, const std::string& field, const std::string& what)
{
  if (!ok)
    throw std::invalid_argument("lateral route: " + field + " " + what);
}
}  // namespace

HorizontalWindField uniformHorizontalWind(double east_mps, double north_mps)
{
  if (!std::isfinite(east_mps) || !std::isfinite(north_mps))
    throw std::invalid_argument("uniformHorizontalWind: wind components must be finite");
  HorizontalWindSample s;
  s.velocity_mps << east_mps, north_mps;
  return [s](double, double) { return s; };
}

HorizontalWindField linearHorizontalWind(const Eigen::Vector2d& p0_m, const Eigen::Vector2d& w0_mps,
                                         const Eigen::Matrix2d& jacobian_per_s)
{
  if (!p0_m.allFinite() || !w0_mps.allFinite() || !jacobian_per_s.allFinite())
    throw std::invalid_argument("linearHorizontalWind: every number must be finite");
  return [=](double x, double y) {
    HorizontalWindSample s;
    s.velocity_mps = w0_mps + jacobian_per_s * (Eigen::Vector2d(x, y) - p0_m);
    s.jacobian = jacobian_per_s;
    return s;
  };
}

HorizontalWindField horizontalWindAt(std::shared_ptr<const um::WindField> field, double altitude_m, double t_s,
                                     double step_m)
{
  if (!field)
    throw std::invalid_argument("horizontalWindAt: no wind field");
  if (!std::isfinite(altitude_m) || !std::isfinite(t_s) || !std::isfinite(step_m) || step_m <= 0.0)
    throw std::invalid_argument("horizontalWindAt: altitude, time and a step > 0 must be finite");
  return [field, altitude_m, t_s, step_m](double x, double y) {
    const auto w = [&](double px, double py) { return Eigen::Vector2d(field->windAt(px, py, altitude_m, t_s).head<2>()); };
    const auto jacobian = [&](double px, double py) {
      Eigen::Matrix2d J;
      J.col(0) = (w(px + step_m, py) - w(px - step_m, py)) / (2.0 * step_m);
      J.col(1) = (w(px, py + step_m) - w(px, py - step_m)) / (2.0 * step_m);
      return J;
    };
    HorizontalWindSample s;
    s.velocity_mps = w(x, y);
    s.jacobian = jacobian(x, y);
    const Eigen::Matrix2d dJ_dx = (jacobian(x + step_m, y) - jacobian(x - step_m, y)) / (2.0 * step_m);
    const Eigen::Matrix2d dJ_dy = (jacobian(x, y + step_m) - jacobian(x, y - step_m)) / (2.0 * step_m);
    for (int i = 0; i < 2; ++i)
    {
      s.hessian[i] << dJ_dx(i, 0), dJ_dy(i, 0), dJ_dx(i, 1), dJ_dy(i, 1);
      s.hessian[i](0, 1) = s.hessian[i](1, 0) = 0.5 * (dJ_dy(i, 0) + dJ_dx(i, 1));  // symmetric
    }
    return s;
  };
}

NoFlyZones loadNoFlyZones(const std::string& path)
{
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const std::exception& e)
  {
    throw std::invalid_argument("no-fly file " + path + ": cannot be read as YAML (" + e.what() + ")");
  }
  const auto fail = [&](const std::string& what) { throw std::invalid_argument("no-fly file " + path + ": " + what); };
  if (!root.IsMap() || !root["no_fly"] || !root["no_fly"].IsSequence())
    fail("needs a list under the key 'no_fly'");
  for (const auto& kv : root)
    if (kv.first.as<std::string>() != "no_fly" && kv.first.as<std::string>() != "description")
      fail("unknown key '" + kv.first.as<std::string>() + "' (known: no_fly, description)");
  const auto number = [&](const YAML::Node& n, const std::string& where) {
    double v = 0.0;
    try
    {
      v = n.as<double>();
    }
    catch (const std::exception&)
    {
      fail(where + " is not a number");
    }
    if (!std::isfinite(v))
      fail(where + " is not finite");
    return v;
  };
  const auto point = [&](const YAML::Node& n, const std::string& where) {
    if (!n.IsSequence() || n.size() != 2)
      fail(where + " must be [x, y] in metres");
    return Eigen::Vector2d(number(n[0], where + "[0]"), number(n[1], where + "[1]"));
  };
  NoFlyZones zones;
  int index = 0;
  for (const YAML::Node& z : root["no_fly"])
  {
    const std::string where = "zone " + std::to_string(index++);
    if (!z.IsMap() || !z["name"])
      fail(where + " needs a name");
    const std::string name = z["name"].as<std::string>();
    for (const auto& kv : z)
    {
      const std::string key = kv.first.as<std::string>();
      if (key != "name" && key != "circle" && key != "polygon_m")
        fail("zone '" + name + "': unknown key '" + key + "' (known: name, circle, polygon_m)");
    }
    if (static_cast<bool>(z["circle"]) == static_cast<bool>(z["polygon_m"]))
      fail("zone '" + name + "' needs exactly one of circle, polygon_m");
    if (z["circle"])
    {
      const YAML::Node c = z["circle"];
      if (!c.IsMap() || !c["center_m"] || !c["radius_m"] || c.size() != 2)
        fail("zone '" + name + "': circle needs exactly center_m and radius_m");
      const Eigen::Vector2d centre = point(c["center_m"], "zone '" + name + "' circle.center_m");
      const double r = number(c["radius_m"], "zone '" + name + "' circle.radius_m");
      if (r <= 0.0)
        fail("zone '" + name + "': circle.radius_m must be > 0");
      zones.circles.push_back({ name, centre.x(), centre.y(), r });
    }
    else
    {
      const YAML::Node v = z["polygon_m"];
      if (!v.IsSequence())
        fail("zone '" + name + "': polygon_m must be a list of [x, y]");
      NoFlyPolygon poly{ name, {} };
      for (std::size_t i = 0; i < v.size(); ++i)
        poly.vertices_m.push_back(point(v[i], "zone '" + name + "' polygon_m[" + std::to_string(i) + "]"));
      try
      {
        halfPlanesOf(poly);
      }
      catch (const std::invalid_argument& e)
      {
        fail(e.what());
      }
      zones.polygons.push_back(poly);
    }
  }
  return zones;
}

LateralRouteResult straightLateralRoute(const um::MultirotorModel& model, const Eigen::Vector2d& from_m,
                                        const Eigen::Vector2d& to_m, const HorizontalWindField& wind,
                                        const std::vector<NoFlyCircle>& circles,
                                        const std::vector<NoFlyPolygon>& polygons, const LateralRouteOptions& o)
{
  const um::MultirotorParams& p = model.params();
  require(from_m.allFinite() && to_m.allFinite(), "from/to", "must be finite");
  const double distance = (to_m - from_m).norm();
  require(distance >= 1.0, "from/to", "must be at least 1 m apart");
  require(std::isfinite(o.output_step_s) && o.output_step_s > 0.0, "output_step_s", "must be > 0");
  for (const NoFlyPolygon& poly : polygons)
    halfPlanesOf(poly);  // convex, or a message naming the polygon
  const double vmax = o.speed_max_mps > 0.0 ? o.speed_max_mps : std::min(p.ground_speed_max_mps, p.vmo_mps);
  double v_air = 0.0;
  straightCruiseEnergy_J(model, distance, o.altitude_m, o.speed_min_mps, vmax, &v_air);
  if (o.initial_speed_mps)
    v_air = *o.initial_speed_mps;
  require(std::isfinite(v_air) && v_air > 0.0, "initial_speed_mps", "must be > 0");
  const HorizontalWindField field = wind ? wind : uniformHorizontalWind(0.0, 0.0);
  const Eigen::Vector2d track = (to_m - from_m) / distance, left(-track.y(), track.x());
  const double track_angle = std::atan2(track.y(), track.x());
  const um::MultirotorLevelTrim trim = model.levelTrim(v_air, o.altitude_m);
  LateralRouteResult res;
  res.status = SolveStatus::Optimal;
  res.min_no_fly_clearance_m = kInf;
  double s = 0.0, t = 0.0;
  while (true)
  {
    const Eigen::Vector2d pos = from_m + s * track;
    const Eigen::Vector2d w = field(pos.x(), pos.y()).velocity_mps;
    const double w_along = w.dot(track), w_cross = w.dot(left);
    if (std::fabs(w_cross) >= v_air)
    {
      res.status = SolveStatus::Failed;
      res.message = "the crosswind exceeds the airspeed at (" + std::to_string(pos.x()) + ", " + std::to_string(pos.y()) + ")";
      return res;
    }
    const double ground = w_along + std::sqrt(v_air * v_air - w_cross * w_cross);
    if (ground < 0.5)
    {
      res.status = SolveStatus::Failed;
      res.message = "the headwind leaves a ground speed below 0.5 m/s";
      return res;
    }
    LateralRoutePoint pt;
    pt.t = t;
    pt.x = pos.x();
    pt.y = pos.y();
    pt.airspeed = v_air;
    pt.heading = track_angle - std::asin(w_cross / v_air);  // crab into the crosswind
    pt.ground_speed = ground;
    pt.pitch = trim.theta_rad;
    pt.thrust = trim.thrust_N;
    pt.power = trim.power_W;
    pt.energy = trim.power_W * t;
    pt.no_fly_clearance = noFlyClearanceOfCheckedZones_m(pos, circles, polygons);
    res.min_no_fly_clearance_m = std::min(res.min_no_fly_clearance_m, pt.no_fly_clearance);
    res.samples.push_back(pt);
    if (s >= distance)
      break;
    // the next step: o.output_step_s at this ground speed, the last one ending on the target
    const double ds = std::min(ground * o.output_step_s, distance - s);
    t += ds / ground;
    s += ds;
  }
  res.duration_s = t;
  res.energy_J = trim.power_W * t;
  res.length_m = distance;
  return res;
}

double segmentDistance_m(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const Eigen::Vector2d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

double noFlyClearance_m(const Eigen::Vector2d& p, const std::vector<NoFlyCircle>& circles,
                        const std::vector<NoFlyPolygon>& polygons)
{
  for (const NoFlyPolygon& poly : polygons)
    halfPlanesOf(poly);  // convex, or a message naming the polygon
  return noFlyClearanceOfCheckedZones_m(p, circles, polygons);
}

double noFlyClearanceOfCheckedZones_m(const Eigen::Vector2d& p, const std::vector<NoFlyCircle>& circles,
                                      const std::vector<NoFlyPolygon>& polygons)
{
  double clearance = kInf;
  for (const NoFlyCircle& c : circles)
    clearance = std::min(clearance, (p - Eigen::Vector2d(c.center_x_m, c.center_y_m)).norm() - c.radius_m);
  for (const NoFlyPolygon& poly : polygons)
  {
    // distance to the boundary; inside a convex polygon p lies on the same side of every edge
    const auto& v = poly.vertices_m;
    double d = kInf;
    bool left = true, right = true;
    for (size_t i = 0; i < v.size(); ++i)
    {
      const Eigen::Vector2d& a = v[i];
      const Eigen::Vector2d& b = v[(i + 1) % v.size()];
      d = std::min(d, segmentDistance_m(p, a, b));
      const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
      left = left && cross >= 0.0;
      right = right && cross <= 0.0;
    }
    clearance = std::min(clearance, left || right ? -d : d);
  }
  return clearance;
}

double straightCruiseEnergy_J(const um::MultirotorModel& model, double distance_m, double altitude_m,
                              double speed_min_mps, double speed_max_mps, double* best_speed_mps)
{
  require(speed_min_mps > 0.0 && speed_max_mps > speed_min_mps, "speed bounds", "must satisfy 0 < min < max");
  const auto perMetre = [&](double v) { return model.levelTrim(v, altitude_m).power_W / v; };
  // scan, then golden-section refinement around the best sample (P(V)/V is unimodal for the rotor model)
  const int n = 200;
  int best = 0;
  for (int i = 1; i <= n; ++i)
    if (perMetre(speed_min_mps + (speed_max_mps - speed_min_mps) * i / n) <
        perMetre(speed_min_mps + (speed_max_mps - speed_min_mps) * best / n))
      best = i;
  double a = speed_min_mps + (speed_max_mps - speed_min_mps) * std::max(0, best - 1) / n;
  double b = speed_min_mps + (speed_max_mps - speed_min_mps) * std::min(n, best + 1) / n;
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100 && b - a > 1e-9; ++it)
  {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (perMetre(c) < perMetre(d))
      b = d;
    else
      a = c;
  }
  const double v = 0.5 * (a + b);
  if (best_speed_mps)
    *best_speed_mps = v;
  return distance_m * perMetre(v);
}

LateralRouteResult planLateralRoute(const um::MultirotorModel& model, const Eigen::Vector2d& from_m,
                                    const Eigen::Vector2d& to_m, const HorizontalWindField& wind,
                                    const std::vector<NoFlyCircle>& circles, const std::vector<NoFlyPolygon>& polygons,
                                    const LateralRouteOptions& o)
{
  const um::MultirotorParams& p = model.params();
  require(from_m.allFinite() && to_m.allFinite(), "from/to", "must be finite");
  const double distance = (to_m - from_m).norm();
  require(distance >= 1.0, "from/to", "must be at least 1 m apart");
  require(std::isfinite(o.altitude_m) && o.altitude_m >= p.altitude_min_m && o.altitude_m <= p.altitude_max_m,
          "altitude_m", "outside the vehicle's altitude bounds");
  const double vmax = o.speed_max_mps > 0.0 ? o.speed_max_mps : std::min(p.ground_speed_max_mps, p.vmo_mps);
  require(std::isfinite(o.speed_min_mps) && o.speed_min_mps > 0.0 && std::isfinite(vmax) && vmax > o.speed_min_mps,
          "speed_min_mps/speed_max_mps", "must satisfy 0 < min < max");
  require(std::isfinite(o.bank_max_rad) && o.bank_max_rad > 0.0 && o.bank_max_rad < 1.4, "bank_max_rad",
          "must be in (0, 1.4)");
  const double pitch_max = o.pitch_max_rad > 0.0 ? o.pitch_max_rad : p.pitch_max_deg * M_PI / 180.0;
  require(std::isfinite(pitch_max) && pitch_max < 1.4, "pitch_max_rad", "must be in (0, 1.4)");
  require(!o.initial_speed_mps || (*o.initial_speed_mps >= o.speed_min_mps && *o.initial_speed_mps <= vmax),
          "initial_speed_mps", "outside the airspeed bounds");
  require(!o.final_speed_mps || (*o.final_speed_mps >= o.speed_min_mps && *o.final_speed_mps <= vmax),
          "final_speed_mps", "outside the airspeed bounds");
  require(!o.initial_heading_rad || std::isfinite(*o.initial_heading_rad), "initial_heading_rad", "must be finite");
  require(!o.duration_s || (std::isfinite(*o.duration_s) && *o.duration_s > 0.0), "duration_s", "must be > 0");
  require(std::isfinite(o.target_interval_s) && o.target_interval_s > 0.0, "target_interval_s", "must be > 0");
  require(o.min_intervals >= 2, "min_intervals", "must be >= 2");
  require(std::isfinite(o.no_fly_margin_m) && o.no_fly_margin_m >= 0.0, "no_fly_margin_m", "must be >= 0");
  require(std::isfinite(o.polygon_sharpness_per_m) && o.polygon_sharpness_per_m > 0.0, "polygon_sharpness_per_m",
          "must be > 0");
  require(std::isfinite(o.output_step_s) && o.output_step_s >= 0.0, "output_step_s", "must be >= 0");
  for (const NoFlyCircle& c : circles)
    require(std::isfinite(c.center_x_m) && std::isfinite(c.center_y_m) && std::isfinite(c.radius_m) &&
                c.radius_m > 0.0,
            "no-fly circle '" + c.name + "'", "needs a finite centre and a radius > 0");
  for (const Eigen::Vector2d* end : {&from_m, &to_m})
    require(noFlyClearance_m(*end, circles, polygons) > 0.0, end == &from_m ? "from" : "to", "lies in a no-fly zone");

  // the model's constants at the route altitude (docs/vehicle_models.md)
  LateralModel lm;
  lm.mass_kg = p.mass_kg;
  lm.weight_N = model.weight_N();
  const Eigen::Vector4d drag_only = model.dynamics(Eigen::Vector4d(0.0, o.altitude_m, 1.0, 0.0), Eigen::Vector2d(0.0, 0.0));
  lm.drag_per_v2 = -p.mass_kg * drag_only(2);  // D_x at 1 m/s [N s^2/m^2]
  lm.vh_per_sqrt_thrust = model.hoverInducedVelocity(1.0, o.altitude_m).value;
  lm.induced_factor = model.inducedPowerFactor();
  // rate regularization: 0.02 rad/s costs 2 % of hover power (docs/transcription.md, as the arrival model)
  lm.rate_weight = 0.02 * model.hoverPower(o.altitude_m) / (0.02 * 0.02);
  lm.wind = wind ? wind : uniformHorizontalWind(0.0, 0.0);
  for (NoFlyCircle c : circles)
  {
    c.radius_m += o.no_fly_margin_m;
    lm.circles.push_back(c);
  }
  double lse_min = 0.0;
  for (const NoFlyPolygon& poly : polygons)
  {
    lm.polygons.push_back(halfPlanesOf(poly));
    lse_min = std::max(lse_min, std::log(static_cast<double>(poly.vertices_m.size())) / o.polygon_sharpness_per_m);
  }
  lm.polygon_sharpness = o.polygon_sharpness_per_m;
  lm.polygon_min = lse_min + o.no_fly_margin_m;
  const int ng = lm.numPathConstraints();

  // guess: the straight line at the calm-air best speed (or D / T), level trim, no bank
  double v_best = 0.0;
  straightCruiseEnergy_J(model, distance, o.altitude_m, o.speed_min_mps, vmax, &v_best);
  const double v_guess = o.duration_s ? std::clamp(distance / *o.duration_s, o.speed_min_mps, vmax) : v_best;
  const double t_guess = o.duration_s ? *o.duration_s : distance / v_guess;
  const um::MultirotorLevelTrim trim = model.levelTrim(v_guess, o.altitude_m);
  const double bearing = std::atan2(to_m.y() - from_m.y(), to_m.x() - from_m.x());

  auto dynamics = std::make_shared<AutoDiffPhaseDynamics<LateralModel>>(lm, kStates, kControls, kAlgebraic, ng);
  // solve on a mesh of `intervals`; the no-fly constraints hold at the collocation points, so a route whose
  // interpolant between them cuts a zone is solved again on a mesh twice as fine (at most 3 times)
  const auto solveOn = [&](int intervals) {
    PhaseSpec ph;
    ph.initialize(dynamics, "lateral cruise", intervals);
    const double span = distance + 50000.0;
    ph.state_lower << std::min(from_m.x(), to_m.x()) - span, std::min(from_m.y(), to_m.y()) - span, o.speed_min_mps,
        bearing - 4.0 * M_PI, -pitch_max, -o.bank_max_rad;
    ph.state_upper << std::max(from_m.x(), to_m.x()) + span, std::max(from_m.y(), to_m.y()) + span, vmax,
        bearing + 4.0 * M_PI, pitch_max, o.bank_max_rad;
    ph.initial_state_lower = ph.state_lower;
    ph.initial_state_upper = ph.state_upper;
    ph.initial_state_lower.head(2) = ph.initial_state_upper.head(2) = from_m;
    if (o.initial_speed_mps)
      ph.initial_state_lower(kV) = ph.initial_state_upper(kV) = *o.initial_speed_mps;
    if (o.initial_heading_rad)
      ph.initial_state_lower(kPsi) = ph.initial_state_upper(kPsi) = *o.initial_heading_rad;
    ph.final_state_lower = ph.state_lower;
    ph.final_state_upper = ph.state_upper;
    ph.final_state_lower.head(2) = ph.final_state_upper.head(2) = to_m;
    if (o.final_speed_mps)
      ph.final_state_lower(kV) = ph.final_state_upper(kV) = *o.final_speed_mps;
    const double rate_max = p.pitch_rate_max_dps * M_PI / 180.0;  // the vehicle's attitude rate bound, both axes
    ph.control_lower << -rate_max, -rate_max;
    ph.control_upper << rate_max, rate_max;
    const double vh_hover = model.hoverInducedVelocity(lm.weight_N, o.altitude_m).value;
    ph.algebraic_lower << 1e-3 * vh_hover;
    ph.algebraic_upper << 20.0 * vh_hover;
    ph.path_lower = Eigen::VectorXd::Zero(ng);
    ph.path_upper = Eigen::VectorXd::Constant(ng, kInf);
    ph.path_lower(1) = -kInf;
    ph.path_upper(1) = p.max_power_W;
    for (size_t i = 0; i < lm.polygons.size(); ++i)
      ph.path_lower(2 + lm.circles.size() + i) = lm.polygon_min;
    ph.path_upper(0) = 0.0;
    if (o.duration_s)
      ph.duration_lower = ph.duration_upper = *o.duration_s;
    else
    {
      ph.duration_lower = 1.0;
      ph.duration_upper = 100.0 * distance / o.speed_min_mps;
    }
    ph.state_scale << std::max(1000.0, distance), std::max(1000.0, distance), std::max(1.0, v_best), 1.0, 0.3, 0.3;
    ph.control_scale << 0.02, 0.02;
    ph.algebraic_scale << vh_hover;
    ph.path_scale = Eigen::VectorXd::Ones(ng);
    ph.path_scale(0) = std::pow(vh_hover, 4);
    ph.path_scale(1) = std::max(1.0, trim.power_W);
    for (size_t i = 0; i < lm.polygons.size(); ++i)
      ph.path_scale(2 + lm.circles.size() + i) = std::max(100.0, 0.1 * distance);
    ph.duration_scale = t_guess;
    ph.guess_duration = t_guess;
    const Eigen::Vector2d from = from_m, to = to_m;
    ph.guess_function = [=](double tau, Eigen::VectorXd& x, Eigen::VectorXd& u, Eigen::VectorXd& z) {
      x.resize(kStates);
      const Eigen::Vector2d pos = from + tau * (to - from);
      x << pos.x(), pos.y(), v_guess, bearing, trim.theta_rad, 0.0;
      u.resize(kControls);
      u << 0.0, 0.0;
      z.resize(kAlgebraic);
      z << trim.induced_velocity_mps;
    };
    OcpProblem problem;
    problem.phases.push_back(ph);
    problem.objective_scale = std::max(1.0, trim.power_W * t_guess);

    const OcpSolution sol = solveOcp(problem, o.solver);
    LateralRouteResult res;
    res.status = sol.status;
    res.message = sol.message;
    res.iterations = sol.iterations;
    res.solve_time_s = sol.solve_time_s;
    if (!sol.ok() || sol.phases.empty())
      return res;
    const PhaseSolution& ps = sol.phases[0];
    res.duration_s = ps.duration;
    // energy: the integral of P alone (L adds the rate regularization), Simpson on each interval's node,
    // midpoint, node (the Hermite-Simpson quadrature)
    {
      std::vector<double> wp(kStates + kControls + kAlgebraic), op(dynamics->numOutputs());
      std::vector<double> power(ps.states.rows());
      for (int j = 0; j < ps.states.rows(); ++j)
      {
        for (int i = 0; i < kStates; ++i)
          wp[i] = ps.states(j, i);
        for (int i = 0; i < kControls; ++i)
          wp[kStates + i] = ps.controls(j, i);
        wp[kVi] = ps.algebraic(j, 0);
        lm(wp.data(), op.data());
        power[j] = op[kStates + 1];
      }
      for (int j = 0; j + 2 < ps.states.rows(); j += 2)
        res.energy_J += (ps.time[j + 2] - ps.time[j]) / 6.0 * (power[j] + 4.0 * power[j + 1] + power[j + 2]);
    }
    // samples: the collocation points and every output_step_s, by time
    std::vector<double> taus;
    for (double t : ps.time)
      taus.push_back((t - ps.start_time) / std::max(1e-12, ps.duration));
    if (o.output_step_s > 0.0)
      for (double t = o.output_step_s; t < ps.duration; t += o.output_step_s)
        taus.push_back(t / ps.duration);
    std::sort(taus.begin(), taus.end());
    taus.erase(std::unique(taus.begin(), taus.end(), [](double a, double b) { return std::fabs(a - b) < 1e-12; }),
               taus.end());
    std::vector<double> w(kStates + kControls + kAlgebraic), out(dynamics->numOutputs());
    res.min_no_fly_clearance_m = kInf;
    for (double tau : taus)
    {
      const Eigen::VectorXd xs = ps.stateAt(tau), us = ps.controlAt(tau), zs = ps.algebraicAt(tau);
      for (int i = 0; i < kStates; ++i)
        w[i] = xs(i);
      for (int i = 0; i < kControls; ++i)
        w[kStates + i] = us(i);
      w[kTheta] = std::clamp(w[kTheta], -pitch_max, pitch_max);  // the interpolant between points
      w[kPhi] = std::clamp(w[kPhi], -o.bank_max_rad, o.bank_max_rad);
      w[kVi] = zs(0);
      // v_i from the vehicle model's own momentum-theory root at the sample (not the interpolated algebraic):
      // the model's (V_x, V_h) in the plane of the rotor tilt reproduce V^2 = V_T^2 and V sin(alpha)
      const double thrust = lm.weight_N / (std::cos(w[kPhi]) * std::cos(w[kTheta]));
      const double beta = std::asin(std::cos(w[kPhi]) * std::sin(w[kTheta])) - w[kTheta];
      w[kVi] = model.inducedVelocity(thrust, w[kV] * std::cos(beta), w[kV] * std::sin(beta), w[kTheta], o.altitude_m).value;
      lm(w.data(), out.data());
      LateralRoutePoint pt;
      pt.t = tau * ps.duration;
      pt.x = w[kX];
      pt.y = w[kY];
      pt.airspeed = w[kV];
      pt.heading = w[kPsi];
      pt.ground_speed = std::hypot(out[0], out[1]);
      pt.pitch = w[kTheta];
      pt.bank = w[kPhi];
      pt.thrust = thrust;
      pt.power = out[kStates + 1];
      pt.no_fly_clearance = noFlyClearanceOfCheckedZones_m(Eigen::Vector2d(pt.x, pt.y), circles, polygons);
      res.min_no_fly_clearance_m = std::min(res.min_no_fly_clearance_m, pt.no_fly_clearance);
      if (!res.samples.empty())
      {
        const LateralRoutePoint& prev = res.samples.back();
        pt.energy = prev.energy + 0.5 * (prev.power + pt.power) * (pt.t - prev.t);
        res.length_m += std::hypot(pt.x - prev.x, pt.y - prev.y);
      }
      res.samples.push_back(pt);
    }
    return res;
  };
  int intervals = std::max(o.min_intervals, static_cast<int>(std::ceil(t_guess / o.target_interval_s)));
  LateralRouteResult res = solveOn(intervals);
  for (int refinement = 0; refinement < 3 && res.ok() && res.min_no_fly_clearance_m < 0.0; ++refinement)
  {
    intervals *= 2;
    const double earlier_s = res.solve_time_s;
    const int earlier_iterations = res.iterations;
    res = solveOn(intervals);
    res.solve_time_s += earlier_s;
    res.iterations += earlier_iterations;
  }
  return res;
}
}  // namespace uam_trajopt
