// Multirotor phases (docs/vehicle_models.md) and the kit the CONOP builders (src/conops/) assemble with.
#include <uam_trajopt/multirotor_ocp.h>

#include <uam_vehicle_models/atmosphere.h>

#include <algorithm>
#include <functional>
#include <sstream>
#include <cmath>
#include <limits>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;

namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
enum StateIndex
{
  kX = 0,
  kH = 1,
  kVx = 2,
  kVh = 3
};
enum PathIndex
{
  kResidual = 0,
  kPower = 1,
  kVrs = 2
};

void putRow(double* row, const um::MultirotorScalar& s)
{
  // w = [x, h, Vx, Vh, theta, T, dtheta, dT, v_i]
  row[0] = 0.0;
  row[1] = s.d_altitude;
  row[2] = s.d_vx;
  row[3] = s.d_vh;
  row[4] = s.d_theta;
  row[5] = s.d_thrust;
  row[6] = 0.0;
  row[7] = 0.0;
  row[8] = s.d_induced_velocity;
}

MultirotorPhaseShape reducedShape(MultirotorSegment shape)
{
  switch (shape)
  {
    case MultirotorSegment::Free: return MultirotorPhaseShape::Free;
    case MultirotorSegment::LevelFixed:
    case MultirotorSegment::Hover: return MultirotorPhaseShape::Steady;
    case MultirotorSegment::LevelFree: return MultirotorPhaseShape::Level;
    case MultirotorSegment::Vertical: return MultirotorPhaseShape::Vertical;
  }
  return MultirotorPhaseShape::Free;
}

/// Entries `map` (full-model indices minus offset) of a full-model vector.
Eigen::VectorXd pick(const Eigen::VectorXd& full, const std::vector<int>& map, int offset)
{
  Eigen::VectorXd v(map.size());
  for (size_t i = 0; i < map.size(); ++i)
    v(i) = full(map[i] - offset);
  return v;
}

const ReducedMultirotorDynamics& reducedOf(const PhaseSpec& ph)
{
  return static_cast<const ReducedMultirotorDynamics&>(*ph.dynamics);
}

/// Speed profile from v_start to v_end over `duration` covering `distance`: smoothstep ramps of
/// length ramp at both ends around a constant middle speed. Returns speed and acceleration at t.
void rampProfile(double v_start, double v_end, double distance, double duration, double t, double& v, double& a)
{
  const double ramp = std::min(0.25 * duration, 60.0);
  const double v_mid = (distance - 0.5 * (v_start + v_end) * ramp) / std::max(1e-6, duration - ramp);
  auto smooth = [](double s) { return s * s * (3.0 - 2.0 * s); };
  auto dsmooth = [](double s) { return 6.0 * s * (1.0 - s); };
  if (t < ramp)
  {
    const double s = t / ramp;
    v = v_start + (v_mid - v_start) * smooth(s);
    a = (v_mid - v_start) * dsmooth(s) / ramp;
  }
  else if (t > duration - ramp)
  {
    const double s = (t - (duration - ramp)) / ramp;
    v = v_mid + (v_end - v_mid) * smooth(s);
    a = (v_end - v_mid) * dsmooth(s) / ramp;
  }
  else
  {
    v = v_mid;
    a = 0.0;
  }
}

/// Position on rampProfile at t (its integral; the middle speed makes it end at `distance`).
double rampPosition(double v_start, double v_end, double distance, double duration, double t)
{
  // Simpson on a fine grid: exact enough for a guess and free of a second formula
  const int n = 64;
  double sum = 0.0, v = 0.0, a = 0.0;
  for (int i = 0; i <= n; ++i)
  {
    rampProfile(v_start, v_end, distance, duration, t * i / n, v, a);
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * v;
  }
  return sum * t / (3.0 * n);
}

/// Pitch and thrust that fly acceleration (a_x, a_h) at state y (docs/vehicle_models.md solved for u).
Eigen::Vector2d inverseDynamics(const um::MultirotorModel& m, const Eigen::Vector4d& y, double a_x, double a_h)
{
  const double mass = m.params().mass_kg;
  const Eigen::Vector4d f0 = m.dynamics(y, Eigen::Vector2d(0.0, 0.0));  // drag and gravity only
  const double fx = mass * (a_x - f0(kVx)), fh = mass * (a_h - f0(kVh));
  return Eigen::Vector2d(std::atan2(fx, fh), std::hypot(fx, fh));
}

/// Initial-guess point of a phase from s0 to s1 ([x, h, V_x, V_h]) at normalized time tau:
/// ramp speed profiles in x and h, pitch and thrust by inverse dynamics (clamped to the
/// bounds), their rates by central differences, v_i solved. Consistent with the dynamics, so
/// Ipopt starts with small defects.
void guessPoint(const um::MultirotorModel& m, const Eigen::Vector4d& s0, const Eigen::Vector4d& s1,
                double duration, double tau, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                Eigen::VectorXd& x, Eigen::VectorXd& u, Eigen::VectorXd& z)
{
  auto at = [&](double t, Eigen::Vector4d& y, Eigen::Vector2d& c) {
    t = std::max(0.0, std::min(duration, t));
    double ax = 0.0, ah = 0.0;
    rampProfile(s0(kVx), s1(kVx), s1(kX) - s0(kX), duration, t, y(kVx), ax);
    rampProfile(s0(kVh), s1(kVh), s1(kH) - s0(kH), duration, t, y(kVh), ah);
    y(kX) = s0(kX) + rampPosition(s0(kVx), s1(kVx), s1(kX) - s0(kX), duration, t);
    y(kH) = s0(kH) + rampPosition(s0(kVh), s1(kVh), s1(kH) - s0(kH), duration, t);
    for (int i = 0; i < 4; ++i)
      y(i) = std::max(lo(i), std::min(hi(i), y(i)));
    c = inverseDynamics(m, y, ax, ah);
    for (int i = 0; i < 2; ++i)
      c(i) = std::max(lo(4 + i), std::min(hi(4 + i), c(i)));
  };
  const double t = tau * duration, dt = std::min(1.0, 0.01 * duration);
  Eigen::Vector4d y, ya, yb;
  Eigen::Vector2d c, ca, cb;
  at(t, y, c);
  at(t - dt, ya, ca);
  at(t + dt, yb, cb);
  x.resize(6);
  x << y, c;
  u = (cb - ca) / (std::min(duration, t + dt) - std::max(0.0, t - dt));
  z.resize(1);
  z << m.inducedVelocity(c(1), y(kVx), y(kVh), c(0), std::max(0.0, y(kH))).value;
}

/// A phase and its (reduced) dynamics, which also map its points to the output quantities.
struct MultirotorPhase
{
  PhaseSpec spec;
  std::shared_ptr<const ReducedMultirotorDynamics> dynamics;
};

/// Bounds, scales and guess of a phase, written for the full docs/vehicle_models.md point and then
/// restricted to the phase's shape.
MultirotorPhase makePhase(const std::shared_ptr<const um::MultirotorModel>& model, const MultirotorPhaseBuild& b,
                          int intervals, double x_max_m, double pitch_max_rad, const MeshSizes& mesh,
                          const AlongTrackWind& wind)
{
  const um::MultirotorParams& p = model->params();
  const double weight = model->weight_N();
  const double hover_power = std::max(1e-6, model->hoverPower(0.0));
  // rate regularization: 0.02 rad/s, or 1 % of the weight per second, costs 2 % of hover power
  // (these weights take 20 % fewer Ipopt iterations than half of them over 27 CONOP 0 requests, with
  // the same EHang grid energies within -0.16..+0.07 %; docs/transcription.md)
  const double w_theta = mesh.pitch_rate_weight > 0 ? mesh.pitch_rate_weight : 0.02 * hover_power / (0.02 * 0.02);
  const double w_thrust =
      mesh.thrust_rate_weight > 0 ? mesh.thrust_rate_weight : 0.02 * hover_power / std::pow(0.01 * weight, 2);
  auto full_dynamics = std::make_shared<MultirotorPhaseDynamics>(model, w_theta, w_thrust, wind);
  PhaseSpec f;
  f.initialize(full_dynamics, phaseName(b.kind), intervals);
  const double thrust_min = std::max(p.thrust_min_N, 0.05 * weight);
  f.state_lower << 0.0, p.altitude_min_m, p.ground_speed_min_mps, -p.descent_rate_max_mps, -pitch_max_rad,
      thrust_min;
  const double speed_max = b.speed_max_mps > 0 ? b.speed_max_mps : std::min(p.ground_speed_max_mps, p.vmo_mps);
  f.state_upper << x_max_m, p.altitude_max_m, speed_max, p.climb_rate_max_mps,
      pitch_max_rad, p.thrust_max_N;
  const double vh_hover = model->hoverInducedVelocity(weight, b.altitude_m > 0 ? b.altitude_m : 0.0).value;
  // actuator rate limits of the vehicle: without them the fastest arrivals of CONOP 5 used
  // pitch and thrust jerks no aircraft flies, and Ipopt wandered to rates of thousands of N/s
  const double pitch_rate_max = p.pitch_rate_max_dps * M_PI / 180.0;
  const double thrust_rate_max = p.thrust_rate_max_g_per_s * weight;
  f.control_lower << -pitch_rate_max, -thrust_rate_max;
  f.control_upper << pitch_rate_max, thrust_rate_max;
  f.algebraic_lower << 1e-3 * vh_hover;
  f.algebraic_upper << 20.0 * vh_hover;
  f.path_lower << 0.0, -kInf, p.vrs_ratio_min, -kInf, -kInf;
  f.path_upper << 0.0, p.max_power_W, b.kind == FlightPhase::Descent ? 0.0 : kInf, kInf, kInf;
  // scaling: typical magnitudes
  f.state_scale << std::max(1000.0, x_max_m), std::max(10.0, p.altitude_max_m / 5.0),
      std::max(1.0, p.cruise_speed_mps), std::max(1.0, p.descent_rate_max_mps), 0.3, weight;
  f.control_scale << 0.02, 0.01 * weight;
  f.algebraic_scale << vh_hover;
  f.path_scale << std::pow(vh_hover, 4), hover_power, 0.3, 1.0, 1.0;
  // initial guess: a smooth kinematic plan flown by inverse dynamics (guessPoint)
  const Eigen::Vector4d s0 = b.guess_start, s1 = b.guess_end;
  const double duration = std::max(b.duration_lower, std::min(b.duration_upper, b.guess_duration));
  std::shared_ptr<const um::MultirotorModel> m = model;
  const Eigen::VectorXd lo = f.state_lower, hi = f.state_upper;
  auto full_guess = [m, s0, s1, duration, lo, hi](double tau, Eigen::VectorXd& x, Eigen::VectorXd& u,
                                                  Eigen::VectorXd& z) {
    guessPoint(*m, s0, s1, duration, tau, lo, hi, x, u, z);
  };

  auto reduced = std::make_shared<ReducedMultirotorDynamics>(full_dynamics, reducedShape(b.shape), b.altitude_m,
                                                             b.speed_mps, b.x_m);
  const std::vector<int>&xs = reduced->stateMap(), &us = reduced->controlMap(), &zs = reduced->algebraicMap(),
                         &gs = reduced->pathMap();
  PhaseSpec ph;
  ph.initialize(reduced, phaseName(b.kind), intervals);
  ph.state_lower = pick(f.state_lower, xs, 0);
  ph.state_upper = pick(f.state_upper, xs, 0);
  ph.state_scale = pick(f.state_scale, xs, 0);
  ph.control_lower = pick(f.control_lower, us, 6);
  ph.control_upper = pick(f.control_upper, us, 6);
  ph.control_scale = pick(f.control_scale, us, 6);
  ph.algebraic_lower = pick(f.algebraic_lower, zs, 8);
  ph.algebraic_upper = pick(f.algebraic_upper, zs, 8);
  ph.algebraic_scale = pick(f.algebraic_scale, zs, 8);
  ph.path_lower = pick(f.path_lower, gs, 0);
  ph.path_upper = pick(f.path_upper, gs, 0);
  ph.path_scale = pick(f.path_scale, gs, 0);
  ph.duration_lower = b.duration_lower;
  ph.duration_upper = b.duration_upper;
  ph.guess_duration = std::max(b.duration_lower, std::min(b.duration_upper, b.guess_duration));
  ph.duration_scale = std::max(1.0, ph.guess_duration);
  ph.guess_function = [full_guess, xs, us, zs](double tau, Eigen::VectorXd& x, Eigen::VectorXd& u,
                                               Eigen::VectorXd& z) {
    Eigen::VectorXd xf, uf, zf;
    full_guess(tau, xf, uf, zf);
    x = pick(xf, xs, 0);
    u = pick(uf, us, 6);
    z = pick(zf, zs, 8);
  };
  return {ph, reduced};
}

/// Fastest steady VRS-safe glide that loses `drop_m` over `distance_m` [m/s], at most `v_max`:
/// V sin(alpha) <= 0 in steady flight needs -V_h >= V_x D_x / (m g), so the altitude lost over the
/// distance is at least distance V_x^2 (0.5 rho C_D F_x) / (m g). At sea-level density: an initial
/// guess, not a bound.
double glideSpeed(const um::MultirotorModel& m, double drop_m, double distance_m, double v_max)
{
  const um::MultirotorParams& p = m.params();
  const double k = 0.5 * m.density(0.0) * p.drag_coefficient * p.flat_plate_front_m2;
  const double v = std::sqrt(std::max(0.0, drop_m) * m.weight_N() / std::max(1e-6, distance_m * k));
  return std::max(1.0, std::min(v_max, v));
}

void fix(Eigen::VectorXd& lo, Eigen::VectorXd& hi, int i, double v)
{
  lo(i) = v;
  hi(i) = v;
}

enum class End
{
  Initial,
  Final
};

/// Fix quantity q (0 x, 1 h, 2 V_x, 3 V_h) at one end of a phase, if the phase carries it.
void fixQuantity(PhaseSpec& ph, End end, int q, double value)
{
  const int i = reducedOf(ph).stateIndex(q);
  if (i < 0)
    return;
  if (end == End::Initial)
    fix(ph.initial_state_lower, ph.initial_state_upper, i, value);
  else
    fix(ph.final_state_lower, ph.final_state_upper, i, value);
}

/// Chain phases (x, h, V_x, V_h continuous: linked where both phases carry them, else the
/// carrying side fixed to the other's constant), start and end conditions, RTA or min-time.
FlightOcp assemble(const std::shared_ptr<const um::MultirotorModel>& model, const std::vector<MultirotorPhaseBuild>& builds,
                   const Eigen::Vector4d& start, const Eigen::Vector4d& end, bool end_x_free, OcpObjective objective,
                   double time_to_arrival_s, double x_max_m, double pitch_max_rad, const MeshSizes& mesh,
                   const AlongTrackWind& wind = {})
{
  FlightOcp f;
  for (size_t i = 0; i < builds.size(); ++i)
  {
    const bool steady = builds[i].shape == MultirotorSegment::Hover || builds[i].shape == MultirotorSegment::LevelFixed;
    const int intervals = steady ? (i < mesh.fixed.size() ? mesh.fixed[i] : 1)  // x linear: exact
                                 : mesh.intervalsFor(builds[i].guess_duration, i);
    const MultirotorPhase phase = makePhase(model, builds[i], intervals, x_max_m, pitch_max_rad, mesh, wind);
    f.addPhase(phase.spec, builds[i].kind, phase.dynamics);
    if (f.tod_phase < 0 && builds[i].kind == FlightPhase::Descent)
      f.tod_phase = static_cast<int>(i);
  }
  for (size_t i = 0; i + 1 < builds.size(); ++i)
  {
    PhaseSpec &a = f.problem.phases[i], &b = f.problem.phases[i + 1];
    Linkage link;  // pitch and thrust may jump between phases
    link.phase = static_cast<int>(i);
    for (int q = kX; q <= kVh; ++q)
    {
      const int ia = reducedOf(a).stateIndex(q), ib = reducedOf(b).stateIndex(q);
      if (ia >= 0 && ib >= 0)
      {
        link.states.push_back(ia);
        link.next_states.push_back(ib);
      }
      else if (ia >= 0)
        fixQuantity(a, End::Final, q, reducedOf(b).heldValue(q));
      else if (ib >= 0)
        fixQuantity(b, End::Initial, q, reducedOf(a).heldValue(q));
    }
    if (!link.states.empty())
      f.problem.linkages.push_back(link);
  }
  for (int q = kX; q <= kVh; ++q)
  {
    fixQuantity(f.problem.phases.front(), End::Initial, q, start(q));
    if (!(q == kX && end_x_free))
      fixQuantity(f.problem.phases.back(), End::Final, q, end(q));
  }
  LinearEventConstraint total;
  for (size_t i = 0; i < builds.size(); ++i)
    total.terms.push_back({static_cast<int>(i), EndpointKind::Duration, 0, 1.0});
  total.scale = std::max(1.0, time_to_arrival_s);
  double guess_total = 0.0;
  for (const auto& b : builds)
    guess_total += b.guess_duration;
  if (objective == OcpObjective::Energy)
  {
    total.lower = total.upper = time_to_arrival_s;
    f.problem.events.push_back(total);
    f.problem.objective_scale = std::max(1.0, model->hoverPower(0.0) * time_to_arrival_s);
  }
  else
  {
    f.problem.mayer = total.terms;
    f.problem.lagrange_weight = 0.0;
    f.problem.objective_scale = std::max(1.0, guess_total);
  }
  return f;
}

}  // namespace

MultirotorPhaseDynamics::MultirotorPhaseDynamics(std::shared_ptr<const um::MultirotorModel> model,
                                                 double pitch_rate_weight, double thrust_rate_weight, AlongTrackWind wind)
  : model_(std::move(model)), pitch_rate_weight_(pitch_rate_weight), thrust_rate_weight_(thrust_rate_weight),
    wind_(std::move(wind))
{
}

void MultirotorPhaseDynamics::evaluate(const double* w, double* out, double* jacobian) const
{
  // w = [x, h, Vx, Vh, theta, T, dtheta, dT, v_i]
  const double h = w[1], vx_ground = w[2], vh = w[3], theta = w[4], thrust = w[5], dtheta = w[6], dthrust = w[7],
               vi = w[8];
  // the model flies the airspeed V_x - W(h) (docs/conops.md "Wind"); x advances at the ground speed
  double dwind_dh = 0.0;
  const double vx = vx_ground - wind_.at(h, &dwind_dh);
  const um::MultirotorState y(w[0], h, vx, vh);
  const um::MultirotorControl u(theta, thrust);
  um::MultirotorDynamicsJacobian dj;
  const Eigen::Vector4d f = model_->dynamics(y, u, jacobian ? &dj : nullptr);
  const um::MultirotorScalar r = model_->inducedVelocityResidual(vi, thrust, vx, vh, theta, h);
  const um::MultirotorScalar P = model_->power(thrust, vi, vx, vh, theta);
  const um::MultirotorScalar vrs = model_->vrsRatio(thrust, vx, vh, theta, h);
  for (int i = 0; i < 4; ++i)
    out[i] = f(i);
  out[0] = vx_ground;
  out[4] = dtheta;
  out[5] = dthrust;
  out[6] = r.value;
  out[7] = P.value;
  out[8] = vrs.value;
  out[9] = f(2);
  out[10] = f(3);
  out[11] = P.value + pitch_rate_weight_ * dtheta * dtheta + thrust_rate_weight_ * dthrust * dthrust;
  if (!jacobian)
    return;
  constexpr int n = 9;
  std::fill(jacobian, jacobian + 12 * n, 0.0);
  for (int i = 0; i < 4; ++i)
  {
    for (int c = 0; c < 4; ++c)
      jacobian[i * n + c] = dj.df_dy(i, c);
    jacobian[i * n + 4] = dj.df_du(i, 0);
    jacobian[i * n + 5] = dj.df_du(i, 1);
  }
  jacobian[4 * n + 6] = 1.0;
  jacobian[5 * n + 7] = 1.0;
  putRow(jacobian + 6 * n, r);
  putRow(jacobian + 7 * n, P);
  putRow(jacobian + 8 * n, vrs);
  // chain rule of the airspeed: d/dh gains -dW/dh times d/dV_x (not in dx/dt = V_x, dh/dt = V_h)
  if (dwind_dh != 0.0)
    for (int row = 2; row < 9; ++row)
      jacobian[row * n + 1] -= dwind_dh * jacobian[row * n + 2];
  for (int c = 0; c < 6; ++c)
  {
    jacobian[9 * n + c] = jacobian[2 * n + c];
    jacobian[10 * n + c] = jacobian[3 * n + c];
  }
  putRow(jacobian + 11 * n, P);
  jacobian[11 * n + 6] = 2.0 * pitch_rate_weight_ * dtheta;
  jacobian[11 * n + 7] = 2.0 * thrust_rate_weight_ * dthrust;
}

void MultirotorPhaseDynamics::toProfile(const double* w, const double* out, ProfilePoint& pt) const
{
  pt.x = w[0];
  pt.h = w[1];
  pt.vx = w[2];
  pt.vh = w[3];
  pt.pitch = w[4];
  pt.thrust = w[5];
  pt.power = out[7];
}

double MultirotorPhaseDynamics::alongTrack(const PhaseSolution& phase, int point) const
{
  return phase.states(point, 0);
}

void MultirotorPhaseDynamics::alongTrackAltitude(const Eigen::VectorXd& state, double& x_m, double& h_m) const
{
  x_m = state(0);
  h_m = state(1);
}

ReducedMultirotorDynamics::ReducedMultirotorDynamics(std::shared_ptr<const MultirotorPhaseDynamics> full,
                                                     MultirotorPhaseShape shape, double altitude_m,
                                                     double speed_mps, double x_m)
  : full_(std::move(full)), shape_(shape)
{
  std::fill(constants_, constants_ + 9, 0.0);
  constants_[0] = x_m;
  constants_[1] = altitude_m;
  const um::MultirotorModel& model = full_->model();
  switch (shape)
  {
    case MultirotorPhaseShape::Free:
      states_ = {0, 1, 2, 3, 4, 5};
      controls_ = {6, 7};
      algebraic_ = {8};
      path_ = {kResidual, kPower, kVrs};
      num_integrated_ = 4;
      break;
    case MultirotorPhaseShape::Steady:
    {
      // steady level flight at the ground speed: the trim of its airspeed V - W(h) (docs/conops.md "Wind")
      const um::MultirotorLevelTrim trim = model.levelTrim(speed_mps - full_->wind().at(altitude_m), altitude_m);
      constants_[2] = speed_mps;
      constants_[4] = trim.theta_rad;
      constants_[5] = trim.thrust_N;
      constants_[8] = trim.induced_velocity_mps;
      states_ = {0};
      num_integrated_ = 1;
      break;
    }
    case MultirotorPhaseShape::Level:
      states_ = {0, 2, 4};
      controls_ = {6};
      algebraic_ = {8};
      path_ = {kResidual, kPower, kVrs};
      num_integrated_ = 2;
      break;
    case MultirotorPhaseShape::Vertical:
      states_ = {1, 3, 5};
      controls_ = {7};
      algebraic_ = {8};
      path_ = {kResidual, kPower, kVrs};
      num_integrated_ = 2;
      break;
  }
  buildMaps();
}

void ReducedMultirotorDynamics::buildMaps()
{
  // output rows: f of the carried states, the kept path constraints, L
  output_rows_ = states_;
  for (int r : path_)
    output_rows_.push_back(6 + r);
  output_rows_.push_back(kFullOutputs - 1);
  point_columns_ = states_;
  point_columns_.insert(point_columns_.end(), controls_.begin(), controls_.end());
  point_columns_.insert(point_columns_.end(), algebraic_.begin(), algebraic_.end());
  // full point [x, h, Vx, Vh, theta, T, dtheta, dT, v_i]: x and the rate controls enter affinely
  nonlinear_columns_.clear();
  for (size_t c = 0; c < point_columns_.size(); ++c)
    if (point_columns_[c] != 0 && point_columns_[c] != 6 && point_columns_[c] != 7)
      nonlinear_columns_.push_back(static_cast<int>(c));
}

void ReducedMultirotorDynamics::hessian(const double* w, const double* weights, double* H) const
{
  differenceHessian(w, weights, H, nonlinear_columns_);
  const int n = numPointVariables();
  const double weight_L = weights[numOutputs() - 1];
  for (size_t c = 0; c < point_columns_.size(); ++c)
    if (point_columns_[c] == 6)
      H[c * n + c] = 2.0 * full_->pitchRateWeight() * weight_L;
    else if (point_columns_[c] == 7)
      H[c * n + c] = 2.0 * full_->thrustRateWeight() * weight_L;
}

int ReducedMultirotorDynamics::stateIndex(int full_index) const
{
  for (size_t i = 0; i < states_.size(); ++i)
    if (states_[i] == full_index)
      return static_cast<int>(i);
  return -1;
}

void ReducedMultirotorDynamics::expand(const double* w, double* full_point) const
{
  std::copy(constants_, constants_ + 9, full_point);
  int k = 0;
  for (const std::vector<int>* map : {&states_, &controls_, &algebraic_})
    for (int j : *map)
      full_point[j] = w[k++];
  if (shape_ == MultirotorPhaseShape::Level)
    full_point[5] = full_->model().weight_N() / std::cos(full_point[4]);  // T cos(theta) = m g
}

void ReducedMultirotorDynamics::evaluate(const double* w, double* out, double* jacobian) const
{
  double wf[kFullVars], of[kFullOutputs], jf[kFullOutputs * kFullVars];
  expand(w, wf);
  full_->evaluate(wf, of, jacobian ? jf : nullptr);
  const int* const rows = output_rows_.data();
  const int* const cols = point_columns_.data();
  const int m = static_cast<int>(output_rows_.size()), n = numPointVariables();
  for (int r = 0; r < m; ++r)
    out[r] = of[rows[r]];
  if (!jacobian)
    return;
  // d full point / d w: identity on the mapped entries, plus dT/dtheta in level flight
  for (int r = 0; r < m; ++r)
  {
    const double* const full_row = jf + rows[r] * kFullVars;
    double* const row = jacobian + r * n;
    for (int c = 0; c < n; ++c)
      row[c] = full_row[cols[c]];
  }
  if (shape_ == MultirotorPhaseShape::Level)
  {
    const int theta_col = stateIndex(4);
    const double dthrust_dtheta = full_->model().weight_N() * std::sin(wf[4]) / std::pow(std::cos(wf[4]), 2);
    if (theta_col >= 0)
      for (int r = 0; r < m; ++r)
        jacobian[r * n + theta_col] += jf[rows[r] * kFullVars + 5] * dthrust_dtheta;
  }
}

void ReducedMultirotorDynamics::toProfile(const double* w, const double*, ProfilePoint& pt) const
{
  double wf[9], of[12];
  expand(w, wf);
  full_->evaluate(wf, of, nullptr);
  full_->toProfile(wf, of, pt);
}

double ReducedMultirotorDynamics::alongTrack(const PhaseSolution& phase, int point) const
{
  const int i = stateIndex(0);
  return i >= 0 ? phase.states(point, i) : constants_[0];
}

void ReducedMultirotorDynamics::alongTrackAltitude(const Eigen::VectorXd& state, double& x_m, double& h_m) const
{
  const int ix = stateIndex(0), ih = stateIndex(1);
  x_m = ix >= 0 ? state(ix) : constants_[0];
  h_m = ih >= 0 ? state(ih) : constants_[1];
}

double MultirotorMission::fixedTodDistance() const
{
  return (initial_altitude_m - final_altitude_m) / std::tan(tod_glide_angle_rad);
}

double MultirotorMission::cruiseToFixedTodTime_s() const
{
  return (distance_m - std::min(fixedTodDistance(), distance_m)) / std::max(1.0, initial_speed_mps);
}

std::string MultirotorConopCheck::levelCruiseRule() const
{
  // the level-speed limit is one of airspeed: the ground speed less the tailwind
  const double airspeed = mission.initial_speed_mps - mission.wind.at(mission.initial_altitude_m);
  if (fixed_pitch && airspeed > model.maxLevelSpeed(mission.pitch_max_rad, mission.initial_altitude_m))
    return "initial_speed above the maximum level speed with the fixed-pitch bound (airspeed " +
           std::to_string(airspeed) + " m/s)";
  return "";
}

std::string MultirotorConopCheck::fixedTodRules() const
{
  const std::string level = levelCruiseRule();
  if (!level.empty())
    return level;
  if (mission.distance_m <= mission.fixedTodDistance())
    return "distance_to_go shorter than the 3 deg TOD distance " + std::to_string(mission.fixedTodDistance()) + " m";
  return "";
}

MultirotorConopKit::MultirotorConopKit(std::shared_ptr<const um::MultirotorModel> model,
                                       const MultirotorMission& mission, OcpObjective objective,
                                       double time_to_arrival_s, const MeshSizes& mesh)
  : model_(std::move(model)), mission_(mission), objective_(objective), time_to_arrival_s_(time_to_arrival_s),
    mesh_(mesh)
{
  const MultirotorMission& m = mission_;
  total_s_ = objective == OcpObjective::Energy ? time_to_arrival_s
                                               : m.distance_m / std::max(1.0, m.nominal_speed_mps) +
                                                     m.vertical_descent_s + m.transition_s + 60.0;
  duration_max_s_ = objective == OcpObjective::Energy ? time_to_arrival_s : 1e5;
}

double MultirotorConopKit::fixedTodDistance_m() const
{
  return std::min(mission_.fixedTodDistance(), mission_.distance_m);
}

double MultirotorConopKit::cruiseToFixedTodTime_s() const { return mission_.cruiseToFixedTodTime_s(); }

void MultirotorConopKit::addCruise(MultirotorSegment shape, double x_end_m, double v_end_mps, double duration_s)
{
  const double h0 = mission_.initial_altitude_m, V0 = mission_.initial_speed_mps;
  MultirotorPhaseBuild c;
  c.kind = FlightPhase::Cruise;
  c.shape = shape;
  c.speed_mps = V0;
  c.altitude_m = h0;
  c.duration_upper = duration_max_s_;
  c.guess_duration = duration_s;
  c.guess_start = Eigen::Vector4d(0.0, h0, V0, 0.0);
  c.guess_end = Eigen::Vector4d(x_end_m, h0, v_end_mps, 0.0);
  add(c);
}

void MultirotorConopKit::addFreeDescent(double x_tod_m, double v_tod_mps, double duration_s)
{
  MultirotorPhaseBuild d;
  d.kind = FlightPhase::Descent;
  d.shape = MultirotorSegment::Free;
  d.duration_upper = duration_max_s_;
  d.guess_duration = duration_s;
  d.guess_start = Eigen::Vector4d(x_tod_m, mission_.initial_altitude_m, v_tod_mps, 0.0);
  d.guess_end = Eigen::Vector4d(mission_.distance_m, mission_.final_altitude_m, 0.0, 0.0);
  add(d);
}

void MultirotorConopKit::addVerticalDescent()
{
  const double D = mission_.distance_m;
  MultirotorPhaseBuild d;
  d.kind = FlightPhase::Descent;
  d.shape = MultirotorSegment::Vertical;
  d.x_m = D;
  d.duration_lower = d.duration_upper = d.guess_duration = mission_.vertical_descent_s;
  d.guess_start = Eigen::Vector4d(D, mission_.initial_altitude_m, 0.0, 0.0);
  d.guess_end = Eigen::Vector4d(D, mission_.final_altitude_m, 0.0, 0.0);
  add(d);
}

void MultirotorConopKit::addHover(double x_m, double altitude_m, double duration_s)
{
  MultirotorPhaseBuild hv;
  hv.kind = FlightPhase::Hover;
  hv.shape = MultirotorSegment::Hover;
  hv.altitude_m = altitude_m;
  hv.x_m = x_m;
  hv.duration_lower = 0.0;
  hv.duration_upper = duration_max_s_;
  hv.guess_duration = std::max(0.0, duration_s);
  hv.guess_start = hv.guess_end = Eigen::Vector4d(x_m, altitude_m, 0.0, 0.0);
  add(hv);
}

void MultirotorConopKit::addPadHover(double altitude_m, double duration_s)
{
  addHover(mission_.distance_m, altitude_m, duration_s);
}

void MultirotorConopKit::addHold(double x_m, double duration_s)
{
  addHover(x_m, mission_.initial_altitude_m, duration_s);
}

void MultirotorConopKit::addCruiseThenFreeDescent(MultirotorSegment shape)
{
  const double x_tod = mission_.distance_m - fixedTodDistance_m(), t_cruise = cruiseToFixedTodTime_s();
  addCruise(shape, x_tod, mission_.initial_speed_mps, t_cruise);
  addFreeDescent(x_tod, mission_.initial_speed_mps, std::max(60.0, total_s_ - t_cruise));
}

void MultirotorConopKit::addFixedTodDescent(double available_s)
{
  // A descent from a fixed TOD cannot climb (V sin(alpha) <= 0), and the fastest steady glide over
  // the fixed distance (glideSpeed: about 10 m/s for the EHang) absorbs only so much time; the rest
  // is cheapest spent stopped. Where the aircraft stops is not left to the optimizer (in the denser
  // air low over the pad a hover costs less): the descent keeps moving (a glide of ground speed >=
  // kGlideSpeedMin_mps, then a flare of at most kFlareMax_s to rest at the fix), and the delay beyond
  // the fastest descent waits in a hold at cruise altitude before the TOD, its own phase of free
  // duration (a stop inside the descent's mesh takes 200-300 RTA-solve iterations, the phase about 20).
  // Decelerating into the hold and re-accelerating to the TOD cost time and energy; a delay up to
  // kTodHoldMinDelay_s the slower glide absorbs.
  const MultirotorMission& m = mission_;
  const double d3 = fixedTodDistance_m(), x_tod = m.distance_m - d3, h0 = m.initial_altitude_m;
  const double V0 = m.initial_speed_mps, t_tr = m.transition_s;
  const double glide = std::max(60.0, d3 / glideSpeed(*model_, h0 - m.final_altitude_m, d3, V0));
  const double fastest = m.fastest_tod_descent_s > 0.0 ? m.fastest_tod_descent_s : glide;
  const bool hold =
      objective_ == OcpObjective::Energy && !phases_.empty() && available_s > fastest + kTodHoldMinDelay_s;
  double v_tod = phases_.empty() ? V0 : phases_.back().guess_end(2);
  if (hold)
  {
    const double d_acc = 0.5 * V0 * t_tr, x_hold = x_tod - d_acc;
    MultirotorPhaseBuild& before = phases_.back();
    const bool fixed_speed = before.shape == MultirotorSegment::LevelFixed;
    if (fixed_speed)
    {
      // a level deceleration into the hold, as CONOP 4's above the vertiport
      const double x_dec = std::max(before.guess_start(0), x_hold - 0.5 * before.speed_mps * t_tr);
      before.guess_end(0) = x_dec;
      before.guess_duration = std::max(1.0, (x_dec - before.guess_start(0)) / std::max(1.0, before.speed_mps));
      add(levelTransition(x_dec, before.speed_mps, x_hold, 0.0, t_tr));
    }
    else
      before.guess_end = Eigen::Vector4d(x_hold, h0, 0.0, 0.0);  // the free-speed cruise decelerates into it
    addHold(x_hold, available_s - fastest - t_tr);
    // where exactly is free: within V0 transition_s of the TOD after a fixed-speed cruise (whose resumption
    // at a free speed is short), anywhere before the TOD after a free-speed one
    phases_.back().x_lower_m = fixed_speed ? x_tod - 2.0 * d_acc : 0.0;
    phases_.back().x_upper_m = x_tod;
    MultirotorPhaseBuild accel = levelTransition(x_hold, 0.0, x_tod, V0, t_tr);
    accel.kind = FlightPhase::Cruise;  // the cruise resumes
    accel.duration_lower = 1.0;
    accel.duration_upper = duration_max_s_;
    add(accel);
    v_tod = V0;
  }
  if (!phases_.empty())
    final_fixes_.push_back({static_cast<int>(phases_.size()) - 1, MultirotorKinematic::AlongTrack, x_tod});
  if (objective_ != OcpObjective::Energy)
  {
    addFreeDescent(x_tod, v_tod, std::min(available_s, glide));  // the fastest descent never waits
    return;
  }
  const double descent_s = hold ? fastest : available_s;
  // the glide ends just before the fix at the speed floor, the flare stops there
  const double hf = m.final_altitude_m, D = m.distance_m;
  const double flare_s = 0.5 * kFlareMax_s, x_flare = D - 0.5 * kGlideSpeedMin_mps * flare_s;
  MultirotorPhaseBuild g;
  g.kind = FlightPhase::Descent;
  g.shape = MultirotorSegment::Free;
  g.speed_min_mps = kGlideSpeedMin_mps;
  g.duration_upper = duration_max_s_;
  g.guess_duration = std::max(1.0, descent_s - flare_s);
  g.guess_start = Eigen::Vector4d(x_tod, h0, std::max(kGlideSpeedMin_mps, v_tod), 0.0);
  g.guess_end = Eigen::Vector4d(x_flare, hf, kGlideSpeedMin_mps, 0.0);
  add(g);
  MultirotorPhaseBuild flare = g;
  flare.speed_min_mps = 0.0;
  flare.duration_lower = 1.0;
  flare.duration_upper = kFlareMax_s;
  flare.guess_duration = flare_s;
  flare.guess_start = g.guess_end;
  flare.guess_end = Eigen::Vector4d(D, hf, 0.0, 0.0);
  add(flare);
}

MultirotorPhaseBuild MultirotorConopKit::levelTransition(double x_start_m, double v_start_mps, double x_end_m,
                                                         double v_end_mps, double duration_s) const
{
  const double h0 = mission_.initial_altitude_m;
  MultirotorPhaseBuild tr;
  tr.kind = FlightPhase::Transition;
  tr.shape = MultirotorSegment::LevelFree;
  tr.altitude_m = h0;
  tr.duration_lower = tr.duration_upper = tr.guess_duration = duration_s;
  tr.guess_start = Eigen::Vector4d(x_start_m, h0, v_start_mps, 0.0);
  tr.guess_end = Eigen::Vector4d(x_end_m, h0, v_end_mps, 0.0);
  return tr;
}

FlightOcp MultirotorConopKit::assemble() const
{
  const MultirotorMission& m = mission_;
  // an aircraft already flying faster than the model's max ground speed (up to VMO) may keep that speed
  const um::MultirotorParams& p = model_->params();
  std::vector<MultirotorPhaseBuild> builds = phases_;
  for (auto& phase : builds)
    phase.speed_max_mps = std::max(std::min(p.ground_speed_max_mps, p.vmo_mps), m.initial_speed_mps);
  const Eigen::Vector4d start(0.0, m.initial_altitude_m, m.initial_speed_mps, 0.0),
      end(m.distance_m, m.final_altitude_m, 0.0, 0.0);
  // intervals per phase of another phase structure (a warm start from an RTA on the other side of the
  // hold's threshold) do not fit these phases: size them by their durations instead
  MeshSizes mesh = mesh_;
  if (mesh.fixed.size() != builds.size())
    mesh.fixed.clear();
  FlightOcp f = uam_trajopt::assemble(model_, builds, start, end, false, objective_, time_to_arrival_s_, m.distance_m,
                                      m.pitch_max_rad, mesh, m.wind);
  for (const FinalFix& fx : final_fixes_)
    fixFinal(f, fx.phase, fx.quantity, fx.value);
  for (size_t i = 0; i < builds.size(); ++i)
  {
    PhaseSpec& ph = f.problem.phases[i];
    const int ix = reducedOf(ph).stateIndex(kX), ivx = reducedOf(ph).stateIndex(kVx);
    if (builds[i].speed_min_mps > 0.0 && ivx >= 0)
      ph.state_lower(ivx) = std::max(ph.state_lower(ivx), builds[i].speed_min_mps);
    if (builds[i].x_upper_m > builds[i].x_lower_m && ix >= 0)
    {
      ph.state_lower(ix) = std::max(ph.state_lower(ix), builds[i].x_lower_m);
      ph.state_upper(ix) = std::min(ph.state_upper(ix), builds[i].x_upper_m);
    }
  }
  return f;
}

void MultirotorConopKit::fixFinal(FlightOcp& ocp, int phase, MultirotorKinematic q, double value)
{
  fixQuantity(ocp.problem.phases.at(phase), End::Final, static_cast<int>(q), value);
}

void MultirotorConopKit::stopAboveVertiport(FlightOcp& ocp, int phase, const MultirotorMission& mission)
{
  fixFinal(ocp, phase, MultirotorKinematic::AlongTrack, mission.distance_m);
  fixFinal(ocp, phase, MultirotorKinematic::GroundSpeed, 0.0);
}

FlightOcp buildMultirotorConop(std::shared_ptr<const um::MultirotorModel> model, const MultirotorMission& m,
                               const ConopBuilder& conop, OcpObjective objective, double time_to_arrival_s,
                               const MeshSizes& mesh)
{
  MultirotorConopKit kit(std::move(model), m, objective, time_to_arrival_s, mesh);
  return conop.build(kit);
}

FlightOcp buildFixedTodDescent(std::shared_ptr<const um::MultirotorModel> model, const MultirotorMission& m,
                               OcpObjective objective, double duration_s, const MeshSizes& mesh)
{
  MultirotorMission descent = m;  // the same geometry from the TOD on
  descent.distance_m = std::min(m.fixedTodDistance(), m.distance_m);
  MultirotorConopKit kit(std::move(model), descent, objective, duration_s, mesh);
  kit.addFixedTodDescent(duration_s > 0.0 ? duration_s : 3600.0);  // alone: no hold; min time: the glide guess
  return kit.assemble();
}

FlightOcp buildVerticalDescent(std::shared_ptr<const um::MultirotorModel> model, const MultirotorMission& m,
                               OcpObjective objective, double duration_s, const MeshSizes& mesh)
{
  MultirotorPhaseBuild d;
  d.kind = FlightPhase::Descent;
  d.shape = MultirotorSegment::Vertical;
  d.x_m = 0.0;
  const double t_guess = duration_s > 0 ? duration_s
                                        : 1.2 * (m.initial_altitude_m - m.final_altitude_m) /
                                              std::max(0.1, model->maxVrsSafeDescentRate(m.final_altitude_m));
  d.duration_lower = objective == OcpObjective::Energy ? duration_s : 1.0;
  d.duration_upper = objective == OcpObjective::Energy ? duration_s : 1e4;
  d.guess_duration = t_guess;
  d.guess_start = Eigen::Vector4d(0.0, m.initial_altitude_m, 0.0, 0.0);
  d.guess_end = Eigen::Vector4d(0.0, m.final_altitude_m, 0.0, 0.0);
  return assemble(model, {d}, d.guess_start, d.guess_end, false, objective, duration_s, 1000.0, m.pitch_max_rad,
                  mesh, m.wind);
}

FlightOcp buildMinimumEnergyVerticalDescent(std::shared_ptr<const um::MultirotorModel> model, const MultirotorMission& m,
                                            double duration_lower_s, double duration_upper_s, const MeshSizes& mesh)
{
  if (!(duration_lower_s > 0.0 && duration_upper_s >= duration_lower_s))
    throw std::invalid_argument("vertical descent duration bounds need 0 < lower <= upper");
  FlightOcp f = buildVerticalDescent(model, m, OcpObjective::Energy, duration_lower_s, mesh);
  // buildVerticalDescent fixes the duration twice: the phase's bounds and the total-duration event
  // assemble() appends last; both become the range
  f.problem.phases[0].duration_lower = duration_lower_s;
  f.problem.phases[0].duration_upper = duration_upper_s;
  LinearEventConstraint& total = f.problem.events.back();
  total.lower = duration_lower_s;
  total.upper = duration_upper_s;
  return f;
}

FlightOcp buildConstantSpeedMission(std::shared_ptr<const um::MultirotorModel> model, const ConstantSpeedMission& m,
                                    const MeshSizes& mesh)
{
  const um::MultirotorParams& p = model->params();
  const double h0 = m.end_altitude_m, hc = m.cruise_altitude_m, v0 = m.end_speed_mps, vc = m.cruise_speed_mps;
  if (!(hc >= h0 && hc <= p.altitude_max_m))
    throw std::invalid_argument("mission cruise altitude " + std::to_string(hc) + " m outside [end altitude " +
                                std::to_string(h0) + " m, altitude_max_m " + std::to_string(p.altitude_max_m) + " m]");
  const double climb_m = hc - h0;
  const bool level = climb_m <= 0.0;
  const double accel_guess = std::max(2.0, vc / 2.0);  // ~2 m/s^2
  const double x_max = std::max(1000.0, 2.0 * p.vmo_mps * m.duration_s);
  // fastest vertical parts of the climb and the descent, and guesses at half those rates
  const double climb_min_s = climb_m / p.climb_rate_max_mps, descent_min_s = climb_m / p.descent_rate_max_mps;
  const double climb_guess = std::max(accel_guess, 2.0 * climb_min_s);
  const double descent_guess = std::max(accel_guess, 2.0 * descent_min_s);
  const double x1 = 0.5 * vc * climb_guess;
  const double t_cruise = std::max(1.0, m.duration_s - climb_guess - descent_guess);
  const double x2 = x1 + vc * t_cruise;
  const Eigen::Vector4d start(0.0, h0, v0, 0.0);
  std::vector<MultirotorPhaseBuild> b(3);
  b[0].kind = level ? FlightPhase::Cruise : FlightPhase::Transition;
  b[0].shape = level ? MultirotorSegment::LevelFree : MultirotorSegment::Free;
  b[0].guess_start = start;
  b[0].guess_end = Eigen::Vector4d(x1, hc, vc, 0.0);
  b[0].guess_duration = climb_guess;
  b[0].duration_lower = std::max(0.1, climb_min_s);
  b[0].duration_upper = std::min(m.duration_s, kMissionTransientMax_s + climb_min_s);
  b[1].shape = MultirotorSegment::LevelFixed;
  b[1].speed_mps = vc;
  b[1].altitude_m = hc;
  b[1].guess_start = b[0].guess_end;
  b[1].guess_end = Eigen::Vector4d(x2, hc, vc, 0.0);
  b[1].guess_duration = t_cruise;
  b[1].duration_lower = 0.1;
  b[1].duration_upper = m.duration_s;
  b[2].kind = level ? FlightPhase::Cruise : FlightPhase::Descent;
  b[2].shape = b[0].shape;
  b[2].guess_start = b[1].guess_end;
  b[2].guess_end = Eigen::Vector4d(x2 + 0.5 * vc * descent_guess, h0, v0, 0.0);
  b[2].guess_duration = descent_guess;
  b[2].duration_lower = std::max(0.1, descent_min_s);
  b[2].duration_upper = std::min(m.duration_s, kMissionTransientMax_s + descent_min_s);
  b[0].altitude_m = b[2].altitude_m = h0;
  const Eigen::Vector4d end(0.0, h0, v0, 0.0);
  FlightOcp f = assemble(model, b, start, end, true, OcpObjective::Energy, m.duration_s, x_max,
                         p.pitch_max_deg * M_PI / 180.0, mesh);
  for (int i : {0, 2})
  {
    PhaseSpec& ph = f.problem.phases[i];
    ph.state_upper(reducedOf(ph).stateIndex(kVx)) = vc;  // no faster than the cruise
    const int ih = reducedOf(ph).stateIndex(kH);
    if (ih >= 0)
      ph.state_lower(ih) = h0;  // no lower than the ends
  }
  return f;
}

}  // namespace uam_trajopt
