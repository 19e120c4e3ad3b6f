// Tilt-wing (Vahana) arrival of docs/vehicle_models.md on uam_vehicle_models::TiltWingModel.
#include <uam_trajopt/tiltwing_ocp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace uam_trajopt
{
namespace um = uam_vehicle_models;
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Row of d/d(V, alpha, T) from a TiltWingScalar into a cruise Jacobian row (w = [x, V, alpha, T]).
void cruiseRow(double* row, const um::TiltWingScalar& s)
{
  row[0] = 0.0;
  row[1] = s.d_speed;
  row[2] = s.d_alpha;
  row[3] = s.d_thrust;
}
/// Initial guess of the vertical descent h0 -> hf lasting duration_s: a smooth trapezoidal
/// descent-rate profile (cubic smoothstep ramps over 15 % of the motion at each end) lasting
/// motion_s, then hover at hf for the rest of duration_s, if any. Thrust by inverse dynamics
/// T = W + m dV_c/dt + D(V_c), its rate by central differences: the guess nearly satisfies the
/// dynamics.
void descentGuess(const um::TiltWingModel& model, double h0, double hf, double motion_s, double duration_s,
                  double tau, Eigen::VectorXd& x, Eigen::VectorXd& u)
{
  constexpr double ramp = 0.15;
  const double v_max = (hf - h0) / (motion_s * (1.0 - ramp));  // negative
  // normalized descent-rate profile g(s), its integral G(s) and derivative dg/ds, s in [0, 1]
  auto profile = [ramp](double s, double& g, double& G, double& dg) {
    auto rise = [ramp](double q, double& gr, double& Gr, double& dgr) {  // q in [0, 1] of the ramp
      gr = q * q * (3.0 - 2.0 * q);
      Gr = ramp * (q * q * q - 0.5 * q * q * q * q);
      dgr = 6.0 * q * (1.0 - q) / ramp;
    };
    s = std::max(0.0, std::min(1.0, s));
    if (s < ramp)
      rise(s / ramp, g, G, dg);
    else if (s <= 1.0 - ramp)
    {
      g = 1.0;
      G = 0.5 * ramp + (s - ramp);
      dg = 0.0;
    }
    else
    {
      double Gr;
      rise((1.0 - s) / ramp, g, Gr, dg);
      dg = -dg;
      G = (1.0 - ramp) - Gr;
    }
  };
  auto at = [&](double t, double& h, double& vc, double& thrust) {
    t = std::max(0.0, std::min(duration_s, t));
    double g, G, dg;
    profile(t / motion_s, g, G, dg);
    h = h0 + v_max * motion_s * G;
    vc = v_max * g;
    const double acc = v_max * dg / motion_s;
    // verticalAcceleration at T = W is -D/m
    thrust = model.weight_N() + model.params().mass_kg * (acc - model.verticalAcceleration(vc, model.weight_N(), h).value);
  };
  const double t = tau * duration_s, dt = std::min(1.0, 0.01 * duration_s);
  double h, vc, thrust, ha, va, ta, hb, vb, tb;
  at(t, h, vc, thrust);
  at(t - dt, ha, va, ta);
  at(t + dt, hb, vb, tb);
  x.resize(3);
  x << h, vc, thrust;
  u.resize(1);
  u << (tb - ta) / (std::min(duration_s, t + dt) - std::max(0.0, t - dt));
}
}  // namespace

TiltWingPhaseDynamics::TiltWingPhaseDynamics(std::shared_ptr<const um::TiltWingModel> model, FlightPhase kind,
                                             double altitude_m, double x_m, double thrust_rate_weight,
                                             double tailwind_mps)
  : model_(std::move(model)), kind_(kind), altitude_m_(altitude_m), x_m_(x_m), thrust_rate_weight_(thrust_rate_weight),
    tailwind_mps_(tailwind_mps)
{
}

int TiltWingPhaseDynamics::numStates() const
{
  return kind_ == FlightPhase::Hover ? 1 : (kind_ == FlightPhase::Descent ? 3 : 2);
}
int TiltWingPhaseDynamics::numControls() const
{
  return kind_ == FlightPhase::Cruise ? 2 : (kind_ == FlightPhase::Descent ? 1 : 0);
}
int TiltWingPhaseDynamics::numPathConstraints() const
{
  return kind_ == FlightPhase::Cruise ? 4 : (kind_ == FlightPhase::Descent ? 2 : 0);
}

void TiltWingPhaseDynamics::evaluate(const double* w, double* out, double* J) const
{
  const int n = numPointVariables();
  if (J)
    std::fill(J, J + numOutputs() * n, 0.0);
  const double h0 = altitude_m_;
  switch (kind_)
  {
    case FlightPhase::Cruise:
    {
      // x advances at the ground speed V, the wing flies the airspeed (d/dV = d/dV_a: W_0 is constant)
      const double V = w[1], airspeed = V - tailwind_mps_, alpha = w[2], T = w[3];
      const um::TiltWingScalar acc = model_->cruiseAcceleration(airspeed, alpha, T, h0);
      const um::TiltWingScalar res = model_->cruiseVerticalForceResidual(airspeed, alpha, T, h0);
      const um::TiltWingScalar P = model_->cruisePower(airspeed, alpha, T);
      const um::TiltWingScalar cl = model_->liftCoefficient(alpha);
      out[0] = V;
      out[1] = acc.value;
      out[2] = res.value;
      out[3] = P.value;
      out[4] = cl.value;
      out[5] = acc.value;
      out[6] = P.value;
      if (J)
      {
        J[0 * n + 1] = 1.0;
        cruiseRow(J + 1 * n, acc);
        cruiseRow(J + 2 * n, res);
        cruiseRow(J + 3 * n, P);
        cruiseRow(J + 4 * n, cl);
        cruiseRow(J + 5 * n, acc);
        cruiseRow(J + 6 * n, P);
      }
      break;
    }
    case FlightPhase::Transition:
    {
      const double V = w[1];
      const um::TiltWingScalar acc = model_->transitionAcceleration(V - tailwind_mps_, h0);
      out[0] = V;
      out[1] = acc.value;
      out[2] = model_->transitionPower(h0).value;
      if (J)
      {
        J[0 * n + 1] = 1.0;
        J[1 * n + 1] = acc.d_speed;
      }
      break;
    }
    case FlightPhase::Hover:
      out[0] = 0.0;
      out[1] = model_->hoverPower(h0);
      break;
    case FlightPhase::Descent:
    {
      const double h = w[0], Vc = w[1], T = w[2], dT = w[3];
      const um::TiltWingScalar acc = model_->verticalAcceleration(Vc, T, h);
      const um::TiltWingScalar vrs = model_->vrsRatio(Vc, T, h);
      const um::TiltWingScalar P = model_->verticalPower(Vc, T, h);
      out[0] = Vc;
      out[1] = acc.value;
      out[2] = dT;
      out[3] = vrs.value;
      out[4] = P.value;
      out[5] = P.value + thrust_rate_weight_ * dT * dT;
      if (J)
      {
        J[0 * n + 1] = 1.0;
        J[2 * n + 3] = 1.0;
        const int rows[] = {1, 3, 4, 5};
        const um::TiltWingScalar* values[] = {&acc, &vrs, &P, &P};
        for (int r = 0; r < 4; ++r)
        {
          J[rows[r] * n + 0] = values[r]->d_altitude;
          J[rows[r] * n + 1] = values[r]->d_speed;
          J[rows[r] * n + 2] = values[r]->d_thrust;
        }
        J[5 * n + 3] = 2.0 * thrust_rate_weight_ * dT;
      }
      break;
    }
  }
}

void TiltWingPhaseDynamics::toProfile(const double* w, const double* out, ProfilePoint& pt) const
{
  const double tilt = model_->params().wing_tilt_deg * M_PI / 180.0;
  switch (kind_)
  {
    case FlightPhase::Cruise:
      pt.x = w[0];
      pt.h = altitude_m_;
      pt.vx = w[1];
      pt.vh = 0.0;
      pt.pitch = w[2];
      pt.thrust = w[3];
      pt.power = out[3];
      break;
    case FlightPhase::Transition:
      pt.x = w[0];
      pt.h = altitude_m_;
      pt.vx = w[1];
      pt.vh = 0.0;
      pt.pitch = tilt;
      pt.thrust = model_->weight_N();
      pt.power = out[2];
      break;
    case FlightPhase::Hover:
      pt.x = w[0];
      pt.h = altitude_m_;
      pt.vx = pt.vh = 0.0;
      pt.pitch = tilt;
      pt.thrust = model_->weight_N();
      pt.power = out[1];
      break;
    case FlightPhase::Descent:
      pt.x = x_m_;
      pt.h = w[0];
      pt.vx = 0.0;
      pt.vh = w[1];
      pt.pitch = tilt;
      pt.thrust = w[2];
      pt.power = out[4];
      break;
  }
}

double TiltWingPhaseDynamics::alongTrack(const PhaseSolution& phase, int point) const
{
  return kind_ == FlightPhase::Descent ? x_m_ : phase.states(point, 0);
}

void TiltWingPhaseDynamics::alongTrackAltitude(const Eigen::VectorXd& state, double& x_m, double& h_m) const
{
  if (kind_ == FlightPhase::Descent)
  {
    x_m = x_m_;
    h_m = state(0);
  }
  else
  {
    x_m = state(0);
    h_m = altitude_m_;
  }
}

TiltWingTransition tiltWingTransition(const um::TiltWingModel& model, double initial_speed_mps, double altitude_m,
                                      double tailwind_mps)
{
  TiltWingTransition t;
  t.start_airspeed_mps = initial_speed_mps - tailwind_mps;
  t.end_ground_speed_mps = model.params().transition_end_speed_mps + std::max(0.0, tailwind_mps);
  t.end_airspeed_mps = t.end_ground_speed_mps - tailwind_mps;
  t.duration_s = model.transitionTime_s(t.start_airspeed_mps, altitude_m, t.end_airspeed_mps);
  t.air_distance_m = model.transitionDistance_m(t.start_airspeed_mps, altitude_m, t.end_airspeed_mps);
  t.distance_m = t.air_distance_m + tailwind_mps * t.duration_s;
  return t;
}

FlightOcp buildTiltWingArrival(std::shared_ptr<const um::TiltWingModel> model, const TiltWingMission& m,
                               OcpObjective objective, double time_to_arrival_s, const MeshSizes& mesh)
{
  const um::TiltWingParams& p = model->params();
  const double W = model->weight_N();
  const double D = m.distance_m, h0 = m.initial_altitude_m, hf = m.final_altitude_m, V0 = m.initial_speed_mps;
  const double Tmax = objective == OcpObjective::Energy ? time_to_arrival_s : 1e5;
  // the level phases fly the airspeed V - W0; the hover and the descent are stationary over the ground
  const double W0 = m.wind.at(h0);
  const TiltWingTransition tr = tiltWingTransition(*model, V0, h0, W0);
  const double t_tr = tr.duration_s, x_tr = tr.distance_m;
  // the vertical descent lasts at most 5 % longer than its fastest (VRS-limited) one: delay waits at cruise
  // altitude, above the pad, not low over it (docs/conops.md "Tilt-wing")
  constexpr double kDescentTimeFactor = 1.05;
  const double t_desc = kDescentTimeFactor * model->fastestVerticalDescentTime(h0, hf);
  const double x_cruise = std::max(1.0, D - x_tr);
  const double t_cruise = x_cruise / V0;
  const double t_total = objective == OcpObjective::Energy ? time_to_arrival_s : t_cruise + t_tr + t_desc;
  FlightOcp f;
  f.tod_phase = 3;
  const double hover_power = model->hoverPower(h0);

  // 1. cruise
  PhaseSpec c;
  const auto cruise = std::make_shared<const TiltWingPhaseDynamics>(model, FlightPhase::Cruise, h0, D, 0.0, W0);
  c.initialize(cruise, "cruise", mesh.intervalsFor(t_cruise, 0));
  c.state_lower << 0.0, p.cruise_speed_min_mps + W0;  // airspeed bounds on the ground speed
  c.state_upper << D, std::min(p.cruise_speed_max_mps, p.vmo_mps) + W0;
  c.initial_state_lower << 0.0, V0;
  c.initial_state_upper << 0.0, V0;
  c.control_lower << -0.2, 0.0;
  c.control_upper << 0.5, p.thrust_max_N;
  c.path_lower << 0.0, -kInf, -kInf, m.constant_speed ? 0.0 : -kInf;
  c.path_upper << 0.0, p.max_power_W, p.cl_max, m.constant_speed ? 0.0 : kInf;
  const um::TiltWingCruiseTrim trim = model->cruiseTrim(tr.start_airspeed_mps, h0);
  c.guess_initial_state << 0.0, V0;
  c.guess_final_state << x_cruise, V0;
  c.guess_control << trim.alpha_rad, trim.thrust_N;
  c.duration_lower = 1.0;
  c.duration_upper = Tmax;
  c.guess_duration = t_cruise;
  c.state_scale << std::max(1000.0, D), 50.0;
  c.control_scale << 0.1, std::max(1.0, trim.thrust_N);
  c.path_scale << W, hover_power, 1.0, 1.0;
  c.duration_scale = t_cruise;
  f.addPhase(c, FlightPhase::Cruise, cruise);

  // 2. transition (the drag-only deceleration is fast at first: a finer mesh)
  PhaseSpec t;
  const auto transition =
      std::make_shared<const TiltWingPhaseDynamics>(model, FlightPhase::Transition, h0, D, 0.0, W0);
  t.initialize(transition, "transition", std::max(40, mesh.intervalsFor(t_tr, 1)));
  t.state_lower << 0.0, 0.0;
  t.state_upper << D, p.vmo_mps + W0;
  t.final_state_lower << D, tr.end_ground_speed_mps;
  t.final_state_upper << D, tr.end_ground_speed_mps;
  t.guess_initial_state << x_cruise, V0;
  t.guess_final_state << D, tr.end_ground_speed_mps;
  const double Va0 = tr.start_airspeed_mps;
  t.guess_function = [Va0, W0, k_inv = tr.air_distance_m / std::log(Va0 / tr.end_airspeed_mps), x_cruise, t_tr](
                         double tau, Eigen::VectorXd& x, Eigen::VectorXd& u, Eigen::VectorXd& z) {
    // analytic airspeed V_a(t) = V_a0 / (1 + k V_a0 t), x(t) = ln(1 + k V_a0 t) / k + W0 t
    const double time = tau * t_tr, k = 1.0 / k_inv;
    x.resize(2);
    x << x_cruise + std::log(1.0 + k * Va0 * time) / k + W0 * time, Va0 / (1.0 + k * Va0 * time) + W0;
    u.resize(0);
    z.resize(0);
  };
  t.duration_lower = 1.0;
  t.duration_upper = Tmax;
  t.guess_duration = t_tr;
  t.state_scale << std::max(1000.0, D), 50.0;
  t.duration_scale = std::max(1.0, t_tr);
  f.addPhase(t, FlightPhase::Transition, transition);

  // 3. hover above the vertiport
  PhaseSpec hv;
  const auto hover = std::make_shared<const TiltWingPhaseDynamics>(model, FlightPhase::Hover, h0, D);
  hv.initialize(hover, "hover", mesh.fixed.size() > 2 ? mesh.fixed[2] : 3);
  hv.guess_initial_state << D;
  hv.guess_final_state << D;
  hv.duration_lower = 0.0;
  hv.duration_upper = Tmax;
  hv.guess_duration = std::max(0.0, t_total - t_cruise - t_tr - t_desc);  // the delay the cruise does not absorb
  hv.state_scale << std::max(1000.0, D);
  hv.duration_scale = std::max(10.0, hv.guess_duration);
  f.addPhase(hv, FlightPhase::Hover, hover);

  // 4. vertical descent h0 -> hf, hover to hover; thrust is a state driven by its rate, whose
  // regularization makes a rate of 1 % of the weight per second cost 1 % of hover power
  const double thrust_rate_weight = 0.01 * hover_power / std::pow(0.01 * W, 2);
  PhaseSpec d;
  const auto descent =
      std::make_shared<const TiltWingPhaseDynamics>(model, FlightPhase::Descent, h0, D, thrust_rate_weight);
  d.initialize(descent, "descent", mesh.intervalsFor(t_desc, 3));
  d.state_lower << std::min(p.altitude_min_m, hf), -p.descent_rate_max_mps, 0.05 * W;
  d.state_upper << p.altitude_max_m, p.climb_rate_max_mps, p.thrust_max_N;
  d.initial_state_lower << h0, 0.0, 0.05 * W;
  d.initial_state_upper << h0, 0.0, p.thrust_max_N;
  d.final_state_lower << hf, 0.0, 0.05 * W;
  d.final_state_upper << hf, 0.0, p.thrust_max_N;
  d.path_lower << p.vrs_ratio_min, -kInf;
  d.path_upper << 0.0, p.max_power_W;
  d.guess_initial_state << h0, 0.0, W;
  d.guess_final_state << hf, 0.0, W;
  d.guess_function = [model, h0, hf, t_desc](double tau, Eigen::VectorXd& x, Eigen::VectorXd& u,
                                                            Eigen::VectorXd& z) {
    descentGuess(*model, h0, hf, t_desc, t_desc, tau, x, u);
    z.resize(0);
  };
  // the descent lasts t_desc, also for the earliest arrival (a fixed duration: the phases sum to the RTA exactly)
  d.duration_lower = d.duration_upper = t_desc;
  d.guess_duration = t_desc;
  d.state_scale << std::max(10.0, h0), 3.0, W;
  d.control_lower << -p.thrust_rate_max_g_per_s * W;  // vehicle's thrust-rate limit
  d.control_upper << p.thrust_rate_max_g_per_s * W;
  d.control_scale << 0.01 * W;
  d.path_scale << 0.3, hover_power;
  d.duration_scale = t_desc;
  f.addPhase(d, FlightPhase::Descent, descent);

  f.problem.linkages = {{0, {0, 1}, {}}, {1, {0}, {}}};
  LinearEventConstraint total;
  for (int i = 0; i < 4; ++i)
    total.terms.push_back({i, EndpointKind::Duration, 0, 1.0});
  total.scale = std::max(1.0, t_total);
  if (objective == OcpObjective::Energy)
  {
    total.lower = total.upper = time_to_arrival_s;
    f.problem.events.push_back(total);
    f.problem.objective_scale = hover_power * time_to_arrival_s;
  }
  else
  {
    f.problem.mayer = total.terms;
    f.problem.lagrange_weight = 0.0;
    f.problem.objective_scale = t_total;
  }
  return f;
}

}  // namespace uam_trajopt
